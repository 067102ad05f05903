// Point-set readers and writers: every format's round trip (bit for bit against the fixed point), the text
// grammar, the wrap policy, several files, and each malformed file rejected with its exact file:position.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "common/error.h"
#include "io/points_file.h"
#include "temp_dir.h"

namespace stochspec {
namespace {

using PointsFile = TempDirTest;

// Little-endian bytes of a value, for hand-made binary files.
template <class T>
std::string le(T value) {
  const auto bits = std::bit_cast<std::array<unsigned char, sizeof(T)>>(value);
  std::string s;
  for (std::size_t i = 0; i < sizeof(T); ++i)
    s += char(bits[std::endian::native == std::endian::little ? i : sizeof(T) - 1 - i]);
  return s;
}

std::string utkHeader(std::uint8_t dtype, std::uint32_t m, std::uint32_t n, std::uint32_t d = 2) {
  return le(std::uint32_t(0x214B5455)) + std::string(1, char(dtype)) + std::string(3, '\0') + le(m) + le(n) + le(d);
}

PointSet randomPoints(int n, int m, std::uint32_t seed) {
  std::mt19937 rng(seed);
  PointSet p{n, m, std::vector<std::uint32_t>(2 * std::size_t(n) * std::size_t(m))};
  for (auto& u : p.xy) u = std::uint32_t(rng());
  // The extremes of the fixed point: 0, the largest u (x = 1 − 2⁻³²), one half, the smallest step.
  if (p.xy.size() >= 4) p.xy[0] = 0, p.xy[1] = 0xffffffffu, p.xy[2] = 0x80000000u, p.xy[3] = 1;
  return p;
}

void expectSame(const PointSet& got, const PointSet& want) {
  EXPECT_EQ(got.n, want.n);
  EXPECT_EQ(got.realizations, want.realizations);
  EXPECT_EQ(got.xy, want.xy);
}

// An input error at exactly `file:position:` whose message contains `contains`.
template <class F>
void expectInputError(F f, const fs::path& file, long position, const std::string& contains) {
  const std::string where = file.string() + ":" + std::to_string(position) + ": ";
  SCOPED_TRACE(where + contains);
  try {
    f();
    ADD_FAILURE() << "expected an Error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.code(), Exit::input) << what;
    EXPECT_EQ(what.rfind(where, 0), 0u) << what;
    EXPECT_NE(what.find(contains), std::string::npos) << what;
  }
}

std::uint32_t readOne(const fs::path& file, WrapPolicy wrap = WrapPolicy::reject) {
  const PointSet p = readPoints(file, PointFormat::automatic, wrap);
  EXPECT_EQ(p.n, 1);
  return p.xy.at(0);
}

// ---- round trips -------------------------------------------------------------------------------------------------

TEST_F(PointsFile, UtkTextRoundTripIsBitExact) {
  const PointSet p = randomPoints(50, 3, 1);
  for (const char* name : {"p.txt", "p.dat", "p.pts"}) {
    writeUtkText(dir_ / name, p);
    expectSame(readPoints(dir_ / name), p);
  }
}

TEST_F(PointsFile, UtkBinRoundTripIsBitExactAndWritesTheUtkHeader) {
  const PointSet p = randomPoints(7, 4, 2);
  writeUtkBin(dir_ / "p.bin", p);
  std::ifstream in(dir_ / "p.bin", std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  ASSERT_EQ(bytes.size(), 20u + 4 * 7 * 2 * 8);
  EXPECT_EQ(bytes.substr(0, 20), utkHeader(5, 4, 7));
  EXPECT_EQ(bytes.substr(20, 8), le(toUnit(p.xy[0])));
  expectSame(readPoints(dir_ / "p.bin"), p);
}

TEST_F(PointsFile, UtkBinEveryDtype) {
  // Floats are read exactly; integers are coordinates as numbers, so only 0 lies in [0, 1).
  const float f[] = {0.1f, 0.75f};
  const double d[] = {0.1, 1 - 0x1p-53};
  const std::uint32_t uf[] = {std::uint32_t(std::floor(double(f[0]) * 0x1p32)), 0xC0000000u};
  const std::uint32_t ud[] = {std::uint32_t(std::floor(0.1 * 0x1p32)), 0xffffffffu};
  EXPECT_EQ(readPoints(write("f32.bin", utkHeader(4, 1, 1) + le(f[0]) + le(f[1]))).xy,
            std::vector<std::uint32_t>(uf, uf + 2));
  EXPECT_EQ(readPoints(write("f64.bin", utkHeader(5, 1, 1) + le(d[0]) + le(d[1]))).xy,
            std::vector<std::uint32_t>(ud, ud + 2));
  const std::vector<std::uint32_t> zero = {0, 0};
  EXPECT_EQ(readPoints(write("i32.bin", utkHeader(0, 1, 1) + le(std::int32_t(0)) + le(std::int32_t(0)))).xy, zero);
  EXPECT_EQ(readPoints(write("i64.bin", utkHeader(1, 1, 1) + le(std::int64_t(0)) + le(std::int64_t(0)))).xy, zero);
  EXPECT_EQ(readPoints(write("u32.bin", utkHeader(2, 1, 1) + le(std::uint32_t(0)) + le(std::uint32_t(0)))).xy, zero);
  const fs::path u64 = write("u64.bin", utkHeader(3, 1, 1) + le(std::uint64_t(0)) + le(std::uint64_t(7)));
  expectInputError([&] { readPoints(u64); }, u64, 28, "byte offset 28 (realization 1, point 1, y = 7)");
  EXPECT_EQ(readPoints(u64, PointFormat::automatic, WrapPolicy::wrap).xy, zero);
  const fs::path i32 = write("neg.bin", utkHeader(0, 1, 1) + le(std::int32_t(-3)) + le(std::int32_t(0)));
  expectInputError([&] { readPoints(i32); }, i32, 20, "outside [0, 1)");
}

TEST_F(PointsFile, PsaTextAndRawFloatPairs) {
  const PointSet psa = readPoints(write("psa.txt", "3\n0.5 0.25\n0 0.75\n\n0.125 0.5\n"));
  EXPECT_EQ(psa.n, 3);
  EXPECT_EQ(psa.realizations, 1);
  EXPECT_EQ(psa.xy, (std::vector<std::uint32_t>{1u << 31, 1u << 30, 0, 3u << 30, 1u << 29, 1u << 31}));
  // An explicit format overrides the extension.
  EXPECT_EQ(readPoints(write("psa.pts", "1\n0.5 0.5\n"), PointFormat::psaText).xy,
            (std::vector<std::uint32_t>{1u << 31, 1u << 31}));

  const float v[] = {0.1f, 0.2f, 0.3f, 0.999f};
  std::string raw;
  for (float x : v) raw += le(x);
  std::vector<std::uint32_t> want;
  for (float x : v) want.push_back(std::uint32_t(std::floor(double(x) * 0x1p32)));
  for (const char* name : {"p.rps", "p.raw", "P.RAW"}) {
    const PointSet p = readPoints(write(name, raw));
    EXPECT_EQ(p.n, 2) << name;
    EXPECT_EQ(p.xy, want) << name;
  }
  EXPECT_EQ(readPoints(write("raw.dat", raw), PointFormat::raw).xy, want);
}

// A .npy file as numpy.save writes it (format 1.0): the header dict padded with spaces to a multiple of 64 bytes.
std::string npy(const std::string& descr, const std::string& shape, const std::string& data, bool fortran = false) {
  std::string header =
      "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") + ", 'shape': " + shape + ", }";
  header += std::string(63 - (10 + header.size()) % 64, ' ') + "\n";
  return "\x93NUMPY" + std::string(1, '\x01') + std::string(1, '\0') + le(std::uint16_t(header.size())) + header + data;
}

TEST_F(PointsFile, NpyAndCsvReadBitExact) {
  const PointSet p = randomPoints(50, 3, 4);
  std::string f8, f4;
  for (std::uint32_t u : p.xy) f8 += le(toUnit(u)), f4 += le(float(toUnit(u)));
  expectSame(readPoints(write("p.npy", npy("<f8", "(3, 50, 2)", f8))), p);
  PointSet one{50, 1, std::vector<std::uint32_t>(p.xy.begin(), p.xy.begin() + 100)};
  expectSame(readPoints(write("one.npy", npy("<f8", "(50, 2)", f8.substr(0, 800)))), one);
  // float32: each value as the float it is (1 − 2⁻³² rounds to 1.0f, wrapped to 0).
  const PointSet p32 =
      readPoints(write("p32.npy", npy("<f4", "(3, 50, 2)", f4)), PointFormat::automatic, WrapPolicy::wrap);
  ASSERT_EQ(p32.xy.size(), p.xy.size());
  for (std::size_t i = 0; i < p.xy.size(); ++i)
    ASSERT_EQ(p32.xy[i], *unitToFixed(double(float(toUnit(p.xy[i]))), WrapPolicy::wrap)) << i;
  // CSV: a header line, comments, blanks around the commas, CRLF; one set per file.
  const PointSet csv = readPoints(write("p.csv", "x,y\r\n# comment\n0.5, 0.25\n 0 ,0.75\r\n\n0.125,0.5\n"));
  EXPECT_EQ(csv.realizations, 1);
  EXPECT_EQ(csv.xy, (std::vector<std::uint32_t>{1u << 31, 1u << 30, 0, 3u << 30, 1u << 29, 1u << 31}));
  EXPECT_EQ(readPoints(write("p.txt", "0.5,0.5\n"), PointFormat::csv).xy,
            (std::vector<std::uint32_t>{1u << 31, 1u << 31}));
}

TEST_F(PointsFile, MalformedNpyAndCsvNameTheirPosition) {
  const std::string two = le(0.5) + le(0.5);
  const std::size_t header = 10;  // where numpy.save's header dict starts (format 1.0)
  expectInputError([&] { readPoints(write("a.npy", "NUMPY")); }, dir_ / "a.npy", 0, "not a .npy file");
  expectInputError([&] { readPoints(write("b.npy", npy(">f8", "(1, 2)", two))); }, dir_ / "b.npy", header,
                   "descr '>f8'");
  expectInputError([&] { readPoints(write("c.npy", npy("<i4", "(1, 2)", two))); }, dir_ / "c.npy", header,
                   "float64 or float32");
  expectInputError([&] { readPoints(write("d.npy", npy("<f8", "(1, 2)", two, true))); }, dir_ / "d.npy", header,
                   "fortran_order");
  expectInputError([&] { readPoints(write("e.npy", npy("<f8", "(2, 1)", two))); }, dir_ / "e.npy", header,
                   "expected (N, 2) or (M, N, 2)");
  expectInputError([&] { readPoints(write("f.npy", npy("<f8", "(2, 2)", two))); }, dir_ / "f.npy",
                   long(npy("<f8", "(2, 2)", two).size()), "bytes after the header");
  expectInputError([&] { readPoints(write("g.npy", npy("<f8", "(0, 2)", ""))); }, dir_ / "g.npy", header, "no points");
  expectInputError([&] { readPoints(write("h.npy", npy("<f8", "(1, 2)", le(0.5) + le(1.5)))); }, dir_ / "h.npy",
                   long(npy("<f8", "(1, 2)", "").size() + 8), "y = 1.5");
  expectInputError([&] { readPoints(write("a.csv", "0.5,0.5\n0.5\n")); }, dir_ / "a.csv", 2, "expected 2 values");
  expectInputError([&] { readPoints(write("b.csv", "0.5,0.5\nx,y\n")); }, dir_ / "b.csv", 2, "cannot parse 'x'");
  expectInputError([&] { readPoints(write("c.csv", "x,y\n")); }, dir_ / "c.csv", 1, "no points");
}

TEST_F(PointsFile, FormatNamesAndDetection) {
  for (PointFormat f : {PointFormat::automatic, PointFormat::utkText, PointFormat::utkBin, PointFormat::psaText,
                        PointFormat::raw, PointFormat::npy, PointFormat::csv})
    EXPECT_EQ(parsePointFormat(pointFormatName(f)), f);
  try {
    parsePointFormat("xyz");
    ADD_FAILURE() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), Exit::usage);
  }
  const std::vector<fs::path> files = {write("a.txt", "\n 2 \n0.5 0.5\n0.5 0.5\n"),
                                       write("b.txt", "0.5 0.5\n"),
                                       write("c.txt", "# 2\n0.5 0.5\n"),
                                       write("d.bin", utkHeader(5, 1, 1) + le(0.5) + le(0.5)),
                                       write("e.rps", le(0.5f) + le(0.5f)),
                                       write("f", "0.5 0.5\n"),
                                       write("g.NPY", npy("<f8", "(1, 2)", le(0.5) + le(0.5))),
                                       write("h.csv", "0.5,0.5\n")};
  std::vector<PointFormat> used;  // each call appends the format it read
  for (const fs::path& f : files)
    readPoints(std::vector<fs::path>{f}, PointFormat::automatic, WrapPolicy::reject, &used);
  EXPECT_EQ(used, (std::vector<PointFormat>{PointFormat::psaText, PointFormat::utkText, PointFormat::utkText,
                                            PointFormat::utkBin, PointFormat::raw, PointFormat::utkText,
                                            PointFormat::npy, PointFormat::csv}));
}

