// Scene files (issue 7): parsing and its messages, frames of several objects sharing one
// depth buffer, and `mode13 render --scene` end to end — the example scenes draw something
// sane, and a scene of one object draws exactly what `mode13 render` draws.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <set>
#include <span>

#include "mode13/pipeline.hpp"
#include "mode13/prepare.hpp"
#include "mode13/scene.hpp"
#include "mode13/shapes.hpp"
#include "mode13/scene_file.hpp"
#include "support.hpp"

using namespace mode13;
using namespace mode13::testing;

namespace {

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// The LoadError message of parsing `text` as "scene.toml", or "" when it parses.
std::string parse_error(const std::string& text) {
  try {
    parse_scene_file(text, "scene.toml");
  } catch (const LoadError& e) {
    return e.what();
  }
  return "";
}

std::string render_items(std::span<const SceneItem> items, uint8_t background, bool skips) {
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  Workspace work;
  render_scene(items, background, *frame, *depth, work, SceneSkips{.bounds = skips});
  return std::string(frame->pixels.begin(), frame->pixels.end());
}

std::string render_frame_of(const SceneFile& scene, int frame_index, bool skips = false) {
  Warnings warnings;
  const SceneMeshes meshes = load_scene_file_meshes(scene, warnings);
  return render_items(scene_items(scene, meshes, frame_index), static_cast<uint8_t>(scene.background), skips);
}

const char* const kExampleScenes[] = {"one_torus", "several", "static", "off_screen", "near_plane", "backdrop"};

SceneFile example_scene(const std::string& name) {
  return load_scene_file(std::string(MODE13_SOURCE_DIR) + "/assets/scenes/" + name + ".toml");
}

}  // namespace

TEST(SceneFile, ReadsEveryKey) {
  const SceneFile s = parse_scene_file(R"(
ambient = 5
palette = "pal.gpl"
[light]
point = [1, 2, 3.5]
[camera]
background = 17
[[object]]
shape = "cube"
shading = "flat"
position = [1, -2, -6]
angles = [10, 20, 30]
spin = [0.5, -1, 2]
ramp = 7
[[object]]
mesh = "m.obj"
fit = false
)", "dir/scene.toml");
  EXPECT_EQ(s.ambient, 5);
  EXPECT_EQ(s.background, 17);
  EXPECT_EQ(s.palette_path, "dir/pal.gpl");
  EXPECT_EQ(s.light_kind, LightKind::Point);
  EXPECT_EQ(s.light, (Vec3d{1, 2, 3.5}));
  ASSERT_EQ(s.objects.size(), 2u);
  const SceneObject& a = s.objects[0];
  EXPECT_EQ(a.shape, "cube");
  EXPECT_EQ(a.shading, Shading::Flat);
  EXPECT_EQ(a.position, (Vec3d{1, -2, -6}));
  EXPECT_EQ(a.angles, (Vec3d{10, 20, 30}));
  EXPECT_EQ(a.spin, (Vec3d{0.5, -1, 2}));
  EXPECT_EQ(a.ramp, 7);
  EXPECT_EQ(a.line, 8);
  const SceneObject& b = s.objects[1];
  EXPECT_EQ(b.mesh_path, "dir/m.obj");
  EXPECT_FALSE(b.fit);
  EXPECT_EQ(b.shading, Shading::Gouraud);  // the defaults
  EXPECT_EQ(b.position, (Vec3d{0, 0, -3}));
  EXPECT_EQ(b.spin, (Vec3d{0, 0, 0}));
  EXPECT_EQ(b.ramp, 1);
}

