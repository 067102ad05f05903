#include "render/render_files.h"

#include <cctype>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <sstream>

#include "common/limits.h"
#include "io/atomic_file.h"
#include "io/manifest.h"
#include "io/npy.h"
#include "io/png_file.h"
#include "vk/embedded_shaders.h"

namespace stochspec {
namespace {

namespace fs = std::filesystem;

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// FNV-1a, 64 bits.
struct Fnv1a {
  std::uint64_t h = 1469598103934665603ull;
  void mix(const void* data, std::size_t bytes) {
    for (std::size_t i = 0; i < bytes; ++i) h = (h ^ static_cast<const unsigned char*>(data)[i]) * 1099511628211ull;
  }
  std::string hex() const {
    char out[17];
    std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
    return out;
  }
};

// Over everything the reference depends on: the scene file, the effects forced, its spp and seed, and the render
// shader itself.
std::string referenceKey(const Scene& scene, const RenderRequest& r, int spp, int parts) {
  Fnv1a h;
  const std::string text = readFile(scene.file);
  h.mix(text.data(), text.size());
  for (const auto& [effect, on] : r.forced) {
    const int v[2] = {int(effect), on};
    h.mix(v, sizeof v);
  }
  const std::uint32_t v[2] = {std::uint32_t(spp), r.seed};
  h.mix(v, sizeof v);
  if (parts > 1) h.mix(&parts, sizeof parts);  // the whole reference keeps the key it always had
  for (const vk::EmbeddedShader& s : vk::embeddedShaders())
    if (s.name == "render") h.mix(s.words, s.count * sizeof(std::uint32_t));
  return h.hex();
}

}  // namespace

std::string fileFingerprint(const std::string& file) {
  Fnv1a h;
  const std::string text = readFile(file);
  h.mix(text.data(), text.size());
  return h.hex();
}

RenderSetup makeSetup(const Scene& scene, const RenderRequest& r) {
  checked(kSppBound, r.spp);
  RenderSetup setup;
  setup.scene = scene;
  setup.effects = deriveEffects(scene, r.forced);
  setup.domains = packDomains(setup.effects, scene, r.spp, r.strategy, r.domainStrategies, r.seed);
  setup.spp = r.spp;
  return setup;
}

RenderRequest referenceRequest(const RenderRequest& r, int spp) {
  RenderRequest rr = r;
  rr.strategy = kReferenceStrategy;
  rr.domainStrategies.clear();
  rr.spp = spp;
  rr.seed = r.seed + kReferenceSeedOffset;
  return rr;
}

fs::path referencePath(const fs::path& dir, const Scene& scene, const RenderRequest& r, int spp, int parts) {
  return dir / "reference" / (scene.name + "-" + referenceKey(scene, r, spp, parts) + ".exr");
}

std::optional<Image> readCachedReference(const fs::path& file, const Scene& scene) {
  if (!fs::exists(file)) return std::nullopt;
  Image image = readImageExr(file);
  if (image.width != scene.camera.width || image.height != scene.camera.height) return std::nullopt;
  return image;
}

double meanSquaredError(const Image& a, const Image& b) {
  double sum = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) sum += (double(a.rgb[i]) - b.rgb[i]) * (double(a.rgb[i]) - b.rgb[i]);
  return sum / double(a.rgb.size());
}

std::string fileStem(const std::string& key) {
  std::string s;
  for (char c : key) s += std::isalnum(static_cast<unsigned char>(c)) || c == '.' ? c : '_';
  return s;
}

std::string renderStem(const Scene& scene, const RenderRequest& r) {
  return scene.name + "-" + fileStem(parseSamplerKey(r.strategy).key) + "-" + std::to_string(r.spp) + "spp";
}

nlohmann::json samplingJson(const RenderSetup& s) {
  nlohmann::json effects = nlohmann::json::array(), domains = nlohmann::json::array();
  for (int i = 0; i < kEffects; ++i)
    effects.push_back(
        {{"name", effectName(Effect(i))}, {"on", s.effects.state[i].on}, {"reason", s.effects.state[i].reason}});
  for (const Domain& d : s.domains)
    domains.push_back(
        {{"name", d.name}, {"dims", {d.first, d.first + d.dims - 1}}, {"strategy", d.spec.key}, {"n", d.n}});
  return {{"effects", effects}, {"domains", domains}};
}

nlohmann::json renderFields(const RenderSetup& setup, const RenderRequest& r) {
  const Scene& scene = setup.scene;
  return {{"scene",
           {{"file", scene.file},
            {"name", scene.name},
            {"width", scene.camera.width},
            {"height", scene.camera.height},
            {"light_samples", scene.lightSamples}}},
          {"strategy", parseSamplerKey(r.strategy).key},
          {"spp", r.spp},
          {"seed", r.seed},
          {"sampling", samplingJson(setup)}};
}

nlohmann::json checkJson(const TwinComparison& c, const std::string& against) {
  return {{"against", against},         {"pixels", c.pixels},        {"edge_flips", c.flips},
          {"mismatches", c.mismatches}, {"max_abs_diff", c.maxDiff}, {"passed", c.passed()}};
}

void writeRenderImages(const fs::path& dir, const std::string& stem, const Image& img, bool npy) {
  writeImageExr(dir / (stem + ".exr"), img);
  writePng(dir / (stem + ".png"), img.width, img.height, img.rgb);
  if (npy) writeNpyFloat32(dir / (stem + ".npy"), img.rgb, {img.height, img.width, 3});
}