// ---- the text grammar and the fixed point --------------------------------------------------------------------------

TEST_F(PointsFile, UtkTextGrammar) {
  // Leading and repeated '#' lines are skipped, a trailing one ends nothing; tabs, CRLF, blank lines, '+' signs.
  const PointSet p = readPoints(write("g.txt",
                                      "# UTK\n#\n0.5\t0.25\r\n  0 +0.75  \n\n#\n#\n"
                                      "1e-1 2.5E-1\n0.125 .5\n#\n"));
  EXPECT_EQ(p.n, 2);
  EXPECT_EQ(p.realizations, 2);
  EXPECT_EQ(p.xy, (std::vector<std::uint32_t>{1u << 31, 1u << 30, 0, 3u << 30, std::uint32_t(std::floor(0.1 * 0x1p32)),
                                              1u << 30, 1u << 29, 1u << 31}));
}

TEST_F(PointsFile, FixedPointIsTheFloorOfXTimesTwoToThe32) {
  EXPECT_EQ(readOne(write("a", "0.5 0")), 1u << 31);
  EXPECT_EQ(readOne(write("b", "0.99999994039535522 0")), 0xffffff00u);  // 1 − 2⁻²⁴ (hard case 3)
  EXPECT_EQ(readOne(write("c", "0.99999999999999989 0")), 0xffffffffu);  // 1 − 2⁻⁵³, the largest double below 1
  EXPECT_EQ(readOne(write("d", "1.1641532182693481e-10 0")), 0u);        // 2⁻³³: below one step
  EXPECT_EQ(readOne(write("e", "2.3283064365386963e-10 0")), 1u);        // 2⁻³²: one step
  EXPECT_EQ(readOne(write("f", "4.9e-324 0")), 0u);                      // subnormal
  EXPECT_EQ(readOne(write("g", "1e-999 0")), 0u);                        // underflows to 0
  EXPECT_EQ(readOne(write("h", "-0 0")), 0u);
}

