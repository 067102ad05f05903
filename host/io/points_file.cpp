#include "io/points_file.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>
#include <string_view>

#include "common/error.h"
#include "common/limits.h"
#include "common/scope_exit.h"
#include "io/atomic_file.h"

namespace fs = std::filesystem;

namespace stochspec {
namespace {

constexpr std::uint32_t kUtkMagic = 0x214B5455;  // "UTK!" read as a little-endian word
constexpr std::size_t kUtkHeader = 20;
constexpr std::size_t kDtypeWidth[] = {4, 8, 4, 8, 4, 8};
constexpr unsigned kF64 = 5;

// The file being read: its name for messages and what to do with coordinates outside [0, 1).
struct Source {
  std::string name;
  WrapPolicy wrap;
  [[noreturn]] void fail(std::size_t position, const std::string& message) const {
    throw Error(Exit::input, name, long(position), message);
  }
};

// One read of the whole file: the parsers below scan it in memory.
std::string readFile(const fs::path& file) {
  const bool standardInput = file == "-";
  std::FILE* f = standardInput ? stdin : std::fopen(file.c_str(), "rb");
  if (!f) throw Error(Exit::input, "cannot read " + file.string() + ": " + std::strerror(errno));
  ScopeExit close([f, standardInput] {
    if (!standardInput) std::fclose(f);
  });
  std::error_code ec;
  const std::uintmax_t size = !standardInput && fs::is_regular_file(file, ec) ? fs::file_size(file, ec) : 0;
  if (standardInput) ec = std::make_error_code(std::errc::not_supported);  // a pipe: no size to go by
  const std::string tooLong = "cannot read " + file.string() + ": longer than " +
                              showBound(static_cast<long long>(kMaxPointFileBytes)) +
                              " bytes, the most read from one point file";
  if (!ec && size > kMaxPointFileBytes) throw Error(Exit::input, tooLong);
  // One byte more than the size, so that a regular file is read by one fread that stops short at its end; pipes
  // and files that grew meanwhile take the doubling path, up to the limit.
  std::string data(ec ? 1 : std::size_t(size) + 1, '\0');
  std::size_t got = 0;
  while ((got += std::fread(data.data() + got, 1, data.size() - got, f)) == data.size()) {
    if (data.size() > kMaxPointFileBytes) throw Error(Exit::input, tooLong);
    data.resize(std::min<std::size_t>(2 * data.size(), kMaxPointFileBytes + 1));
  }
  if (std::ferror(f)) throw Error(Exit::input, "cannot read " + file.string() + ": " + std::strerror(errno));
  data.resize(got);
  return data;
}

// Lines of a text buffer, numbered from 1; a trailing '\r' (CRLF files) is dropped.
class Lines {
 public:
  explicit Lines(std::string_view data) : data_(data) {}
  bool next(std::string_view& line) {
    if (pos_ >= data_.size()) return false;
    std::size_t end = data_.find('\n', pos_);
    if (end == std::string_view::npos) end = data_.size();
    line = data_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end + 1;
    ++number_;
    return true;
  }
  std::size_t number() const { return number_; }

