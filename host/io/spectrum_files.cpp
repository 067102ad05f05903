#include "io/spectrum_files.h"

#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>

#include <array>
#include <cinttypes>
#include <cstdio>

#include "common/error.h"
#include "io/atomic_file.h"
#include "io/csv_comments.h"

namespace fs = std::filesystem;

namespace stochspec {
namespace {

constexpr const char* kNormalization =
    "S(w) = (1/N) sum_j exp(-2 pi i w.x_j); periodogram = N<|S|^2>; variance = N(V(Re S)+V(Im S)), unbiased "
    "(M-1); pixel (x,y) <-> w = (x-K/2, y-K/2)";
constexpr const char* kNormalizationAttr = "stochspec.normalization";
constexpr const char* kNAttr = "stochspec.n";
constexpr const char* kRealizationsAttr = "stochspec.realizations";

constexpr std::array<const char*, 5> kChannels = {"mean.re", "mean.im", "amplitude", "periodogram", "variance"};

// The channels in kChannels order, so writer and reader cannot disagree on which vector is which.
template <class Stats>
auto channelsOf(Stats& s) {
  return std::array{&s.meanRe, &s.meanIm, &s.amplitude, &s.periodogram, &s.variance};
}

}  // namespace

void writeSpectrumExr(const fs::path& path, const SpectrumStats& stats) {
  const std::size_t cells = std::size_t(stats.k) * std::size_t(stats.k);
  const auto channels = channelsOf(stats);
  for (const auto* channel : channels)
    if (stats.k <= 0 || channel->size() != cells)
      throw Error(Exit::internal, "writeSpectrumExr: channel size does not match K = " + std::to_string(stats.k));

  // OpenEXR stores float; convert every channel first (the buffers must outlive writePixels).
  std::array<std::vector<float>, 5> pixels;
  for (std::size_t c = 0; c < kChannels.size(); ++c) {
    pixels[c].resize(cells);
    for (std::size_t i = 0; i < cells; ++i) pixels[c][i] = static_cast<float>((*channels[c])[i]);
  }

  AtomicFile file(path);
  try {
    Imf::Header header(stats.k, stats.k);
    header.compression() = Imf::ZIP_COMPRESSION;
    header.insert(kNormalizationAttr, Imf::StringAttribute(kNormalization));
    header.insert(kNAttr, Imf::IntAttribute(stats.n));
    header.insert(kRealizationsAttr, Imf::IntAttribute(stats.realizations));
    Imf::FrameBuffer frame;
    for (std::size_t c = 0; c < kChannels.size(); ++c) {
      header.channels().insert(kChannels[c], Imf::Channel(Imf::FLOAT));
      frame.insert(kChannels[c], Imf::Slice::Make(Imf::FLOAT, pixels[c].data(), header.dataWindow()));
    }
    Imf::OutputFile out(file.tempPath().c_str(), header);  // closed at the end of this scope, before commit
    out.setFrameBuffer(frame);
    out.writePixels(stats.k);
  } catch (const Iex::BaseExc& e) {
    throw Error(Exit::output, "cannot write " + path.string() + ": " + e.what());
  }
  file.commit();
}

SpectrumStats readSpectrumExr(const fs::path& path) {
  SpectrumStats s;
  try {
    Imf::InputFile in(path.c_str());
    const Imf::Header& header = in.header();
    const Imath::Box2i window = header.dataWindow();
    const int width = window.max.x - window.min.x + 1;
    const int height = window.max.y - window.min.y + 1;
    if (width != height || width % 2 != 0)
      throw Error(Exit::input, path.string() + ": not a stochspec spectrum (data window " + std::to_string(width) +
                                   "x" + std::to_string(height) + ", expected K x K with K even)");
    const auto* n = header.findTypedAttribute<Imf::IntAttribute>(kNAttr);
    const auto* m = header.findTypedAttribute<Imf::IntAttribute>(kRealizationsAttr);
    if (!n || !m)
      throw Error(Exit::input, path.string() + ": not a stochspec spectrum (missing " + kNAttr + " or " +
                                   kRealizationsAttr + " attribute)");
    s.k = width;
    s.n = n->value();
    s.realizations = m->value();

    const std::size_t cells = std::size_t(s.k) * std::size_t(s.k);
    std::array<std::vector<float>, 5> pixels;
    Imf::FrameBuffer frame;
    for (std::size_t c = 0; c < kChannels.size(); ++c) {
      if (!header.channels().findChannel(kChannels[c]))
        throw Error(Exit::input, path.string() + ": missing channel " + kChannels[c]);
      pixels[c].resize(cells);
      frame.insert(kChannels[c], Imf::Slice::Make(Imf::FLOAT, pixels[c].data(), window));
    }
    in.setFrameBuffer(frame);
    in.readPixels(window.min.y, window.max.y);

    const auto channels = channelsOf(s);
    for (std::size_t c = 0; c < kChannels.size(); ++c) channels[c]->assign(pixels[c].begin(), pixels[c].end());
  } catch (const Iex::BaseExc& e) {
    throw Error(Exit::input, "cannot read " + path.string() + ": " + e.what());
  }
  return s;
}

void writeRadialCsv(const fs::path& path, const std::vector<RadialRow>& rows, const std::vector<std::string>& comments,
                    const std::vector<CsvColumn>& extra) {
  for (const CsvColumn& c : extra)
    if (c.values.size() != rows.size())
      throw Error(Exit::internal, "writeRadialCsv: column " + c.name + " has " + std::to_string(c.values.size()) +
                                      " values for " + std::to_string(rows.size()) + " rows");
  std::string text = csvComments(comments);
  text += "radius,count,periodogram,amplitude,variance,anisotropy_db";
  for (const CsvColumn& c : extra) text += "," + c.name;
  text += "\n";
  char buf[256];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const RadialRow& r = rows[i];
    // %.9g round-trips float, the precision of the device's data.
    std::snprintf(buf, sizeof buf, "%d,%" PRId64 ",%.9g,%.9g,%.9g,%.9g", r.radius, r.count, r.periodogram, r.amplitude,
                  r.variance, r.anisotropyDb);
    text += buf;
    for (const CsvColumn& c : extra) {
      std::snprintf(buf, sizeof buf, ",%.9g", c.values[i]);
      text += buf;
    }
    text += "\n";
  }
  writeTextFile(path, text);
}

}  // namespace stochspec