TEST_F(PointsFile, WrapPolicyTakesCoordinatesModuloOne) {
  const fs::path one = write("one.txt", "0.5 0.5\n1 0.5\n");
  expectInputError([&] { readPoints(one); }, one, 2, "coordinate outside [0, 1): x = 1 (--wrap");
  // 1.0 wraps to 0: the same point as x = 0 (hard case 3).
  EXPECT_EQ(readPoints(one, PointFormat::automatic, WrapPolicy::wrap).xy,
            readPoints(write("zero.txt", "0.5 0.5\n0 0.5\n")).xy);
  const std::pair<const char*, std::uint32_t> cases[] = {
      {"-0.25", 3u << 30}, {"1.5", 1u << 31},   {"-1e-20", 0xffffffffu}, {"3", 0u},      {"-7", 0u},
      {"1e300", 0u},       {"-1.75", 1u << 30}, {"12345.5", 1u << 31},   {"1e-999", 0u}, {"0.75", 3u << 30}};
  for (const auto& [text, u] : cases)
    EXPECT_EQ(readOne(write("w.txt", std::string(text) + " 0\n"), WrapPolicy::wrap), u) << text;
  for (const char* bad : {"nan", "inf", "-inf", "1e999"}) {
    const fs::path f = write("bad.txt", std::string("0 ") + bad + "\n");
    expectInputError([&] { readPoints(f, PointFormat::automatic, WrapPolicy::wrap); }, f, 1,
                     std::string(bad) == "nan" ? "NaN coordinate: y = nan" : "infinite coordinate: y = ");
  }
}

