// Output files: atomic writes, the EXR spectrum round trip, the radial CSV and the UTK point dump.
#include <ImfCompression.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfStringAttribute.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>

#include "common/error.h"
#include "io/atomic_file.h"
#include "io/points_file.h"
#include "io/spectrum_files.h"
#include "temp_dir.h"

namespace stochspec {
namespace {

class IoTest : public TempDirTest {
 protected:
  // Entries of the test folder, so a test can assert that a failure left nothing behind.
  std::size_t entries() const { return std::size_t(std::distance(fs::directory_iterator(dir_), {})); }

  // A regular file, so paths below it can never be created, even by root.
  fs::path blocker() const {
    const fs::path file = dir_ / "blocker";
    std::ofstream(file) << "not a folder\n";
    return file;
  }
};

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

template <class F>
void expectError(Exit code, F f) {
  try {
    f();
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), code) << e.what();
  }
}

SpectrumStats randomSpectrum(int k) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-3, 3);
  SpectrumStats s;
  s.k = k;
  s.n = 4096;
  s.realizations = 123;
  const std::size_t cells = std::size_t(k) * std::size_t(k);
  for (auto* channel : {&s.meanRe, &s.meanIm, &s.amplitude, &s.periodogram, &s.variance}) {
    channel->resize(cells);
    for (double& v : *channel) v = u(rng);  // float values, so the float EXR must hold them exactly
  }
  s.variance[0] = 0;
  s.periodogram[1] = 1e30f;
  s.amplitude[2] = 1e-30f;
  return s;
}

TEST_F(IoTest, AtomicFileWithoutCommitLeavesNothing) {
  {
    AtomicFile file(dir_ / "out.txt");
    std::ofstream(file.tempPath()) << "partial";
    EXPECT_TRUE(fs::exists(file.tempPath()));
    EXPECT_EQ(file.tempPath().parent_path(), dir_);
  }
  EXPECT_EQ(entries(), 0u);
}

