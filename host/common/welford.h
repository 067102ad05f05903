// The running (mean, M2) state every statistic of the suite keeps (spectra, pixel images, measures), in one place:
// Welford's update by one value, and Chan et al.'s pairwise update that merges two states.
#pragma once

namespace stochspec {

// Adds value v as the n-th (n ≥ 1): the update of m2 is a product of two same-signed terms, so it never goes
// negative (E[x²] − E[x]² would, at every zero-variance alias of a grid).
inline void welfordAdd(double& mean, double& m2, double v, double n) {
  const double d = v - mean;
  mean += d / n;
  m2 += d * (v - mean);
}

// The (mean, M2) of na values joined by the (mean, M2) of nb more.
struct ChanStep {
  double wb, wab;  // nb / n and na·nb / n, n = na + nb
  ChanStep(double na, double nb) : wb(nb / (na + nb)), wab(na * nb / (na + nb)) {}
  void operator()(double& mean, double& m2, double meanB, double m2B) const {
    const double d = meanB - mean;
    mean += d * wb;
    m2 += m2B + d * d * wab;
  }
};

// A merge's trivial cases, for any state with `count` and `values`: `b` empty adds nothing, and an empty `into`
// becomes `b` exactly (so a merge of one shard is that shard). False when both hold values.
template <class State>
bool mergedTrivially(State& into, const State& b) {
  if (b.count == 0) return true;
  if (into.count != 0) return false;
  into.values = b.values;
  into.count = b.count;
  return true;
}

}  // namespace stochspec
