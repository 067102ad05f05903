// The accumulator state of a spectrum run: what shards, checkpoints and merges exchange. Per element of the half
// plane the device computes (ωy ∈ [−K/2, 0] × ωx ∈ [−K/2, K/2], row-major, (K/2 + 1) × (K + 1) elements) the
// Welford state (mean.re, mean.im, m2.re, m2.im) in fp64 over `count` realizations; the rest of the K×K grid is
// its mirror S(−ω) = conj S(ω).
#pragma once

#include <cstdint>
#include <vector>

#include "spectrum/stats.h"

namespace stochspec {

struct Accumulator {
  int k = 0;
  std::int64_t count = 0;      // realizations accumulated (the same for every element)
  std::vector<double> values;  // 4 per element

  static std::size_t elements(int k) { return std::size_t(k / 2 + 1) * std::size_t(k + 1); }
};

// Chan et al.'s pairwise update: `into` becomes the state of its realizations followed by those of `b`. An empty
// `into` becomes `b` exactly, so a merge of one shard is that shard.
void mergeInto(Accumulator& into, const Accumulator& b);

// The K×K statistics (mirroring the half plane) for N points per realization.
SpectrumStats finalizeAccumulator(const Accumulator& a, int n);

}  // namespace stochspec