nlohmann::json renderManifest(const vk::DeviceInfo* device, nlohmann::json fields, double renderMs,
                              const std::string& renderMsSource, const nlohmann::json& reference,
                              const nlohmann::json& mse, const nlohmann::json& check, const std::string& stem) {
  fields.update({{"render_ms", renderMs},
                 {"render_ms_source", renderMsSource},
                 {"reference", reference},
                 {"mse", mse},
                 {"check", check},
                 {"outputs", {stem + ".exr", stem + ".png"}}});
  return provenanceJson(device, fields);
}

std::string sheetStem(const RenderRequest& r) {
  return fileStem(parseSamplerKey(r.strategy).key) + "-" + std::to_string(r.spp) + "spp";
}

namespace {

// summary.json and table.md of a sheet in `out`.
void writeSheetFiles(const fs::path& out, const vk::DeviceInfo* device, const std::string& devices, const Sheet& sheet,
                     const Scene& scene, const RenderSetup& setup, const std::vector<SheetRow>& rows,
                     const std::string& costStrategy, int costSpp, const std::vector<EffectCost>& costs) {
  nlohmann::json rowsJson = nlohmann::json::array(), costsJson = nlohmann::json::array();
  bool passed = true;
  for (const SheetRow& row : rows) {
    passed = passed && row.checkPassed;
    rowsJson.push_back({{"strategy", row.strategy},
                        {"spp", row.spp},
                        {"render_ms", row.renderMs},
                        {"mse", row.mse},
                        {"check_passed", row.checkPassed},
                        {"image", row.image}});
  }
  for (const EffectCost& e : costs)
    costsJson.push_back({{"effect", e.effect},
                         {"ms_with", e.msWith},
                         {"ms_without", e.msWithout},
                         {"cost_ms", e.msWith - e.msWithout}});
  const nlohmann::json summary = provenanceJson(
      device, {{"sheet", sheet.name},
               {"title", sheet.title},
               {"scene", scene.file},
               {"resolution", {scene.camera.width, scene.camera.height}},
               {"light_samples", scene.lightSamples},
               {"sampling", samplingJson(setup)},
               {"reference",
                {{"strategy", kReferenceStrategy}, {"spp", sheet.referenceSpp}, {"image", "renders/reference.npy"}}},
               {"renders", rowsJson},
               {"effect_costs", {{"strategy", costStrategy}, {"spp", costSpp}, {"effects", costsJson}}},
               {"checks_passed", passed}});
  writeJsonFile(out / "summary.json", summary);

  std::ostringstream md;
  md << "# " << sheet.title << "\n\nCommand: `" << commandLine() << "` with " << toolLine() << "; device " << devices
     << ". Scene " << scene.file << ", " << scene.camera.width << "×" << scene.camera.height << ", reference "
     << kReferenceStrategy << " at " << sheet.referenceSpp << " spp.\n\n";
  md << "| strategy | spp | render ms | MSE |\n|---|---|---|---|\n";
  for (const SheetRow& row : rows) {
    char line[160];
    std::snprintf(line, sizeof line, "| %s | %d | %.2f | %.3e |\n", row.strategy.c_str(), row.spp, row.renderMs,
                  row.mse);
    md << line;
  }
  md << "\nWhat each effect costs (" << costStrategy << ", " << costSpp
     << " spp; the same render with the effect compiled out, fastest of three each):\n\n| effect | ms with | ms "
        "without | cost ms |\n"
     << "|---|---|---|---|\n";
  for (const EffectCost& e : costs) {
    char line[160];
    std::snprintf(line, sizeof line, "| %s | %.2f | %.2f | %.2f |\n", e.effect.c_str(), e.msWith, e.msWithout,
                  e.msWith - e.msWithout);
    md << line;
  }
  writeTextFile(out / "table.md", md.str());
}

}  // namespace

bool writeSheet(const fs::path& dir, const vk::DeviceInfo* device, const std::string& devices, const Sheet& sheet,
                const Scene& scene, const ReferenceImage& ref, const std::vector<SheetRender>& renders,
                const std::vector<EffectCost>& costs, const std::string& renderMsSource, int parts) {
  const fs::path out = dir / "renders";
  ensureWritableDir(out);
  // Beside the renders, for the error maps of the sheet's plot.
  writeNpyFloat32(out / "reference.npy", ref.image.rgb, {ref.image.height, ref.image.width, 3});
  const nlohmann::json reference = {
      {"strategy", kReferenceStrategy}, {"spp", ref.spp}, {"file", ref.file.string()}, {"cached", ref.cached}};
  std::vector<SheetRow> rows;
  bool passed = true;
  std::size_t at = 0;
  for (int spp : sheet.spps)
    for (const std::string& key : sheet.strategies) {
      const SheetRender& render = renders.at(at++);
      const RenderRequest r{key, spp, {}, {}, sheet.seed};
      const std::string stem = sheetStem(r);
      const double mse = meanSquaredError(render.image, ref.image);
      writeRenderImages(out, stem, render.image, true);
      nlohmann::json fields = render.fields;
      if (parts > 1) fields["layout"] = {{"parts", parts}};
      writeJsonFile(out / (stem + ".json"),
                    renderManifest(device, fields, render.renderMs, renderMsSource, reference, mse,
                                   checkJson(render.check, "CPU twin (fp64), 8x8 pixels"), stem));
      passed = passed && render.check.passed();
      rows.push_back(
          {parseSamplerKey(key).key, spp, render.renderMs, mse, render.check.passed(), "renders/" + stem + ".npy"});
    }
  RenderRequest base;  // the sheet's sampling: its effects and domains (the default strategy and spp)
  base.seed = sheet.seed;
  writeSheetFiles(dir, device, devices, sheet, scene, makeSetup(scene, base), rows,
                  parseSamplerKey(sheet.costStrategy).key, sheet.spps.back(), costs);
  return passed;
}

}  // namespace stochspec
