// The pair pass of the spatial measures on the device (shaders/measures/pairs.comp): per realization, blocks of
// rows whose running state fits the storage-buffer range, each swept by dispatches of kMeasureCols columns,
// several dispatches per submission.
#include <algorithm>
#include <chrono>
#include <cstring>

#include "common/error.h"
#include "common/scope_exit.h"
#include "measures/measures.h"
#include "vk/buffer.h"
#include "vk/program.h"

namespace stochspec {
namespace {

using vk::Buffer;
using vk::Memory;

std::uint64_t ceilDiv(std::uint64_t a, std::uint64_t b) { return (a + b - 1) / b; }

// Pairs per submission (whole dispatches, at least one): the histogram's uint32 counters cannot overflow within
// one (it is read and cleared after each), and a submission stays short for progress reports and time limits.
constexpr std::uint64_t kPairsPerSubmission = 1ull << 28;
constexpr std::uint64_t kMaxBlockRows = 1ull << 18;
static_assert(kMaxBlockRows * gpu::kMeasureCols <= kPairsPerSubmission);

// Pairs i < j of a dispatch: rows [i0, i0 + rows) against columns [j0, jEnd).
double pairsIn(std::uint64_t i0, std::uint64_t rows, std::uint64_t j0, std::uint64_t jEnd) {
  const std::uint64_t iEnd = i0 + rows;
  const std::uint64_t full = std::min(iEnd, j0) > i0 ? std::min(iEnd, j0) - i0 : 0;  // rows i < j0: every column
  double pairs = double(full) * double(jEnd - j0);
  const std::uint64_t lo = std::max(i0, j0), hi = std::min(iEnd, jEnd > 0 ? jEnd - 1 : 0);
  // Rows i ∈ [lo, hi) see jEnd − 1 − i columns: an arithmetic series.
  if (hi > lo) pairs += double(hi - lo) * (double(jEnd - 1 - lo) + double(jEnd - hi)) / 2;
  return pairs;
}

}  // namespace

MeasuresResult computeMeasures(vk::Context& ctx, const PointSet& points, const MeasureOptions& options) {
  validateMeasureOptions(options, points.n);
  if (!ctx.info.float64) throw Error(Exit::noDevice, "device lacks shaderFloat64, needed by the measures");
  const std::uint32_t n = std::uint32_t(points.n), kinds = gpu::kDiscrepancyKinds;
  const bool pcf = options.measures & kPcfMeasure, disc = options.measures & kDiscrepancyMeasure,
             mind = options.measures & kMinDistanceMeasure;
  // Every buffer within the storage-buffer range, capped at 64 MiB as the other stages are.
  const std::uint64_t limit = std::min<std::uint64_t>(ctx.properties.limits.maxStorageBufferRange, 1ull << 26);
  if (std::uint64_t(n) * 8 > limit)
    throw Error(Exit::usage, "N = " + std::to_string(n) + " points need " + std::to_string(std::uint64_t(n) * 8) +
                                 " bytes, more than the device's storage-buffer range (" + std::to_string(limit) +
                                 " bytes) allows the measures");
  // Rows per block: the row state within the range, and at most 2¹⁸ rows so that a dispatch (rows × kMeasureCols)
  // is at most 2²⁸ pairs: its uint32 histogram cannot overflow and it ends in bounded time on any device.
  std::uint64_t blockRows = std::min<std::uint64_t>({n, limit / (8 * kinds), kMaxBlockRows});
  if (options.blockRows > 0) blockRows = std::min<std::uint64_t>(blockRows, std::uint64_t(options.blockRows));
  const std::uint32_t cols = options.cols > 0 ? std::uint32_t(options.cols) : gpu::kMeasureCols;
  const std::uint64_t submissionPairs = std::min<std::uint64_t>(
      options.submissionPairs > 0 ? std::uint64_t(options.submissionPairs) : ~0ull, kPairsPerSubmission);
  const std::uint32_t bins = std::uint32_t(options.bins);

  vk::Program program{};
  Buffer pointBuf{}, edgeBuf{}, histBuf{}, sumBuf{}, compBuf{}, minBuf{};
  ScopeExit release([&] {
    for (Buffer* b : {&pointBuf, &edgeBuf, &histBuf, &sumBuf, &compBuf, &minBuf})
      if (b->buffer) vk::destroyBuffer(ctx, *b);
    if (program.pipeline) vk::destroyProgram(ctx, program);
  });
  program = vk::createProgram(ctx, "pairs", 6, sizeof(gpu::MeasurePush), {gpu::kMeasureGroup, options.measures});
  pointBuf = vk::createBuffer(ctx, std::uint64_t(n) * 8, Memory::host);
  edgeBuf = vk::createBuffer(ctx, 8 * (std::uint64_t(bins) + 1), Memory::host);
  histBuf = vk::createBuffer(ctx, 4 * std::uint64_t(bins), Memory::host);
  // Row state only where the measure is on (a placeholder binding otherwise).
  sumBuf = vk::createBuffer(ctx, disc ? 8 * kinds * blockRows : 8, Memory::host);
  compBuf = vk::createBuffer(ctx, disc ? 8 * kinds * blockRows : 8, Memory::host);
  minBuf = vk::createBuffer(ctx, mind ? 8 * blockRows : 8, Memory::host);
  const std::vector<std::uint64_t> edges = pcfEdges(int(bins));
  std::memcpy(edgeBuf.mapped, edges.data(), edges.size() * 8);
  const std::initializer_list<const Buffer*> bindings = {&pointBuf, &edgeBuf, &histBuf, &sumBuf, &compBuf, &minBuf};

  // lavapipe compiles the pipeline at its first dispatch: an empty one, so that the timing is the pass alone.
  vk::submitAndWait(ctx, [&](VkCommandBuffer cmd) {
    gpu::MeasurePush push{n, 0, 0, 0, 0, bins};
    vk::dispatch(ctx, cmd, program, bindings, &push, 1);
    vk::computeBarrier(cmd);
  });

  const auto start = std::chrono::steady_clock::now();
  const double totalPairs = double(points.realizations) * (double(n) * (n - 1) / 2);
  double pairsDone = 0;
  std::vector<PairSums> sums(std::size_t(points.realizations));
  for (int r = 0; r < points.realizations; ++r) {
    PairSums& out = sums[std::size_t(r)];
    if (pcf) out.pairs.assign(bins, 0);
    std::memcpy(pointBuf.mapped, points.xy.data() + 2 * std::size_t(r) * n, std::size_t(n) * 8);
    struct Compensated {
      double s = 0, c = 0;
    } total[gpu::kDiscrepancyKinds];
    for (std::uint32_t i0 = 0; i0 < n; i0 += std::uint32_t(blockRows)) {
      const std::uint32_t rows = std::uint32_t(std::min<std::uint64_t>(blockRows, n - i0));
      // The block's dispatches, j0 = i0, i0 + cols, …, cut into submissions of about kPairsPerSubmission pairs.
      std::uint32_t j0 = i0;
      bool first = true;
      while (j0 < n) {
        std::uint64_t pairs = 0;
        std::vector<gpu::MeasurePush> batch;
        for (; j0 < n && (batch.empty() || pairs < submissionPairs); j0 += std::min(cols, n - j0)) {
          // Rows i < j0 + cols only: the others have no column j > i in this dispatch.
          const auto live = std::uint32_t(std::min<std::uint64_t>(rows, std::uint64_t(j0) + cols - i0));
          batch.push_back({n, i0, live, j0, cols, bins});
          pairs += std::uint64_t(live) * cols;
        }
        vk::submitAndWait(ctx, [&](VkCommandBuffer cmd) {
          if (pcf) vkCmdFillBuffer(cmd, histBuf.buffer, 0, VK_WHOLE_SIZE, 0);
          if (first && disc) {
            vkCmdFillBuffer(cmd, sumBuf.buffer, 0, VK_WHOLE_SIZE, 0);
            vkCmdFillBuffer(cmd, compBuf.buffer, 0, VK_WHOLE_SIZE, 0);
          }
          if (first && mind) vkCmdFillBuffer(cmd, minBuf.buffer, 0, VK_WHOLE_SIZE, ~0u);
          vk::computeBarrier(cmd);
          for (const gpu::MeasurePush& push : batch) {
            const std::uint64_t groups = ceilDiv(push.rows, gpu::kMeasureGroup);
            const std::uint64_t y = ceilDiv(groups, 65535), x = ceilDiv(groups, y);
            vk::dispatch(ctx, cmd, program, bindings, &push, std::uint32_t(x), std::uint32_t(y), 1);
            vk::computeBarrier(cmd);
          }
        });
        first = false;
        if (pcf) {
          const auto* counts = static_cast<const std::uint32_t*>(histBuf.mapped);
          for (std::uint32_t b = 0; b < bins; ++b) out.pairs[b] += counts[b];
        }
        for (const gpu::MeasurePush& push : batch)
          pairsDone += pairsIn(push.i0, push.rows, push.j0, std::min(push.j0 + push.cols, n));
        if (options.progress) options.progress(pairsDone / totalPairs);
      }
      // Rows in order: each rounded to sum + compensation, added with the twin's compensation.
      const auto* s = static_cast<const double*>(sumBuf.mapped);
      const auto* c = static_cast<const double*>(compBuf.mapped);
      const auto* mins = static_cast<const std::uint64_t*>(minBuf.mapped);
      for (std::uint32_t row = 0; row < rows; ++row) {
        if (disc)
          for (std::uint32_t q = 0; q < kinds; ++q) {
            const double v = s[row * kinds + q] + c[row * kinds + q];
            Compensated& t = total[q];
            const double sum = t.s + v;
            t.c += std::abs(t.s) >= std::abs(v) ? (t.s - sum) + v : (v - sum) + t.s;
            t.s = sum;
          }
        if (mind) out.minDistance2 = std::min(out.minDistance2, mins[row]);
      }
    }
    if (disc)
      for (std::uint32_t q = 0; q < kinds; ++q) out.upper[q] = total[q].s + total[q].c;
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  MeasuresResult res = finalizeMeasures(points, std::move(sums), options);
  res.pairMs = ms;
  return res;
}

}  // namespace stochspec
