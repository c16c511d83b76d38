// The front end: rotate and translate the positions, light, clip, project, cull, and hand
// each visible polygon to the fill.
//
// Ranges (why nothing overflows). scene_in_range: mesh radius + |distance| <= kMaxCoord =
// 2^30 (Q16, 16384 units), enforced where scenes are built. A rotation-matrix row has
// length 4096 (1 + 2^-11) at most (entries within 0.51 of exact), so a rotated position
// is below 2^30 (1 + 2^-11) in every component and, translated, below 2^30 (1 + 2^-10) <
// 2^31: int32 holds view space. Rotation sums three Q12 x Q16 products (< 2^43 each) in 64
// bits. Clip-plane distances are below kGuardScale 2^31 + kFocalX 2^31 < 2^61, and the clip
// interpolation multiplies them by a coordinate difference (< 2^32) in 128 bits. Only
// positions inside every plane are projected, and the clips leave every corner inside
// (crossings are rounded, so within a unit), hence within the guard band: |x|, |y| below
// (8192 + 160) 64 + 1 < kMaxScreenCoord sub-pixels, and the depth key is in
// [kDepthNear kNearZ / 2^31, kDepthNear] = [819, 2^29], never 0.
#include "mode13/pipeline.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <stdexcept>
#include <string>

#include "mode13/int128.hpp"  // Int128: __int128, or two words where there is none (i686)

