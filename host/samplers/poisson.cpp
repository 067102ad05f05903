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

namespace {

// One dart-throwing pass with the candidate stream `block`; false when it jams before placing n points.
bool throwDarts(const SamplerRun& run, std::uint32_t realization, std::uint32_t block, std::uint32_t* out) {
  const double radius = poissonMinDistance(run.n, run.spec.poissonRadius);
  // Background grid with cells no wider than radius/√2: a cell holds at most one point, and a conflict
  // can only come from the 5×5 cells around the candidate's.
  const int cells = std::max(1, int(std::ceil(std::sqrt(2.0) / radius)));
  std::vector<int> grid(std::size_t(cells) * cells, -1);
  const double r2 = radius * radius;
  const long long maxAttempts = 1000LL * run.n + 100000;
  int placed = 0;
  for (long long attempt = 0; placed < run.n; ++attempt) {
    if (attempt >= maxAttempts) return false;
    const auto w = randomWords(run.seed, realization, std::uint32_t(attempt), block);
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
  return true;
}

}  // namespace

void poissonDisk(const SamplerRun& run, std::uint32_t realization, std::uint32_t* out) {
  // Near the jamming limit a pass can get stuck (a few in a hundred at ρ = 0.75 and small N); a fresh
  // candidate stream restarts it and keeps the set a pure function of (seed, realization).
  constexpr std::uint32_t kPasses = 16;
  for (std::uint32_t pass = 0; pass < kPasses; ++pass)
    if (throwDarts(run, realization, 1 + pass, out)) return;
  throw Error(Exit::usage, "poisson: could not place " + std::to_string(run.n) + " points at relative radius " +
                               std::to_string(run.spec.poissonRadius) + " in " + std::to_string(kPasses) +
                               " passes; use a smaller radius (e.g. poisson:0.7)");
}

}  // namespace stochspec
