#version 460
#extension GL_GOOGLE_include_directive : require
// The viewer's frame, drawn in passes over the window's packed 8-bit pixels, which are then copied into the
// swapchain image. After a fill with the background: SS_VIEW_IMAGE, the K×K image scaled to its square (the host
// maps the statistic through the log scale and colormap once per upload, view_shared.h); SS_VIEW_RINGS, the radial average's plot over the image's lower quarter; SS_VIEW_LEGEND,
// the colormap bar; SS_VIEW_TEXT, one workgroup per HUD character cell that holds a character.
// Each pass covers only its own pixels: llvmpipe runs both sides of a branch, so one shader for the whole window
// paid for every feature at every pixel (115 ms of CPU per 1024×768 frame; docs/view.md).
// view_shared.h's colormap and font, filled from its C++ arrays.
layout(std430, binding = 4) readonly buffer Tables { uint viridis[27]; uint font[192]; };
#include "view_shared.h"

#if defined(SS_VIEW_TEXT)
layout(local_size_x = 6, local_size_y = 10) in;  // kCellW × kCellH
#elif defined(SS_VIEW_RINGS)
layout(local_size_x = 64) in;  // one invocation per column of the plot
#else
layout(local_size_x = 8, local_size_y = 8) in;
#endif
layout(push_constant) uniform Push { ViewPush p; };
layout(std430, binding = 0) readonly buffer Image { uint image[]; };  // colormapRgba per K×K pixel
layout(std430, binding = 1) readonly buffer Rings { float rings[]; };
// One character per cell (0 = none), then the indices of the cells that hold one: the text pass's workgroups.
layout(std430, binding = 2) readonly buffer Text { uint text[]; };
layout(std430, binding = 3) buffer Pixels { uint pixels[]; };

// Packed R, G, B, A bytes in the swapchain's order.
uint swapchainOrder(uint rgba) {
  return (p.flags & kViewBgra) != 0u ? (rgba & 0xff00ff00u) | ((rgba >> 16u) & 255u) | ((rgba & 255u) << 16u) : rgba;
}
// Divides each colour channel by d: the same in RGB and BGR order.
uint dim(uint packed, uint d) {
  uvec3 c = uvec3(packed & 255u, (packed >> 8u) & 255u, (packed >> 16u) & 255u) / d;
  return c.x | (c.y << 8u) | (c.z << 16u) | (255u << 24u);
}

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
  int side = imageSide(int(p.width), int(p.height));
  int x0 = imageX0(), y0 = imageY0();
#if defined(SS_VIEW_IMAGE)
  // Dispatched over the side × side square.
  ivec2 d = ivec2(gl_GlobalInvocationID.xy);
  if (d.x >= side || d.y >= side) return;
  ivec2 q = ivec2(x0, y0) + d;
  int k = int(p.k), ix = imageIndex(q.x, x0, side, k), iy = imageIndex(q.y, y0, side, k);
  pixels[q.y * int(p.width) + q.x] = swapchainOrder(image[iy * k + ix]);
#elif defined(SS_VIEW_RINGS)
  // One invocation per column of the plot, the square's lower quarter: darkened, with the polyline through the
  // rings (the column's span from its left to its right end). The span once per column, not per pixel.
  int plotH = side / 4, plotTop = y0 + side - plotH, x = int(gl_GlobalInvocationID.x);
  if (x >= side) return;
  float ya = ringHeight(float(x) / float(side), y0 + side - 1, plotH);
  float yb = ringHeight(float(x + 1) / float(side), y0 + side - 1, plotH);
  float top = min(ya, yb) - 1.0, bottom = max(ya, yb) + 1.0;
  for (int y = plotTop; y < plotTop + plotH; ++y) {
    uint at = uint(y * int(p.width) + x0 + x);
    pixels[at] = float(y) >= top && float(y) <= bottom ? 0xffffffffu : dim(pixels[at], 2u);
  }
#elif defined(SS_VIEW_LEGEND)
  // Dispatched over the bar, kLegendBar × side.
  ivec2 d = ivec2(gl_GlobalInvocationID.xy);
  if (d.x >= kLegendBar || d.y >= side) return;
  ivec2 q = ivec2(legendX0(side), y0) + d;
  pixels[q.y * int(p.width) + q.x] = swapchainOrder(colormapRgba(legendPosition(d.y, side)));
#elif defined(SS_VIEW_TEXT)
  // Workgroup i draws the i-th listed cell: ink white, the rest of the cell dimmed to a third.
  uint cell = text[p.textCols * p.textRows + gl_WorkGroupID.x];
  int cx = int(cell % p.textCols), cy = int(cell / p.textCols);
  ivec2 l = ivec2(gl_LocalInvocationID.xy), q = ivec2(cx * kCellW, cy * kCellH) + l;
  if (q.x >= int(p.width) || q.y >= int(p.height)) return;
  uint at = uint(q.y * int(p.width) + q.x);
  pixels[at] = glyphInk(text[cell], l.x, l.y - 1) ? 0xffffffffu : dim(pixels[at], 3u);
#endif
}