namespace mode13 {
namespace {

// The view-space clip planes, one bit each; a distance >= 0 is inside.
enum ClipPlane : uint8_t {
  kClipNear = 1 << 0,
  kClipLeft = 1 << 1,
  kClipRight = 1 << 2,
  kClipTop = 1 << 3,
  kClipBottom = 1 << 4,
};
constexpr int kClipPlanes = 5;
// Each clip adds at most one corner to a convex polygon.
static_assert(kMaxPolygonCorners + kClipPlanes <= kMaxFillCorners);
static_assert((kGuardPixels + kFrameWidth / 2) * kSubpixelOne + 1 < kMaxScreenCoord);

// The guard band's half-width, in the units of focal * coordinate (kFocalBits pixels x
// position units: the guard planes do not depend on the position format).
constexpr int64_t kGuardScale = kGuardPixels << kFocalBits;

// The quality settings as the front end uses them (quality.hpp), fixed for one frame.
struct Camera {
  int32_t near_z = kNearZ;  // the near plane, the mesh's pos_bits
  int subpixel_bits = kSubpixelBits;
};

// The near plane's z with 30 fraction bits: round(0.05 2^30); every format is rounded from it.
constexpr int64_t kNearZFine = 53687091;
constexpr int kNearZFineBits = 30;
static_assert(shift_round(kNearZFine, kNearZFineBits - kPosBits) == kNearZ);

static_assert(Quality{}.subpixel_bits == kSubpixelBits && Quality{}.shade_bits == kShadeBits &&
              Quality{}.sine_bits == kSineTableBits);
static_assert(kMaxSubpixelBits <= kFocalBits && kMaxPosBits <= kPosBits);

int64_t plane_distance(int plane, Vec3Pos p, const Camera& camera) {
  const int64_t depth = -int64_t{p.z};  // > 0 in front of the camera
  switch (plane) {
    case kClipNear: return depth - camera.near_z;
    case kClipLeft: return kFocalX * p.x + kGuardScale * depth;
    case kClipRight: return kGuardScale * depth - kFocalX * p.x;
    case kClipTop: return kGuardScale * depth - kFocalY * p.y;
    default: return kFocalY * p.y + kGuardScale * depth;  // kClipBottom
  }
}

// The planes p is outside of: plane_distance < 0 for each, written out for the vertex
// stage, which asks it of every position.
uint8_t outside_planes(Vec3Pos p, const Camera& camera) {
  const int64_t depth = -int64_t{p.z};
  const int64_t fx = kFocalX * p.x, fy = kFocalY * p.y, guard = kGuardScale * depth;
  return static_cast<uint8_t>((depth - camera.near_z < 0 ? kClipNear : 0) |
                              (fx + guard < 0 ? kClipLeft : 0) | (guard - fx < 0 ? kClipRight : 0) |
                              (guard - fy < 0 ? kClipTop : 0) | (fy + guard < 0 ? kClipBottom : 0));
}

// Screen position (sub-pixel) and depth key of a point in front of the near plane. x/z is
// the same number in any position format, so only the sub-pixel bits enter.
inline ScreenVertex project(Vec3Pos p, const Camera& camera) {
  const int64_t depth = -int64_t{p.z};
  assert(depth >= camera.near_z);
  const int sub = camera.subpixel_bits;
  const int64_t per_subpixel = depth << (kFocalBits - sub);
  ScreenVertex s;
  s.x = static_cast<int32_t>((int64_t{kFrameWidth / 2} << sub) + div_round(kFocalX * p.x, per_subpixel));
  s.y = static_cast<int32_t>((int64_t{kFrameHeight / 2} << sub) - div_round(kFocalY * p.y, per_subpixel));
  s.depth = static_cast<int32_t>(int64_t{kDepthNear} * camera.near_z / depth);
  return s;
}

// shade = ambient + 15 max(0, n.l), from n.l in Q24: rounded to a whole shade (flat) or to
// shade_bits of fraction (Gouraud, and flat when dithered), clamped to 15 either way.
int flat_shade(int64_t n_dot_l, int ambient) {
  const int64_t lit = shift_round(kMaxShade * std::max<int64_t>(n_dot_l, 0), 2 * kQ12Bits);
  return static_cast<int>(std::min<int64_t>(ambient + lit, kMaxShade));
}

int32_t gouraud_shade(int64_t n_dot_l, int ambient, int shade_bits) {
  const int64_t lit =
      shift_round(kMaxShade * std::max<int64_t>(n_dot_l, 0), 2 * kQ12Bits - shade_bits);
  return static_cast<int32_t>(
      std::min<int64_t>((int64_t{ambient} << shade_bits) + lit, int64_t{kMaxShade} << shade_bits));
}

// A length of kPosBits in the mesh's pos_bits, rounded to nearest.
int64_t to_pos_bits(int64_t v, int pos_bits) {
  return pos_bits == kPosBits ? v : shift_round(v, kPosBits - pos_bits);
}

// The light vector in object space, unit length: the seed's "move the light source into
// object space", one vector for the whole object.
Vec3Q12 object_light(const Light& light, const Mat3& r, Vec3Pos object_position) {
  Vec3Q12 view = light.direction;
  if (light.kind == LightKind::Point) {
    view = normalize_q12(int64_t{light.position.x} - object_position.x,
                         int64_t{light.position.y} - object_position.y,
                         int64_t{light.position.z} - object_position.z);
  }
  const Vec3Q12 turned = rotate_inverse(r, view);
  return normalize_q12(turned.x.raw(), turned.y.raw(), turned.z.raw());
}

// The light as the shading sees it (Quality::light_mode and normal_mode): in object space,
// where the normals are as loaded, or in view space, where they are turned by R.
struct Lighting {
  Vec3Q12 uniform;           // the one light vector: a sun, or a point light per object
  bool per_polygon = false;  // a point light taken at each polygon's centroid
  bool per_vertex = false;   // a point light taken at each position (Gouraud)
  int64_t point[3] = {};     // the point light in the normals' space, the mesh's pos_bits
};

// LightMode::Auto: whether one vector for the whole object is within half a shade of the
// vector taken at each position (Gouraud) or centroid (flat), proven from the light's
// distance P (relative to the object's centre, in the normals' space) and a radius rho
// of the object. Both are in the mesh's format.
//
// Proof. Let q (|q| <= rho) be a position or centroid relative to the centre, u = P/|P| the
// per-object vector and w = (P - q)/|P - q| the per-position one, theta the angle between
// them: the angle at the light of the triangle centre, light, q. By the sine rule
// sin theta = |q| sin(angle at q) / |P| <= rho/|P| =: s, and theta < 90 degrees since
// (P - q).P >= |P|^2 - rho |P| > 0. The test asks |P| >= 32 rho, so s <= 1/32, and
//   |u - w| = 2 sin(theta/2) = sin theta / cos(theta/2)
//           <= s / sqrt((1 + sqrt(1 - s^2)) / 2) <= 1.000123 s <= 1.000123 / 32.
// max(0, .), the ambient added and the clamp at 15 move no difference up, so the shades
// differ by at most 15 |n| |u - w| <= 15 (1 + 2^-10) 1.000123 / 32 < 0.4693 shade (|n| is
// 4096 within a unit per component, turned by R in the view-space normal modes). Rounding
// adds, at most: the per-object vector's three roundings of 0.87 unit (normalise, turn by
// R^T, normalise: 2.7 / 4096) and the per-position vector's normalisation (0.87 / 4096):
// 15 x 3.6 / 4096 < 0.014 shade; the matrix entries'
// 0.51 / 4096 against an exact rotation, 15 x 3 x 0.51 / 4096 < 0.006 shade; a turned
// normal's rounding (view-space normal modes), 15 x 0.87 / 4096 < 0.0032 shade; the shade's
// fraction, 2^-17. In all < 0.493: within half a shade of the per-position vector, the
// engine's (PerVertex) as well as an exact one. (tests/test_light_skips.cpp checks it on
// random meshes, poses and lights.)
// rho: the mesh's radius, widened by 1/1024 for the rotation of the positions (view-space
// normal modes: positions as turned, within radius (1 + 3.7e-4) + 1), and by 8 units for
// the centroid's rounding (0.87) and the light's rounding into the mesh's format and by
// R^T (1.75, which moves the direction as a position 1.75 (32/31) further out would, by
// the superadditivity of asin). A light inside the object or near it fails the test and is
// taken per position.
static_assert(kAutoLightRatio >= 32, "the proof above needs s <= 1/32");
int64_t auto_radius(const Mesh& mesh) {
  return int64_t{mesh.radius} + mesh.radius / 1024 + 8;
}

// |p|^2 >= (kAutoLightRatio rho)^2: components below 2^32, rho below 2^31, in 128 bits.
bool auto_per_object(const int64_t p[3], const Mesh& mesh) {
  const Int128 d2 = Int128{p[0]} * p[0] + Int128{p[1]} * p[1] + Int128{p[2]} * p[2];
  const Int128 least = Int128{kAutoLightRatio} * auto_radius(mesh);
  return d2 >= least * least;
}

Lighting make_lighting(const Light& light, const Mat3& r, Vec3Pos object_position,
                       const Quality& quality, const Mesh& mesh, bool gouraud) {
  const bool object_space = quality.normal_mode == NormalMode::LightInObjectSpace;
  const int pos_bits = mesh.pos_bits;
  Lighting out;
  if (object_space) {
    out.uniform = object_light(light, r, object_position);
  } else if (light.kind == LightKind::Sun) {
    out.uniform = light.direction;
  } else {
    out.uniform = normalize_q12(int64_t{light.position.x} - object_position.x,
                                int64_t{light.position.y} - object_position.y,
                                int64_t{light.position.z} - object_position.z);
  }
  if (light.kind != LightKind::Point || quality.light_mode == LightMode::PerObject) return out;
  // Relative to the object's origin, in the mesh's format; turned into object space by R^T.
  const int64_t d[3] = {to_pos_bits(int64_t{light.position.x} - object_position.x, pos_bits),
                        to_pos_bits(int64_t{light.position.y} - object_position.y, pos_bits),
                        to_pos_bits(int64_t{light.position.z} - object_position.z, pos_bits)};
  if (object_space) {
    for (int c = 0; c < 3; ++c)
      out.point[c] = shift_round(r.m[0][c].raw() * d[0] + r.m[1][c].raw() * d[1] +
                                     r.m[2][c].raw() * d[2], kQ12Bits);
  } else {
    out.point[0] = d[0] - to_pos_bits(-int64_t{object_position.x}, pos_bits);
    out.point[1] = d[1] - to_pos_bits(-int64_t{object_position.y}, pos_bits);
    out.point[2] = d[2] - to_pos_bits(-int64_t{object_position.z}, pos_bits);
  }
  // Auto: the light relative to the centre as the per-position vectors see it (in object
  // space the positions are the mesh's own about 0; in view space they are turned about
  // the origin, from which the light is d).
  if (quality.light_mode == LightMode::Auto && auto_per_object(object_space ? out.point : d, mesh))
    return out;
  const bool vertex_mode = quality.light_mode != LightMode::PerPolygon;  // PerVertex, Auto
  out.per_vertex = gouraud && vertex_mode;
  out.per_polygon = !out.per_vertex;
  return out;
}

// The unit vector from p (the normals' space, the mesh's pos_bits) towards the point light;
// the per-object vector should p be the light itself.
Vec3Q12 light_from(const Lighting& lighting, int64_t x, int64_t y, int64_t z) {
  const int64_t dx = lighting.point[0] - x, dy = lighting.point[1] - y, dz = lighting.point[2] - z;
  if (dx == 0 && dy == 0 && dz == 0) return lighting.uniform;
  return normalize_q12(dx, dy, dz);
}

// The Gouraud shade of position i (shade_bits of fraction): the light per object or per
// position, at positions[i] (the normals' space, the mesh's pos_bits).
int32_t shade_position(const Mesh& mesh, const DrawParams& params, const Mat3& r,
                       const Lighting& lighting, const Vec3Pos* positions, size_t i) {
  const Vec3Pos p = positions[i];
  const Vec3Q12 l = lighting.per_vertex ? light_from(lighting, p.x, p.y, p.z) : lighting.uniform;
  const Vec3Q12 n = lighting_normal(r, mesh.vertex_normals[i], params.quality.normal_mode);
  return gouraud_shade(dot_q24(n, l), params.ambient, params.quality.shade_bits);
}

// The Gouraud shade of every position into out[] (shade_position).
void shade_positions(const Mesh& mesh, const DrawParams& params, const Mat3& r,
                     const Lighting& lighting, const Vec3Pos* positions, int32_t* out) {
  const Quality& quality = params.quality;
  const size_t count = mesh.positions.size();
  if (quality.normal_mode == NormalMode::LightInObjectSpace && !lighting.per_vertex) {
    for (size_t i = 0; i < count; ++i)
      out[i] = gouraud_shade(dot_q24(mesh.vertex_normals[i], lighting.uniform), params.ambient,
                             quality.shade_bits);
    return;
  }
  for (size_t i = 0; i < count; ++i) out[i] = shade_position(mesh, params, r, lighting, positions, i);
}

// Everything shade_positions reads, for the light carried into object space (the normals
// and positions then do not move with the object): the mesh, the light vector (and the
// point light's position when taken per position), the ambient and the shade bits.
ShadeCache::Key shade_key(const Mesh& mesh, const DrawParams& params, const Lighting& lighting) {
  ShadeCache::Key key;
  key.mesh = &mesh;
  key.positions = mesh.positions.data();
  key.normals = mesh.vertex_normals.data();
  key.count = mesh.positions.size();
  key.light = lighting.uniform;
  key.per_vertex = lighting.per_vertex;
  if (lighting.per_vertex)
    for (int c = 0; c < 3; ++c) key.point[c] = lighting.point[c];
  key.ambient = params.ambient;
  key.shade_bits = params.quality.shade_bits;
  return key;
}

// The Gouraud shades of the positions: in work.vertex_shade, or, with a cache and the
// light in object space, kept in the cache and recomputed only when its key changes
// (reused tells which). With a light per position (a square root each) they are computed
// lazily, position by position as drawn polygons ask for them (known[i] != 0 once shade i
// is there), so that the positions only culled faces use are never lit; else all at once
// (known is null).
struct VertexShades {
  int32_t* shade = nullptr;
  uint8_t* known = nullptr;
};

VertexShades vertex_shades(const Mesh& mesh, const DrawParams& params, const Mat3& r,
                           const Lighting& lighting, const Vec3Pos* positions, Workspace& work,
                           ShadeCache* cache, bool& reused) {
  reused = false;
  const size_t count = mesh.positions.size();
  const bool lazy = lighting.per_vertex;
  std::vector<int32_t>* shades = &work.vertex_shade;
  std::vector<uint8_t>* known = &work.vertex_shade_known;
  bool fresh = true;
  if (cache != nullptr && params.quality.normal_mode == NormalMode::LightInObjectSpace) {
    const ShadeCache::Key key = shade_key(mesh, params, lighting);
    reused = cache->key == key;
    fresh = !reused;
    cache->key = key;
    shades = &cache->shades;
    known = &cache->known;
  }
  if (fresh) {
    shades->resize(count);
    if (lazy) known->assign(count, 0);
    else shade_positions(mesh, params, r, lighting, positions, shades->data());
  }
  return {shades->data(), lazy ? known->data() : nullptr};
}

struct ClipVertex {
  Vec3Pos p;
  int32_t shade = 0;
};

// a + (b - a) * num / den, rounded to nearest, in 128 bits.
int32_t lerp(int32_t a, int32_t b, Int128 num, Int128 den) {
  Int128 scaled = Int128{b - int64_t{a}} * num;
  Int128 q = scaled / den, r = scaled % den;
  if (r < 0) { --q; r += den; }      // floor
  if (2 * r >= den) ++q;             // then round half up
  return static_cast<int32_t>(a + q);
}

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

}  // namespace

void check_draw_params(const Mesh& mesh, const DrawParams& params) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("DrawParams: " + what); };
  if (params.ambient < 0 || params.ambient > kMaxShade)
    fail("ambient " + std::to_string(params.ambient) + " is outside 0..15");
  if (params.ramp < 0 || params.ramp >= kRamps)
    fail("ramp " + std::to_string(params.ramp) + " is outside 0..15");
  const Light& light = params.light;
  if (light.kind == LightKind::Sun) {
    // |d|^2 within (4096 (1 +- 1/64))^2: a zero or tiny direction would be divided by, and
    // the view-space normal modes dot with it as it is.
    const Vec3Q12 d = light.direction;
    const int64_t length2 = dot_q24(d, d);
    constexpr int64_t kLow = (kQ12One - kQ12One / 64) * (kQ12One - kQ12One / 64);
    constexpr int64_t kHigh = (kQ12One + kQ12One / 64) * (kQ12One + kQ12One / 64);
    if (length2 < kLow || length2 > kHigh)
      fail("the sun's direction must be a unit vector (Q12, length 4096)");
  } else if (light.position == object_position(params)) {
    fail("the point light sits at the object's centre");
  }
  if (params.shading == Shading::Gouraud && mesh.vertex_normals.size() != mesh.positions.size())
    fail("a mesh drawn Gouraud needs one vertex normal per position "
         "(PrepareOptions::vertex_normals)");
  const Quality& q = params.quality;
  if (q.subpixel_bits < kMinSubpixelBits || q.subpixel_bits > kMaxSubpixelBits ||
      q.shade_bits < kMinShadeBits || q.shade_bits > kMaxShadeBits ||
      q.sine_bits < kMinSineBits || q.sine_bits > kSineTableBits)
    fail("a Quality field is outside its range (quality.hpp)");
  if (mesh.pos_bits < kMinPosBits || mesh.pos_bits > kMaxPosBits)
    fail("Mesh::pos_bits " + std::to_string(mesh.pos_bits) + " is outside 8..16");
  if (!scene_in_range(mesh, params))
    fail("the object lies beyond the scene's range (scene_in_range: radius + |position| <= 16384)");
}

