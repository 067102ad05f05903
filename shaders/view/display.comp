#version 460
#extension GL_GOOGLE_include_directive : require
// The viewer's frame, one invocation per window pixel, written as packed 8-bit colour for a copy into the
// swapchain image: the statistic through the log scale and colormap (view_shared.h), the legend bar, the radial
// average overlay and the HUD text.
// view_shared.h's colormap and font, filled from its C++ arrays.
layout(std430, binding = 4) readonly buffer Tables { uint viridis[27]; uint font[192]; };
#include "view_shared.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(push_constant) uniform Push { ViewPush p; };
layout(std430, binding = 0) readonly buffer Image { float image[]; };
layout(std430, binding = 1) readonly buffer Rings { float rings[]; };
layout(std430, binding = 2) readonly buffer Text { uint text[]; };  // one character per cell, 0 = none
layout(std430, binding = 3) writeonly buffer Pixels { uint pixels[]; };

uvec3 colormap(float t) { return uvec3(colormapByte(t, 0u), colormapByte(t, 1u), colormapByte(t, 2u)); }

// The radial average at fraction f of the plot's width (rings interpolated linearly), as a window row.
float ringHeight(float f, int bottom, int plotH) {
  float r = f * float(p.rings - 1u);
  uint i = min(uint(r), p.rings - 2u);
  float t0 = logPosition(rings[i], p.lo, p.hi), t1 = logPosition(rings[i + 1u], p.lo, p.hi);
  return float(bottom) - mix(t0, t1, r - float(i)) * float(plotH - 1);
}

bool glyphInk(uint c, int x, int y) {
  if (c < 32u || c > 127u || x < 0 || x >= 5 || y < 0 || y >= 7) return false;
  uint bit = uint(y * 5 + x);
  uint word = font[2u * (c - 32u) + (bit >> 5u)];
  return ((word >> (bit & 31u)) & 1u) != 0u;
}

void main() {
  ivec2 q = ivec2(gl_GlobalInvocationID.xy);
  if (q.x >= int(p.width) || q.y >= int(p.height)) return;
  uvec3 rgb = uvec3(24u);
  int side = imageSide(int(p.width), int(p.height));
  int x0 = imageX0(), y0 = imageY0(), k = int(p.k);
  if (side > 1 && q.x >= x0 && q.x < x0 + side && q.y >= y0 && q.y < y0 + side) {
    int ix = imageIndex(q.x, x0, side, k), iy = imageIndex(q.y, y0, side, k);
    rgb = colormap(logPosition(image[iy * k + ix], p.lo, p.hi));
    // The radial average over the lower quarter: ring r at x ∝ r, height by the same log scale.
    if ((p.flags & kViewRadial) != 0u && p.rings > 1u) {
      int plotTop = y0 + side - side / 4, plotH = side / 4;
      if (q.y >= plotTop) rgb = rgb / 2u;
      // The polyline through the rings: this column's span from its left to its right end.
      float ya = ringHeight(float(q.x - x0) / float(side), y0 + side - 1, plotH);
      float yb = ringHeight(float(q.x - x0 + 1) / float(side), y0 + side - 1, plotH);
      if (q.y >= plotTop && float(q.y) >= min(ya, yb) - 1.0 && float(q.y) <= max(ya, yb) + 1.0) rgb = uvec3(255u);
    }
  }
  int lx = legendX0(side);
  if (side > 1 && q.x >= lx && q.x < lx + kLegendBar && q.y >= y0 && q.y < y0 + side)
    rgb = colormap(legendPosition(q.y - y0, side));
  int cx = q.x / kCellW, cy = q.y / kCellH;
  if (cx < int(p.textCols) && cy < int(p.textRows)) {
    uint c = text[cy * int(p.textCols) + cx];
    if (c != 0u) rgb = glyphInk(c, q.x - cx * kCellW, q.y - cy * kCellH - 1) ? uvec3(255u) : rgb / 3u;
  }
  uvec3 o = (p.flags & kViewBgra) != 0u ? rgb.bgr : rgb;
  pixels[q.y * int(p.width) + q.x] = o.x | (o.y << 8u) | (o.z << 16u) | (255u << 24u);
}
