#include "io/image_files.h"

#include <Iex.h>
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>

#include "common/error.h"
#include "io/atomic_file.h"

namespace stochspec {
namespace {

constexpr const char* kRgb[3] = {"R", "G", "B"};

// The three channels interleaved in `rgb`, addressed as the window's pixels.
Imf::FrameBuffer interleaved(float* rgb, int width) {
  Imf::FrameBuffer frame;
  for (int c = 0; c < 3; ++c)
    frame.insert(kRgb[c], Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(rgb + c), 3 * sizeof(float),
                                     3 * sizeof(float) * std::size_t(width)));
  return frame;
}

}  // namespace

void writeImageExr(const std::filesystem::path& path, const Image& image) {
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != 3 * std::size_t(image.width) * image.height)
    throw Error(Exit::internal, "writeImageExr: pixel count does not match the image size");
  std::vector<float> rgb = image.rgb;  // OpenEXR's slices take a non-const base pointer
  AtomicFile file(path);
  try {
    Imf::Header header(image.width, image.height);
    header.compression() = Imf::ZIP_COMPRESSION;
    for (const char* c : kRgb) header.channels().insert(c, Imf::Channel(Imf::FLOAT));
    Imf::OutputFile out(file.tempPath().c_str(), header);  // closed at the end of this scope, before commit
    out.setFrameBuffer(interleaved(rgb.data(), image.width));
    out.writePixels(image.height);
  } catch (const Iex::BaseExc& e) {
    throw Error(Exit::output, "cannot write " + path.string() + ": " + e.what());
  }
  file.commit();
}

Image readImageExr(const std::filesystem::path& path) {
  Image image;
  try {
    Imf::InputFile in(path.c_str());
    const Imath::Box2i window = in.header().dataWindow();
    if (window.min.x != 0 || window.min.y != 0) throw Error(Exit::input, path.string() + ": data window not at 0, 0");
    image.width = window.max.x + 1;
    image.height = window.max.y + 1;
    for (const char* c : kRgb)
      if (!in.header().channels().findChannel(c)) throw Error(Exit::input, path.string() + ": missing channel " + c);
    image.rgb.resize(3 * std::size_t(image.width) * image.height);
    in.setFrameBuffer(interleaved(image.rgb.data(), image.width));
    in.readPixels(0, window.max.y);
  } catch (const Iex::BaseExc& e) {
    throw Error(Exit::input, "cannot read " + path.string() + ": " + e.what());
  }
  return image;
}

}  // namespace stochspec
