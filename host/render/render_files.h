// What a render reads and writes besides the scene file: the request from the command line and the setup made
// from it, the cached reference (<dir>/reference/), the images (EXR, PNG, NPY), a render's manifest fields, and a
// sheet's summary.json and table.md. `render` and `merge` write the same files through these.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/image_files.h"
#include "render/cpu_render.h"
#include "render/effects.h"
#include "render/sheet.h"
#include "vk/context.h"

namespace stochspec {

// What `render SCENE` takes from its flags (-s, --spp, --domain, --effect, --seed).
struct RenderRequest {
  std::string strategy = "jitter";
  int spp = 16;
  std::map<std::string, std::string> domainStrategies;
  std::map<Effect, bool> forced;
  std::uint32_t seed = 1;
};
// Checks spp and the domains' strategies (Error(Exit::usage)) before any device work.
RenderSetup makeSetup(const Scene& scene, const RenderRequest& request);

inline constexpr const char* kReferenceStrategy = "sobol.owen";     // unbiased, the lowest variance per sample here
inline constexpr std::uint32_t kReferenceSeedOffset = 0x9e3779b9u;  // its noise is independent of the render's

// The reference's request: the same scene and effects, sobol.owen at `spp`, its seed offset.
RenderRequest referenceRequest(const RenderRequest& r, int spp);
// <dir>/reference/<scene>-<hash>.exr, the hash (FNV-1a) over the scene file, the forced effects, the reference's
// spp and seed, and the render shader's SPIR-V.
std::filesystem::path referencePath(const std::filesystem::path& dir, const Scene& scene, const RenderRequest& r,
                                    int spp);
// The cached reference at `file` when it exists and has the scene's size.
std::optional<Image> readCachedReference(const std::filesystem::path& file, const Scene& scene);

double meanSquaredError(const Image& a, const Image& b);

// FNV-1a (64 bits, hex) of a file's bytes: render shards name their scene file's, so merge refuses one that changed.
std::string fileFingerprint(const std::string& file);

// "<scene>-<key>-<spp>spp" (the key with anything but letters, digits and dots as '_').
std::string fileStem(const std::string& key);
std::string renderStem(const Scene& scene, const RenderRequest& r);

// {"effects": [...], "domains": [...]}: what the render simulates and how it samples.
nlohmann::json samplingJson(const RenderSetup& setup);
// A render manifest's description of what was rendered: scene, strategy, spp, seed, sampling.
nlohmann::json renderFields(const RenderSetup& setup, const RenderRequest& r);
// The twin check of a manifest, `against` saying what was compared.
nlohmann::json checkJson(const TwinComparison& c, const std::string& against);

// <stem>.exr and .png (and .npy when `npy`) in `dir`.
void writeRenderImages(const std::filesystem::path& dir, const std::string& stem, const Image& image, bool npy);

// One row of a sheet: a render's strategy, spp, time and MSE.
struct SheetRow {
  std::string strategy;  // canonical key
  int spp = 0;
  double renderMs = 0, mse = 0;
  bool checkPassed = false;
  std::string image;  // the .npy, relative to the sheet's folder
};
struct EffectCost {
  std::string effect;
  double msWith = 0, msWithout = 0;
};
// summary.json and table.md of a sheet in `dir`. `device`: where it rendered.
void writeSheetFiles(const std::filesystem::path& dir, const vk::DeviceInfo& device, const Sheet& sheet,
                     const Scene& scene, const RenderSetup& setup, const std::vector<SheetRow>& rows,
                     const std::string& costStrategy, int costSpp, const std::vector<EffectCost>& costs);

}  // namespace stochspec
