// The clip stage. In: a convex polygon in view space (ClipVertex: position and Gouraud
// shade) with a corner outside one of the planes of stages.hpp (the near plane, the guard
// band's four). Out: its part inside that plane, convex, with at most one corner more.
// Guarantees: a crossing lies on the plane within rounding (a unit), and two polygons that
// share an edge get the very same crossing (watertight); the interpolation is exact in
// 128 bits (pipeline.cpp's ranges).
#include "mode13/int128.hpp"  // Int128: __int128, or two words where there is none (i686)
#include "stages.hpp"

namespace mode13::detail {
namespace {

// a + (b - a) * num / den, rounded to nearest, in 128 bits.
int32_t lerp(int32_t a, int32_t b, Int128 num, Int128 den) {
  Int128 scaled = Int128{b - int64_t{a}} * num;
  Int128 q = scaled / den, r = scaled % den;
  if (r < 0) { --q; r += den; }      // floor
  if (2 * r >= den) ++q;             // then round half up
  return static_cast<int32_t>(a + q);
}

}  // namespace

// Sutherland-Hodgman against one plane. The crossing point of an edge is always computed
// from its inside corner towards its outside one, so two polygons that share the edge get
// the very same point and stay watertight.
int clip_against(int plane, const ClipVertex* in, int count, ClipVertex* out,
                 const Camera& camera) {
  int n = 0;
  for (int i = 0; i < count; ++i) {
    const ClipVertex& a = in[i];
    const ClipVertex& b = in[(i + 1) % count];
    const int64_t da = plane_distance(plane, a.p, camera), db = plane_distance(plane, b.p, camera);
    if (da >= 0) out[n++] = a;
    if ((da >= 0) != (db >= 0)) {
      const ClipVertex& inside = da >= 0 ? a : b;
      const ClipVertex& outside = da >= 0 ? b : a;
      const Int128 num = da >= 0 ? da : db;   // inside distance, >= 0
      const Int128 den = num - (da >= 0 ? db : da);
      ClipVertex c;
      c.p.x = lerp(inside.p.x, outside.p.x, num, den);
      c.p.y = lerp(inside.p.y, outside.p.y, num, den);
      c.p.z = plane == kClipNear ? -camera.near_z : lerp(inside.p.z, outside.p.z, num, den);
      c.shade = lerp(inside.shade, outside.shade, num, den);
      out[n++] = c;
    }
  }
  return n;
}

}  // namespace mode13::detail
