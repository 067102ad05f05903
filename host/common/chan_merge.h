// Chan et al.'s pairwise update, shared by every Welford state that merges (spectrum grids, pixel images): the
// (mean, M2) of na values joined by the (mean, M2) of nb more.
#pragma once

namespace stochspec {

struct ChanStep {
  double wb, wab;  // nb / n and na·nb / n, n = na + nb
  ChanStep(double na, double nb) : wb(nb / (na + nb)), wab(na * nb / (na + nb)) {}
  void operator()(double& mean, double& m2, double meanB, double m2B) const {
    const double d = meanB - mean;
    mean += d * wb;
    m2 += m2B + d * d * wab;
  }
};

}  // namespace stochspec
