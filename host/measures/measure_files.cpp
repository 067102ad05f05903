#include "measures/measure_files.h"

#include <cinttypes>
#include <cstdio>

#include "io/atomic_file.h"
#include "io/csv_comments.h"
#include "io/manifest.h"

namespace stochspec {
namespace {

std::string g17(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

nlohmann::json spreadJson(const Spread& s) { return {{"mean", s.mean}, {"sd", s.sd}, {"min", s.min}, {"max", s.max}}; }

}  // namespace

nlohmann::json writeMeasureOutputs(const vk::DeviceInfo* device, const MeasureOutputs& out, const MeasuresResult& r) {
  const unsigned measures = r.options.measures;
  const std::vector<std::string> header = {toolLine(), "label: " + out.label, out.originComment,
                                           device ? "device: " + deviceLine(*device) : "device: the CPU twin",
                                           "command: " + commandLine()};
  nlohmann::json outputs = nlohmann::json::object(), summary = nlohmann::json::object();

  if (measures & kPcfMeasure) {
    std::string text = csvComments(header);
    text +=
        csvComments({"pair correlation g(r) on the unit torus: pairs i<j at toroidal distance in [r_low, r_high), "
                     "divided by N(N-1)/2 * pi (r_high^2 - r_low^2); g = 1 for uniform random points",
                     "g: mean over realizations; g_sd: its sample standard deviation over realizations; pairs: "
                     "summed over realizations"});
    text += "r,r_low,r_high,pairs,g,g_sd\n";
    for (std::size_t b = 0; b < r.pcf.g.size(); ++b) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%" PRIu64, r.pcf.pairs[b]);
      text += g17((r.pcf.rLow[b] + r.pcf.rHigh[b]) / 2) + "," + g17(r.pcf.rLow[b]) + "," + g17(r.pcf.rHigh[b]) + "," +
              buf + "," + g17(r.pcf.g[b]) + "," + g17(r.pcf.gSd[b]) + "\n";
    }
    writeTextFile(out.outDir / (out.stem + ".pcf.csv"), text);
    outputs["pcf_csv"] = out.stem + ".pcf.csv";
    summary["pcf"] = {{"bins", r.options.bins},
                      {"bin_width", 0.5 / r.options.bins},
                      {"kernel", "histogram: bins of width 1/(2 bins) over r in [0, 1/2), exact integer counts"}};
  }
  if (measures & kDiscrepancyMeasure) {
    std::string text = csvComments(header);
    text +=
        csvComments({"L2 discrepancies (the discrepancy D, not D^2) per realization, closed forms: "
                     "l2star (Warnock), centered, wraparound, symmetric (Hickernell), generalized (Lemieux)"});
    text += "realization";
    for (DiscrepancyKind k : kDiscrepancyKinds) text += std::string(",") + discrepancyName(k);
    text += "\n";
    for (int i = 0; i < r.realizations; ++i) {
      text += std::to_string(i);
      for (DiscrepancyKind k : kDiscrepancyKinds) text += "," + g17(r.discrepancy[std::size_t(k)][std::size_t(i)]);
      text += "\n";
    }
    writeTextFile(out.outDir / (out.stem + ".discrepancy.csv"), text);
    outputs["discrepancy_csv"] = out.stem + ".discrepancy.csv";
    nlohmann::json d = nlohmann::json::object();
    for (DiscrepancyKind k : kDiscrepancyKinds) {
      d[discrepancyName(k)] = spreadJson(r.discrepancySpread[std::size_t(k)]);
      d[discrepancyName(k)]["random_expectation_d2"] = randomDiscrepancySquared(k, r.n);
    }
    summary["discrepancy"] = d;
  }
  if (measures & kMinDistanceMeasure) {
    std::string text = csvComments(header);
    text +=
        csvComments({"minimum toroidal distance per realization; relative_radius = min_distance / d_max, "
                     "d_max = sqrt(2 / (sqrt(3) N)) = " +
                     g17(hexagonalDistance(r.n)) + " (hexagonal packing)"});
    text += "realization,min_distance,relative_radius\n";
    for (int i = 0; i < r.realizations; ++i)
      text += std::to_string(i) + "," + g17(r.minDistance[std::size_t(i)]) + "," +
              g17(r.relativeRadius[std::size_t(i)]) + "\n";
    writeTextFile(out.outDir / (out.stem + ".mindist.csv"), text);
    outputs["mindist_csv"] = out.stem + ".mindist.csv";
    summary["mindist"] = {{"min_distance", spreadJson(r.minDistanceSpread)},
                          {"relative_radius", spreadJson(r.relativeRadiusSpread)},
                          {"d_max", hexagonalDistance(r.n)}};
  }
  nlohmann::json fields = {
      {"label", out.label},
      {out.originKey, out.origin},
      {"config", {{"measures", measuresName(measures)}, {"n", r.n}, {"realizations", r.realizations}}},
      {"measures", summary},
      {"timings",
       {{"pair_pass_ms", r.pairMs},
        {"pair_pass_ms_per_realization", r.pairMs / std::max(r.realizations, 1)},
        {"source", "wall clock"}}},
      {"outputs", outputs}};
  nlohmann::json manifest = provenanceJson(device, fields);
  writeJsonFile(out.outDir / (out.stem + ".measures.json"), manifest);
  return manifest;
}

}  // namespace stochspec
