// The integration stage on the device: sampler dispatch → evaluate.comp (f at every point, fp64 sum per
// realization inside a workgroup) → only the M sums are read back. Instance i of an integrand uses realizations
// [i·m, (i + 1)·m) of the sampler, so instances see independent point sets.
#pragma once

#include <functional>
#include <vector>

#include "integrate/integrands.h"
#include "samplers/gpu_samplers.h"
#include "samplers/point_set.h"
#include "vk/context.h"

namespace stochspec {

class Integrator {
 public:
  explicit Integrator(vk::Context& ctx);
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  // estimates[k][i]: the secondary estimate (1/N) Σ f(x_j) of integrands[k][r / m] on realization r = first + i
  // of `run`, for the `count` realizations from `first` (a shard's range, docs/shards.md) inside [0, instances·m)
  // (every integrands[k] has the same number of instances); count < 0: to the end. A realization's estimate does
  // not depend on the range or batch it is computed in. The points are generated once per batch and shared by all
  // integrands. Throws Error(Exit::checkFailed) if point location in triangles missed or double-counted a point,
  // Error(Exit::usage) for sizes checkIntegrationSize rejects. `progress` (if any) is called after each submission
  // with the realizations done and the range's count; an exception it throws ends the estimate (Ctrl-C in Python).
  // `checkpoint` (if any) is called after each submission too, with the realizations done and a reader of their
  // estimates (as the result, for [first, first + done)), which reads back only when called: the caller decides
  // whether a checkpoint is due.
  using Estimates = std::vector<std::vector<double>>;
  using CheckpointFn = std::function<void(int done, const std::function<Estimates()>& soFar)>;
  Estimates estimate(const SamplerRun& run, int m, const std::vector<std::vector<Integrand>>& integrands, int first = 0,
                     int count = -1, const std::function<void(int done, int total)>& progress = {},
                     const CheckpointFn& checkpoint = {});

  double gpuMs() const { return gpuMs_; }  // wall time spent in submissions, summed

 private:
  vk::Context& ctx_;
  SamplerStage sampler_;
  vk::Program evaluate_;
  double gpuMs_ = 0;
};

// CPU twin: the same estimates from the points themselves, in fp64 (realization r of `points` is global
// realization realization0 + r).
std::vector<double> estimateOnCpu(const PointSet& points, int realization0, int m,
                                  const std::vector<Integrand>& instances);

}  // namespace stochspec
