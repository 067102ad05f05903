#include "spectrum/reference.h"

#include <numbers>
#include <thread>

namespace stochspec {

std::complex<double> referencePhasor(int w, std::uint32_t u) {
  std::uint32_t p = std::uint32_t(w) * u;  // ω·x mod 1 turn, exactly
  double theta = 2 * std::numbers::pi * double(std::int32_t(p)) * 0x1p-32;
  return {std::cos(theta), -std::sin(theta)};
}

std::vector<std::complex<double>> referenceSpectrum(const PointSet& points, int r, int k) {
  const int n = points.n, half = k / 2;
  std::vector<std::complex<double>> ax(std::size_t(n) * k), ay(std::size_t(n) * k);
  for (int j = 0; j < n; ++j)
    for (int f = 0; f < k; ++f) {
      ax[std::size_t(j) * k + f] = referencePhasor(f - half, points.x(r, j));
      ay[std::size_t(j) * k + f] = referencePhasor(f - half, points.y(r, j));
    }
  std::vector<std::complex<double>> s(std::size_t(k) * k);
  auto rows = [&](int begin, int end) {
    std::vector<std::complex<double>> row(static_cast<std::size_t>(k));
    for (int y = begin; y < end; ++y) {
      std::fill(row.begin(), row.end(), 0.0);
      for (int j = 0; j < n; ++j) {
        const std::complex<double> b = ay[std::size_t(j) * k + y];
        const std::complex<double>* a = &ax[std::size_t(j) * k];
        for (int x = 0; x < k; ++x) row[std::size_t(x)] += b * a[x];
      }
      for (int x = 0; x < k; ++x) s[std::size_t(y) * k + x] = row[std::size_t(x)] / double(n);
    }
  };
  const int threads = int(std::max(1u, std::min(8u, std::thread::hardware_concurrency())));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(rows, k * t / threads, k * (t + 1) / threads);
  for (auto& t : pool) t.join();
  return s;
}

std::complex<double> directSpectrum(const PointSet& points, int r, int wx, int wy) {
  std::complex<double> sum = 0;
  for (int j = 0; j < points.n; ++j) {
    std::uint32_t p = std::uint32_t(wx) * points.x(r, j) + std::uint32_t(wy) * points.y(r, j);
    double theta = 2 * std::numbers::pi * double(std::int32_t(p)) * 0x1p-32;
    sum += std::complex<double>(std::cos(theta), -std::sin(theta));
  }
  return sum / double(points.n);
}

SpectrumStats referenceStats(const PointSet& points, int k) {
  std::vector<Welford> states(std::size_t(k) * k);
  for (int r = 0; r < points.realizations; ++r) {
    const auto s = referenceSpectrum(points, r, k);
    for (std::size_t i = 0; i < s.size(); ++i) states[i].add(s[i].real(), s[i].imag());
  }
  return finalize(k, points.n, states);
}

}  // namespace stochspec
