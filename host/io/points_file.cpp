#include "io/points_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "common/error.h"
#include "io/atomic_file.h"

namespace stochspec {

void writeUtkText(const std::filesystem::path& path, const PointSet& points) {
  if (points.n < 0 || points.realizations < 0 ||
      points.xy.size() != 2 * std::size_t(points.n) * std::size_t(points.realizations))
    throw Error(Exit::internal, "writeUtkText: point buffer size does not match n x realizations");
  AtomicFile file(path);
  // Streamed through stdio rather than built in memory: a dump can hold N·M = 10⁸ points.
  std::FILE* f = std::fopen(file.tempPath().c_str(), "w");
  if (!f) throw Error(Exit::output, "cannot write " + path.string() + ": " + std::strerror(errno));
  bool ok = true;
  for (int r = 0; r < points.realizations && ok; ++r) {
    if (r > 0) ok = std::fputs("#\n", f) >= 0;
    // u·2⁻³² is exact in a double, and %.17g round-trips any double, so the text parses back to u exactly.
    for (int j = 0; j < points.n && ok; ++j)
      ok = std::fprintf(f, "%.17g %.17g\n", toUnit(points.x(r, j)), toUnit(points.y(r, j))) > 0;
  }
  const int writeErr = errno;
  if (std::fclose(f) != 0 || !ok)
    throw Error(Exit::output, "cannot write " + path.string() + ": " + std::strerror(ok ? errno : writeErr));
  file.commit();
}

}  // namespace stochspec