// ---- malformed files
// -------------------------------------------------------------------------------------------------

TEST_F(PointsFile, MalformedTextNamesTheLine) {
  struct Case {
    const char* name;
    const char* text;
    long line;
    const char* message;
  };
  const Case cases[] = {
      {"nan.txt", "0.1 0.2\n0.3 0.4\nnan 0.5\n", 3, "NaN coordinate: x = nan"},
      {"inf.txt", "0.1 0.2\n0.3 Infinity\n", 2, "infinite coordinate: y = Infinity"},
      {"one.txt", "# c\n0.1 0.2\n1.0 0.5\n", 3, "coordinate outside [0, 1): x = 1.0"},
      {"neg.txt", "0.1 -0.2\n", 1, "coordinate outside [0, 1): y = -0.2"},
      {"three.txt", "0.1 0.2\n\n0.1 0.2 0.3\n", 3, "expected 2 coordinates (x y), found 3"},
      {"one_column.dat", "0.1 0.2\n0.5\n", 2, "expected 2 coordinates (x y), found 1"},
      {"word.txt", "0.1 0.2\n0.1 abc\n", 2, "cannot parse 'abc' as a number"},
      {"suffix.txt", "0.1 0.2x\n", 1, "cannot parse '0.2x'"},
      {"hex.txt", "0x1p-2 0.5\n", 1, "cannot parse '0x1p-2'"},
      {"comma.txt", "0.1,0.2\n", 1, "found 1"},
      {"empty.txt", "", 1, "no points"},
      {"comments.txt", "#\n# nothing\n\n#\n", 1, "no points"},
      {"sizes.txt", "0.1 0.1\n0.2 0.2\n#\n0.3 0.3\n#\n0.4 0.4\n0.5 0.5\n", 4,
       "realization 2 has 1 points but the first one"},
      {"psa_short.txt", "3\n0.1 0.2\n0.3 0.4\n", 1, "N = 3 but the file holds 2 points"},
      {"psa_long.txt", "\n1\n0.1 0.2\n0.3 0.4\n", 4, "more points than N = 1"},
      {"psa_zero.txt", "0\n", 1, "N = 0: no points"},
      {"psa_nan.txt", "2\n0.1 0.2\n0.3 nan\n", 3, "NaN coordinate"},
  };
  for (const Case& c : cases) {
    const fs::path f = write(c.name, c.text);
    expectInputError([&] { readPoints(f); }, f, c.line, c.message);
  }
  const fs::path header = write("psa_header.pts", "2 points\n0.1 0.2\n");
  expectInputError([&] { readPoints(header, PointFormat::psaText); }, header, 1, "point count N alone");
}