void check_mesh(const Mesh& mesh) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("Mesh: " + what); };
  if (mesh.radius < 0) fail("negative radius");
  if (!mesh.vertex_normals.empty() && mesh.vertex_normals.size() != mesh.positions.size())
    fail("vertex_normals must be empty or one per position");
  for (size_t k = 0; k < mesh.polygons.size(); ++k) {
    const Polygon& polygon = mesh.polygons[k];
    auto name = [k] { return "polygon " + std::to_string(k); };  // built only to fail
    if (polygon.count < 3 || polygon.count > kMaxPolygonCorners)
      fail(name() + " has " + std::to_string(polygon.count) + " corners (3..64)");
    if (polygon.first > mesh.corners.size() || polygon.count > mesh.corners.size() - polygon.first)
      fail(name() + "'s corners run past Mesh::corners");
    for (uint32_t c = polygon.first; c < polygon.first + polygon.count; ++c)
      if (mesh.corners[c] >= mesh.positions.size()) fail(name() + " names a missing position");
    if (polygon.ramp >= kRamps && polygon.ramp != kObjectRamp)
      fail(name() + "'s ramp " + std::to_string(polygon.ramp) + " is outside 0..15");
  }
}

namespace {

// check_mesh as a bool, for assert.
[[maybe_unused]] bool mesh_is_valid(const Mesh& mesh) {
  try {
    check_mesh(mesh);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

}  // namespace

Vec3Pos object_position(const DrawParams& params) {
  return params.position ? *params.position : Vec3Pos{0, 0, -params.distance};
}

bool scene_in_range(const Mesh& mesh, const DrawParams& params) {
  if (mesh.radius < 0) return false;
  if (!params.position) {
    const int64_t distance = params.distance < 0 ? -int64_t{params.distance} : params.distance;
    return mesh.radius + distance <= kMaxCoord;
  }
  const Vec3Pos p = *params.position;
  for (const int64_t c : {int64_t{p.x}, int64_t{p.y}, int64_t{p.z}})
    if (mesh.radius + (c < 0 ? -c : c) > kMaxCoord) return false;
  return true;
}

int32_t near_plane_z(int pos_bits) {
  return static_cast<int32_t>(shift_round(kNearZFine, kNearZFineBits - pos_bits));
}

Vec3Q12 lighting_normal(const Mat3& r, Vec3Q12 n, NormalMode mode) {
  if (mode == NormalMode::LightInObjectSpace) return n;
  const Vec3Q12 turned = rotate(r, n);
  if (mode == NormalMode::RotateNormals) return turned;
  return normalize_q12(turned.x.raw(), turned.y.raw(), turned.z.raw());
}

bool uses_depth_test(const Mesh& mesh, const DrawParams& params) {
  switch (params.depth_test) {
    case DepthTest::On: return true;
    case DepthTest::Off: return false;
    default: return !mesh.closed_convex;
  }
}

namespace {

// The object's centre in the mesh's format, rounded symmetrically about the camera.
Vec3Pos mesh_origin(const Mesh& mesh, const DrawParams& params) {
  const Vec3Pos position = object_position(params);  // kPosBits
  auto origin_of = [&](int32_t c) { return static_cast<int32_t>(-to_pos_bits(-int64_t{c}, mesh.pos_bits)); };
  return {origin_of(position.x), origin_of(position.y), origin_of(position.z)};
}

// Whether the ball (centre c, radius r) lies wholly on the positive side of the plane
// a x + b y + c z > 0 through the camera: d(c) > 0 and d(c)^2 > r^2 |n|^2. d is below 2^62
// and |n|^2 below 2^63 (a, b, c below 2^31), r below 2^32: every square fits 128 bits.
bool ball_beyond(int64_t a, int64_t b, int64_t c, Vec3Pos centre, int64_t r) {
  const Int128 d = Int128{a} * centre.x + Int128{b} * centre.y + Int128{c} * centre.z;
  if (d <= 0) return false;
  const Int128 n2 = Int128{a} * a + Int128{b} * b + Int128{c} * c;
  return d * d > Int128{r} * r * n2;
}

DrawStats draw_mesh_checked(const Mesh& mesh, const DrawParams& params, Frame& frame,
                            DepthBuffer& depth, Workspace& work, bool all_inside,
                            ShadeCache* cache);

}  // namespace

Bounds object_bounds(const Mesh& mesh, const DrawParams& params) {
  check_draw_params(mesh, params);
  const Vec3Pos c = mesh_origin(mesh, params);
  // Every drawn corner lies within r of the centre: a rotated position within radius
  // (1 + 3.7e-4) + 1 (the matrix entries within 0.51/4096 of exact, then rounding), a clip
  // crossing on an edge between two of them within rounding (+1).
  const int64_t r = int64_t{mesh.radius} + mesh.radius / 1024 + 4;
  const int64_t depth = -int64_t{c.z};
  const int64_t near_z = near_plane_z(mesh.pos_bits);
  if (depth + r < near_z) return Bounds::Outside;  // wholly behind the near plane
  // Beyond a screen edge by a pixel: x_s < -1, x_s > 321, y_s < -1, y_s > 201. These planes
  // pass through the camera; depth = -z.
  constexpr int64_t kEdgeX = int64_t{kFrameWidth / 2 + 1} << kFocalBits;
  constexpr int64_t kEdgeY = int64_t{kFrameHeight / 2 + 1} << kFocalBits;
  if (ball_beyond(-kFocalX, 0, kEdgeX, c, r) || ball_beyond(kFocalX, 0, kEdgeX, c, r) ||
      ball_beyond(0, kFocalY, kEdgeY, c, r) || ball_beyond(0, -kFocalY, kEdgeY, c, r))
    return Bounds::Outside;
  // Inside the near plane and the guard band's four planes (plane_distance >= 0).
  if (depth - r >= near_z && ball_beyond(kFocalX, 0, -kGuardScale, c, r) &&
      ball_beyond(-kFocalX, 0, -kGuardScale, c, r) && ball_beyond(0, -kFocalY, -kGuardScale, c, r) &&
      ball_beyond(0, kFocalY, -kGuardScale, c, r))
    return Bounds::Inside;
  return Bounds::Crossing;
}

bool light_per_object(const Mesh& mesh, const DrawParams& params) {
  check_draw_params(mesh, params);
  const Quality& q = params.quality;
  const Mat3 r = rotation(params.pitch, params.yaw, params.roll, q.sine_bits);
  const Lighting lighting = make_lighting(params.light, r, object_position(params), q, mesh,
                                          params.shading == Shading::Gouraud);
  return !lighting.per_vertex && !lighting.per_polygon;
}

int64_t auto_light_distance(const Mesh& mesh) { return kAutoLightRatio * auto_radius(mesh); }

std::vector<int32_t> gouraud_vertex_shades(const Mesh& mesh, const DrawParams& params) {
  DrawParams gouraud = params;
  gouraud.shading = Shading::Gouraud;
  check_draw_params(mesh, gouraud);
  const Mat3 r = rotation(params.pitch, params.yaw, params.roll, params.quality.sine_bits);
  const Lighting lighting = make_lighting(params.light, r, object_position(params), params.quality,
                                          mesh, true);
  if (lighting.per_polygon) return {};  // shaded per corner: no shade per position
  std::vector<Vec3Pos> positions = mesh.positions;
  if (params.quality.normal_mode != NormalMode::LightInObjectSpace) {
    const Vec3Pos origin = mesh_origin(mesh, params);
    for (Vec3Pos& p : positions) {
      p = rotate(r, p);
      p.x += origin.x;
      p.y += origin.y;
      p.z += origin.z;
    }
  }
  std::vector<int32_t> out(positions.size());
  shade_positions(mesh, params, r, lighting, positions.data(), out.data());
  return out;
}

DrawStats draw_mesh(const Mesh& mesh, const DrawParams& params, Frame& frame,
                    DepthBuffer& depth, Workspace& work) {
  assert(mesh_is_valid(mesh));
  // check_draw_params: in object_bounds.
  // An object whose bounding sphere is inside every clip plane needs no clip test (the
  // standard torus, most objects); the frame and the stats are the same either way.
  const bool inside = object_bounds(mesh, params) == Bounds::Inside;
  return draw_mesh_checked(mesh, params, frame, depth, work, inside, nullptr);
}

namespace {

// draw_mesh; with all_inside (object_bounds is Inside) the per-position clip tests are
// skipped, since every one would find the position inside; with a cache, the Gouraud shades
// are kept there and reused while their key holds (SceneSkips::relight).
DrawStats draw_mesh_checked(const Mesh& mesh, const DrawParams& params, Frame& frame,
                            DepthBuffer& depth, Workspace& work, bool all_inside,
                            ShadeCache* cache) {
  assert(params.ambient >= 0 && params.ambient <= kMaxShade);
  assert(params.ramp >= 0 && params.ramp < kRamps);
  const bool gouraud = params.shading == Shading::Gouraud;
  assert(!gouraud || mesh.vertex_normals.size() == mesh.positions.size());
  assert(scene_in_range(mesh, params));
  const Quality& quality = params.quality;
  assert(quality.sine_bits >= kMinSineBits && quality.sine_bits <= kSineTableBits);
  assert(mesh.pos_bits >= kMinPosBits && mesh.pos_bits <= kMaxPosBits);
  const Camera camera{near_plane_z(mesh.pos_bits), quality.subpixel_bits};

  const Mat3 r = rotation(params.pitch, params.yaw, params.roll, quality.sine_bits);
  const Vec3Pos position = object_position(params);  // kPosBits
  const Vec3Pos origin = mesh_origin(mesh, params);
  const Lighting lighting = make_lighting(params.light, r, position, quality, mesh, gouraud);
  const bool object_space = quality.normal_mode == NormalMode::LightInObjectSpace;

  const size_t count = mesh.positions.size();
  work.view.resize(count);
  work.screen.resize(count);
  work.outside.resize(count);
  for (size_t i = 0; i < count; ++i) {
    Vec3Pos v = rotate(r, mesh.positions[i]);
    v.x += origin.x;
    v.y += origin.y;
    v.z += origin.z;
    work.view[i] = v;
    work.outside[i] = all_inside ? 0 : outside_planes(v, camera);
    assert(!all_inside || outside_planes(v, camera) == 0);
    // Only positions inside the guard band are projected: beyond it x_s would not fit
    // int32 near the camera, and those positions reach the fill through the clips only.
    if (work.outside[i] == 0) work.screen[i] = project(v, camera);
  }
  // Where a point light is taken, in the normals' space.
  auto position_of = [&](uint32_t i) { return object_space ? mesh.positions[i] : work.view[i]; };
  auto centroid_light = [&](const uint32_t* index, int n) {
    int64_t sum[3] = {0, 0, 0};
    for (int k = 0; k < n; ++k) {
      const Vec3Pos p = position_of(index[k]);
      sum[0] += p.x;
      sum[1] += p.y;
      sum[2] += p.z;
    }
    return light_from(lighting, div_round(sum[0], n), div_round(sum[1], n), div_round(sum[2], n));
  };
  // Gouraud shades per position, unless the light is taken per polygon (then per corner).
  const bool shade_per_corner = gouraud && lighting.per_polygon;
  const Vec3Pos* light_positions = object_space ? mesh.positions.data() : work.view.data();
  VertexShades shades;
  bool reused = false;
  if (gouraud && !shade_per_corner)
    shades = vertex_shades(mesh, params, r, lighting, light_positions, work, cache, reused);
  auto vertex_shade = [&](uint32_t i) {
    if (shades.known != nullptr && !shades.known[i]) {
      shades.shade[i] = shade_position(mesh, params, r, lighting, light_positions, i);
      shades.known[i] = 1;
    }
    return shades.shade[i];
  };
  std::array<int32_t, kMaxPolygonCorners> shade_of{};
  auto corner_shades = [&](const uint32_t* index, int n) {
    if (!shade_per_corner) {
      for (int k = 0; k < n; ++k) shade_of[k] = vertex_shade(index[k]);
      return;
    }
    const Vec3Q12 l = centroid_light(index, n);
    for (int k = 0; k < n; ++k) {
      const Vec3Q12 normal = lighting_normal(r, mesh.vertex_normals[index[k]], quality.normal_mode);
      shade_of[k] = gouraud_shade(dot_q24(normal, l), params.ambient, quality.shade_bits);
    }
  };

  DepthBuffer* depth_buffer = uses_depth_test(mesh, params) ? &depth : nullptr;
  FillStyle style;
  style.shading = params.shading;
  const uint8_t object_base = palette_index(params.ramp, 0);
  style.subpixel_bits = quality.subpixel_bits;
  style.shade_bits = quality.shade_bits;
  style.dither = quality.dither;
  style.gouraud_rule = quality.gouraud_rule;

  DrawStats stats;
  std::array<ScreenVertex, kMaxFillCorners> corners;
  std::array<ClipVertex, kMaxFillCorners> clip_a, clip_b;
  for (const Polygon& polygon : mesh.polygons) {
    const uint32_t* index = mesh.corners.data() + polygon.first;
    const int n_in = static_cast<int>(polygon.count);
    uint8_t any_out = 0, all_out = all_inside ? 0 : 0xff;
    if (!all_inside) {
      for (int k = 0; k < n_in; ++k) {
        any_out |= work.outside[index[k]];
        all_out &= work.outside[index[k]];
      }
    }
    if (all_out != 0) {  // wholly outside one plane
      ++stats.clipped_away;
      continue;
    }
    int n = n_in;
    if (any_out == 0) {
      if (signed_area2(work.screen.data(), index, n) <= 0) {
        ++stats.culled;
        continue;
      }
      for (int k = 0; k < n; ++k) corners[k] = work.screen[index[k]];
      if (shade_per_corner) {
        corner_shades(index, n);
        for (int k = 0; k < n; ++k) corners[k].shade = shade_of[k];
      } else if (gouraud) {
        for (int k = 0; k < n; ++k) corners[k].shade = vertex_shade(index[k]);
      }
    } else {
      if (gouraud) corner_shades(index, n);
      for (int k = 0; k < n; ++k) clip_a[k] = {work.view[index[k]], gouraud ? shade_of[k] : 0};
      ClipVertex* in = clip_a.data();
      ClipVertex* out = clip_b.data();
      for (int i = 0; i < kClipPlanes && n >= 3; ++i) {
        if (!(any_out & (1 << i))) continue;
        n = clip_against(1 << i, in, n, out, camera);
        std::swap(in, out);
      }
      if (n < 3) {
        ++stats.clipped_away;
        continue;
      }
      for (int k = 0; k < n; ++k) {
        corners[k] = project(in[k].p, camera);
        corners[k].shade = in[k].shade;
      }
      if (signed_area2(corners.data(), n) <= 0) {
        ++stats.culled;
        continue;
      }
    }
    if (!gouraud) {
      const Vec3Q12 l = lighting.per_polygon || lighting.per_vertex ? centroid_light(index, n_in)
                                                                    : lighting.uniform;
      const int64_t n_dot_l = dot_q24(lighting_normal(r, polygon.normal, quality.normal_mode), l);
      style.flat_shade = static_cast<uint8_t>(flat_shade(n_dot_l, params.ambient));
      if (quality.dither) style.flat_value = gouraud_shade(n_dot_l, params.ambient, quality.shade_bits);
    }
    assert(polygon.ramp == kObjectRamp || polygon.ramp < kRamps);
    style.base = polygon.ramp == kObjectRamp ? object_base : palette_index(polygon.ramp, 0);
    if (fill_convex(corners.data(), n, style, frame, depth_buffer)) stats.covered = true;
    ++stats.drawn;
  }
  stats.shades_reused = reused ? 1 : 0;
  return stats;
}

}  // namespace

DrawStats render_frame(const Mesh& mesh, const DrawParams& params, uint8_t background,
                       Frame& frame, DepthBuffer& depth, Workspace& work) {
  frame.clear(background);
  if (uses_depth_test(mesh, params)) depth.clear();
  return draw_mesh(mesh, params, frame, depth, work);
}

bool scene_uses_depth_test(const Mesh& mesh, const DrawParams& params, size_t objects) {
  if (params.depth_test == DepthTest::Auto && objects > 1) return true;
  return uses_depth_test(mesh, params);
}

namespace {

// render_scene's drawing, over whatever the frame holds (the depth buffer cleared first
// when any object uses it).
DrawStats draw_scene(std::span<const SceneItem> items, Frame& frame, DepthBuffer& depth,
                     Workspace& work, const SceneSkips& skips) {
  bool any_depth = false;
  for (const SceneItem& item : items)
    any_depth = any_depth || scene_uses_depth_test(*item.mesh, item.params, items.size());
  if (any_depth) depth.clear();
  if (skips.relight && work.shade_cache.size() < items.size()) work.shade_cache.resize(items.size());
  DrawStats total;
  for (size_t k = 0; k < items.size(); ++k) {
    const SceneItem& item = items[k];
    DrawParams params = item.params;
    params.depth_test = scene_uses_depth_test(*item.mesh, params, items.size()) ? DepthTest::On
                                                                                 : DepthTest::Off;
    const Bounds bounds = skips.bounds ? object_bounds(*item.mesh, params) : Bounds::Crossing;
    if (bounds == Bounds::Outside) continue;
    ShadeCache* cache = skips.relight ? &work.shade_cache[k] : nullptr;
    const DrawStats s = draw_mesh_checked(*item.mesh, params, frame, depth, work,
                                          bounds == Bounds::Inside, cache);
    total.drawn += s.drawn;
    total.culled += s.culled;
    total.clipped_away += s.clipped_away;
    total.shades_reused += s.shades_reused;
    total.covered = total.covered || s.covered;
  }
  return total;
}

}  // namespace

DrawStats render_scene(std::span<const SceneItem> items, uint8_t background, Frame& frame,
                       DepthBuffer& depth, Workspace& work, const SceneSkips& skips) {
  for (const SceneItem& item : items) {
    if (item.mesh == nullptr) throw std::invalid_argument("SceneItem: no mesh");
    assert(mesh_is_valid(*item.mesh));
    check_draw_params(*item.mesh, item.params);
  }
  const bool skip_clear = skips.background && work.last_frame_covered;
  if (!skip_clear) frame.clear(background);
  DrawStats stats = draw_scene(items, frame, depth, work, skips);
  if (skip_clear && !stats.covered) {  // the guess was wrong: draw the frame again, cleared
    frame.clear(background);
    const int reused = stats.shades_reused;  // (the second draw reuses the first's shades)
    stats = draw_scene(items, frame, depth, work, skips);
    stats.shades_reused = reused;
    stats.redrawn = true;
  }
  stats.clear_skipped = skip_clear && !stats.redrawn;
  work.last_frame_covered = stats.covered;
  return stats;
}

}  // namespace mode13