TEST(SceneFile, BadFilesNameTheLineAndWhatWasExpected) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[[object]]\ncolour = 3\n", "scene.toml:2: unknown key 'colour' in [[object]]"},
      {"fog = 1\n[[object]]\n", "scene.toml:1: unknown key 'fog'"},
      {"[[object]]\nramp = 16\n", "scene.toml:2: ramp 16 is out of range (expected an integer 0..15)"},
      {"[[object]]\nramp = 1.5\n", "scene.toml:2: ramp is a number (expected an integer"},
      {"ambient = -1\n[[object]]\n", "scene.toml:1: ambient -1 is out of range"},
      {"[[object]]\nshading = \"phong\"\n", "scene.toml:2: unknown shading \"phong\" (expected"},
      {"[[object]]\nshape = \"teapot\"\n", "scene.toml:2: unknown shape \"teapot\" (expected"},
      {"[[object]]\n\nposition = [1, 2]\n", "scene.toml:3: position has 2 values (expected [x, y, z]"},
      {"[[object]]\nposition = [1, \"a\", 2]\n", "scene.toml:2: position value is a string (expected a number"},
      {"[[object]]\nposition = [1, 2, 1e9]\n", "scene.toml:2: position value 1e+09 is out of range"},
      {"[[object]]\nspin = [0, 400, 0]\n", "scene.toml:2: spin value 400 is out of range"},
      {"[[object]]\nfit = 1\n", "scene.toml:2: fit is an integer (expected true or false)"},
      {"[[object]]\nshape = \"cube\"\nmesh = \"a.obj\"\n", "scene.toml:2: both mesh and shape"},
      {"[light]\nsun = [0, 0, 0]\n[[object]]\n", "scene.toml:2: the sun's direction is zero"},
      {"[light]\nsun = [1, 0, 0]\npoint = [1, 0, 0]\n[[object]]\n", "scene.toml:3: a second light"},
      {"[light]\nlamp = [1, 0, 0]\n[[object]]\n", "scene.toml:2: unknown key 'lamp' in [light]"},
      {"[camera]\nfov = 90\n[[object]]\n", "scene.toml:2: unknown key 'fov' in [camera]"},
      {"[camera]\nbackground = 256\n[[object]]\n", "scene.toml:2: background 256 is out of range"},
      {"object = 3\n", "scene.toml:1: object is an integer (expected [[object]] tables)"},
      {"ambient = 3\n", "scene.toml:2: no [[object]] tables (expected at least one)"},
      {"[[object]\n", "scene.toml:1: "},
  };
  for (const auto& [text, expected] : cases) {
    const std::string message = parse_error(text);
    EXPECT_NE(message.find(expected), std::string::npos) << text << "\ngot: " << message;
    EXPECT_NE(message.find("expected"), std::string::npos) << text << "\ngot: " << message;
  }
}

TEST(SceneFile, ALightAtAnObjectsCentreIsBadInput) {
  const SceneFile s = parse_scene_file("[light]\npoint = [0, 0, -3]\n[[object]]\nshape = \"cube\"\n", "s.toml");
  Warnings warnings;
  const SceneMeshes meshes = load_scene_file_meshes(s, warnings);
  EXPECT_THROW(scene_items(s, meshes, 0), LoadError);
}

TEST(SceneRender, ClosedConvexObjectsStillHideEachOther) {
  // Two cubes overlapping on the screen: drawn in either order, the nearer one is in front,
  // so each must be depth-tested although each alone would need no depth test.
  const std::string near_first = R"([[object]]
shape = "cube"
position = [0.3, 0.2, -3]
angles = [30, 20, 0]
ramp = 2
[[object]]
shape = "cube"
shading = "flat"
position = [-0.2, 0, -4]
angles = [10, 40, 0]
ramp = 5
)";
  const std::string far_first = R"([[object]]