TEST_F(PointsFile, MalformedBinaryNamesTheByteOffset) {
  const std::string pair = le(0.25) + le(0.5);
  struct Case {
    const char* name;
    std::string bytes;
    long offset;
    const char* message;
  };
  const Case cases[] = {
      {"short.bin", utkHeader(5, 1, 1).substr(0, 10), 10, "truncated header: 10 of 20 bytes"},
      {"magic.bin", "UTK?" + utkHeader(5, 1, 1).substr(4) + pair, 0, "magic 0x3F4B5455, expected 0x214B5455"},
      {"dtype.bin", utkHeader(6, 1, 1) + pair, 4, "unknown dtype 6"},
      {"dim.bin", utkHeader(5, 1, 1, 3) + pair + le(0.5), 16, "D = 3"},
      {"m0.bin", utkHeader(5, 0, 1), 8, "M = 0, N = 1: no points"},
      {"n0.bin", utkHeader(5, 2, 0), 12, "M = 2, N = 0: no points"},
      {"data.bin", utkHeader(5, 2, 1) + pair + le(0.5), 44, "truncated: M × N × D = 2 × 1 × 2 values need"},
      {"huge.bin", utkHeader(1, 0xffffffffu, 0xffffffffu) + pair, 36, "truncated"},
      {"extra.bin", utkHeader(5, 1, 1) + pair + "x", 36, "1 bytes after the M × N × D values"},
      {"nan.bin", utkHeader(5, 2, 1) + pair + le(0.5) + le(std::nan("")), 44,
       "NaN coordinate: byte offset 44 (realization 2, point 1, y = nan)"},
      {"far.bin", utkHeader(4, 1, 2) + le(0.5f) + le(0.5f) + le(2.5f) + le(0.5f), 28,
       "coordinate outside [0, 1): byte offset 28 (realization 1, point 2, x = 2.5)"},
      {"empty.rps", "", 0, "empty file: no points"},
      {"odd.rps", le(0.5f) + le(0.5f) + le(0.5f), 8, "truncated: 12 bytes are not a whole number"},
      {"inf.raw", le(0.5f) + le(INFINITY), 4, "infinite coordinate: byte offset 4 (realization 1, point 1, y = inf)"},
  };
  for (const Case& c : cases) {
    const fs::path f = write(c.name, c.bytes);
    expectInputError([&] { readPoints(f); }, f, c.offset, c.message);
  }
}

