#include "integrate/gpu_integrate.h"

#include <algorithm>
#include <chrono>
#include <cstring>

#include "../../shaders/integrate/integrate_shared.h"  // beside its shader: the stage's push block and layouts
#include "common/error.h"
#include "common/limits.h"
#include "common/scope_exit.h"
#include "integrate/integrate_experiment.h"
#include "vk/buffer.h"
#include "vk/program.h"

namespace stochspec {
namespace {

std::uint32_t shaderFamily(IntegrandFamily family) {
  switch (family) {
    case IntegrandFamily::occlusion:
    case IntegrandFamily::constant:
      return gpu::kIntegrandConstant;
    case IntegrandFamily::linear:
      return gpu::kIntegrandLinear;
    case IntegrandFamily::zonePlate:
      return gpu::kIntegrandZonePlate;
    case IntegrandFamily::trig:
      return gpu::kIntegrandTrig;
    case IntegrandFamily::gauss:
      return gpu::kIntegrandGauss;
  }
  return gpu::kIntegrandConstant;
}

bool hasTriangles(IntegrandFamily f) {
  return f == IntegrandFamily::occlusion || f == IntegrandFamily::constant || f == IntegrandFamily::linear;
}

}  // namespace

Integrator::Integrator(vk::Context& ctx) : ctx_(ctx) {
  sampler_ = createSamplerStage(ctx);
  evaluate_ = vk::createProgram(ctx, "evaluate", 3, sizeof(gpu::IntegratePush), {gpu::kIntegrateGroup});
}

Integrator::~Integrator() {
  vk::destroyProgram(ctx_, evaluate_);
  destroySamplerStage(ctx_, sampler_);
}

Integrator::Estimates Integrator::estimate(const SamplerRun& run, int m,
                                           const std::vector<std::vector<Integrand>>& integrands, int first, int count,
                                           const std::function<void(int done, int total)>& progress,
                                           const CheckpointFn& checkpoint) {
  if (integrands.empty()) return {};
  checkIntegrationSize(static_cast<long long>(integrands[0].size()), m);
  const auto instances = int(integrands[0].size());
  const int all = instances * m;  // ≤ 2^24 after the check
  if (count < 0) count = all - first;
  if (first < 0 || first > all || count > all - first)
    throw Error(Exit::internal, "estimate: realizations [" + std::to_string(first) + ", +" + std::to_string(count) +
                                    ") outside [0, " + std::to_string(all) + ")");
  const int end = first + count;
  const std::uint64_t limit = std::min<std::uint64_t>(ctx_.properties.limits.maxStorageBufferRange, 1ull << 26);
  const std::uint64_t bytes = 8 * std::uint64_t(run.n);
  // At most 2^20 points a submission, so that `progress` (and Ctrl-C with it) comes every fraction of a second.
  const auto batch =
      int(std::min<std::uint64_t>({limit / bytes, ctx_.properties.limits.maxComputeWorkGroupCount[0],
                                   std::max<std::uint64_t>(1, (1u << 20) / run.n), std::uint64_t(std::max(count, 1))}));
  if (batch == 0)
    throw Error(Exit::usage,
                "N = " + std::to_string(run.n) + " needs a larger buffer than the device's storage-buffer range");

  struct Job {
    vk::Buffer params, sums;
    gpu::IntegratePush push{};
  };
  std::vector<Job> jobs(integrands.size());
  vk::Buffer points = vk::createBuffer(ctx_, std::uint64_t(batch) * bytes, vk::Memory::host);
  ScopeExit release([&] {
    for (Job& j : jobs) vk::destroyBuffer(ctx_, j.params), vk::destroyBuffer(ctx_, j.sums);
    vk::destroyBuffer(ctx_, points);
  });
  for (std::size_t k = 0; k < integrands.size(); ++k) {
    if (int(integrands[k].size()) != instances) throw Error(Exit::internal, "integrands differ in instance count");
    std::vector<std::vector<double>> packed;
    std::size_t stride = 1;
    for (const Integrand& f : integrands[k]) stride = std::max(stride, packed.emplace_back(packIntegrand(f)).size());
    std::vector<double> flat(stride * packed.size(), 0.0);
    for (std::size_t i = 0; i < packed.size(); ++i) std::copy(packed[i].begin(), packed[i].end(), &flat[i * stride]);
    Job& j = jobs[k];
    j.params = vk::createBuffer(ctx_, flat.size() * sizeof(double), vk::Memory::host);
    std::memcpy(j.params.mapped, flat.data(), flat.size() * sizeof(double));
    // evaluate.comp writes sums[global realization]: the buffer spans [0, end), no more than a whole run's.
    j.sums = vk::createBuffer(ctx_, std::uint64_t(std::max(end, 1)) * sizeof(gpu::IntegrateSum), vk::Memory::host);
    j.push.n = std::uint32_t(run.n);
    j.push.perInstance = std::uint32_t(m);
    j.push.family = shaderFamily(integrands[k][0].family);
    j.push.stride = std::uint32_t(stride);
  }

  // The estimates of realizations [first, upTo), from the sums the submissions so far wrote.
  auto readBack = [&](int upTo) {
    Estimates out(jobs.size());
    for (std::size_t k = 0; k < jobs.size(); ++k) {
      const auto* sums = static_cast<const gpu::IntegrateSum*>(jobs[k].sums.mapped);
      const bool triangles = hasTriangles(integrands[k][0].family);
      out[k].resize(std::size_t(upTo - first));
      for (int r = first; r < upTo; ++r) {
        if (triangles && sums[r].covered != std::uint32_t(run.n))
          throw Error(Exit::checkFailed, "point location: realization " + std::to_string(r) + " covered " +
                                             std::to_string(sums[r].covered) + " of " + std::to_string(run.n) +
                                             " points once");
        out[k][std::size_t(r - first)] = sums[r].sum / run.n;
      }
    }
    return out;
  };

  for (int done = first; done < end; done += batch) {
    const int size = std::min(batch, end - done);
    const auto start = std::chrono::steady_clock::now();
    vk::submitAndWait(ctx_, [&](VkCommandBuffer cmd) {
      recordSampler(ctx_, sampler_, cmd, run, std::uint32_t(done), size, points);
      vk::computeBarrier(cmd);
      for (Job& j : jobs) {
        j.push.realization0 = std::uint32_t(done);
        vk::dispatch(ctx_, cmd, evaluate_, {&points, &j.params, &j.sums}, &j.push, std::uint32_t(size));
      }
      vk::computeBarrier(cmd);
    });
    gpuMs_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (progress) progress(done + size - first, end - first);
    if (checkpoint) checkpoint(done + size - first, [&, upTo = done + size] { return readBack(upTo); });
  }
  return readBack(end);
}

std::vector<double> estimateOnCpu(const PointSet& points, int realization0, int m,
                                  const std::vector<Integrand>& instances) {
  std::vector<double> out(std::size_t(points.realizations));
  for (int r = 0; r < points.realizations; ++r) {
    const Integrand& f = instances[std::size_t((realization0 + r) / m)];
    double sum = 0;
    for (int j = 0; j < points.n; ++j) sum += evaluateIntegrand(f, points.x(r, j), points.y(r, j));
    out[std::size_t(r)] = sum / points.n;
  }
  return out;
}

}  // namespace stochspec
