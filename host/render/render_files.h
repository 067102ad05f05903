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
// spp and seed, and the render shader's SPIR-V; and `parts` when above 1 (a sheet's `--split n` renders its
// reference in n parts, as its merged shards do, and that image is one fp32 step from the whole one here and there).
std::filesystem::path referencePath(const std::filesystem::path& dir, const Scene& scene, const RenderRequest& r,
                                    int spp, int parts = 1);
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

// A render's manifest fields beside renderFields (which `fields` holds): its device time and what measured it, the
// reference it was compared with and the MSE (null without one), its twin check and its outputs.
nlohmann::json renderManifest(const vk::DeviceInfo* device, nlohmann::json fields, double renderMs,
                              const std::string& renderMsSource, const nlohmann::json& reference,
                              const nlohmann::json& mse, const nlohmann::json& check, const std::string& stem);

// A sheet's reference, rendered, read from its cache at `file` or merged from shards.
struct ReferenceImage {
  Image image;
  std::filesystem::path file;
  int spp = 0;
  bool cached = false;
};

// One render of a sheet, rendered or merged: `fields` starts as renderFields and may carry more (a merge's shards).
struct SheetRender {
  Image image;
  double renderMs = 0;
  TwinComparison check;
  nlohmann::json fields;
};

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
// The sheet's file stem of a render: "<key>-<spp>spp" (renders/ holds one scene's).
std::string sheetStem(const RenderRequest& r);

// Everything a sheet writes into `dir` but its plot, from its renders (in the sheet's order: spp by spp, the
// strategies in each) and reference: per render renders/<stem>.exr, .png, .npy and .json, renders/reference.npy,
// summary.json and table.md (sheet.md's tables). `device`: where it rendered, null for a merge (its manifests name
// the shards'), `devices` the table's words for it; `renderMsSource` what render_ms is; `parts` the layout.
// Returns whether every render's check passed.
bool writeSheet(const std::filesystem::path& dir, const vk::DeviceInfo* device, const std::string& devices,
                const Sheet& sheet, const Scene& scene, const ReferenceImage& reference,
                const std::vector<SheetRender>& renders, const std::vector<EffectCost>& costs,
                const std::string& renderMsSource, int parts);

}  // namespace stochspec