 private:
  std::string_view data_;
  std::size_t pos_ = 0, number_ = 0;
};

// The first two blank-separated fields of a line, and how many there are in all.
struct Fields {
  std::array<std::string_view, 2> field;
  int count = 0;
};

Fields split(std::string_view line) {
  Fields r;
  auto blank = [](char c) { return c == ' ' || c == '\t'; };
  for (std::size_t i = 0;;) {
    while (i < line.size() && blank(line[i])) ++i;
    if (i == line.size()) return r;
    std::size_t j = i;
    while (j < line.size() && !blank(line[j])) ++j;
    if (r.count < 2) r.field[std::size_t(r.count)] = line.substr(i, j - i);
    ++r.count;
    i = j;
  }
}

// The fields of a CSV line, separated by commas, blanks around them dropped.
Fields splitCsv(std::string_view line) {
  Fields r;
  auto blank = [](char c) { return c == ' ' || c == '\t'; };
  if (line.find_first_not_of(" \t") == std::string_view::npos) return r;
  for (std::size_t i = 0;;) {
    std::size_t j = std::min(line.find(',', i), line.size());
    std::string_view field = line.substr(i, j - i);
    while (!field.empty() && blank(field.front())) field.remove_prefix(1);
    while (!field.empty() && blank(field.back())) field.remove_suffix(1);
    if (r.count < 2) r.field[std::size_t(r.count)] = field;
    ++r.count;
    if (j == line.size()) return r;
    i = j + 1;
  }
}

bool parseInteger(std::string_view token, long long& value) {
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  return ec == std::errc() && end == token.data() + token.size();
}

double parseNumber(const Source& src, std::size_t line, std::string_view token) {
  std::string_view t = token;
  if (t.size() > 1 && t[0] == '+' && t[1] != '-') t.remove_prefix(1);  // printf's %+g writes it; from_chars refuses it
  double v = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (end != t.data() + t.size() || (ec != std::errc() && ec != std::errc::result_out_of_range))
    src.fail(line, "cannot parse '" + std::string(token) + "' as a number");
  // from_chars leaves v unset when out of range; strtod gives ±HUGE_VAL or the underflowed value.
  if (ec == std::errc::result_out_of_range) v = std::strtod(std::string(t).c_str(), nullptr);
  return v;
}

std::string shortest(double v) {
  char text[32];
  const auto [end, ec] = std::to_chars(text, text + sizeof text, v);
  return ec == std::errc() ? std::string(text, end) : "?";
}

// x → u = floor(x·2³²), exact: scaling by a power of two loses nothing. Under wrap, the floor is taken modulo 2³²
// (fmod is exact too): that is floor(frac(x)·2³²) without the rounding of frac(x) itself (−1e-20 → 2³² − 1,
// where 1 + (−1e-20) would round to 1.0). `subject` names the value in messages.
template <class Subject>
std::uint32_t toFixed(double x, const Source& src, std::size_t position, Subject subject) {
  if (std::isnan(x)) src.fail(position, "NaN coordinate: " + subject());
  if (std::isinf(x)) src.fail(position, "infinite coordinate: " + subject());
  const std::optional<std::uint32_t> u = unitToFixed(x, src.wrap);
  if (!u) src.fail(position, "coordinate outside [0, 1): " + subject() + " (--wrap takes coordinates modulo 1)");
  return *u;
}

// Appends realizations to `set`, checking that each has the first one's N.
class Collector {
 public:
  explicit Collector(PointSet& set) : set_(set) {}
  // `position` names the point in the message when the files hold more points than fit in memory.
  void add(const Source& src, std::size_t position, std::uint32_t x, std::uint32_t y) {
    if (set_.xy.size() == 2 * std::size_t(kMaxPointsInMemory))
      src.fail(position, "more than " + showBound(kMaxPointsInMemory) + " points in all, the most held in memory");
    set_.xy.push_back(x), set_.xy.push_back(y);
  }
  // Ends the realization being read; `position` and `index` (1-based within the file) name it in messages.
  void close(const Source& src, std::size_t position, std::size_t index) {
    const std::size_t n = set_.xy.size() / 2 - closed_;
    if (n > std::size_t(kPointsBound.hi))
      src.fail(position, "realization " + std::to_string(index) + " has " + std::to_string(n) + " points, more than " +
                             showBound(kPointsBound.hi));
    if (set_.realizations == 0) {
      set_.n = int(n);
      first_ = src.name;
    } else if (n != std::size_t(set_.n)) {
      src.fail(position, "realization " + std::to_string(index) + " has " + std::to_string(n) +
                             " points but the first one (" + first_ + ") has " + std::to_string(set_.n) +
                             ": all realizations must have the same N");
    }
    ++set_.realizations;
    closed_ += n;
  }

