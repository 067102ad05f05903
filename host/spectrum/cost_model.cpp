#include "spectrum/cost_model.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace stochspec {

namespace {
// The precision modes by name (gpu_spectrum.h's precisionName); a model names each, so none falls back silently.
constexpr const char* kModes[] = {"naive32", "exact32", "exact32-acc64", "fp64"};

double positive(const nlohmann::json& object, const char* key, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number()) throw Error(Exit::input, where + ": '" + key + "' must be a number");
  const double v = it->get<double>();
  if (!std::isfinite(v) || v <= 0) throw Error(Exit::input, where + ": '" + key + "' must be finite and positive");
  return v;
}

const nlohmann::json& object(const nlohmann::json& parent, const char* key, const std::string& where) {
  const auto it = parent.find(key);
  if (it == parent.end() || !it->is_object()) throw Error(Exit::input, where + ": '" + key + "' must be an object");
  return *it;
}

NufftCost readNufft(const nlohmann::json& model, const char* key, const std::string& file) {
  const nlohmann::json& o = object(model, key, file);
  const std::string where = file + ": " + key;
  return {positive(o, "fft_ns", where), positive(o, "grid_ns", where), positive(o, "spread_ns", where)};
}

nlohmann::json nufftJson(const NufftCost& c) {
  return {{"fft_ns", c.fftNs}, {"grid_ns", c.gridNs}, {"spread_ns", c.spreadNs}};
}
}  // namespace

// Fitted per stage from one loaded run of W3 and W4 at K = 512 (exact32 direct; the fp32 NUFFT's spread, fft,
// convert and deconvolve stages). One set serves every mode: fp64's direct and NUFFT paths are both slower.
const CostModel& builtinCostModel() {
  static const CostModel model = [] {
    CostModel m;
    // Fitted by `stochspec bench` on lavapipe, 2-core AMD EPYC
    // (results/bench/llvmpipe-llvm-15.0.6-256-bits-on-amd-epyc).
    m.directNs = {{"naive32", 0.22}, {"exact32", 0.34}, {"exact32-acc64", 0.30}, {"fp64", 0.61}};
    m.nufft32 = {1.3, 7.2, 10.1};
    m.nufft64 = {1.7, 5.8, 7.5};
    m.source = "built in (lavapipe, 2-core AMD EPYC; stochspec bench fits this device's, --cost-model reads them)";
    return m;
  }();
  return model;
}

double directCostMs(const CostModel& model, const std::string& precision, int n, int k) {
  const double half = k / 2 + 1;
  return model.directNs.at(precision) * n * half * half * 1e-6;
}

double nufftCostMs(const CostModel& model, bool fp64, int n, int fine, int width) {
  const NufftCost& c = fp64 ? model.nufft64 : model.nufft32;
  const double nf2 = double(fine) * fine;
  return (c.fftNs * nf2 * std::log2(nf2) + c.gridNs * nf2 + c.spreadNs * double(n) * width * width) * 1e-6;
}

long long crossoverN(const CostModel& model, const std::string& precision, bool nufftFp64, int k, int fine, int width) {
  const double half = k / 2 + 1;
  const double perPoint =
      model.directNs.at(precision) * half * half - (nufftFp64 ? model.nufft64 : model.nufft32).spreadNs * width * width;
  if (perPoint <= 0) return 0;
  const double fixedNs = nufftCostMs(model, nufftFp64, 0, fine, width) * 1e6;
  return static_cast<long long>(std::floor(fixedNs / perPoint)) + 1;
}

nlohmann::json costModelJson(const CostModel& model) {
  return {{"source", model.source},
          {"direct_ns_per_term", model.directNs},
          {"nufft32", nufftJson(model.nufft32)},
          {"nufft64", nufftJson(model.nufft64)}};
}

CostModel readCostModel(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(Exit::input, name + ": cannot open the cost model");
  std::stringstream text;
  text << in.rdbuf();
  const nlohmann::json doc = nlohmann::json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object()) throw Error(Exit::input, name + ": not a JSON object");
  const nlohmann::json& model = doc.contains("cost_model") ? object(doc, "cost_model", name) : doc;
  CostModel m;
  const nlohmann::json& direct = object(model, "direct_ns_per_term", name);
  for (const char* mode : kModes) m.directNs[mode] = positive(direct, mode, name + ": direct_ns_per_term");
  m.nufft32 = readNufft(model, "nufft32", name);
  m.nufft64 = readNufft(model, "nufft64", name);
  const auto source = model.find("source");
  m.source = name + (source != model.end() && source->is_string() ? " (" + source->get<std::string>() + ")" : "");
  return m;
}

}  // namespace stochspec
