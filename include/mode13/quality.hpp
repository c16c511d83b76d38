#pragma once
// mode13/quality.hpp — the engine's quality knobs: run-time settings of the one pipeline
// (never a copy of it per setting). The defaults are the engine's own rules: a point light
// near an object taken per position (LightMode::Auto), GL's fan for Gouraud (Fan), six
// sub-pixel bits, sixteen bits of shade fraction; docs/accuracy.md ("Run time against
// error") gives the measurements they were chosen from (`mode13 bench`).
//
// CONVENTIONS
//   subpixel_bits   fraction bits of the projected screen coordinates, kMinSubpixelBits..
//                   kMaxSubpixelBits (default kSubpixelBits = 6). Coverage stays exact for
//                   the rounded corners; fewer bits move the corners further.
//   shade_bits      fraction bits of the Gouraud shade at the corners and of its steps along
//                   edges and spans, kMinShadeBits..kMaxShadeBits (default kShadeBits = 16).
//   sine_bits       the sine table read at 2^sine_bits entries per turn, kMinSineBits..
//                   kSineTableBits (default: every entry): a stride into the one table of
//                   angle.hpp, still interpolated linearly.
//   Position bits   not here: a property of the Mesh (Mesh::pos_bits, chosen in
//                   PrepareOptions), since positions are converted once at load.
//   light_mode      where a point light's vector is taken: PerObject from the object's
//                   centre (the seed's), PerPolygon from each polygon's centroid,
//                   PerVertex from each position (Gouraud; flat shading takes it per
//                   polygon), Auto (default) as PerVertex unless the light is so far from
//                   the object (distance >= kAutoLightRatio x its radius, with margins) that
//                   the per-object vector is provably within half a shade of the per-position
//                   one everywhere on it: then as PerObject (docs/architecture.md, "The
//                   light's Auto bound").
//                   A sun is the same vector everywhere, so it ignores this.
//   normal_mode     LightInObjectSpace: the light is turned into object space by R^T and no
//                   normal is rotated (default). RotateNormals: each normal is turned into
//                   view space by R (Q12, rounded). RotateAndRenormalize: and rescaled to
//                   length 4096.
//   gouraud_rule    how Gouraud shades a polygon of more than three corners (docs/design.md):
//                   Fan (default), GL's fan of triangles from the first corner, each shaded by
//                   the plane through its corners' shades; EdgeAndSpan, the seed's rule, the
//                   shade stepped along the edges and then across each span. Triangles are
//                   their own plane either way, to within rounding.
//   dither          ordered 4x4 Bayer dithering between the two nearest shades, from the
//                   shade's fraction (flat and Gouraud). Off by default: it raises the
//                   per-pixel error but lowers the error seen over a 4x4 area.
#include <cstdint>

namespace mode13 {

inline constexpr int kMinSubpixelBits = 2;
inline constexpr int kMaxSubpixelBits = 8;
inline constexpr int kMinShadeBits = 4;
inline constexpr int kMaxShadeBits = 16;
inline constexpr int kMinSineBits = 4;
inline constexpr int kMinPosBits = 8;
inline constexpr int kMaxPosBits = 16;

enum class LightMode : uint8_t { PerObject, PerPolygon, PerVertex, Auto };

// LightMode::Auto takes one vector per object when the light is at least this many object
// radii (widened for rounding) from the object's centre: 15 x 1.0002 / 32 < 0.47 shade of
// geometry, and the rest of half a shade for rounding (docs/architecture.md, "The light's
// Auto bound").
inline constexpr int kAutoLightRatio = 32;
enum class NormalMode : uint8_t { LightInObjectSpace, RotateNormals, RotateAndRenormalize };
enum class GouraudRule : uint8_t { Fan, EdgeAndSpan };

struct Quality {
  int subpixel_bits = 6;  // = kSubpixelBits (raster.hpp)
  int shade_bits = 16;    // = kShadeBits (raster.hpp)
  int sine_bits = 12;     // = kSineTableBits (angle.hpp)
  LightMode light_mode = LightMode::Auto;
  NormalMode normal_mode = NormalMode::LightInObjectSpace;
  bool dither = false;
  GouraudRule gouraud_rule = GouraudRule::Fan;
  friend constexpr bool operator==(const Quality&, const Quality&) = default;
};

// The 4x4 Bayer matrix: thresholds 0..15, each used once per 4x4 block.
inline constexpr uint8_t kBayer4[4][4] = {
    {0, 8, 2, 10}, {12, 4, 14, 6}, {3, 11, 1, 9}, {15, 7, 13, 5}};

}  // namespace mode13
