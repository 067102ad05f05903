// Point-set files: the formats researchers already have (UTK text and binary, PSA, raw).
//
//   utk      UTK text: one point per line, "x y" separated by spaces or tabs. A line starting with '#' ends a
//            realization; leading and repeated '#' lines are skipped (UTK drops empty sets too). Blank lines are
//            ignored, CRLF is accepted.
//   utk-bin  UTK .bin: 20-byte little-endian header: magic 0x214B5455 ("UTK!"), dtype byte + 3 reserved bytes,
//            then M, N, D as uint32; then M·N·D values row-major. dtype 0 i32, 1 i64, 2 u32, 3 u64, 4 f32, 5 f64.
//            D must be 2. Integer values are read as the coordinates they are, so only 0 lies in [0, 1).
//   psa      PSA text: the first non-empty line holds N, then N "x y" lines; one set per file.
//   raw      little-endian float32 (x, y) pairs and nothing else (PSA .rps, pbrt's raw points); one set per file.
//   npy      NumPy .npy (numpy.save): float64 or float32, little-endian, C order, shape (N, 2) for one set or
//            (M, N, 2) for M sets.
//   csv      one point "x,y" per line, one set per file; '#' lines are comments, and a first line that is not two
//            numbers is a header.
// The file "-" is standard input, its format taken from its first bytes when not given: .npy's or UTK .bin's
// magic, else text (csv when the first point's line has a comma; psa or utk as for .txt).
//
// Coordinates: x (the double nearest the text, or the binary value) must lie in [0, 1) and becomes the fixed point
// u = floor(x·2³²), exact in double arithmetic (scaling by 2³² loses nothing), so writeUtkText's output reads back
// bit for bit. WrapPolicy::wrap takes x modulo 1 instead: 1.0 becomes 0, the same point as x = 0 (hard
// case 3), −0.25 becomes 0.75. NaN and ±Inf are errors under either policy.
//
// Errors: Error(Exit::input, file, position, message). The position is the 1-based line in text formats and the
// 0-based byte offset of the offending value or header field in binary formats (utk-bin, raw; the message says
// "byte offset"). Errors about a realization's size point at its first point (text), at N (utk-bin: offset 12;
// psa: its line) or at offset 0 (raw); a file without points is reported at line 1 / offset 0. A file that cannot
// be read at all is Error(Exit::input, "cannot read …"), without a position, like the other readers here.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "samplers/point_set.h"

namespace stochspec {

enum class PointFormat { automatic, utkText, utkBin, psaText, raw, npy, csv };
enum class WrapPolicy { reject, wrap };

// "auto", "utk", "utk-bin", "psa", "raw", "npy", "csv"; throws Error(Exit::usage) for anything else.
PointFormat parsePointFormat(const std::string& name);
const char* pointFormatName(PointFormat format);

// One coordinate x → u = floor(x·2³²) under `wrap`, as every reader converts it; nothing for NaN, ±Inf and (under
// reject) x outside [0, 1). The Python module converts arrays with it.
std::optional<std::uint32_t> unitToFixed(double x, WrapPolicy wrap);

// automatic: from the extension: .bin → utk-bin; .rps, .raw → raw; .npy → npy; .csv → csv; .txt → psa when the
// first non-empty line is a single integer, else utk; anything else → utk; "-" (standard input) by its content.
PointSet readPoints(const std::filesystem::path& file, PointFormat format = PointFormat::automatic,
                    WrapPolicy wrap = WrapPolicy::reject);

// Several files, their realizations appended in order; every realization must have the same N. `used`, when
// given, receives the format each file was read as.
PointSet readPoints(const std::vector<std::filesystem::path>& files, PointFormat format = PointFormat::automatic,
                    WrapPolicy wrap = WrapPolicy::reject, std::vector<PointFormat>* used = nullptr);

// Full precision: each coordinate printed so that it parses back to exactly u·2⁻³² (%.17g).
void writeUtkText(const std::filesystem::path& path, const PointSet& points);

// UTK .bin with dtype 5 (f64): u·2⁻³² is exact in a double, so this too reads back bit for bit.
void writeUtkBin(const std::filesystem::path& path, const PointSet& points);

}  // namespace stochspec
