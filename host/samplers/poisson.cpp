#include "samplers/poisson.h"

#include <algorithm>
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

// The wrapped difference of fixed-point coordinates is the signed toroidal distance.
double torusDelta(std::uint32_t a, std::uint32_t b) { return double(std::int32_t(a - b)) * 0x1p-32; }

// Points placed at minimum distance r, in a background grid with cells no wider than r/√2: a cell holds at most
// one point, and every point within r of a location lies within `reach` cells of the location's.
class DiskGrid {
 public:
  explicit DiskGrid(double radius)
      : r2_(radius * radius),
        cells_(std::max(1, int(std::ceil(std::sqrt(2.0) / radius)))),
        reach_(int(std::floor(radius * cells_)) + 1),
        grid_(std::size_t(cells_) * cells_, -1) {}

  int cells() const { return cells_; }
  const std::vector<std::uint32_t>& points() const { return points_; }
  int count() const { return int(points_.size() / 2); }

  // No placed point is closer than r.
  bool free(std::uint32_t x, std::uint32_t y) const {
    return !any(cellOf(x), cellOf(y), [&](std::uint32_t qx, std::uint32_t qy) {
      const double ex = torusDelta(x, qx), ey = torusDelta(y, qy);
      return ex * ex + ey * ey < r2_;
    });
  }

  void place(std::uint32_t x, std::uint32_t y) {
    grid_[std::size_t(cellOf(y)) * cells_ + std::size_t(cellOf(x))] = count();
    points_.push_back(x), points_.push_back(y);
  }

  // Whether one placed point is closer than r to every point of cell (cx, cy) of the grid refined `level` times
  // (side 1/(cells·2^level)): the farthest corner is, the disc being convex.
  bool covers(std::uint32_t cx, std::uint32_t cy, int level) const {
    const std::uint64_t d = std::uint64_t(cells_) << level;
    const auto edge = [d](std::uint64_t i) { return std::uint32_t((i << 32) / d); };  // i = d wraps to 0
    const std::uint32_t x0 = edge(cx), x1 = edge(cx + 1), y0 = edge(cy), y1 = edge(cy + 1);
    // The cell relative to one image of the point: [ax, ax + width] × [ay, ay + height], whose farthest corner
    // bounds the toroidal distance from above (the nearest image can only be closer).
    const double width = double(std::uint32_t(x1 - x0)) * 0x1p-32, height = double(std::uint32_t(y1 - y0)) * 0x1p-32;
    return any(int(cx >> level), int(cy >> level), [&](std::uint32_t qx, std::uint32_t qy) {
      const double ax = torusDelta(x0, qx), bx = ax + width, ay = torusDelta(y0, qy), by = ay + height;
      return std::max(ax * ax, bx * bx) + std::max(ay * ay, by * by) < r2_;
    });
  }

 private:
  int cellOf(std::uint32_t u) const { return int((std::uint64_t(u) * std::uint64_t(cells_)) >> 32); }

  template <class Pred>
  bool any(int gx, int gy, Pred pred) const {
    for (int dy = -reach_; dy <= reach_; ++dy)
      for (int dx = -reach_; dx <= reach_; ++dx) {
        const std::size_t row = std::size_t(((gy + dy) % cells_ + cells_) % cells_);
        const int other = grid_[row * cells_ + std::size_t(((gx + dx) % cells_ + cells_) % cells_)];
        if (other >= 0 && pred(points_[2 * std::size_t(other)], points_[2 * std::size_t(other) + 1])) return true;
      }
    return false;
  }

  double r2_;
  int cells_, reach_;
  std::vector<int> grid_;
  std::vector<std::uint32_t> points_;
};

// One dart-throwing pass with the candidate stream `block`; false when it jams before placing n points.
bool throwDarts(const SamplerRun& run, std::uint32_t realization, std::uint32_t block, std::uint32_t* out) {
  DiskGrid grid(poissonMinDistance(run.n, run.spec.poissonRadius));
  const long long maxAttempts = 1000LL * run.n + 100000;
  for (long long attempt = 0; grid.count() < run.n; ++attempt) {
    if (attempt >= maxAttempts) return false;
    const auto w = randomWords(run.seed, realization, std::uint32_t(attempt), block);
    if (grid.free(w[0], w[1])) grid.place(w[0], w[1]);
  }
  std::copy(grid.points().begin(), grid.points().end(), out);
  return true;
}

// One try of the maximal sampler at radius r: darts uniform over the cells not yet covered by one disc, as many as
// there are cells, then each cell split in four and the covered quarters dropped, until no cell is left (an
// accepted dart is uniform over the uncovered area: random sequential adsorption run to saturation). Cells stop
// being split at 2⁻²⁸ of the square, far below any gap that occurs.
DiskGrid maximalTry(const SamplerRun& run, std::uint32_t realization, std::uint32_t block, double radius) {
  DiskGrid grid(radius);
  struct Cell {
    std::uint32_t x, y;
  };
  std::vector<Cell> active;
  for (int y = 0; y < grid.cells(); ++y)
    for (int x = 0; x < grid.cells(); ++x) active.push_back({std::uint32_t(x), std::uint32_t(y)});
  std::uint32_t counter = 0;
  for (int level = 0; !active.empty() && (std::uint64_t(grid.cells()) << level) <= (1ull << 28); ++level) {
    const std::uint64_t d = std::uint64_t(grid.cells()) << level;
    for (std::size_t t = 0, throws = active.size(); t < throws; ++t) {
      const auto w = randomWords(run.seed, realization, counter++, block);
      const Cell c = active[std::size_t((std::uint64_t(w[0]) * active.size()) >> 32)];
      const auto x = std::uint32_t(((std::uint64_t(c.x) << 32) + w[1]) / d);
      const auto y = std::uint32_t(((std::uint64_t(c.y) << 32) + w[2]) / d);
      if (grid.free(x, y)) grid.place(x, y);
    }
    std::vector<Cell> next;
    for (const Cell& c : active)
      for (std::uint32_t q = 0; q < 4; ++q) {
        const Cell child{2 * c.x + (q & 1), 2 * c.y + (q >> 1)};
        if (!grid.covers(child.x, child.y, level + 1)) next.push_back(child);
      }
    active.swap(next);
  }
  return grid;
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

double maximalPoissonDisk(const SamplerRun& run, std::uint32_t realization, std::uint32_t* out) {
  constexpr std::uint32_t kTries = 2000;
  double radius = poissonMinDistance(run.n, kMaximalRelativeRadius);
  for (std::uint32_t t = 0; t < kTries; ++t) {
    const DiskGrid set = maximalTry(run, realization, kMaximalBlock + t, radius);
    if (set.count() == run.n) {
      std::copy(set.points().begin(), set.points().end(), out);
      return radius;
    }
    radius *= std::pow(double(set.count()) / run.n, 0.5 / (t + 1));
  }
  throw Error(Exit::usage, "poisson.maximal: no maximal set of exactly " + std::to_string(run.n) + " points in " +
                               std::to_string(kTries) + " tries");
}

}  // namespace stochspec
