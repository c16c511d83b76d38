// Issue 26: the library in units (units.hpp, demo.hpp, data.hpp). A raw number does not
// compile where units are meant; a scene in units draws the command line's frames byte for
// byte (shapes, an OBJ with materials, sun and point light, several objects); every misuse
// is std::invalid_argument naming the object and the value; data_dir finds the build's
// copy of the run-time files.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "mode13/mode13.hpp"
#include "support.hpp"

namespace mode13 {
namespace {

using namespace mode13::literals;

// Units and degrees take no raw number implicitly: `place.z = 3`, `yaw = 30` and a
// Position of three ints do not compile (the fixed-point integers of DrawParams did).
static_assert(!std::is_convertible_v<int, Units> && !std::is_convertible_v<double, Units>);
static_assert(!std::is_convertible_v<int, Degrees> && !std::is_convertible_v<double, Degrees>);
static_assert(!std::is_assignable_v<Units&, int> && !std::is_assignable_v<Degrees&, double>);
static_assert(!std::is_constructible_v<Position, int, int, int>);
static_assert(std::is_constructible_v<Position, Units, Units, Units>);
static_assert((2_units + 0.5_units).value() == 2.5 && (-3_units).value() == -3);
static_assert(Degrees(30) == 30_deg);

// The mode13 executable's frame for `args` (render --indices).
std::string cli_frame(std::vector<std::string> args) {
  testing::TempDir dir;
  args.insert(args.begin(), "render");
  args.push_back("--indices");
  args.push_back(dir / "f.raw");
  const testing::RunResult r = testing::run_mode13(args);
  EXPECT_EQ(r.status, 0) << r.err;
  return testing::read_file(dir / "f.raw");
}

std::string bytes(const Frame& f) { return std::string(f.pixels.begin(), f.pixels.end()); }

TEST(Units, NonFiniteValuesAreRefused) {
  EXPECT_THROW(Units(std::nan("")), std::invalid_argument);
  EXPECT_THROW((void)Degrees(INFINITY), std::invalid_argument);
  EXPECT_THROW(Units(1e308) * 10, std::invalid_argument);  // overflows to infinity
  EXPECT_THROW(to_fixed(Units(16384)), std::invalid_argument);
  EXPECT_EQ(to_fixed(Units(-1.5)), -3 * kPosOne / 2);
  EXPECT_EQ(to_angle(90_deg), Angle::quarter_turn());
  EXPECT_EQ(to_angle(-270_deg), Angle::quarter_turn());
  EXPECT_EQ(unit_direction(-1, 1, 1), kDefaultSunDirection);
  EXPECT_THROW(unit_direction(0, 0, 0), std::invalid_argument);
  EXPECT_THROW(sun(0, 0, 0), std::invalid_argument);
}

TEST(DemoScene, ADefaultSceneOfTheTorusIsModeRendersDefaultFrame) {
  Scene scene;
  scene.add(shape_model("torus"), {0_units, 0_units, -3_units});
  Renderer renderer;
  EXPECT_EQ(bytes(renderer.draw(scene)), cli_frame({}));
  scene.objects[0].yaw = 30_deg;
  scene.objects[0].pitch = 12.5_deg;
  scene.objects[0].shading = Shading::Flat;
  scene.ambient = 5;
  EXPECT_EQ(bytes(renderer.draw(scene)),
            cli_frame({"--yaw", "30", "--pitch", "12.5", "--shading", "flat", "--ambient", "5"}));
}

TEST(DemoScene, AnObjWithMaterialsDrawsInItsMaterialsRampsAsTheCommandLineDoes) {
  const std::string path = data_path("colour_cube.obj");
  Scene scene;
  const Model cube = load_mesh(path, scene.palette);
  ASSERT_EQ(cube.materials().size(), 6U);
  EXPECT_EQ(cube.materials()[0].material, "Right");
  EXPECT_NE(cube.materials()[0].ramp, kObjectRamp);
  Object& o = scene.add(cube, {0_units, 0_units, -3_units});
  o.yaw = 35_deg;
  o.pitch = 25_deg;
  scene.light = point_light({-2_units, 2_units, 1_units});
  Renderer renderer;
  const std::string frame = bytes(renderer.draw(scene));
  EXPECT_EQ(frame, cli_frame({"--mesh", path, "--yaw", "35", "--pitch", "25", "--light", "-2,2,1"}));
  std::set<int> ramps;
  for (const char c : frame) ramps.insert(static_cast<uint8_t>(c) / 16);
  EXPECT_GE(ramps.size(), 4U);  // the background's and three faces' at least
  // Without materials, every polygon takes the object's ramp.
  scene.objects[0].model = load_mesh(path, scene.palette, {.materials = false});
  scene.objects[0].ramp = 6;
  EXPECT_EQ(bytes(renderer.draw(scene)),
            cli_frame({"--mesh", path, "--yaw", "35", "--pitch", "25", "--light", "-2,2,1", "--ramp", "6"}));
}

TEST(DemoScene, ThreeObjectsUnderOneLightAreTheSceneFilesFrame) {
  testing::TempDir dir;
  const std::string toml = dir.write("three.toml", R"(light = { point = [2, 2, 0] }
ambient = 2
[[object]]
mesh = ")" + data_path("colour_cube.obj") + R"("
position = [-1.5, 0, -5]
angles = [30, 20, 0]
[[object]]
shape = "torus"
position = [1.5, 0, -5]
ramp = 4
[[object]]
shape = "sphere"
position = [0, 1, -7]
ramp = 9
shading = "flat"
)");
  Scene scene;
  scene.light = point_light({2_units, 2_units, 0_units});
  scene.ambient = 2;
  Object& cube = scene.add(load_mesh(data_path("colour_cube.obj"), scene.palette), {-1.5_units, 0_units, -5_units});
  cube.yaw = 30_deg;
  cube.pitch = 20_deg;
  scene.add(shape_model("torus"), {1.5_units, 0_units, -5_units}).ramp = 4;
  Object& ball = scene.add(shape_model("sphere"), {0_units, 1_units, -7_units});
  ball.ramp = 9;
  ball.shading = Shading::Flat;
  Renderer renderer;
  EXPECT_EQ(bytes(renderer.draw(scene)), cli_frame({"--scene", toml}));
  EXPECT_GT(renderer.stats().drawn, 300);
}

TEST(DemoScene, MisuseNamesTheObjectAndTheValue) {
  Renderer renderer;
  auto message = [&](const Scene& scene) -> std::string {
    try {
      renderer.draw(scene);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no exception";
  };
  Scene scene;
  scene.add(shape_model("cube"), {0_units, 0_units, -3_units});
  scene.add(Model{}, {0_units, 0_units, -3_units});
  EXPECT_EQ(message(scene), "object 1: no model (load_mesh or shape_model)");
  scene.objects.pop_back();
  scene.ambient = 16;
  EXPECT_NE(message(scene).find("object 0: DrawParams: ambient 16 is outside 0..15"), std::string::npos);
  scene.ambient = 3;
  scene.objects[0].ramp = -1;
  EXPECT_NE(message(scene).find("ramp -1"), std::string::npos);
  scene.objects[0].ramp = 1;
  scene.background = 300;
  EXPECT_NE(message(scene).find("background 300"), std::string::npos);
  scene.background = 0;
  scene.objects[0].place.z = Units(-20000);
  EXPECT_NE(message(scene).find("object 0 place.z -20000"), std::string::npos);
  scene.objects[0].place.z = Units(-16383.5);
  EXPECT_NE(message(scene).find("scene's range"), std::string::npos);
  scene.objects[0].place.z = -3_units;
  scene.light = point_light({0_units, 0_units, -3_units});
  EXPECT_NE(message(scene).find("object 0: DrawParams: the point light sits at the object's centre"),
            std::string::npos);
  scene.light = sun(0, 1, 0);
  renderer.quality.subpixel_bits = 1;
  EXPECT_NE(message(scene).find("Quality::subpixel_bits 1"), std::string::npos);
  renderer.quality = {};
  scene.objects[0].model = shape_model("cube", {.vertex_normals = false});
  EXPECT_NE(message(scene).find("vertex normal"), std::string::npos);
  scene.objects[0].shading = Shading::Flat;
  EXPECT_EQ(message(scene), "no exception");
  EXPECT_THROW(shape_model("dodecahedron"), std::invalid_argument);
  EXPECT_THROW(load_mesh(data_path("colour_cube.obj"), scene.palette, {.choices = {{"Nowhere", "3"}}}),
               std::invalid_argument);
  EXPECT_THROW(Model{}.mesh(), std::logic_error);
}

TEST(DataDir, IsTheBuildsCopyOfTheRunTimeFilesAndTheEnvironmentOverridesIt) {
  const std::string dir = data_dir();
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir) / "palettes" / "default.toml")) << dir;
  EXPECT_NE(dir.find("share/mode13"), std::string::npos) << dir;
  EXPECT_EQ(data_path("torus.obj"), (std::filesystem::path(dir) / "torus.obj").string());
  EXPECT_THROW(data_path("no_such_mesh.obj"), LoadError);
  testing::TempDir elsewhere;
  setenv("MODE13_DATA_DIR", elsewhere.path().c_str(), 1);
  EXPECT_EQ(data_dir(), std::filesystem::path(elsewhere.path()).lexically_normal().string());
  unsetenv("MODE13_DATA_DIR");
  EXPECT_EQ(data_dir(), dir);
  EXPECT_EQ(find_data_dir(elsewhere.path().c_str()),
            std::filesystem::path(elsewhere.path()).lexically_normal().string());
}

}  // namespace
}  // namespace mode13
