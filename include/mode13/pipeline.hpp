#pragma once
// mode13/pipeline.hpp — one mesh, one frame: transform, light, clip, cull, fill (front end).
//
// CONVENTIONS
//   Object transform  v_view = T(position) * R v, R = rotation(pitch, yaw, roll); the
//                     position is DrawParams::position when set, else (0, 0, -distance).
//   Projection        gluPerspective(60 deg, 4/3) into the 320x200 viewport:
//                     x_s = 160 + f_x x / -z, y_s = 100 - f_y y / -z,
//                     f_y = 100 / tan 30 deg, f_x = 1.2 f_y; near plane z = -0.05, clipped
//                     in 3D before projection. The screen edges are clipped exactly by the
//                     fill; a polygon reaching beyond a guard band of kGuardPixels around
//                     the screen centre is first clipped in 3D against the band's planes
//                     too, which keeps the fill's numbers small (a convex polygon stays
//                     convex under both clips).
//   Lighting          the light is carried into object space (the seed: "move the light
//                     source into object space"): the inverse rotation R^T turns the light
//                     vector instead of R turning every normal, which is the same dot
//                     product n.(R^T l) = (R n).l with no normal rotated per frame.
//                     shade = ambient + 15 max(0, n.l), rounded to nearest, clamped to 15;
//                     Gouraud keeps kShadeBits of fraction per vertex.
//   Point light       its position in view space; the seed's light vector per object:
//                     normalise(light - object position), the same for every polygon, or
//                     per position / polygon (Quality::light_mode); LightMode::Auto takes it
//                     per object only where that is provably within half a shade of the
//                     per-position vector (light_per_object).
//   Sun               a direction in view space, towards the light.
//   Quality           DrawParams::quality (quality.hpp) changes formats and rules at run
//                     time: sub-pixel and Gouraud bits, the sine table's stride, where a point
//                     light's vector is taken, whether normals are turned, dithering. The
//                     mesh's positions carry Mesh::pos_bits; the near plane is converted to
//                     them, and the light and the object's distance (kPosBits) as well.
#include <atomic>
#include <cstdint>
#include <optional>
#include <span>
#include <thread>
#include <vector>

#include "mode13/frame.hpp"
#include "mode13/mesh.hpp"
#include "mode13/quality.hpp"
#include "mode13/raster.hpp"
#include "mode13/vec.hpp"

namespace mode13 {

// The near plane, z = -0.05 (kPosBits; near_plane_z gives it in other position formats),
// and the focal lengths in pixels with kFocalBits fraction bits.
inline constexpr int32_t kNearZ = 3277;            // round(0.05 * 65536)
inline constexpr int kFocalBits = 16;
inline constexpr int64_t kFocalX = 13621402;       // round(1.2 * 100 / tan 30deg * 65536)
inline constexpr int64_t kFocalY = 11351168;       // round(100 / tan 30deg * 65536)
inline constexpr int64_t kGuardPixels = 8192;

enum class LightKind { Point, Sun };

// The sun of `mode13 render`: (-1, 1, 1) normalised, round(4096 / sqrt 3) = 2365 a component.
inline constexpr Vec3Q12 kDefaultSunDirection{Q12::from_raw(-2365), Q12::from_raw(2365),
                                              Q12::from_raw(2365)};

struct Light {
  LightKind kind = LightKind::Sun;
  Vec3Pos position;     // Point: view space; never the object's centre
  Vec3Q12 direction = kDefaultSunDirection;  // Sun: unit vector towards the light, view
                                             // space (length 4096, within 1/64 of it)
};

enum class DepthTest { Auto, On, Off };  // Auto: on unless the mesh is closed and convex

// A default DrawParams draws what `mode13 render` draws by default: the object at distance 3,
// Gouraud, the sun (-1, 1, 1), ambient 3, ramp 1. check_draw_params lists what must hold.
struct DrawParams {
  Quality quality;
  Angle pitch, yaw, roll;
  int32_t distance = 3 * kPosOne;
  std::optional<Vec3Pos> position;  // the object's centre in view space (kPosBits); replaces
                                    // (0, 0, -distance) when set
  Shading shading = Shading::Gouraud;
  Light light;
  int ambient = 3;  // 0..15
  int ramp = 1;     // 0..15: the polygons whose Polygon::ramp is kObjectRamp
  DepthTest depth_test = DepthTest::Auto;
};

struct DrawStats {
  int drawn = 0;          // polygons that reached the fill
  int culled = 0;         // back faces (and faces seen exactly edge-on)
  int clipped_away = 0;   // wholly behind the near plane
  int shades_reused = 0;  // objects whose Gouraud shades were kept from before (SceneSkips)
  bool covered = false;   // a polygon covered the whole frame (fill_convex, raster.hpp)
  bool clear_skipped = false;  // render_scene drew without clearing the frame (SceneSkips)
  bool redrawn = false;        // ... found the frame not covered, and drew it again cleared
};

// One object's Gouraud shades kept between frames (SceneSkips::relight), with everything
// they were computed from. Only for the light carried into object space, where neither
// the normals nor the positions the light is taken at move with the object: the shades are
// then a function of the key alone. The mesh is named by its address and its arrays'; a
// caller that changes a mesh in place while a Workspace holds its shades clears
// Workspace::shade_cache.
struct ShadeCache {
  struct Key {
    const Mesh* mesh = nullptr;  // nullptr: nothing cached
    const Vec3Pos* positions = nullptr;
    const Vec3Q12* normals = nullptr;
    size_t count = 0;
    Vec3Q12 light;               // the light vector per object (object space)
    bool per_vertex = false;     // a point light taken at each position, from:
    int64_t point[3] = {};       //   its position in object space, the mesh's pos_bits
    int ambient = 0;
    int shade_bits = 0;
    bool lazy = false;           // lit where front faces use them (else all at once)
    friend bool operator==(const Key&, const Key&) = default;
  };
  Key key;
  std::vector<int32_t> shades;  // one per position, key.shade_bits of fraction; -1 where
                                // not lit yet (lazy: no frame's front faces used it)
};

// The thread a Workspace belongs to: the first that draws with it. Another thread drawing
// with it throws std::logic_error (at the draw's entry, before anything is written), until
// release() hands it on. A copy belongs to no thread yet.
class ThreadOwner {
 public:
  ThreadOwner() = default;
  ThreadOwner(const ThreadOwner&) noexcept {}
  ThreadOwner& operator=(const ThreadOwner&) noexcept {
    release();
    return *this;
  }
  // Makes the calling thread the owner if there is none; throws std::logic_error naming
  // `call` when another thread owns it.
  void claim(const char* call);
  void release() { owner_.store(std::thread::id{}, std::memory_order_relaxed); }
  bool owned_here() const { return owner_.load(std::memory_order_relaxed) == std::this_thread::get_id(); }

