// One object's polygons through the stages (stages.hpp), in this order: the light made
// (light.cpp), the shades taken at every position (light.cpp) unless only front faces'
// positions are to be lit, the positions transformed and projected (transform.cpp), then,
// for those, the back faces culled and their positions marked (cull.cpp) and the marked
// ones lit (light.cpp); then the polygon loop: each polygon wholly outside a plane dropped,
// one with a corner outside clipped (clip.cpp), back faces culled, and each visible polygon
// handed to the fill (raster/fill.cpp) with its ramp and shades.
// In: a Mesh and DrawParams that pass check_draw_params. Out: the frame (and depth buffer)
// drawn over, and DrawStats.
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
#include <algorithm>
#include <array>
#include <cassert>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "raster/planes.hpp"
#include "stages.hpp"

namespace mode13 {

static_assert(Quality{}.subpixel_bits == kSubpixelBits && Quality{}.shade_bits == kShadeBits &&
              Quality{}.sine_bits == kSineTableBits);
static_assert(kMaxSubpixelBits <= kFocalBits && kMaxPosBits <= kPosBits);

void check_draw_params(const Mesh& mesh, const DrawParams& params) {
  require_checked_mesh(mesh);
  auto fail = [](const std::string& what) { throw std::invalid_argument("DrawParams: " + what); };
  auto in_range = [&fail](const char* field, int value, int low, int high) {
    if (value < low || value > high)
      fail(std::string(field) + " " + std::to_string(value) + " is outside " + std::to_string(low) +
           ".." + std::to_string(high));
  };
  in_range("shading", static_cast<int>(params.shading), 0, static_cast<int>(Shading::Gouraud));
  in_range("depth_test", static_cast<int>(params.depth_test), 0, static_cast<int>(DepthTest::Off));
  in_range("light.kind", static_cast<int>(params.light.kind), 0, static_cast<int>(LightKind::Sun));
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
  in_range("Quality::subpixel_bits", q.subpixel_bits, kMinSubpixelBits, kMaxSubpixelBits);
  in_range("Quality::shade_bits", q.shade_bits, kMinShadeBits, kMaxShadeBits);
  in_range("Quality::sine_bits", q.sine_bits, kMinSineBits, kSineTableBits);
  in_range("Quality::light_mode", static_cast<int>(q.light_mode), 0, static_cast<int>(LightMode::Auto));
  in_range("Quality::normal_mode", static_cast<int>(q.normal_mode), 0,
           static_cast<int>(NormalMode::RotateAndRenormalize));
  in_range("Quality::gouraud_rule", static_cast<int>(q.gouraud_rule), 0,
           static_cast<int>(GouraudRule::EdgeAndSpan));
  if (mesh.pos_bits < kMinPosBits || mesh.pos_bits > kMaxPosBits)
    fail("Mesh::pos_bits " + std::to_string(mesh.pos_bits) + " is outside 8..16");
  if (!scene_in_range(mesh, params))
    fail("the object lies beyond the scene's range (scene_in_range: radius + |position| <= 16384)");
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

bool uses_depth_test(const Mesh& mesh, const DrawParams& params) {
  switch (params.depth_test) {
    case DepthTest::On: return true;
    case DepthTest::Off: return false;
    default: return !mesh.closed_convex;
  }
}

DrawStats draw_mesh(const Mesh& mesh, const DrawParams& params, Frame& frame,
                    DepthBuffer& depth, Workspace& work) {
  work.thread.claim("draw_mesh");
  // check_draw_params: in object_bounds.
  // An object whose bounding sphere is inside every clip plane needs no clip test (the
  // standard torus, most objects); the frame and the stats are the same either way.
  const bool inside = object_bounds(mesh, params) == Bounds::Inside;
  return detail::draw_mesh_checked(mesh, params, frame, depth, work, inside, nullptr);
}

namespace detail {
namespace {

// Whether the polygon at index is a front face (front_face), and then its corners copied
// into corners[0..n): a quad's corners each one vector load, for the cull and the copy both.
[[gnu::always_inline]] inline bool copy_front_face(const ScreenVertex* screen, const uint32_t* index, int n,
                                                   ScreenVertex* corners) {
  using raster::Corner;
  if (n == 4) {
    Corner a, b, c, d;
    raster::load_corner(screen[index[0]], a), raster::load_corner(screen[index[1]], b);
    raster::load_corner(screen[index[2]], c), raster::load_corner(screen[index[3]], d);
    if (!raster::quad_is_front(a, b, c, d)) return false;
    raster::store_corner(corners[0], a);
    raster::store_corner(corners[1], b);
    raster::store_corner(corners[2], c);
    raster::store_corner(corners[3], d);
    return true;
  }
  if (!raster::front_face(screen, index, n)) return false;
  for (int k = 0; k < n; ++k) corners[k] = screen[index[k]];
  return true;
}

// Where the polygon loop takes its corners' Gouraud shades (none flat), and so which
// polygons it reads: the policy of polygon_loop, chosen once per object by draw_mesh_checked.
enum class CornerShades {
  Flat,       // none: one flat shade per polygon, from its normal
  Carried,    // each position's, carried in work.screen from the vertex stage
  Indexed,    // a light per position: each position's, from the light stage's shades, for
              // the polygons the cull stage listed, the only ones it lit for
  PerCorner,  // a point light per polygon centroid: each corner's shade from it
};

// Everything the polygon loop reads, fixed for one object.
struct PolygonInputs {
  const Mesh& mesh;
  const DrawParams& params;
  const Mat3& r;
  const Lighting& lighting;
  const Camera& camera;
  const Workspace& work;
  const int32_t* shade;             // Carried, Indexed: one per position
  std::span<const uint32_t> front;  // Indexed: the cull stage's polygons
  bool object_space;                // the normals' space (lighting.point, centroids)
  uint8_t object_base;              // the object's ramp's first index
  Frame& frame;
  DepthBuffer* depth;               // null: no depth test
};

// One object's polygons in order: each wholly outside one plane dropped (unless kAllInside:
// none can be), one with a corner outside clipped, back faces culled, and the rest filled
// with their ramp and their corners' shades (kShades); Indexed reads the cull stage's list
// instead, which has dropped and culled all but those that clip. The same polygons reach
// the fill in the same order, with the same corners, whatever the policy: the policies only
// move the per-object choices out of the loop.
template <bool kAllInside, CornerShades kShades>
void polygon_loop(const PolygonInputs& in, FillStyle& style, DrawStats& stats) {
  constexpr bool kFlat = kShades == CornerShades::Flat;
  constexpr bool kListed = kShades == CornerShades::Indexed;
  const Mesh& mesh = in.mesh;
  const Quality& quality = in.params.quality;
  const Lighting& lighting = in.lighting;
  // Copies of the arrays' addresses: fill_convex, opaque here, could otherwise have changed
  // the vectors, which would be read again for every polygon.
  const uint32_t* const mesh_corners = mesh.corners.data();
  const Polygon* const polygons = mesh.polygons.data();
  const ScreenVertex* const screen = in.work.screen.data();
  const uint8_t* const outside = in.work.outside.data();
  const int32_t* const shade = in.shade;
  Frame& frame = in.frame;
  DepthBuffer* const depth = in.depth;
  const uint8_t object_base = in.object_base;
  std::array<ScreenVertex, kMaxFillCorners> corners;
  // Where a point light is taken at a polygon's centroid, in the normals' space.
  auto centroid_light = [&](const uint32_t* index, int n) {
    int64_t sum[3] = {0, 0, 0};
    for (int k = 0; k < n; ++k) {
      const Vec3Pos p = in.object_space ? mesh.positions[index[k]] : in.work.view[index[k]];
      sum[0] += p.x;
      sum[1] += p.y;
      sum[2] += p.z;
    }
    return light_from(lighting, div_round(sum[0], n), div_round(sum[1], n), div_round(sum[2], n));
  };
  // The shade of each of the polygon's corners (not kFlat), into shades[0..n).
  auto corner_shades = [&](const uint32_t* index, int n, int32_t* shades) {
    if constexpr (kShades == CornerShades::PerCorner) {
      const Vec3Q12 l = centroid_light(index, n);
      for (int k = 0; k < n; ++k) {
        const Vec3Q12 normal = turn_normal(in.r, mesh.vertex_normals[index[k]], quality.normal_mode);
        shades[k] = gouraud_shade(dot_q24(normal, l), in.params.ambient, quality.shade_bits);
      }
    } else if constexpr (!kFlat) {
      for (int k = 0; k < n; ++k) shades[k] = shade[index[k]];
    }
  };
  uint8_t style_ramp = kObjectRamp;  // the ramp of style.base
  style.base = object_base;
  int culled = 0, clipped_away = 0;  // every other polygon is drawn
  bool covered = false;
  auto draw = [&](const Polygon& polygon) [[gnu::always_inline]] {
    const uint32_t* index = mesh_corners + polygon.first;
    const int n_in = static_cast<int>(polygon.count);
    uint8_t any_out = 0;
    if constexpr (!kAllInside) {
      const PolygonOutside o = polygon_outside(outside, index, n_in);
      if (!kListed && o.all != 0) {  // wholly outside one plane
        ++clipped_away;
        return;
      }
      any_out = o.any;
    }
    int n = n_in;
    if (any_out == 0) {
      if constexpr (kListed) {  // a front face
        auto copy = [&](int k) {
          corners[k] = screen[index[k]];
          corners[k].shade = shade[index[k]];
          assert(corners[k].shade != kShadeUnknown);  // (the light stage's contract)
        };
        if (n == 4) {  // unrolled for the common quad
          copy(0), copy(1), copy(2), copy(3);
        } else {
          for (int k = 0; k < n; ++k) copy(k);
        }
      } else if (!copy_front_face(screen, index, n, corners.data())) {
        ++culled;
        return;
      }
      if constexpr (kShades == CornerShades::PerCorner) {
        std::array<int32_t, kMaxPolygonCorners> shades;
        corner_shades(index, n, shades.data());
        for (int k = 0; k < n; ++k) corners[k].shade = shades[k];
      }
    } else if constexpr (!kAllInside) {
      std::array<int32_t, kMaxPolygonCorners> shades{};
      corner_shades(index, n, shades.data());
      std::array<ClipVertex, kMaxFillCorners> clip_a, clip_b;
      for (int k = 0; k < n; ++k) clip_a[k] = {in.work.view[index[k]], shades[k]};
      ClipVertex* from = clip_a.data();
      ClipVertex* to = clip_b.data();
      for (int i = 0; i < kClipPlanes && n >= 3; ++i) {
        if (!(any_out & (1 << i))) continue;
        n = clip_against(1 << i, from, n, to, in.camera);
        std::swap(from, to);
      }
      if (n < 3) {
        ++clipped_away;
        return;
      }
      for (int k = 0; k < n; ++k) {
        corners[k] = project(from[k].p, in.camera);
        corners[k].shade = from[k].shade;
      }
      if (signed_area2(corners.data(), n) <= 0) {
        ++culled;
        return;
      }
    }
    if constexpr (kFlat) {
      const Vec3Q12 l = lighting.per_polygon ? centroid_light(index, n_in) : lighting.uniform;
      const int64_t n_dot_l = dot_q24(turn_normal(in.r, polygon.normal, quality.normal_mode), l);
      style.flat_shade = static_cast<uint8_t>(flat_shade(n_dot_l, in.params.ambient));
      if (quality.dither) style.flat_value = gouraud_shade(n_dot_l, in.params.ambient, quality.shade_bits);
    }
    assert(polygon.ramp == kObjectRamp || polygon.ramp < kRamps);
    if (polygon.ramp != style_ramp) {  // most polygons share their neighbour's ramp
      style_ramp = polygon.ramp;
      style.base = style_ramp == kObjectRamp ? object_base : palette_index(style_ramp, 0);
    }
    covered |= fill_convex(corners.data(), n, style, frame, depth);
  };
  size_t reached;  // the polygons the loop reads
  if constexpr (kListed) {
    for (const uint32_t p : in.front) draw(polygons[p]);
    reached = in.front.size();
  } else {
    const Polygon* const end = polygons + mesh.polygons.size();
    for (const Polygon* polygon = polygons; polygon != end; ++polygon) draw(*polygon);
    reached = mesh.polygons.size();
  }
  stats.drawn += static_cast<int>(reached) - culled - clipped_away;
  stats.culled += culled;
  stats.clipped_away += clipped_away;
  stats.covered = stats.covered || covered;
}

}  // namespace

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

  // The stages in order (stages.hpp). The shades the vertex stage carries into work.screen,
  // and so into each polygon's corners, are taken before it: one light vector's, or a
  // light per position the light stage takes at every position. Where it takes such a
  // light only at the positions front faces use, it comes after the vertex stage and the
  // cull, which marks them; a light per polygon centroid is taken per corner, in the loop.
  const bool marked = gouraud && lighting.per_vertex && !lights_every_position(lighting, quality, all_inside);
  const bool carried = gouraud && !lighting.per_polygon && !marked;
  bool reused = false;
  const int32_t* shades = nullptr;
  if (carried) shades = vertex_shades(mesh, params, r, lighting, nullptr, work, cache, reused);
  // The view-space positions are read by the clips and by a light in view space only.
  const bool keep_view = !all_inside || !object_space;
  transform_positions(mesh, r, origin, camera, all_inside, keep_view, shades, work);
  DrawStats stats;
  std::span<const uint32_t> front;
  if (marked) {
    front = cull_back_faces(mesh, all_inside, work, stats);
    shades = vertex_shades(mesh, params, r, lighting, work.used.data(), work, cache, reused);
  }

  DepthBuffer* depth_buffer = uses_depth_test(mesh, params) ? &depth : nullptr;
  FillStyle style;
  style.shading = params.shading;
  style.subpixel_bits = quality.subpixel_bits;
  style.shade_bits = quality.shade_bits;
  style.dither = quality.dither;
  style.gouraud_rule = quality.gouraud_rule;
  // With every position projected (all inside), one box over them all holds every polygon's.
  if (depth_buffer != nullptr && all_inside) {
    mark_depth_box(work.screen.data(), work.screen.size(), camera.subpixel_bits, depth);
    style.depth_marked = true;
  }

  const PolygonInputs in{mesh, params, r, lighting, camera, work, shades, front,
                         object_space, palette_index(params.ramp, 0), frame, depth_buffer};
  const CornerShades source = !gouraud         ? CornerShades::Flat
                              : marked         ? CornerShades::Indexed
                              : carried        ? CornerShades::Carried
                                               : CornerShades::PerCorner;
  auto run = [&]<bool kAllInside>() {
    switch (source) {
      case CornerShades::Flat: return polygon_loop<kAllInside, CornerShades::Flat>(in, style, stats);
      case CornerShades::Carried: return polygon_loop<kAllInside, CornerShades::Carried>(in, style, stats);
      case CornerShades::Indexed: return polygon_loop<kAllInside, CornerShades::Indexed>(in, style, stats);
      case CornerShades::PerCorner: return polygon_loop<kAllInside, CornerShades::PerCorner>(in, style, stats);
    }
  };
  if (all_inside) run.template operator()<true>();
  else run.template operator()<false>();
  stats.shades_reused = reused ? 1 : 0;
  return stats;
}

}  // namespace detail

DrawStats render_frame(const Mesh& mesh, const DrawParams& params, uint8_t background,
                       Frame& frame, DepthBuffer& depth, Workspace& work) {
  frame.clear(background);
  if (uses_depth_test(mesh, params)) depth.clear();
  return draw_mesh(mesh, params, frame, depth, work);
}

}  // namespace mode13