TEST_F(IoTest, AtomicFileCommitReplacesTarget) {
  const fs::path target = dir_ / "out.txt";
  std::ofstream(target) << "old";
  {
    AtomicFile file(target);
    std::ofstream(file.tempPath()) << "new";
    EXPECT_EQ(readAll(target), "old");  // the target is untouched until commit
    file.commit();
  }
  EXPECT_EQ(readAll(target), "new");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(IoTest, AtomicFileTempNamesAreUnique) {
  AtomicFile a(dir_ / "x"), b(dir_ / "x");
  EXPECT_NE(a.tempPath(), b.tempPath());
}

// The files of an open set appear only at commit; a commit that fails part way puts back what it had replaced;
// closing without a commit removes the set's files and the folders it created.
TEST_F(IoTest, OutputSetCommitsAllOrNothing) {
  const fs::path a = dir_ / "a.txt", b = dir_ / "b.txt";
  std::ofstream(a) << "old";
  {
    OutputSet set;
    writeTextFile(a, "new");
    writeTextFile(b, "new");
    EXPECT_EQ(readAll(a), "old");
    EXPECT_FALSE(fs::exists(b));
    fs::create_directory(b);  // after b was written: the commit replaces a, then fails on b
    expectError(Exit::output, [] { commitOutputs(); });
    EXPECT_EQ(readAll(a), "old");
  }
  EXPECT_EQ(entries(), 2u);  // a and the folder b: no temporary, no kept copy
  fs::remove(b);
  {
    OutputSet set;
    ensureWritableDir(dir_ / "new" / "sub");
    writeTextFile(dir_ / "new" / "sub" / "c.txt", "new");
    writeTextFile(a, "new");
  }
  EXPECT_EQ(readAll(a), "old");
  EXPECT_EQ(entries(), 1u);
  {
    OutputSet set;
    writeTextFile(a, "first");
    writeTextFile(a, "second");  // the last write of a target wins
    commitOutputs();
  }
  EXPECT_EQ(readAll(a), "second");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(IoTest, WriteTextFile) {
  writeTextFile(dir_ / "a.txt", "hello\n");
  EXPECT_EQ(readAll(dir_ / "a.txt"), "hello\n");
  EXPECT_EQ(entries(), 1u);
}

TEST_F(IoTest, WriteIntoMissingOrBlockedFolderFailsWithOutputError) {
  expectError(Exit::output, [&] { writeTextFile(dir_ / "missing" / "a.txt", "x"); });
  const fs::path file = blocker();
  expectError(Exit::output, [&] { writeTextFile(file / "a.txt", "x"); });
  expectError(Exit::output, [&] { writeSpectrumExr(file / "a.exr", randomSpectrum(4)); });
  expectError(Exit::output, [&] { writeUtkText(file / "a.txt", PointSet{1, 1, {0, 0}}); });
  expectError(Exit::output, [&] { writeRadialCsv(file / "a.csv", {}, {}); });
  EXPECT_EQ(entries(), 1u);  // only the blocker
}

TEST_F(IoTest, EnsureWritableDir) {
  ensureWritableDir(dir_ / "a" / "b");
  EXPECT_TRUE(fs::is_directory(dir_ / "a" / "b"));
  EXPECT_TRUE(fs::is_empty(dir_ / "a" / "b"));  // the probe file is gone
  const fs::path file = blocker();
  expectError(Exit::output, [&] { ensureWritableDir(file / "sub"); });
  expectError(Exit::output, [&] { ensureWritableDir(file); });
}

TEST_F(IoTest, ExrRoundTripIsExact) {
  const SpectrumStats s = randomSpectrum(16);
  const fs::path path = dir_ / "s.exr";
  writeSpectrumExr(path, s);
  EXPECT_EQ(entries(), 1u);
  const SpectrumStats r = readSpectrumExr(path);
  EXPECT_EQ(r.k, s.k);
  EXPECT_EQ(r.n, s.n);
  EXPECT_EQ(r.realizations, s.realizations);
  EXPECT_EQ(r.meanRe, s.meanRe);
  EXPECT_EQ(r.meanIm, s.meanIm);
  EXPECT_EQ(r.amplitude, s.amplitude);
  EXPECT_EQ(r.periodogram, s.periodogram);
  EXPECT_EQ(r.variance, s.variance);

  // The metadata a third-party EXR reader sees.
  Imf::InputFile in(path.c_str());
  EXPECT_EQ(in.header().compression(), Imf::ZIP_COMPRESSION);
  const auto* norm = in.header().findTypedAttribute<Imf::StringAttribute>("stochspec.normalization");
  ASSERT_NE(norm, nullptr);
  EXPECT_NE(norm->value().find("periodogram = N<|S|^2>"), std::string::npos);
}

TEST_F(IoTest, ReadingABadExrFailsWithInputError) {
  expectError(Exit::input, [&] { readSpectrumExr(dir_ / "missing.exr"); });
  writeTextFile(dir_ / "junk.exr", "this is not an EXR file");
  expectError(Exit::input, [&] { readSpectrumExr(dir_ / "junk.exr"); });
}

TEST_F(IoTest, RadialCsvLayout) {
  std::vector<RadialRow> rows(2);
  rows[0] = {0, 1, 4096, 1, 0, 0};
  rows[1] = {1, 8, 0.123456789012, 1e-7, 0.9999999, -300};
  const fs::path path = dir_ / "s.radial.csv";
  writeRadialCsv(path, rows, {"label: jitter", "device: llvmpipe\nsecond line"});
  EXPECT_EQ(readAll(path),
            "# label: jitter\n"
            "# device: llvmpipe second line\n"
            "radius,count,periodogram,amplitude,variance,anisotropy_db\n"
            "0,1,4096,1,0,0\n"
            "1,8,0.123456789,1e-07,0.9999999,-300\n");
}

TEST_F(IoTest, UtkTextParsesBackToTheSameFixedPoint) {
  PointSet p;
  p.n = 5;
  p.realizations = 3;
  std::mt19937 rng(9);
  for (int i = 0; i < 2 * p.n * p.realizations; ++i) p.xy.push_back(std::uint32_t(rng()));
  p.xy[0] = 0;
  p.xy[1] = 0xFFFFFFFFu;  // 1 − 2⁻³²: needs all 17 digits not to round to 1.0
  p.xy[2] = 0x80000000u;
  p.xy[3] = 1;
  const fs::path path = dir_ / "p.txt";
  writeUtkText(path, p);

  std::ifstream in(path);
  std::string line;
  std::vector<std::uint32_t> parsed;
  int separators = 0;
  std::size_t perSet = 0;
  while (std::getline(in, line)) {
    if (line == "#") {
      EXPECT_EQ(perSet, std::size_t(p.n));
      perSet = 0;
      ++separators;
      continue;
    }
    std::istringstream fields(line);
    std::string a, b, extra;
    ASSERT_TRUE(fields >> a >> b) << line;
    EXPECT_FALSE(fields >> extra) << line;
    for (const std::string& text : {a, b}) {
      const double x = std::strtod(text.c_str(), nullptr);
      ASSERT_TRUE(x >= 0 && x < 1) << text;
      const double scaled = x * 0x1p32;
      EXPECT_EQ(scaled, std::round(scaled)) << text;  // exactly a multiple of 2⁻³²
      parsed.push_back(std::uint32_t(scaled));
    }
    ++perSet;
  }
  EXPECT_EQ(perSet, std::size_t(p.n));  // the last set is not followed by "#"
  EXPECT_EQ(separators, p.realizations - 1);
  EXPECT_EQ(parsed, p.xy);
}

}  // namespace
}  // namespace stochspec
