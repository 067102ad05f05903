#include "spectrum/accumulator.h"

#include <string>

#include "common/error.h"
#include "common/welford.h"

namespace stochspec {

void mergeInto(Accumulator& into, const Accumulator& b) {
  if (into.k != b.k || into.values.size() != b.values.size())
    throw Error(Exit::internal, "mergeInto: accumulators of different grids");
  if (mergedTrivially(into, b)) return;
  const ChanStep step(double(into.count), double(b.count));
  for (std::size_t i = 0; i < into.values.size(); i += 4) {
    double* a = &into.values[i];
    const double* c = &b.values[i];
    for (int j = 0; j < 2; ++j) step(a[j], a[2 + j], c[j], c[2 + j]);  // (re, im): means then M2s
  }
  into.count += b.count;
}

SpectrumStats finalizeAccumulator(const Accumulator& a, int n) {
  const int k = a.k, h = k / 2, cols = k + 1;
  if (k <= 0 || a.values.size() != 4 * Accumulator::elements(k))
    throw Error(Exit::internal,
                "finalizeAccumulator: " + std::to_string(a.values.size()) + " values for K = " + std::to_string(k));
  std::vector<Welford> grid(std::size_t(k) * std::size_t(k));
  auto at = [&](int wx, int wy) -> Welford& {
    return grid[std::size_t(wy + h) * std::size_t(k) + std::size_t(wx + h)];
  };
  const double count = double(a.count);
  for (int row = 0; row <= h; ++row)
    for (int col = 0; col < cols; ++col) {
      const double* e = &a.values[4 * (std::size_t(row) * std::size_t(cols) + std::size_t(col))];
      const int wx = col - h, wy = row - h;  // wy ≤ 0, wx ∈ [−K/2, K/2]
      if (wx < h) at(wx, wy) = {count, e[0], e[1], e[2], e[3]};
      if (wy < 0 && wy > -h && wx > -h) at(-wx, -wy) = {count, e[0], -e[1], e[2], e[3]};
    }
  return finalize(k, n, grid);
}

}  // namespace stochspec