 private:
  std::atomic<std::thread::id> owner_{};
};

// Per-frame scratch space, kept between frames so that a frame allocates nothing. It
// belongs to one thread (ThreadOwner): each thread that draws keeps its own.
struct Workspace {
  std::vector<Vec3Pos> view;            // view-space positions, when the frame needs them
                                        // (clips, or a light in view space)
  std::vector<ScreenVertex> screen;     // projected positions (valid when in front)
  std::vector<int32_t> vertex_shade;    // Gouraud, kShadeBits (a light per position:
                                        // those of `used` positions; the rest -1 or any)
  std::vector<uint32_t> front;          // a light per position: room for the polygons to
  std::vector<uint8_t> used;            // draw, and the positions they use (the cull, first)
  std::vector<uint8_t> outside;         // clip planes each position is outside of
  std::vector<ShadeCache> shade_cache;  // render_scene's items, by index (SceneSkips::relight)
  bool last_frame_covered = false;      // render_scene's last frame (SceneSkips::background)
  ThreadOwner thread;                   // the thread it belongs to (draw_mesh, render_scene)
};

// Preconditions. Every entry point below that takes a mesh and DrawParams (draw_mesh,
// render_frame, render_scene, object_bounds, light_per_object, gouraud_vertex_shades) calls
// check_draw_params and throws std::invalid_argument, naming the problem, when:
//   the mesh fails require_checked_mesh; ambient or ramp is outside 0..15; a sun's direction
//   is not of unit length (within 1/64; a zero direction included); a point light sits at
//   the object's centre; the mesh is drawn Gouraud without one vertex normal per position
//   (PrepareOptions::vertex_normals); scene_in_range fails; a Quality field (named in the
//   message), an enum or Mesh::pos_bits is outside its range.
// A mesh with no positions or polygons draws nothing. A default Frame, DepthBuffer and
// Workspace are ready to use; a Workspace drawn with by a second thread is std::logic_error.
void check_draw_params(const Mesh& mesh, const DrawParams& params);

// Throws std::invalid_argument, naming the polygon or position, unless: pos_bits is
// kMinPosBits..kMaxPosBits; every position component is within kMaxCoord (16384 units, in
// the mesh's pos_bits) and every position within `radius` of the origin; every polygon has
// 3..kMaxPolygonCorners corners inside Mesh::corners, each naming a position; every
// polygon's ramp is 0..15 or kObjectRamp; vertex_normals is empty or one per position; and
// every normal's components are within 4096 (1 + 1/64).
void check_mesh(const Mesh& mesh);
// The same, and records the mesh as checked (Mesh::checked), so that draws take it at once.
void check_mesh(Mesh& mesh);

// O(1) for a mesh whose Mesh::checked matches it; check_mesh in full otherwise. Every draw
// calls it (check_draw_params).
void require_checked_mesh(const Mesh& mesh);

bool uses_depth_test(const Mesh& mesh, const DrawParams& params);

// The object's centre in view space, kPosBits: params.position, else (0, 0, -distance).
Vec3Pos object_position(const DrawParams& params);

// The near plane z = -0.05 in a position format of pos_bits (kMinPosBits..kMaxPosBits).
int32_t near_plane_z(int pos_bits);

// The normal the pipeline dots with the light (Quality::normal_mode): n itself when the
// light is carried into object space, else R n, rescaled to length 4096 if asked.
Vec3Q12 lighting_normal(const Mat3& r, Vec3Q12 n, NormalMode mode);

// Whether the object is lit by one light vector: a sun, LightMode::PerObject, or
// LightMode::Auto with the point light at least auto_light_distance(mesh) from the object's
// centre (as carried into the normals' space). Then, and only then, is the one vector within
// half a shade of the per-position one at every position and polygon centroid of the
// object (docs/architecture.md, "The light's Auto bound"); otherwise Auto takes it per
// position (Gouraud) or per polygon centroid (flat), as LightMode::PerVertex does.
bool light_per_object(const Mesh& mesh, const DrawParams& params);

// LightMode::Auto's least light distance for one vector per object, the mesh's pos_bits:
// kAutoLightRatio (32) times the mesh's radius widened for rounding (radius (1 + 1/1024) + 8).
int64_t auto_light_distance(const Mesh& mesh);

// The Gouraud shade of every position (params.quality.shade_bits of fraction, before the
// fill's rounding) exactly as draw_mesh computes it; empty when the light is taken per
// polygon (LightMode::PerPolygon), which shades each polygon's corners on their own.
std::vector<int32_t> gouraud_vertex_shades(const Mesh& mesh, const DrawParams& params);

// The scene's one range limit: mesh.radius + |p| <= kMaxCoord (16384 units) for every
// component p of object_position(params). Then every view-space component is below
// kMaxCoord (1 + 2^-10) < 2^31, which is what the
// ranges of the pipeline assume. check_draw_params enforces it; load_scene_mesh with a
// LoadError. (Positions are bounded by the same kMaxCoord per component: check_mesh.)
bool scene_in_range(const Mesh& mesh, const DrawParams& params);

// Draws the mesh over what the frame holds (check_draw_params). Clears nothing: a caller with
// a depth test clears the depth buffer once per frame (render_frame does both).
DrawStats draw_mesh(const Mesh& mesh, const DrawParams& params, Frame& frame,
                    DepthBuffer& depth, Workspace& work);

// Clears the frame to the background index (and the depth buffer when the mesh needs it),
// then draws the mesh.
DrawStats render_frame(const Mesh& mesh, const DrawParams& params, uint8_t background,
                       Frame& frame, DepthBuffer& depth, Workspace& work);

// One object of a scene: its mesh (never null: std::invalid_argument) and its own
// transform, light and colours.
struct SceneItem {
  const Mesh* mesh = nullptr;
  DrawParams params;
};

// The depth-test rule for one object of a scene of `objects` objects: DepthTest::Auto
// means "off" only for a scene of one closed convex mesh, since culling alone hides
// nothing of one object behind another.
bool scene_uses_depth_test(const Mesh& mesh, const DrawParams& params, size_t objects);

// Where an object's bounding sphere (its centre, radius Mesh::radius and a margin for the
// rotation's rounding) lies: wholly in front of the near plane and inside the guard band
// (no position can need a clip, so the per-position clip tests are skipped), wholly behind
// the near plane or beyond one screen edge by a pixel (nothing of it can be drawn), or
// across a plane (drawn as usual).
enum class Bounds { Inside, Outside, Crossing };
Bounds object_bounds(const Mesh& mesh, const DrawParams& params);

// The skips render_scene may take; each leaves the frame byte for byte as it was.
struct SceneSkips {
  bool bounds = false;   // Bounds::Outside: not drawn; Bounds::Inside: no clip tests
  bool relight = false;  // an object's Gouraud shades are reused from the previous frame of
                         // the same Workspace while their ShadeCache::Key is unchanged
  // The frame is not cleared to the background when the Workspace's last frame was wholly
  // covered by one polygon (DrawStats::covered: a wall or floor filling the view). The
  // frame is then checked: when no polygon covered it this time, it is cleared and drawn
  // again, so the skip never shows (it costs a second draw on the frame where the cover ends).
  bool background = false;
};

// One frame of several objects: clears the frame to the background once (not at all where
// SceneSkips::background may leave it out), the depth buffer once if any object uses it,
// then draws each object in turn, all sharing the depth buffer. The stats are summed. A
// scene of one object draws exactly what render_frame does.
DrawStats render_scene(std::span<const SceneItem> items, uint8_t background, Frame& frame,
                       DepthBuffer& depth, Workspace& work, const SceneSkips& skips = {});

}  // namespace mode13