shape = "cube"
shading = "flat"
position = [-0.2, 0, -4]
angles = [10, 40, 0]
ramp = 5
[[object]]
shape = "cube"
position = [0.3, 0.2, -3]
angles = [30, 20, 0]
ramp = 2
)";
  const std::string a = render_frame_of(parse_scene_file(near_first, "a.toml"), 0);
  const std::string b = render_frame_of(parse_scene_file(far_first, "b.toml"), 0);
  EXPECT_EQ(a, b);
  std::set<int> ramps;
  for (const char c : a) ramps.insert(static_cast<uint8_t>(c) >> 4);
  EXPECT_TRUE(ramps.count(2) && ramps.count(5));

  const SceneFile one = parse_scene_file("[[object]]\nshape = \"cube\"\n", "c.toml");
  Warnings warnings;
  const SceneMeshes meshes = load_scene_file_meshes(one, warnings);
  ASSERT_TRUE(meshes[0].closed_convex);
  EXPECT_FALSE(scene_uses_depth_test(meshes[0], DrawParams{}, 1));
  EXPECT_TRUE(scene_uses_depth_test(meshes[0], DrawParams{}, 2));
}

TEST(SceneRender, EveryExampleSceneDrawsEachOfItsObjects) {
  TempDir dir;
  for (const std::string name : kExampleScenes) {
    const std::string path = "assets/scenes/" + name + ".toml";
    const RunResult r = run_mode13({"render", "--scene", path, "--frames", "5", "--indices", dir / "f.raw"});
    ASSERT_EQ(r.status, 0) << name << "\n" << r.err;
    const std::string raw = read_file(dir / "f.raw");
    ASSERT_EQ(raw.size(), 64000u) << name;
    const SceneFile scene = load_scene_file(std::string(MODE13_SOURCE_DIR) + "/" + path);
    EXPECT_EQ(raw, render_frame_of(scene, 4, true)) << name;
    int covered = 0;
    int per_ramp[16] = {};
    for (const char c : raw) {
      const int index = static_cast<uint8_t>(c);
      if (index == scene.background) continue;
      ++covered;
      ++per_ramp[index >> 4];
    }
    EXPECT_GT(covered, 2000) << name;
    if (name == "backdrop") {
      EXPECT_EQ(covered, 64000) << "the wall fills the frame";
    } else {
      EXPECT_LT(covered, 64000) << name;
    }
    int expected_total = 0;
    // Every object in view shows; those the analysis finds outside it (off_screen.toml has
    // two, on ramps of their own) show nothing.
    Warnings warnings;
    const SceneMeshes meshes = load_scene_file_meshes(scene, warnings);
    const std::vector<SceneItem> items = scene_items(scene, meshes, 4);
    std::set<int> ramps;
    for (const SceneItem& item : items)
      if (object_bounds(*item.mesh, item.params) != Bounds::Outside) ramps.insert(item.params.ramp);
    for (const SceneItem& item : items)
      if (!ramps.count(item.params.ramp)) {
        EXPECT_EQ(per_ramp[item.params.ramp], 0) << name;
      }
    for (const int ramp : ramps) {
      EXPECT_GT(per_ramp[ramp], 200) << name << ": ramp " << ramp;
      expected_total += per_ramp[ramp];
    }
    EXPECT_EQ(expected_total, covered) << name << ": pixels outside the objects' ramps";
  }
}

TEST(SceneRender, AStaticSceneStaysPutAndASpinningOneTurns) {
  const SceneFile still = load_scene_file(std::string(MODE13_SOURCE_DIR) + "/assets/scenes/static.toml");
  EXPECT_EQ(render_frame_of(still, 0), render_frame_of(still, 9));
  const SceneFile spinning = load_scene_file(std::string(MODE13_SOURCE_DIR) + "/assets/scenes/several.toml");
  EXPECT_NE(render_frame_of(spinning, 0), render_frame_of(spinning, 9));
}

