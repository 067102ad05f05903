#include "samplers/poisson.h"

#include <cmath>
#include <string>
#include <vector>

#include "common/error.h"
#include "common/rng.h"

namespace stochspec {

double poissonMinDistance(int n, double relativeRadius) {
  return relativeRadius * std::sqrt(2.0 / (std::sqrt(3.0) * n));
}

void poissonDisk(const SamplerRun& run, std::uint32_t realization, std::uint32_t* out) {
  const double radius = poissonMinDistance(run.n, run.spec.poissonRadius);
  // Background grid with cells no wider than radius/√2: a cell holds at most one point, and a conflict
  // can only come from the 5×5 cells around the candidate's.
  const int cells = std::max(1, int(std::ceil(std::sqrt(2.0) / radius)));
  std::vector<int> grid(std::size_t(cells) * cells, -1);
  const double r2 = radius * radius;
  const long long maxAttempts = 2000LL * run.n + 100000;
  int placed = 0;
  for (long long attempt = 0; placed < run.n; ++attempt) {
    if (attempt >= maxAttempts)
      throw Error(Exit::usage, "poisson: placed only " + std::to_string(placed) + " of " + std::to_string(run.n) +
                                   " points at relative radius " + std::to_string(run.spec.poissonRadius) +
                                   "; use a smaller radius (poisson:0.7)");
    const auto w = randomWords(run.seed, realization, std::uint32_t(attempt), 1);
    const int gx = int((std::uint64_t(w[0]) * cells) >> 32), gy = int((std::uint64_t(w[1]) * cells) >> 32);
    bool free = true;
    for (int dy = -2; dy <= 2 && free; ++dy)
      for (int dx = -2; dx <= 2 && free; ++dx) {
        int other = grid[std::size_t((gy + dy + cells) % cells) * cells + std::size_t((gx + dx + cells) % cells)];
        if (other < 0) continue;
        // The wrapped difference of fixed-point coordinates is the signed toroidal distance.
        double ex = double(std::int32_t(w[0] - out[2 * other])) * 0x1p-32;
        double ey = double(std::int32_t(w[1] - out[2 * other + 1])) * 0x1p-32;
        free = ex * ex + ey * ey >= r2;
      }
    if (!free) continue;
    out[2 * placed] = w[0], out[2 * placed + 1] = w[1];
    grid[std::size_t(gy) * cells + gx] = placed++;
  }
}

}  // namespace stochspec
