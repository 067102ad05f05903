#include "render/gpu_render.h"

#include <algorithm>
#include <bit>
#include <cstring>

#include "../../shaders/render/render_shared.h"  // beside its shader: the renderer's buffer layouts
#include "common/error.h"
#include "common/scope_exit.h"
#include "render/geometry.h"
#include "samplers/gpu_samplers.h"
#include "vk/buffer.h"
#include "vk/program.h"
#include "vk/timer.h"

namespace stochspec {
namespace {

constexpr auto kBandRows = std::uint32_t(kRenderBandRows);  // rows per submission: keeps each short on slow devices
// The per-estimate values of one submission (a band's rows × a batch of estimates) at most.
constexpr std::size_t kBatchBytes = std::size_t(32) << 20;

void put(float* out, const Vec3& v) {
  for (int k = 0; k < 3; ++k) out[k] = float(v[k]);
}

gpu::RenderParams renderParams(const RenderSetup& setup) {
  const Scene& s = setup.scene;
  const CameraFrame f = cameraFrame(s.camera);
  gpu::RenderParams p{};
  p.width = std::uint32_t(s.camera.width), p.height = std::uint32_t(s.camera.height);
  p.spp = std::uint32_t(setup.spp), p.lightSamples = std::uint32_t(s.lightSamples);
  p.shapes = std::uint32_t(s.shapes.size()), p.lights = std::uint32_t(s.lights.size());
  put(&p.posX, f.position), put(&p.rightX, f.right), put(&p.upX, f.up), put(&p.forwardX, f.forward);
  p.aperture = float(s.camera.apertureRadius), p.focusDistance = float(s.camera.focusDistance);
  p.shutterOpen = float(s.camera.shutterOpen), p.shutterLength = float(s.camera.shutterClose - s.camera.shutterOpen);
  put(&p.backgroundR, s.background);
  p.epsilon = float(rayEpsilon(s));
  return p;
}

gpu::GpuShape gpuShape(const Shape& s) {
  gpu::GpuShape g{};
  g.kind = s.kind == ShapeKind::sphere ? gpu::kShapeSphere
           : s.kind == ShapeKind::quad ? gpu::kShapeQuad
                                       : gpu::kShapeDisc;
  put(&g.px, s.center);
  g.radius = float(s.radius);
  put(&g.ax, s.kind == ShapeKind::disc ? s.normal : s.edge1);
  put(&g.bx, s.edge2);
  put(&g.albedoR, s.albedo), put(&g.emitR, s.emission), put(&g.vx, s.velocity);
  return g;
}

gpu::GpuLight gpuLight(const Light& l) {
  gpu::GpuLight g{};
  g.kind = l.kind == LightKind::point  ? gpu::kLightPoint
           : l.kind == LightKind::disc ? gpu::kLightDisc
                                       : gpu::kLightQuad;
  put(&g.px, l.position);
  g.radius = float(l.radius);
  if (l.area()) {
    const auto axes = lightAxes(l);
    put(&g.ax, axes[0]), put(&g.bx, axes[1]), put(&g.nx, lightNormal(l));
    g.area = float(lightArea(l));
  }
  put(&g.r, l.intensity);
  return g;
}

gpu::DomainParams domainParams(const Domain& d, std::uint32_t poolFirst) {
  gpu::DomainParams g{};
  g.strategy = samplerPush(SamplerRun{d.spec, d.n, d.seed}, 0);
  g.strategy.k = d.grid.k;
  const auto jitter = std::bit_cast<std::uint64_t>(d.grid.jitter), shift = std::bit_cast<std::uint64_t>(d.grid.shift);
  g.strategy.jitterLo = std::uint32_t(jitter), g.strategy.jitterHi = std::uint32_t(jitter >> 32);
  g.strategy.shiftLo = std::uint32_t(shift), g.strategy.shiftHi = std::uint32_t(shift >> 32);
  g.points = d.points;
  g.dim0 = std::uint32_t(d.first);
  g.shuffle = d.shuffle ? 1 : 0;
  g.poolFirst = poolFirst;
  g.poolSets = std::uint32_t(d.poolSets);
  return g;
}

template <class T>
vk::Buffer upload(vk::Context& ctx, const T* data, std::size_t count) {
  vk::Buffer b = vk::createBuffer(ctx, std::max<std::size_t>(sizeof(T) * count, 16), vk::Memory::host);
  if (count) std::memcpy(b.mapped, data, sizeof(T) * count);
  return b;
}

}  // namespace

GpuRenderer::~GpuRenderer() {
  for (auto& [mask, program] : programs_) vk::destroyProgram(ctx_, program);
}

GpuRender renderOnGpu(vk::Context& ctx, const RenderSetup& setup) { return GpuRenderer(ctx).render(setup); }

GpuRender renderInParts(GpuRenderer& renderer, const RenderSetup& setup, RealizationRange estimates, int parts,
                        const RenderResume* from, const RenderCheckpointFn& checkpoint) {
  if (parts != 1 && (from || checkpoint)) throw Error(Exit::internal, "renderInParts: a checkpoint of several parts");
  GpuRender out;
  for (int p = 0; p < parts; ++p) {
    RealizationRange part = partRange(estimates.count, p, parts);
    part.first += estimates.first;
    GpuRender r = renderer.render(setup, part, from, checkpoint);
    if (p == 0)
      out.stats = std::move(r.stats);
    else
      mergeInto(out.stats, r.stats);
    out.milliseconds += r.milliseconds;
  }
  out.image = out.stats.image();
  return out;
}

GpuRender GpuRenderer::render(const RenderSetup& setup) { return render(setup, {0, setup.spp}); }

GpuRender GpuRenderer::render(const RenderSetup& setup, RealizationRange estimates, const RenderResume* from,
                              const RenderCheckpointFn& checkpoint) {
  if (estimates.first < 0 || estimates.count < 0 || estimates.first + estimates.count > setup.spp)
    throw Error(Exit::internal, "GpuRenderer::render: estimates outside [0, spp)");
  const int height = setup.scene.camera.height;
  if (from && (from->stats.width != setup.scene.camera.width || from->stats.height != height ||
               from->stats.count != estimates.count || from->at.rows % kRenderBandRows != 0 ||
               from->at.rows >= height || from->at.estimates < 0 || from->at.estimates >= estimates.count))
    throw Error(Exit::internal, "GpuRenderer::render: a checkpoint of another render");
  vk::Context& ctx = ctx_;
  const Scene& scene = setup.scene;
  const gpu::RenderParams params = renderParams(setup);
  std::vector<gpu::DomainParams> domains(gpu::kDomains);
  std::vector<std::uint32_t> pool;
  for (const Domain& d : setup.domains) {
    domains[d.id] = domainParams(d, std::uint32_t(pool.size() / 2));
    pool.insert(pool.end(), d.pool.begin(), d.pool.end());
  }
  std::vector<gpu::GpuShape> shapes;
  for (const Shape& s : scene.shapes) shapes.push_back(gpuShape(s));
  std::vector<gpu::GpuLight> lights;
  for (const Light& l : scene.lights) lights.push_back(gpuLight(l));

  std::uint32_t mask = 0;
  std::vector<std::uint32_t> specialization;
  for (int i = 0; i < kEffects; ++i) {
    specialization.push_back(setup.effects.state[i].on);
    mask |= std::uint32_t(setup.effects.state[i].on) << i;
  }
  const bool created = !programs_.count(mask);
  if (created) programs_[mask] = vk::createProgram(ctx, "render", 6, sizeof(gpu::RenderPush), specialization);
  const vk::Program& program = programs_.at(mask);
  vk::Buffer paramBuffer = upload(ctx, &params, 1), domainBuffer = upload(ctx, domains.data(), domains.size());
  vk::Buffer shapeBuffer = upload(ctx, shapes.data(), shapes.size());
  vk::Buffer lightBuffer = upload(ctx, lights.data(), lights.size());
  vk::Buffer poolBuffer = upload(ctx, pool.data(), pool.size());
  const std::uint32_t width = params.width, bandRows = std::min(kBandRows, params.height);
  const std::size_t bytesPerEstimate = 3 * sizeof(float) * std::size_t(width) * bandRows;
  const auto batch = std::uint32_t(std::clamp<std::size_t>(kBatchBytes / bytesPerEstimate, 1,
                                                           std::max<std::size_t>(1, std::size_t(estimates.count))));
  vk::Buffer valueBuffer = vk::createBuffer(ctx, bytesPerEstimate * batch, vk::Memory::host);
  ScopeExit release([&] {
    for (vk::Buffer* b : {&paramBuffer, &domainBuffer, &shapeBuffer, &lightBuffer, &poolBuffer, &valueBuffer})
      vk::destroyBuffer(ctx, *b);
  });
  // Estimates [e0, e0 + count) of a band of rows, estimate e0 + s written to slot s of the value buffer.
  auto band = [&](VkCommandBuffer cmd, std::uint32_t row0, std::uint32_t rows, std::uint32_t e0, std::uint32_t count) {
    for (std::uint32_t s = 0; s < count; ++s) {
      const gpu::RenderPush push{row0, rows, e0 + s, s};
      vk::dispatch(ctx, cmd, program,
                   {&paramBuffer, &domainBuffer, &shapeBuffer, &lightBuffer, &poolBuffer, &valueBuffer}, &push,
                   (width + 7) / 8, (rows + 7) / 8);
    }
    vk::computeBarrier(cmd);  // the values, for the host
  };
  // lavapipe compiles a pipeline at its first dispatch: an empty band first keeps that out of the timing.
  if (created) vk::submitAndWait(ctx, [&](VkCommandBuffer cmd) { band(cmd, 0, 0, 0, 1); });

  GpuRender out;
  PixelStats& stats = out.stats;
  stats.width = scene.camera.width, stats.height = scene.camera.height, stats.count = estimates.count;
  stats.values.assign(PixelStats::valuesFor(stats.width, stats.height), 0.0);
  if (from) stats.values = from->stats.values;
  const double before = from ? from->milliseconds : 0;
  vk::GpuTimer timer(ctx, 2);
  auto milliseconds = [&] {
    const auto& totals = timer.totalsMs();
    return before + (totals.count("render") ? totals.at("render") : 0);
  };
  const auto* data = static_cast<const float*>(valueBuffer.mapped);
  for (std::uint32_t row0 = from ? std::uint32_t(from->at.rows) : 0; row0 < params.height; row0 += kBandRows) {
    const std::uint32_t rows = std::min(kBandRows, params.height - row0);
    const int resumed = from && row0 == std::uint32_t(from->at.rows) ? from->at.estimates : 0;
    for (int done = resumed; done < estimates.count;) {
      const auto count = std::uint32_t(std::min<std::int64_t>(batch, estimates.count - done));
      vk::submitAndWait(ctx, [&](VkCommandBuffer cmd) {
        timer.reset(cmd);
        band(cmd, row0, rows, std::uint32_t(estimates.first + done), count);
        timer.mark(cmd, "render");
      });
      timer.collect();
      // Each pixel's estimates in estimate order: the state depends on the range only, not on bands or batches.
      const std::size_t bandValues = 3 * std::size_t(width) * rows;
      double* state = stats.values.data() + 6 * std::size_t(row0) * width;
      for (std::uint32_t s = 0; s < count; ++s) {
        const double n = double(done + s + 1);
        const float* v = data + s * bandValues;
        for (std::size_t i = 0; i < bandValues; ++i) addEstimate(state + 2 * i, double(v[i]), n);
      }
      done += int(count);
      const bool bandDone = done == estimates.count;
      if (checkpoint && !(bandDone && row0 + rows == params.height))
        checkpoint(stats, bandDone ? RenderProgress{int(row0 + rows), 0} : RenderProgress{int(row0), done},
                   milliseconds());
    }
  }
  out.image = stats.image();
  out.milliseconds = milliseconds();
  return out;
}

}  // namespace stochspec