 private:
  PointSet& set_;
  std::size_t closed_ = 0;  // points in the realizations already closed
  std::string first_;
};

void readXY(const Source& src, std::size_t line, const Fields& fields, Collector& out) {
  if (fields.count != 2) src.fail(line, "expected 2 coordinates (x y), found " + std::to_string(fields.count));
  std::uint32_t u[2];
  for (std::size_t d = 0; d < 2; ++d) {
    const double v = parseNumber(src, line, fields.field[d]);
    u[d] = toFixed(v, src, line, [&] { return std::string(d ? "y = " : "x = ") + std::string(fields.field[d]); });
  }
  out.add(src, line, u[0], u[1]);
}

void readUtkText(const Source& src, std::string_view data, Collector& out) {
  Lines lines(data);
  std::string_view text;
  std::size_t first = 0, index = 0;  // first: line of the open realization's first point (0: none open)
  while (lines.next(text)) {
    const Fields fields = split(text);
    if (fields.count == 0) continue;
    if (fields.field[0][0] == '#') {
      if (first) out.close(src, first, ++index);
      first = 0;
      continue;
    }
    if (!first) first = lines.number();
    readXY(src, lines.number(), fields, out);
  }
  if (first) out.close(src, first, ++index);
  if (index == 0) src.fail(1, "no points");
}

void readPsaText(const Source& src, std::string_view data, Collector& out) {
  Lines lines(data);
  std::string_view text;
  std::size_t header = 0;
  long long n = 0, count = 0;
  while (lines.next(text)) {
    const Fields fields = split(text);
    if (fields.count == 0) continue;
    if (!header) {
      header = lines.number();
      if (fields.count != 1 || !parseInteger(fields.field[0], n))
        src.fail(header, "a PSA file starts with the point count N alone on a line");
      if (n < 1) src.fail(header, "N = " + std::to_string(n) + ": no points");
      continue;
    }
    if (++count > n) src.fail(lines.number(), "more points than N = " + std::to_string(n));
    readXY(src, lines.number(), fields, out);
  }
  if (!header) src.fail(1, "no points");
  if (count < n)
    src.fail(header, "N = " + std::to_string(n) + " but the file holds " + std::to_string(count) + " points");
  out.close(src, header, 1);
}

// CSV: one point "x,y" per line, one set per file; '#' lines are comments, and a first line that is not two
// numbers is a header (numpy.savetxt's, pandas').
void readCsv(const Source& src, std::string_view data, Collector& out) {
  Lines lines(data);
  std::string_view text;
  std::size_t first = 0;
  double ignored = 0;
  while (lines.next(text)) {
    const Fields fields = splitCsv(text);
    if (fields.count == 0 || fields.field[0].starts_with('#')) continue;
    const auto number = [&](std::string_view t) {
      return std::from_chars(t.data(), t.data() + t.size(), ignored).ptr == t.data() + t.size() && !t.empty();
    };
    if (!first && lines.number() == 1 && fields.count == 2 && !(number(fields.field[0]) && number(fields.field[1])))
      continue;  // a header line
    if (fields.count != 2) src.fail(lines.number(), "expected 2 values (x,y), found " + std::to_string(fields.count));
    if (!first) first = lines.number();
    readXY(src, lines.number(), fields, out);
  }
  if (!first) src.fail(1, "no points");
  out.close(src, first, 1);
}

// Little-endian, whatever the host's byte order.
std::uint64_t littleEndian(const unsigned char* p, std::size_t bytes) {
  std::uint64_t v = 0;
  for (std::size_t i = bytes; i-- > 0;) v = v << 8 | p[i];
  return v;
}

double binaryValue(const unsigned char* p, unsigned dtype) {
  switch (dtype) {
    case 0:
      return double(std::int32_t(std::uint32_t(littleEndian(p, 4))));
    case 1:
      return double(std::int64_t(littleEndian(p, 8)));
    case 2:
      return double(littleEndian(p, 4));
    case 3:
      return double(littleEndian(p, 8));
    case 4:
      return double(std::bit_cast<float>(std::uint32_t(littleEndian(p, 4))));
    default:
      return std::bit_cast<double>(littleEndian(p, 8));
  }
}

// `points` (x, y) pairs of `dtype` from `offset` on, as `realizations` sets of equal size.
void readBinaryPoints(const Source& src, std::string_view data, std::size_t offset, unsigned dtype,
                      std::uint64_t realizations, std::uint64_t n, std::size_t sizePosition, Collector& out) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  const std::size_t width = kDtypeWidth[dtype];
  for (std::uint64_t r = 0; r < realizations; ++r) {
    for (std::uint64_t j = 0; j < n; ++j) {
      std::uint32_t u[2];
      for (std::size_t d = 0; d < 2; ++d, offset += width) {
        const double v = binaryValue(bytes + offset, dtype);
        u[d] = toFixed(v, src, offset, [&] {
          return "byte offset " + std::to_string(offset) + " (realization " + std::to_string(r + 1) + ", point " +
                 std::to_string(j + 1) + ", " + (d ? "y" : "x") + " = " + shortest(v) + ")";
        });
      }
      out.add(src, offset - 2 * width, u[0], u[1]);
    }
    out.close(src, sizePosition, r + 1);
  }
}

void readRaw(const Source& src, std::string_view data, Collector& out) {
  if (data.empty()) src.fail(0, "empty file: no points");
  const std::size_t pairs = data.size() / 8;
  if (data.size() % 8 != 0)
    src.fail(pairs * 8, "truncated: " + std::to_string(data.size()) +
                            " bytes are not a whole number of float32 (x, y) pairs (8 bytes each)");
  readBinaryPoints(src, data, 0, 4, 1, pairs, 0, out);
}

void readUtkBin(const Source& src, std::string_view data, Collector& out) {
  if (data.size() < kUtkHeader)
    src.fail(data.size(), "truncated header: " + std::to_string(data.size()) + " of 20 bytes");
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  auto word = [&](std::size_t offset) { return std::uint32_t(littleEndian(bytes + offset, 4)); };
  if (word(0) != kUtkMagic) {
    char magic[16];
    std::snprintf(magic, sizeof magic, "0x%08X", word(0));
    src.fail(0, "not a UTK .bin file: magic " + std::string(magic) + ", expected 0x214B5455 (\"UTK!\")");
  }
  const unsigned dtype = bytes[4];
  if (dtype >= std::size(kDtypeWidth))
    src.fail(4, "unknown dtype " + std::to_string(dtype) + " (0 i32, 1 i64, 2 u32, 3 u64, 4 f32, 5 f64)");
  const std::uint64_t m = word(8), n = word(12), d = word(16);
  if (d != 2) src.fail(16, "D = " + std::to_string(d) + ": a 2D spectrum needs 2-dimensional points");
  if (m == 0 || n == 0)
    src.fail(m == 0 ? 8 : 12, "M = " + std::to_string(m) + ", N = " + std::to_string(n) + ": no points");
  const std::size_t pairBytes = 2 * kDtypeWidth[dtype], have = data.size() - kUtkHeader;
  if (m * n > have / pairBytes)  // m·n < 2⁶⁴; the byte count itself might not be
    src.fail(data.size(), "truncated: M × N × D = " + std::to_string(m) + " × " + std::to_string(n) +
                              " × 2 values need " + std::to_string(m * n) + " × " + std::to_string(pairBytes) +
                              " bytes after the header, the file has " + std::to_string(have));
  const std::size_t end = kUtkHeader + m * n * pairBytes;
  if (end != data.size())
    src.fail(end, std::to_string(data.size() - end) + " bytes after the M × N × D values (wrong dtype or size?)");
  readBinaryPoints(src, data, kUtkHeader, dtype, m, n, 12, out);
}

// NumPy .npy (format 1.0 to 3.0): float64 or float32, little-endian, C order, shape (N, 2) (one set) or (M, N, 2)
// (M sets), as numpy.save writes an array of points.
void readNpy(const Source& src, std::string_view data, Collector& out) {
  if (data.size() < 10 || data.substr(0, 6) != "\x93NUMPY")
    src.fail(0, "not a .npy file: it does not start with \"\\x93NUMPY\"");
  const auto* bytes = reinterpret_cast<const unsigned char*>(data.data());
  const unsigned major = bytes[6];
  if (major < 1 || major > 3) src.fail(6, "unknown .npy format version " + std::to_string(major));
  const std::size_t lengthBytes = major == 1 ? 2 : 4, start = 8 + lengthBytes;
  if (data.size() < start) src.fail(data.size(), "truncated header");
  const std::size_t length = std::size_t(littleEndian(bytes + 8, lengthBytes));
  if (data.size() - start < length)
    src.fail(data.size(), "truncated header: " + std::to_string(length) + " bytes announced");
  const std::string_view header = data.substr(start, length);
  // The header is a Python dict literal: {'descr': '<f8', 'fortran_order': False, 'shape': (M, N, 2), }
  const auto value = [&](std::string_view key) {
    const std::size_t at = header.find("'" + std::string(key) + "'");
    if (at == std::string_view::npos) src.fail(start, "the header has no '" + std::string(key) + "'");
    const std::size_t colon = header.find(':', at);
    if (colon == std::string_view::npos) src.fail(start + at, "'" + std::string(key) + "' has no value");
    return header.substr(colon + 1);
  };
  // A value's first token: a quoted string's contents, or the word up to the next ',' or '}'.
  const auto token = [](std::string_view v) {
    v.remove_prefix(std::min(v.size(), v.find_first_not_of(' ')));
    if (v.starts_with('\'')) return v.substr(1, v.find('\'', 1) - 1);
    return v.substr(0, v.find_first_of(",} "));
  };
  const std::string_view descr = token(value("descr"));
  const unsigned dtype = descr == "<f8" ? kF64 : descr == "<f4" ? 4u : 0u;
  if (dtype == 0)
    src.fail(start,
             "descr '" + std::string(descr) + "': the points must be little-endian float64 or float32 ('<f8', '<f4')");
  if (token(value("fortran_order")) != "False")
    src.fail(start, "fortran_order is not False: save a C-ordered array (numpy.ascontiguousarray)");
  const std::string_view shapeText = value("shape");
  const std::size_t open = shapeText.find('('), close = shapeText.find(')');
  if (open == std::string_view::npos || close == std::string_view::npos || close < open)
    src.fail(start, "the shape is not a tuple");
  std::vector<std::uint64_t> shape;
  for (std::size_t i = open + 1; i < close;) {
    while (i < close && (shapeText[i] == ' ' || shapeText[i] == ',')) ++i;
    if (i == close) break;
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(shapeText.data() + i, shapeText.data() + close, v);
    if (ec != std::errc())
      src.fail(start, "the shape " + std::string(shapeText.substr(open, close - open + 1)) + " is not of integers");
    shape.push_back(v);
    i = std::size_t(end - shapeText.data());
  }
  const std::string shown(shapeText.substr(open, close - open + 1));
  if ((shape.size() != 2 && shape.size() != 3) || shape.back() != 2)
    src.fail(start, "shape " + shown + ": expected (N, 2) or (M, N, 2) points");
  const std::uint64_t m = shape.size() == 3 ? shape[0] : 1, n = shape[shape.size() - 2];
  if (m == 0 || n == 0) src.fail(start, "shape " + shown + ": no points");
  const std::size_t offset = start + length, pairBytes = 2 * kDtypeWidth[dtype], have = data.size() - offset;
  if (m > have / pairBytes || m * n > have / pairBytes || m * n * pairBytes != have)
    src.fail(data.size(), "shape " + shown + " needs " + (m * n > have ? "more" : "other") + " than the " +
                              std::to_string(have) + " bytes after the header");
  readBinaryPoints(src, data, offset, dtype, m, n, start, out);
}

std::string lowercase(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

PointFormat detect(const fs::path& file, std::string_view data) {
  const std::string ext = lowercase(file.extension().string());
  if (ext == ".bin") return PointFormat::utkBin;
  if (ext == ".rps" || ext == ".raw") return PointFormat::raw;
  if (ext == ".npy") return PointFormat::npy;
  if (ext == ".csv") return PointFormat::csv;
  if (file == "-") {  // standard input: by its first bytes, then as text
    if (data.starts_with("\x93NUMPY")) return PointFormat::npy;
    if (data.starts_with("UTK!")) return PointFormat::utkBin;
  } else if (ext != ".txt") {
    return PointFormat::utkText;
  }
  // .txt is PSA's extension and a common one for UTK text: PSA files open with the point count alone.
  Lines lines(data);
  std::string_view text;
  long long n = 0;
  while (lines.next(text)) {
    const Fields fields = split(text);
    if (fields.count == 0) continue;
    if (file == "-" && text.find(',') != std::string_view::npos) return PointFormat::csv;
    return fields.count == 1 && parseInteger(fields.field[0], n) ? PointFormat::psaText : PointFormat::utkText;
  }
  return PointFormat::utkText;
}

PointFormat readInto(const fs::path& file, PointFormat format, WrapPolicy wrap, Collector& out) {
  const std::string data = readFile(file);
  if (format == PointFormat::automatic) format = detect(file, data);
  const Source src{file == "-" ? std::string("standard input") : file.string(), wrap};
  switch (format) {
    case PointFormat::utkBin:
      readUtkBin(src, data, out);
      break;
    case PointFormat::psaText:
      readPsaText(src, data, out);
      break;
    case PointFormat::raw:
      readRaw(src, data, out);
      break;
    case PointFormat::npy:
      readNpy(src, data, out);
      break;
    case PointFormat::csv:
      readCsv(src, data, out);
      break;
    default:
      readUtkText(src, data, out);
      break;
  }
  return format;
}

void checkShape(const PointSet& points, const char* writer) {
  if (points.n < 0 || points.realizations < 0 ||
      points.xy.size() != 2 * std::size_t(points.n) * std::size_t(points.realizations))
    throw Error(Exit::internal, std::string(writer) + ": point buffer size does not match n x realizations");
}

// Streams into `path` through an AtomicFile; `body` returns false when a write failed (errno says why).
void writeStream(const fs::path& path, const char* mode, const std::function<bool(std::FILE*)>& body) {
  AtomicFile file(path);
  std::FILE* f = std::fopen(file.tempPath().c_str(), mode);
  if (!f) throw Error(Exit::output, "cannot write " + path.string() + ": " + std::strerror(errno));
  const bool ok = body(f);
  const int writeErr = errno;
  if (std::fclose(f) != 0 || !ok)
    throw Error(Exit::output, "cannot write " + path.string() + ": " + std::strerror(ok ? errno : writeErr));
  file.commit();
}

void putLittleEndian(std::string& out, std::uint64_t v, std::size_t bytes) {
  for (std::size_t i = 0; i < bytes; ++i, v >>= 8) out += char(v & 0xff);
}

const char* const kFormatNames[] = {"auto", "utk", "utk-bin", "psa", "raw", "npy", "csv"};

}  // namespace

std::optional<std::uint32_t> unitToFixed(double x, WrapPolicy wrap) {
  if (std::isnan(x) || std::isinf(x)) return std::nullopt;
  const double scaled = std::floor(x * 0x1p32);
  if (x >= 0 && x < 1) return std::uint32_t(scaled);
  if (wrap == WrapPolicy::reject) return std::nullopt;
  if (std::abs(x) >= 0x1p52) return 0;  // an integer: x·2³² might not even be finite
  double r = std::fmod(scaled, 0x1p32);
  if (r < 0) r += 0x1p32;
  return std::uint32_t(r);
}

PointFormat parsePointFormat(const std::string& name) {
  for (std::size_t i = 0; i < std::size(kFormatNames); ++i)
    if (name == kFormatNames[i]) return PointFormat(i);
  throw Error(Exit::usage, "unknown point format '" + name + "' (auto, utk, utk-bin, psa, raw, npy, csv)");
}

const char* pointFormatName(PointFormat format) { return kFormatNames[std::size_t(format)]; }

PointSet readPoints(const fs::path& file, PointFormat format, WrapPolicy wrap) {
  return readPoints(std::vector<fs::path>{file}, format, wrap);
}

PointSet readPoints(const std::vector<fs::path>& files, PointFormat format, WrapPolicy wrap,
                    std::vector<PointFormat>* used) {
  if (files.empty()) throw Error(Exit::usage, "no point files given");
  PointSet set;
  Collector out(set);
  for (const fs::path& file : files) {
    const PointFormat read = readInto(file, format, wrap, out);
    if (used) used->push_back(read);
  }
  return set;
}

void writeUtkText(const fs::path& path, const PointSet& points) {
  checkShape(points, "writeUtkText");
  // Streamed through stdio rather than built in memory: a dump can hold N·M = 10⁸ points.
  writeStream(path, "w", [&](std::FILE* f) {
    bool ok = true;
    for (int r = 0; r < points.realizations && ok; ++r) {
      if (r > 0) ok = std::fputs("#\n", f) >= 0;
      // u·2⁻³² is exact in a double, and %.17g round-trips any double, so the text parses back to u exactly.
      for (int j = 0; j < points.n && ok; ++j)
        ok = std::fprintf(f, "%.17g %.17g\n", toUnit(points.x(r, j)), toUnit(points.y(r, j))) > 0;
    }
    return ok;
  });
}

void writeUtkBin(const fs::path& path, const PointSet& points) {
  checkShape(points, "writeUtkBin");
  writeStream(path, "wb", [&](std::FILE* f) {
    std::string block;
    putLittleEndian(block, kUtkMagic, 4);
    putLittleEndian(block, kF64, 4);  // dtype byte, then three reserved zero bytes
    for (std::uint64_t v : {std::uint64_t(points.realizations), std::uint64_t(points.n), std::uint64_t(2)})
      putLittleEndian(block, v, 4);
    // Written in blocks: like the text dump, a file can hold far more points than is worth building in memory.
    for (std::uint32_t u : points.xy) {
      putLittleEndian(block, std::bit_cast<std::uint64_t>(toUnit(u)), 8);
      if (block.size() < (1u << 16)) continue;
      if (std::fwrite(block.data(), 1, block.size(), f) != block.size()) return false;
      block.clear();
    }
    return std::fwrite(block.data(), 1, block.size(), f) == block.size();
  });
}

}  // namespace stochspec
