#include "view/image_worker.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <utility>

#include "view_shared.h"

namespace stochspec::view {
namespace {

Image makeImage(ImageJob job) {
  if (!job.stats && !job.points) job.stats = finalizeAccumulator(job.state, job.n);
  Image image;
  image.show = job.show, image.generation = job.generation;
  image.k = job.stats ? job.stats->k : job.k;
  const std::size_t k = std::size_t(image.k);
  image.colours.resize(k * k);
  const float lo = gpu::kShowLo[job.show], hi = gpu::kShowHi[job.show];
  if (job.points) {
    std::fill(image.colours.begin(), image.colours.end(), gpu::colormapRgba(gpu::logPosition(0.0f, lo, hi)));
    const PointSet& p = *job.points;
    for (int j = 0; p.realizations > 0 && j < p.n; ++j)
      image.colours[std::size_t(toUnit(p.y(0, j)) * double(k)) * k + std::size_t(toUnit(p.x(0, j)) * double(k))] =
          gpu::colormapRgba(gpu::logPosition(1.0f, lo, hi));
    return image;
  }
  const SpectrumStats& s = *job.stats;
  const std::vector<double>& c = job.show == gpu::kShowAmplitude  ? s.amplitude
                                 : job.show == gpu::kShowVariance ? s.variance
                                                                  : s.periodogram;
  // The colormap once per image, not per window pixel per frame: on lavapipe it cost more than the whole frame.
  for (std::size_t i = 0; i < k * k; ++i) image.colours[i] = gpu::colormapRgba(gpu::logPosition(float(c[i]), lo, hi));
  for (const RadialRow& row : radialAverage(s))
    image.rings.push_back(float(job.show == gpu::kShowAmplitude  ? row.amplitude
                                : job.show == gpu::kShowVariance ? row.variance
                                                                 : row.periodogram));
  return image;
}

}  // namespace

ImageWorker::ImageWorker() : thread_([this] { loop(); }) {}

ImageWorker::~ImageWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

bool ImageWorker::busy() {
  std::lock_guard<std::mutex> lock(mutex_);
  return job_ || running_ || done_ || failed_;
}

bool ImageWorker::ready() {
  std::lock_guard<std::mutex> lock(mutex_);
  return done_ || failed_;
}

void ImageWorker::start(ImageJob job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = std::move(job);
  }
  wake_.notify_all();
}

std::optional<Image> ImageWorker::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (failed_) std::rethrow_exception(std::exchange(failed_, nullptr));
  std::optional<Image> image = std::move(done_);
  done_.reset();
  return image;
}

Image ImageWorker::wait() {
  std::unique_lock<std::mutex> lock(mutex_);
  wake_.wait(lock, [this] { return done_ || failed_; });
  if (failed_) std::rethrow_exception(std::exchange(failed_, nullptr));
  Image image = std::move(*done_);
  done_.reset();
  return image;
}

void ImageWorker::loop() {
  // Below the render thread and the driver's threads: on a CPU device (lavapipe) they share the cores, and the
  // frame's slice should not wait for an image that can come a frame later. Linux gives each thread its own nice.
  setpriority(PRIO_PROCESS, id_t(syscall(SYS_gettid)), 10);
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this] { return stop_ || job_; });
    if (stop_) return;
    ImageJob job = std::move(*job_);
    job_.reset();
    running_ = true;
    lock.unlock();
    std::optional<Image> image;
    std::exception_ptr failed;
    try {
      image = makeImage(std::move(job));
    } catch (...) {
      failed = std::current_exception();  // handed to the render thread, which reports it
    }
    lock.lock();
    running_ = false;
    done_ = std::move(image);
    failed_ = failed;
    wake_.notify_all();
  }
}

}  // namespace stochspec::view