TEST(SceneRender, OneObjectDrawsWhatRenderDraws) {
  struct Case {
    std::vector<std::string> options;  // for `mode13 render`
    std::string scene;                 // the same as a scene file
    std::string frames;
  };
  const std::vector<Case> cases = {
      {{}, "[[object]]\nspin = [0.7, 0.45, 0]\n", "1"},
      {{}, "[[object]]\nspin = [0.7, 0.45, 0]\n", "7"},
      {{"--shape", "cube", "--shading", "flat", "--yaw", "10", "--pitch", "20", "--roll", "30",
        "--distance", "4", "--ambient", "5", "--ramp", "3", "--light", "-1,2,1"},
       "ambient = 5\n[light]\npoint = [-1, 2, 1]\n[[object]]\nshape = \"cube\"\nshading = \"flat\"\n"
       "position = [0, 0, -4]\nangles = [10, 20, 30]\nspin = [0.7, 0.45, 0]\nramp = 3\n",
       "4"},
      {{"--shape", "sphere", "--sun", "1,2,3", "--distance", "2.5", "--yaw", "-40"},
       "[light]\nsun = [1, 2, 3]\n[[object]]\nshape = \"sphere\"\nposition = [0, 0, -2.5]\n"
       "angles = [-40, 0, 0]\nspin = [0.7, 0.45, 0]\n",
       "3"},
      {{"--mesh", "assets/l_prism.obj", "--shading", "flat", "--pitch", "15", "--distance", "0.8"},
       "[[object]]\nmesh = \"@ASSETS@/l_prism.obj\"\nshading = \"flat\"\nposition = [0, 0, -0.8]\n"
       "angles = [0, 15, 0]\nspin = [0.7, 0.45, 0]\n",
       "2"},
      {{"--mesh", "assets/torus.obj", "--no-fit", "--palette", "assets/palettes/default.gpl"},
       "palette = \"@ASSETS@/palettes/default.gpl\"\n[[object]]\nmesh = \"@ASSETS@/torus.obj\"\nfit = false\nspin = [0.7, 0.45, 0]\n",
       "1"},
  };
  TempDir dir;
  for (const Case& c : cases) {
    // Paths in the scene are absolute (@ASSETS@), since the scene file is in the temporary
    // folder and its relative paths would be taken from there.
    std::string text = c.scene;
    for (size_t at; (at = text.find("@ASSETS@")) != std::string::npos;)
      text.replace(at, 8, std::string(MODE13_SOURCE_DIR) + "/assets");
    const std::string scene_path = dir / "scene.toml";
    write_text(scene_path, text);
    std::vector<std::string> args = {"render", "--frames", c.frames, "--indices", dir / "a.raw",
                                     "--out", dir / "a.png"};
    args.insert(args.end(), c.options.begin(), c.options.end());
    const RunResult a = run_mode13(args);
    const RunResult b = run_mode13({"render", "--scene", scene_path, "--frames", c.frames,
                                    "--indices", dir / "b.raw", "--out", dir / "b.png"});
    ASSERT_EQ(a.status, 0) << a.err;
    ASSERT_EQ(b.status, 0) << c.scene << "\n" << b.err;
    EXPECT_EQ(read_file(dir / "a.raw"), read_file(dir / "b.raw")) << c.scene;
    EXPECT_EQ(read_file(dir / "a.png"), read_file(dir / "b.png")) << c.scene;
  }
}

