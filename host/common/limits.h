// The bounds of every value that enters from the command line or an experiment file, one place for both, so
// that a value is range checked before it is narrowed and every message states the real limit (docs/cli.md,
// "Exit codes"). Memory bounds are checked before anything is allocated.
#pragma once

#include <cstdint>
#include <string>

namespace stochspec {

// An integer quantity and its inclusive range.
struct IntBound {
  const char* what;  // "the number of points N"
  long long lo, hi;
};

inline constexpr IntBound kPointsBound{"the number of points N", 1, 1LL << 24};
inline constexpr IntBound kRealizationsBound{"the number of realizations M", 1, 100000000};
inline constexpr IntBound kGridBound{"the frequency grid K", 2, 8192};
inline constexpr IntBound kSeedBound{"the seed", 0, 0xffffffffLL};  // seeds are uint32
// Render: every estimate per pixel is one dispatch recorded in a band's command buffer (10^9 of them grew it
// until SIGSEGV), and pixel sums are fp32, each addition rounding at 2^-24 of the sum; 2^16, what sheets always
// allowed, keeps the buffer in megabytes and the rounding below 2^-8 of one estimate.
inline constexpr IntBound kSppBound{"samples per pixel", 1, 1LL << 16};

// M where a variance is estimated from the realizations (integration, Figure 4): it needs two.
inline constexpr IntBound kVarianceRealizationsBound{"the number of realizations M", 2, 100000000};
// Integration: instances × M realizations, each a 16-byte sum per integrand on the device and a double on the
// host.
inline constexpr IntBound kInstancesBound{"the number of instances", 1, 1LL << 24};
inline constexpr long long kMaxIntegrationRealizations = 1LL << 24;

// Points held in host memory at once (8 bytes each): `points`, --dump-points, `analyze`.
inline constexpr long long kMaxPointsInMemory = 1LL << 26;
// `analyze` reads a point file whole; longer files are rejected before or while they are read (a larger set can
// be split into several files, which are analyzed together).
inline constexpr std::uint64_t kMaxPointFileBytes = 1ULL << 30;
// σ of gjitter, bjitter, ugjitter in grid spacings: offsets σ·2^32 stay far inside fp64's exact integers (2^53),
// and beyond a few spacings a jittered grid is already indistinguishable from random points.
inline constexpr double kMaxSigma = 1000;

// `value` itself when lo ≤ value ≤ hi, else Error(Exit::usage, "NAME must be in [LO, HI] (got VALUE)"); NAME is
// `name` ("'n'", "-n") when given, else the bound's description.
long long checked(const IntBound& bound, long long value, const std::string& name = "");
// That message, for a value given as text (which may not fit a long long).
std::string outOfBound(const IntBound& bound, const std::string& value, const std::string& name = "");

// Error(Exit::usage) naming `what` and the limit unless count ≤ kMaxPointsInMemory; n·m is computed without
// overflow.
void checkPointsInMemory(const std::string& what, long long n, long long m);

// Error(Exit::usage) unless `name` can be one file or folder name inside an output folder: not empty, no '/',
// not "." or "..", no control characters. `what` names it in the message ("'name'", "--stem").
void checkFileName(const std::string& what, const std::string& name);

// Bounds as a reader would write them: 16777216 as 2^24, 100000000 as 10^8.
std::string showBound(long long value);

}  // namespace stochspec
