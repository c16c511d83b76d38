// The lighting stage. In: the light (view space), R, the object's position, the Quality and
// the mesh's normals. Out: a Lighting for the frame (one light vector, or a point light to be
// taken per position or polygon centroid) and the shades, shade = ambient + 15 max(0, n.l)
// rounded to nearest and clamped to 15: flat per polygon (a whole shade), Gouraud per
// position (Quality::shade_bits of fraction), cached across frames where nothing they read
// has changed. Guarantees: LightMode::Auto's one vector per object is within half a shade of
// the per-position one (the proof below).
#include <array>
#include <vector>

#include "kernels/kernels.hpp"
#include "mode13/int128.hpp"  // Int128: __int128, or two words where there is none (i686)
#include "stages.hpp"

namespace mode13 {
namespace {

// R^T d, rounded: a vector of view space (the mesh's pos_bits) turned into object space.
void to_object_space(const Mat3& r, const int64_t d[3], int64_t out[3]) {
  for (int c = 0; c < 3; ++c)
    out[c] = shift_round(column_times(r, c, d[0], d[1], d[2]), kQ12Bits);
}

using detail::Lighting;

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

// out[i] = shade(i) where used[i] != 0 and out[i] is kShadeUnknown.
template <class Shade>
void light_used(const uint8_t* used, size_t count, int32_t* out, const Shade& shade) {
  for (size_t i = 0; i < count; ++i)
    if (used[i] != 0 && out[i] == detail::kShadeUnknown) out[i] = shade(i);
}

// The Gouraud shade of every position into out[] (PositionShader), or, with `used`, of every
// position marked used whose out[] is still kShadeUnknown; positions are read only for a
// light per position, and may be null otherwise.
void shade_positions(const Mesh& mesh, const DrawParams& params, const Mat3& r,
                     const Lighting& lighting, const Vec3Pos* positions, const uint8_t* used,
                     int32_t* out) {
  const Quality& quality = params.quality;
  const size_t count = mesh.positions.size();
  const kernels::Kernels& k = kernels::kernels();
  if (!lighting.per_vertex) {  // one light vector: the normals alone, no position read
    const detail::ShadeRule gouraud = detail::shade_rule(params.ambient, quality.shade_bits);
    const Vec3Q12* normals = mesh.vertex_normals.data();
    if (quality.normal_mode == NormalMode::LightInObjectSpace) {
      k.shade_normals(normals, count, lighting.uniform, gouraud, out);
    } else {
      // Copies of our own, which the stores to out[] cannot alias.
      const Vec3Q12 l = lighting.uniform;
      const Mat3 turn = r;
      const NormalMode mode = quality.normal_mode;
      for (size_t i = 0; i < count; ++i)
        out[i] = detail::gouraud_shade(gouraud, dot_q24(detail::turn_normal(turn, normals[i], mode), l));
    }
    return;
  }
  const detail::PositionShader shade(mesh, params, r, lighting, positions);
  if (shade.lit_in_object_space() && k.shade_points != nullptr) {
    k.shade_points({positions, mesh.vertex_normals.data(), count, &shade, used, out});
  } else if (used == nullptr) {
    for (size_t i = 0; i < count; ++i) out[i] = shade(i);
  } else if (shade.lit_in_object_space()) {  // (inline: the common case)
    light_used(used, count, out, [&](size_t i) { return shade.object_space_shade(i); });
  } else {
    light_used(used, count, out, shade);
  }
}

// Everything shade_positions reads, for the light carried into object space (the normals
// and positions then do not move with the object): the mesh, the light vector (and the
// point light's position when taken per position), the ambient and the shade bits.
ShadeCache::Key shade_key(const Mesh& mesh, const DrawParams& params, const Lighting& lighting,
                          bool lazy) {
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
  key.lazy = lazy;  // (shades lit where marked are not all there for a frame that reads them all)
  return key;
}

}  // namespace

Vec3Q12 lighting_normal(const Mat3& r, Vec3Q12 n, NormalMode mode) {
  return detail::turn_normal(r, n, mode);
}

bool light_per_object(const Mesh& mesh, const DrawParams& params) {
  check_draw_params(mesh, params);
  const Quality& q = params.quality;
  const Mat3 r = rotation(params.pitch, params.yaw, params.roll, q.sine_bits);
  const Lighting lighting = detail::make_lighting(params.light, r, object_position(params), q,
                                                  mesh, params.shading == Shading::Gouraud);
  return !lighting.per_vertex && !lighting.per_polygon;
}

int64_t auto_light_distance(const Mesh& mesh) { return kAutoLightRatio * auto_radius(mesh); }

std::vector<int32_t> gouraud_vertex_shades(const Mesh& mesh, const DrawParams& params) {
  DrawParams gouraud = params;
  gouraud.shading = Shading::Gouraud;
  check_draw_params(mesh, gouraud);
  const Mat3 r = rotation(params.pitch, params.yaw, params.roll, params.quality.sine_bits);
  const Lighting lighting = detail::make_lighting(params.light, r, object_position(params),
                                                  params.quality, mesh, true);
  if (lighting.per_polygon) return {};  // shaded per corner: no shade per position
  std::vector<Vec3Pos> positions = mesh.positions;
  if (params.quality.normal_mode != NormalMode::LightInObjectSpace) {
    const Vec3Pos origin = detail::mesh_origin(mesh, params);
    for (Vec3Pos& p : positions) {
      p = rotate(r, p);
      p.x += origin.x;
      p.y += origin.y;
      p.z += origin.z;
    }
  }
  std::vector<int32_t> out(positions.size());
  shade_positions(mesh, params, r, lighting, positions.data(), nullptr, out.data());
  return out;
}

namespace detail {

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
    to_object_space(r, d, out.point);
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

int32_t PositionShader::operator()(size_t i) const {
  if (lit_in_object_space()) return object_space_shade(i);
  Vec3Q12 l = lighting.uniform;
  if (lighting.per_vertex) {
    const Vec3Pos p = positions[i];
    l = light_from(lighting, p.x, p.y, p.z);
  }
  return gouraud_shade(gouraud, dot_q24(turn_normal(r, normals[i], mode), l));
}

// All at once in AVX-512 lanes (eight positions in about the time of one alone) the whole
// heavy torus costs less than the cull stage's marks: A/B time 1.02 against main's lights
// guessed from the eye and patched, where the marks cost 1.08 (docs/performance.md).
bool lights_every_position(const Lighting& lighting, const Quality& quality, bool all_inside) {
  return lighting.per_vertex && all_inside && quality.normal_mode == NormalMode::LightInObjectSpace &&
         kernels::kernels().shade_points != nullptr;
}

int32_t* vertex_shades(const Mesh& mesh, const DrawParams& params, const Mat3& r,
                       const Lighting& lighting, const uint8_t* used, Workspace& work,
                       ShadeCache* cache, bool& reused) {
  reused = false;
  const bool object_space = params.quality.normal_mode == NormalMode::LightInObjectSpace;
  std::vector<int32_t>* shades = &work.vertex_shade;
  bool fresh = true;
  if (cache != nullptr && object_space) {
    const ShadeCache::Key key = shade_key(mesh, params, lighting, used != nullptr);
    reused = cache->key == key;
    fresh = !reused;
    cache->key = key;
    shades = &cache->shades;
  }
  const size_t count = mesh.positions.size();
  if (fresh) {
    if (used != nullptr) shades->assign(count, kShadeUnknown);
    else shades->resize(count);
  }
  // A light per position lights what this frame uses and no frame before it did; one
  // vector lights every position, unless the cache has them.
  if (fresh || used != nullptr) {
    const Vec3Pos* positions = object_space ? mesh.positions.data() : work.view.data();
    shade_positions(mesh, params, r, lighting, positions, used, shades->data());
  }
  return shades->data();
}

}  // namespace detail
}  // namespace mode13