TEST(SceneCli, BadScenesExitOneAndMixingOptionsExitsTwo) {
  TempDir dir;
  write_text(dir / "bad.toml", "[[object]]\nshape = \"cube\"\nramp = 99\n");
  RunResult r = run_mode13({"render", "--scene", dir / "bad.toml", "--out", dir / "x.png"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("bad.toml:3: ramp 99 is out of range (expected"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.png"));

  r = run_mode13({"render", "--scene", dir / "missing.toml", "--out", dir / "x.png"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("missing.toml"), std::string::npos) << r.err;

  write_text(dir / "far.toml", "[[object]]\nmesh = \"m.obj\"\nfit = false\nposition = [0, 0, -1000]\n");
  write_text(dir / "m.obj", "v 0 0 0\nv 16000 0 0\nv 0 16000 0\nf 1 2 3\n");
  r = run_mode13({"render", "--scene", dir / "far.toml", "--out", dir / "x.png"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("far.toml:1:"), std::string::npos) << r.err;

  for (const std::string option : {"--shape", "--yaw", "--ramp", "--palette"}) {
    r = run_mode13({"render", "--scene", "assets/scenes/static.toml", option, "1", "--out", dir / "x.png"});
    EXPECT_EQ(r.status, 2) << option << "\n" << r.err;
  }
  r = run_mode13({"capture", "--scene", "assets/scenes/static.toml", "--distance", "3", "--out", dir / "c"});
  EXPECT_EQ(r.status, 2) << r.err;
}

TEST(SceneSkips, EveryExampleSceneDrawsTheSameWithSkipsOnAndOff) {
  for (const std::string name : kExampleScenes) {
    const SceneFile scene = example_scene(name);
    for (int i = 0; i < 200; i += 7)
      ASSERT_EQ(render_frame_of(scene, i, true), render_frame_of(scene, i, false)) << name << " frame " << i;
  }
}

TEST(SceneSkips, ObjectsAroundTheViewsEdgesDrawTheSameWithSkipsOnAndOff) {
  // Objects placed all around the near plane and the screen's edges, in several position
  // formats: where the analysis skips an object or its clip tests, the frame must not move.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<Mesh> meshes;
  for (const char* shape : {"torus", "cube", "sphere"})
    for (const int pos_bits : {8, 12, 16})
      meshes.push_back(prepare_mesh(builtin_shape(shape), {.vertex_normals = true, .pos_bits = pos_bits}));
  int seen[3] = {};
  for (int n = 0; n < 1500; ++n) {
    const Mesh& mesh = meshes[rng() % meshes.size()];
    SceneItem item;
    item.mesh = &mesh;
    DrawParams& p = item.params;
    const double depth = n % 3 == 0 ? 1.5 * u(rng) : 1 + 9 * (u(rng) + 1) / 2;
    // Around the screen's edges at that depth: |x| / depth near 160 / f_x, |y| near 100 / f_y.
    const double x = depth * (0.77 + 0.8 * u(rng)) * (rng() % 2 ? 1 : -1) * (rng() % 4 ? 1 : 0.2);
    const double y = depth * (0.58 + 0.6 * u(rng)) * (rng() % 2 ? 1 : -1) * (rng() % 4 ? 0.2 : 1);
    p.position = Vec3Pos{pos_from_units(x), pos_from_units(y), pos_from_units(-depth)};
    p.yaw = angle_from_degrees(360 * u(rng));
    p.pitch = angle_from_degrees(360 * u(rng));
    p.roll = angle_from_degrees(360 * u(rng));
    p.shading = rng() % 2 ? Shading::Flat : Shading::Gouraud;
    p.depth_test = DepthTest::On;
    p.light.direction = {Q12::from_raw(0), Q12::from_raw(kQ12One), Q12::from_raw(0)};  // a sun
    ++seen[static_cast<int>(object_bounds(mesh, p))];
    const std::span<const SceneItem> items(&item, 1);
    ASSERT_EQ(render_items(items, 0, true), render_items(items, 0, false)) << "case " << n;
  }
  EXPECT_GT(seen[static_cast<int>(Bounds::Inside)], 100);
  EXPECT_GT(seen[static_cast<int>(Bounds::Outside)], 100);
  EXPECT_GT(seen[static_cast<int>(Bounds::Crossing)], 100);
}

TEST(SceneSkips, ExplainSaysWhatIsSkipped) {
  TempDir dir;
  RunResult r = run_mode13({"render", "--scene", "assets/scenes/off_screen.toml", "--explain",
                            "--indices", dir / "a.raw"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("object 3 (cube): vertex normals computed (Gouraud); depth test on (it shares "
                       "the frame); outside the view"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the whole object skipped"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("object 2 (sphere): vertex normals skipped (flat)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("clip tests skipped"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("z-buffer: cleared and tested"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("background clear: cleared (frame 0 has no polygon covering the whole frame; "
                       "each frame is checked)"), std::string::npos) << r.out;
  r = run_mode13({"render", "--scene", "assets/scenes/off_screen.toml", "--no-skips", "--explain",
                  "--indices", dir / "b.raw"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("background clear: every frame (--no-skips)"), std::string::npos) << r.out;
  EXPECT_EQ(read_file(dir / "a.raw"), read_file(dir / "b.raw"));
  r = run_mode13({"render", "--scene", "assets/scenes/backdrop.toml", "--explain", "--indices", dir / "d.raw"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("background clear: skipped while one polygon covers the whole frame (frame 0: one does)"),
            std::string::npos) << r.out;

  r = run_mode13({"render", "--shape", "cube", "--explain", "--indices", dir / "c.raw"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("depth test off (closed convex: culling alone is exact)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("z-buffer: skipped (one closed convex object)"), std::string::npos) << r.out;
}

// ---- SceneSkips::background -------------------------------------------------------------

namespace {

// Frames 0..count-1 of a scene drawn in turn with one Workspace, with the background skip
// on or off. Before each frame the frame buffer is filled with noise, so that a clear that
// was skipped where it was needed would show.
struct BackgroundRun {
  std::vector<std::string> frames;
  int skipped = 0, redrawn = 0;
};
BackgroundRun run_background(const SceneFile& scene, int count, bool skip) {
  Warnings warnings;
  const SceneMeshes meshes = load_scene_file_meshes(scene, warnings);
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  Workspace work;
  std::mt19937 rng(5);
  BackgroundRun run;
  for (int i = 0; i < count; ++i) {
    for (uint8_t& p : frame->pixels) p = static_cast<uint8_t>(rng());
    const std::vector<SceneItem> items = scene_items(scene, meshes, i);
    const DrawStats s = render_scene(items, static_cast<uint8_t>(scene.background), *frame, *depth, work,
                                     {.bounds = true, .relight = true, .background = skip});
    run.frames.emplace_back(frame->pixels.begin(), frame->pixels.end());
    run.skipped += s.clear_skipped;
    run.redrawn += s.redrawn;
  }
  return run;
}

}  // namespace

// Every example scene draws the same frames with the skip on and off; the backdrop's wall
// covers every frame, so after the first the clear is skipped every time.
TEST(BackgroundSkip, ExampleScenesDrawTheSameFramesWithAndWithout) {
  for (const std::string name : kExampleScenes) {
    const SceneFile scene = example_scene(name);
    const BackgroundRun on = run_background(scene, 60, true), off = run_background(scene, 60, false);
    for (size_t i = 0; i < on.frames.size(); ++i) ASSERT_EQ(on.frames[i], off.frames[i]) << name << " frame " << i;
    EXPECT_EQ(off.skipped, 0);
    EXPECT_EQ(on.redrawn, 0) << name;
    EXPECT_EQ(on.skipped, name == "backdrop" ? 59 : 0) << name;
  }
}

// A wall that turns (3 degrees a frame): it covers the frame while it faces the camera, then
// no longer, then is culled, then covers again. The frame where the cover ends was drawn without a clear on the
// last frame's word and is drawn again, cleared; every frame equals the unskipped one.
TEST(BackgroundSkip, AWallThatTurnsAwayIsDrawnAgainWhereTheCoverEnds) {
  const SceneFile scene = parse_scene_file(R"(
[[object]]
mesh = ")" + std::string(MODE13_SOURCE_DIR) + R"(/assets/wall.obj"
fit = false
shading = "flat"
position = [0, 0, -10]
spin = [3, 0, 0]

[[object]]
shape = "sphere"
position = [0, 0, -4]
)", "turning.toml");
  const BackgroundRun on = run_background(scene, 240, true), off = run_background(scene, 240, false);
  for (size_t i = 0; i < on.frames.size(); ++i) ASSERT_EQ(on.frames[i], off.frames[i]) << "frame " << i;
  EXPECT_EQ(on.redrawn, 2) << "the cover ends once a turn, and 240 frames are two turns";
  EXPECT_GT(on.skipped, 20);
}
