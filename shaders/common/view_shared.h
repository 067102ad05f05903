// The viewer's display, read by both GLSL (shaders/view/display.comp) and C++ (the viewer and its tests): the window
// layout, the colormap with its log scale, and the HUD font. The tests recompute expected pixels from a saved EXR
// through these same functions.
#ifndef STOCHSPEC_VIEW_SHARED_H
#define STOCHSPEC_VIEW_SHARED_H

#ifdef __cplusplus
#include <cmath>
#include <cstddef>
#include <cstdint>
namespace stochspec::gpu {
using uint = std::uint32_t;
#define SS_CONST inline constexpr
#define SS_FN inline
#define SS_ARRAY(type, name, n) inline constexpr type name[n]
#define SS_INIT(type) {
#define SS_END }
#define SS_LOG2 std::log2
#else
#define SS_CONST const
#define SS_FN
#define SS_ARRAY(type, name, n) const type name[n]
#define SS_INIT(type) type[](
#define SS_END )
#define SS_LOG2 log2
#endif

// What the image shows (the viewer's 1–4 keys).
SS_CONST uint kShowPeriodogram = 0u;
SS_CONST uint kShowAmplitude = 1u;
SS_CONST uint kShowVariance = 2u;
SS_CONST uint kShowPoints = 3u;  // realization 0 rasterized on the K×K grid: 1 where a point falls

// log10 of the values at the colormap's ends, per statistic: fixed, so that convergence shows as it happens.
SS_ARRAY(float, kShowLo, 4) = SS_INIT(float) - 2.0f, -3.0f, -2.0f, -1.0f SS_END;
SS_ARRAY(float, kShowHi, 4) = SS_INIT(float) 1.0f, 0.0f, 1.0f, 0.0f SS_END;

// Flags of ViewPush.
SS_CONST uint kViewBgra = 1u;    // the swapchain stores B, G, R, A (else R, G, B, A)
SS_CONST uint kViewRadial = 2u;  // draw the radial average over the image's lower quarter

struct ViewPush {
  uint width, height;  // window pixels
  uint k;              // the image is K×K
  uint rings;          // entries of the radial average
  float lo, hi;        // log10 of the values at the colormap's ends
  uint flags;
  uint textCols, textRows;  // the HUD's character grid (kCellW × kCellH pixels per cell), over the whole window
};

// Layout: the HUD's first kHudRows text rows on top, the K×K image below at the left as the largest square that
// fits, then the legend bar and its labels to its right.
SS_CONST int kCellW = 6;
SS_CONST int kCellH = 10;
SS_CONST int kHudRows = 3;
SS_CONST int kMargin = 8;
SS_CONST int kLegendBar = 16;
SS_CONST int kLegendText = 7 * kCellW;

SS_FN int imageX0() { return kMargin; }
SS_FN int imageY0() { return kHudRows * kCellH + kMargin; }
SS_FN int imageSide(int width, int height) {
  int w = width - imageX0() - 2 * kMargin - kLegendBar - kLegendText, h = height - imageY0() - kMargin;
  int side = w < h ? w : h;
  return side > 0 ? side : 0;
}
SS_FN int legendX0(int side) { return imageX0() + side + kMargin; }

// The image's pixel under window pixel (x, y) inside the square: nearest neighbour, so ω = 0 (pixel K/2, K/2) is
// the block at the square's centre.
SS_FN int imageIndex(int windowCoord, int origin, int side, int k) { return (windowCoord - origin) * k / side; }

// Legend bar row (0 at the top) → colormap position: the top is `hi`.
SS_FN float legendPosition(int row, int side) { return float(side - 1 - row) / float(side - 1); }

// A statistic's value → colormap position: log10 between lo and hi; zero, negative values and NaN give 0.
SS_FN float logPosition(float value, float lo, float hi) {
  float t = (SS_LOG2(value) * 0.30102999566f - lo) / (hi - lo);
  return t > 0.0f ? (t < 1.0f ? t : 1.0f) : 0.0f;
}

// The tables below are C++ arrays; the display shader reads them from a buffer filled from them (indexing a GLSL
// constant array copies it per invocation on lavapipe, which made frames ten times slower).
#ifdef __cplusplus
#define SS_VIRIDIS(i) kViridis[i]
#else
#define SS_VIRIDIS(i) viridis[i]
#endif

#ifdef __cplusplus
// Viridis (matplotlib's perceptually uniform map) at nine stops, 8-bit sRGB, interpolated linearly.
SS_ARRAY(uint, kViridis, 27) = SS_INIT(uint)
    68u, 1u, 84u, 71u, 45u, 123u, 59u, 82u, 139u, 44u, 114u, 142u, 33u, 145u, 140u,
    40u, 174u, 128u, 94u, 201u, 98u, 173u, 220u, 48u, 253u, 231u, 37u SS_END;
#endif

// Channel c (0 red, 1 green, 2 blue) of the colormap at t ∈ [0, 1], as a byte.
SS_FN uint colormapByte(float t, uint c) {
  float x = t * 8.0f;
  uint i = x < 7.0f ? uint(x) : 7u;
  float f = x - float(i);
  float a = float(SS_VIRIDIS(3u * i + c)), b = float(SS_VIRIDIS(3u * i + 3u + c));
  return uint(a + (b - a) * f + 0.5f);
}

// The colormap at t ∈ [0, 1] as packed bytes R, G, B and an opaque alpha, lowest first.
SS_FN uint colormapRgba(float t) {
  return colormapByte(t, 0u) | (colormapByte(t, 1u) << 8u) | (colormapByte(t, 2u) << 16u) | (255u << 24u);
}

#ifdef __cplusplus
// The HUD font: 5×7 glyphs for ASCII 32–127 (lower case drawn as upper case), bit y·5 + x of a glyph's 35 set
// where it is inked, split over two words.
SS_ARRAY(uint, kFont, 192) = SS_INIT(uint)
    0x00000000u, 0x00000000u, 0x00421084u, 0x00000001u, 0x0000014au, 0x00000000u, 0xbea52beau, 0x00000002u,
    0x1f4717c4u, 0x00000001u, 0x32222263u, 0x00000006u, 0x935114a2u, 0x00000005u, 0x00000084u, 0x00000000u,
    0x08210888u, 0x00000002u, 0x88842082u, 0x00000000u, 0x09575480u, 0x00000000u, 0x084f9080u, 0x00000000u,
    0x88600000u, 0x00000000u, 0x000f8000u, 0x00000000u, 0x8c000000u, 0x00000001u, 0x02222200u, 0x00000000u,
    0xa33ae62eu, 0x00000003u, 0x884210c4u, 0x00000003u, 0xc444422eu, 0x00000007u, 0xa304111fu, 0x00000003u,
    0x11f4a988u, 0x00000002u, 0xa3083c3fu, 0x00000003u, 0xa317844cu, 0x00000003u, 0x8422221fu, 0x00000000u,
    0xa317462eu, 0x00000003u, 0x910f462eu, 0x00000001u, 0x0c6018c0u, 0x00000000u, 0x886018c0u, 0x00000000u,
    0x08208888u, 0x00000002u, 0x01f07c00u, 0x00000000u, 0x88882082u, 0x00000000u, 0x0044422eu, 0x00000001u,
    0xab5b422eu, 0x00000003u, 0x631fc62eu, 0x00000004u, 0xe317c62fu, 0x00000003u, 0xa210862eu, 0x00000003u,
    0xd318c527u, 0x00000001u, 0xc217843fu, 0x00000007u, 0x4217843fu, 0x00000000u, 0xa31e862eu, 0x00000007u,
    0x631fc631u, 0x00000004u, 0x8842108eu, 0x00000003u, 0x9284211cu, 0x00000001u, 0x52519531u, 0x00000004u,
    0xc2108421u, 0x00000007u, 0x631ad771u, 0x00000004u, 0x639ace31u, 0x00000004u, 0xa318c62eu, 0x00000003u,
    0x4217c62fu, 0x00000000u, 0x9358c62eu, 0x00000005u, 0x5257c62fu, 0x00000004u, 0xe107043eu, 0x00000003u,
    0x0842109fu, 0x00000001u, 0xa318c631u, 0x00000003u, 0x1518c631u, 0x00000001u, 0xab5ac631u, 0x00000002u,
    0x62a22a31u, 0x00000004u, 0x08422a31u, 0x00000001u, 0xc222221fu, 0x00000007u, 0x8421084eu, 0x00000003u,
    0x20820820u, 0x00000000u, 0x9084210eu, 0x00000003u, 0x00004544u, 0x00000000u, 0xc0000000u, 0x00000007u,
    0x00000082u, 0x00000000u, 0x631fc62eu, 0x00000004u, 0xe317c62fu, 0x00000003u, 0xa210862eu, 0x00000003u,
    0xd318c527u, 0x00000001u, 0xc217843fu, 0x00000007u, 0x4217843fu, 0x00000000u, 0xa31e862eu, 0x00000007u,
    0x631fc631u, 0x00000004u, 0x8842108eu, 0x00000003u, 0x9284211cu, 0x00000001u, 0x52519531u, 0x00000004u,
    0xc2108421u, 0x00000007u, 0x631ad771u, 0x00000004u, 0x639ace31u, 0x00000004u, 0xa318c62eu, 0x00000003u,
    0x4217c62fu, 0x00000000u, 0x9358c62eu, 0x00000005u, 0x5257c62fu, 0x00000004u, 0xe107043eu, 0x00000003u,
    0x0842109fu, 0x00000001u, 0xa318c631u, 0x00000003u, 0x1518c631u, 0x00000001u, 0xab5ac631u, 0x00000002u,
    0x62a22a31u, 0x00000004u, 0x08422a31u, 0x00000001u, 0xc222221fu, 0x00000007u, 0x08411098u, 0x00000006u,
    0x08421084u, 0x00000001u, 0xc8441083u, 0x00000000u, 0x008a8800u, 0x00000000u, 0x00000000u, 0x00000000u SS_END;
#endif

#ifdef __cplusplus
// 32-bit scalars only: size 4·9 with the last member at 4·8 means no padding, every member where GLSL puts it.
static_assert(sizeof(ViewPush) == 36 && offsetof(ViewPush, textRows) == 32, "ViewPush: not the GLSL layout");
#endif

#undef SS_CONST
#undef SS_FN
#undef SS_ARRAY
#undef SS_INIT
#undef SS_END
#undef SS_LOG2
#ifdef __cplusplus
}  // namespace stochspec::gpu
#endif

#endif
