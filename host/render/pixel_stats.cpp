#include "render/pixel_stats.h"

#include "common/error.h"
#include "common/welford.h"

namespace stochspec {

Image PixelStats::image() const {
  Image img{width, height, std::vector<float>(3 * std::size_t(width) * std::size_t(height))};
  for (std::size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = float(values[2 * i]);
  return img;
}

void mergeInto(PixelStats& into, const PixelStats& b) {
  if (into.width != b.width || into.height != b.height || into.values.size() != b.values.size())
    throw Error(Exit::internal, "mergeInto: pixel states of different images");
  if (mergedTrivially(into, b)) return;
  const ChanStep step(double(into.count), double(b.count));
  for (std::size_t i = 0; i < into.values.size(); i += 2)
    step(into.values[i], into.values[i + 1], b.values[i], b.values[i + 1]);  // (mean, M2) per channel
  into.count += b.count;
}

}  // namespace stochspec
