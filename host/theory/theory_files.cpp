#include "theory/theory_files.h"

#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include "common/error.h"
#include "io/atomic_file.h"
#include "io/manifest.h"

namespace stochspec {

const char* const kTheoryConventions =
    "sigma is a fraction of the grid spacing 1/sqrt(N); the actual scale is s = sigma/sqrt(N) (Gaussian: standard "
    "deviation per axis; box: half-width per axis); x = 2 pi s |w|; S(w) = (1/N) sum_j exp(-2 pi i w.x_j); "
    "ratio = |<S'>| / |S_grid| on the aliases w = 0 mod sqrt(N); variance = N V(S), ring means over |w| in "
    "[r - 1/2, r + 1/2)";

PaperEquations fig4PaperEquations(const std::string& sampler) {
  return sampler == "bjitter" ? PaperEquations{10, 11} : PaperEquations{8, 9};
}

std::vector<std::string> theoryCsvComments(const TheoryExperiment& ex, const std::string& device) {
  return {toolLine(), "experiment: " + ex.name + " (" + ex.kind + ")  " + ex.description, "device: " + device,
          "command: " + commandLine(), "conventions: " + std::string(kTheoryConventions)};
}

void writeFig4Exr(const std::filesystem::path& path, const std::vector<Fig4Ring>& rings, int k, int sigmas) {
  const int width = k / 2 - 1, height = sigmas;
  if (rings.size() != std::size_t(width) * std::size_t(height))
    throw Error(Exit::internal, "writeFig4Exr: " + std::to_string(rings.size()) + " rings for " +
                                    std::to_string(height) + " σ of " + std::to_string(width));
  std::vector<std::pair<std::string, std::vector<float>>> channels = {
      {"ratio.exact", {}},    {"ratio.paper", {}},    {"ratio.measured", {}},   {"ratio.exact_aliases", {}},
      {"variance.exact", {}}, {"variance.paper", {}}, {"variance.measured", {}}};
  for (const Fig4Ring& r : rings) {
    const double values[] = {r.ratioExact,    r.ratioPaper,    r.ratioMeasured,   r.ratioExactAliases,
                             r.varianceExact, r.variancePaper, r.varianceMeasured};
    for (std::size_t c = 0; c < channels.size(); ++c) channels[c].second.push_back(float(values[c]));
  }
  AtomicFile file(path);
  try {
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    header.insert("stochspec.layout",
                  Imf::StringAttribute("pixel (x, y): ring radius x + 1, sigma = sigmas[y] of fig4.json; "
                                       "ratio.measured and ratio.exact_aliases are NaN where a ring holds no alias"));
    Imf::FrameBuffer frame;
    for (const auto& [name, pixels] : channels) {
      header.channels().insert(name, Imf::Channel(Imf::FLOAT));
      frame.insert(name, Imf::Slice::Make(Imf::FLOAT, pixels.data(), header.dataWindow()));
    }
    Imf::OutputFile out(file.tempPath().c_str(), header);
    out.setFrameBuffer(frame);
    out.writePixels(height);
  } catch (const Iex::BaseExc& e) {
    throw Error(Exit::output, "cannot write " + path.string() + ": " + e.what());
  }
  file.commit();
}

std::string departuresReport(const std::string& tableMarkdown) {
  return "# Where the paper's second-order forms stop holding\n\nWritten by `" + commandLine() + "` with " +
         toolLine() +
         ". The smallest x = 2π·σ·|ω| at which each form departs from the exact one by more than the threshold, "
         "relative to the exact value; σ is the actual scale (the key's σ divided by √N).\n\n" +
         tableMarkdown;
}

}  // namespace stochspec
