// The window's image of a statistic, made on a worker thread: the readback of the device's state is quick, but
// finalizing K×K elements and mapping them through the colormap cost as much as a frame on lavapipe (with the
// readback, about 35 ms of CPU at K 512). The render thread reads the state back, hands it over, and later copies
// a finished image.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "samplers/point_set.h"
#include "spectrum/accumulator.h"
#include "spectrum/stats.h"

namespace stochspec::view {

// What to draw. Exactly one source: a live run's state (finalized here with the headless path's
// finalizeAccumulator), finalized statistics (a saved EXR), or realization 0's points.
struct ImageJob {
  Accumulator state;
  int n = 0;  // points per realization, for the state
  std::optional<SpectrumStats> stats;
  std::optional<PointSet> points;
  int k = 0;               // the image's side (for points)
  std::uint32_t show = 0;  // gpu::kShow*
  std::uint64_t generation = 0;
};

struct Image {
  int k = 0;
  std::vector<std::uint32_t> colours;  // colormapRgba per K×K pixel
  std::vector<float> rings;            // the radial average of the statistic shown; none for points
  std::uint32_t show = 0;              // the job's
  std::uint64_t generation = 0;
};

// One worker, one job at a time.
class ImageWorker {
 public:
  ImageWorker();
  ~ImageWorker();
  ImageWorker(const ImageWorker&) = delete;
  ImageWorker& operator=(const ImageWorker&) = delete;

  bool busy();                  // a job started whose image has not been taken
  bool ready();                 // that image is finished
  void start(ImageJob job);     // only when !busy()
  std::optional<Image> take();  // the finished image, if there is one; rethrows what the job threw
  Image wait();                 // blocks until the started job's image is finished (only when busy())

 private:
  void loop();
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<ImageJob> job_;
  std::optional<Image> done_;
  std::exception_ptr failed_;
  bool running_ = false, stop_ = false;
  std::thread thread_;
};

}  // namespace stochspec::view