TEST_F(PointsFile, UnreadableFilesAreInputErrors) {
  for (const fs::path& f : {dir_ / "missing.txt", dir_}) {
    try {
      readPoints(f);
      ADD_FAILURE() << "expected an Error for " << f;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), Exit::input) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("cannot read " + f.string() + ": ", 0), 0u) << e.what();
    }
  }
}

// ---- several files -------------------------------------------------------------------------------------------------

TEST_F(PointsFile, SeveralFilesAppendTheirRealizations) {
  const PointSet a = randomPoints(4, 2, 3), b = randomPoints(4, 3, 4);
  writeUtkText(dir_ / "a.txt", a);
  writeUtkBin(dir_ / "b.bin", b);
  std::string raw;
  for (int j = 0; j < 4; ++j) raw += le(0.5f) + le(0.25f);
  write("c.rps", raw);
  std::vector<PointFormat> used;
  const PointSet all =
      readPoints({dir_ / "a.txt", dir_ / "b.bin", dir_ / "c.rps"}, PointFormat::automatic, WrapPolicy::reject, &used);
  EXPECT_EQ(all.n, 4);
  EXPECT_EQ(all.realizations, 6);
  std::vector<std::uint32_t> want = a.xy;
  want.insert(want.end(), b.xy.begin(), b.xy.end());
  for (int j = 0; j < 4; ++j) want.insert(want.end(), {1u << 31, 1u << 30});
  EXPECT_EQ(all.xy, want);
  EXPECT_EQ(used, (std::vector<PointFormat>{PointFormat::utkText, PointFormat::utkBin, PointFormat::raw}));

  // A realization of another size is reported in its own file, naming the first one.
  const fs::path three = write("three.txt", "0.1 0.1\n0.2 0.2\n0.3 0.3\n");
  expectInputError(
      [&] {
        readPoints({dir_ / "a.txt", three});
      },
      three, 1, "realization 1 has 3 points but the first one (" + (dir_ / "a.txt").string() + ") has 4");
  const fs::path bin = dir_ / "five.bin";
  writeUtkBin(bin, randomPoints(5, 1, 5));
  expectInputError([&] { readPoints({dir_ / "a.txt", bin}); }, bin, 12, "has 5 points");
  const fs::path rps = write("short.rps", le(0.5f) + le(0.5f));
  expectInputError([&] { readPoints({dir_ / "a.txt", rps}); }, rps, 0, "has 1 points");
}

// ---- size
// ------------------------------------------------------------------------------------------------------------

TEST_F(PointsFile, AMillionPointsOfUtkText) {
  const PointSet p = randomPoints(250000, 4, 6);
  writeUtkText(dir_ / "big.txt", p);
  const auto start = std::chrono::steady_clock::now();
  const PointSet got = readPoints(dir_ / "big.txt");
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::printf("read 10^6 points (%.1f MB of UTK text) in %.0f ms\n", double(fs::file_size(dir_ / "big.txt")) / 1e6, ms);
  expectSame(got, p);
}

}  // namespace
}  // namespace stochspec
