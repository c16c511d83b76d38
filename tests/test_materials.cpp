// Colour per polygon (issue 12): materials to ramps (by hand, by name, by nearest colour),
// palettes made from a model's materials, and the pipeline drawing each polygon in its ramp.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <set>

#include "mode13/error_metrics.hpp"
#include "mode13/materials.hpp"
#include "mode13/pipeline.hpp"
#include "mode13/prepare.hpp"
#include "mode13/ramp_spec.hpp"
#include "mode13/reference.hpp"
#include "mode13/scene.hpp"
#include "mode13/shapes.hpp"

using namespace mode13;

namespace {

MaterialData material(const std::string& name, Vec3d kd) { return {name, kd, "test.mtl", 1}; }

// The built-in cube with one material per face, in the order of `names`.
MeshData coloured_cube(const std::vector<MaterialData>& materials) {
  MeshData cube = builtin_shape("cube");
  cube.materials = materials;
  for (size_t k = 0; k < cube.polygons.size(); ++k)
    cube.polygons[k].material = static_cast<int32_t>(k % materials.size());
  return cube;
}

Vec3d linear_of(Rgb c) {
  return {srgb_to_linear(c.r / 255.0), srgb_to_linear(c.g / 255.0), srgb_to_linear(c.b / 255.0)};
}

}  // namespace

TEST(Materials, ParsesNameEqualsRamp) {
  MaterialChoice c;
  ASSERT_TRUE(parse_material_choice("Body=3", c));
  EXPECT_EQ(c.material, "Body");
  EXPECT_EQ(c.ramp, "3");
  ASSERT_TRUE(parse_material_choice("a=b=grey", c));  // the ramp is after the last '='
  EXPECT_EQ(c.material, "a=b");
  EXPECT_EQ(c.ramp, "grey");
  EXPECT_FALSE(parse_material_choice("Body", c));
  EXPECT_FALSE(parse_material_choice("=3", c));
  EXPECT_FALSE(parse_material_choice("Body=", c));
}

TEST(Materials, FindsRampsByIndexAndByNameIgnoringCase) {
  const Palette p = default_palette();
  EXPECT_EQ(find_ramp(p, "0"), 0);
  EXPECT_EQ(find_ramp(p, "15"), 15);
  EXPECT_EQ(find_ramp(p, "16"), -1);
  EXPECT_EQ(find_ramp(p, "-1"), -1);
  EXPECT_EQ(find_ramp(p, "007"), -1);
  EXPECT_EQ(find_ramp(p, "red"), 1);
  EXPECT_EQ(find_ramp(p, "RED"), 1);
  EXPECT_EQ(find_ramp(p, "Grey"), 0);
  EXPECT_EQ(find_ramp(p, "re"), -1);
  EXPECT_EQ(find_ramp(p, ""), -1);
}

TEST(Materials, OklabOfWhiteAndBlack) {
  const auto white = oklab_from_linear({1, 1, 1});
  EXPECT_NEAR(white[0], 1.0, 1e-4);
  EXPECT_NEAR(white[1], 0.0, 1e-4);
  EXPECT_NEAR(white[2], 0.0, 1e-4);
  const auto black = oklab_from_srgb({0, 0, 0});
  EXPECT_NEAR(black[0], 0.0, 1e-9);
}

TEST(Materials, EachRampsLitColourIsNearestToItself) {
  const Palette p = default_palette();
  for (int r = 0; r < kRamps; ++r)
    EXPECT_EQ(nearest_ramp(p, linear_of(p.colors[palette_index(r, kMaxShade)])), r) << "ramp " << r;
  EXPECT_EQ(nearest_ramp(p, {1, 1, 1}), 0);          // white: grey's lit end
  EXPECT_EQ(nearest_ramp(p, {0.8, 0.02, 0.02}), 1);  // red
  // Out of range components are taken at the nearest end.
  EXPECT_EQ(nearest_ramp(p, {9, 9, 9}), 0);
}

TEST(Materials, AssignsByHandThenByNameThenByNearestColour) {
  const Palette p = default_palette();
  MeshData cube = coloured_cube({material("Grey", {0.9, 0.02, 0.02}),  // named: grey, whatever its Kd
                                 material("Paint", {0.9, 0.75, 0.03}),  // nearest: yellow
                                 material("Trim", {0.9, 0.75, 0.03})});
  cube.polygons[5].material = kNoMaterial;
  const std::vector<MaterialChoice> chosen = {{"trim", "teal"}};  // case-insensitive material
  const std::vector<MaterialRamp> ramps = assign_ramps(cube, p, chosen, false);
  ASSERT_EQ(ramps.size(), 3u);
  EXPECT_EQ(ramps[0].ramp, 0);
  EXPECT_EQ(ramps[0].reason, RampReason::Name);
  EXPECT_EQ(ramps[1].ramp, find_ramp(p, "yellow"));
  EXPECT_EQ(ramps[1].reason, RampReason::Nearest);
  EXPECT_EQ(ramps[2].ramp, find_ramp(p, "teal"));
  EXPECT_EQ(ramps[2].reason, RampReason::Chosen);
  EXPECT_EQ(cube.polygons[0].ramp, 0);
  EXPECT_EQ(cube.polygons[1].ramp, ramps[1].ramp);
  EXPECT_EQ(cube.polygons[2].ramp, ramps[2].ramp);
  EXPECT_EQ(cube.polygons[5].ramp, kObjectRamp);  // no material: the object's ramp
  EXPECT_NE(describe(ramps, p).find("material Paint: ramp 3 (yellow), nearest colour"), std::string::npos)
      << describe(ramps, p);
}

TEST(Materials, AnExplicitRampLeavesOnlyTheChosenMaterials) {
  const Palette p = default_palette();
  MeshData cube = coloured_cube({material("red", {1, 0, 0}), material("Trim", {0, 0, 1})});
  const std::vector<MaterialChoice> chosen = {{"Trim", "5"}};
  assign_ramps(cube, p, chosen, true);
  for (const PolygonData& poly : cube.polygons)
    EXPECT_EQ(poly.ramp, poly.material == 1 ? 5 : kObjectRamp);
}

TEST(Materials, ChoicesThatNameNothingAreUsageErrors) {
  const Palette p = default_palette();
  MeshData cube = coloured_cube({material("Body", {1, 0, 0})});
  const std::vector<MaterialChoice> no_material = {{"Wheel", "3"}};
  EXPECT_THROW(assign_ramps(cube, p, no_material, false), std::invalid_argument);
  for (const char* ramp : {"16", "purple-ish", "-2", ""}) {
    const std::vector<MaterialChoice> bad_ramp = {{"Body", ramp}};
    EXPECT_THROW(assign_ramps(cube, p, bad_ramp, false), std::invalid_argument) << ramp;
  }
  MeshData torus = builtin_shape("torus");
  try {
    assign_ramps(torus, p, no_material, false);
    FAIL() << "a shape without materials took a choice";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no materials"), std::string::npos) << e.what();
  }
}

TEST(Materials, RampsUsed) {
  MeshData data = coloured_cube({material("a", {1, 0, 0}), material("b", {0, 1, 0})});
  for (PolygonData& poly : data.polygons) poly.ramp = poly.material == 0 ? 7 : kObjectRamp;
  const Mesh mesh = prepare_mesh(data, {.vertex_normals = false});
  EXPECT_EQ(ramps_used(mesh, 2), (std::vector<int>{2, 7}));
  EXPECT_EQ(ramps_used(mesh, 7), (std::vector<int>{7}));
  EXPECT_EQ(ramps_used(prepare_mesh(builtin_shape("torus"), {}), 1), (std::vector<int>{1}));
  EXPECT_THROW(ramps_used(mesh, 16), std::invalid_argument);
}

TEST(Materials, SpecFromMaterialsNamesARampPerMaterial) {
  const MeshData cube = coloured_cube({material("Body", {0.8, 0.1, 0.05}), material("grey", {0.02, 0.3, 0.8}),
                                       material("Glass", {0.1, 0.8, 0.7})});
  Warnings merged;
  const RampSpec spec = spec_from_materials(cube, merged);
  EXPECT_TRUE(merged.empty());
  ASSERT_EQ(spec.ramps.size(), 16u);
  const Palette p = build_palette(parse_ramp_spec(format_ramp_spec(spec), "round-trip.toml"));
  EXPECT_EQ(p.ramp_names[1], "Body");
  EXPECT_EQ(p.ramp_names[2], "grey");
  EXPECT_EQ(p.ramp_names[3], "Glass");
  EXPECT_EQ(p.ramp_names[0], "grey (built-in)");  // left over, renamed: "grey" is a material's
  EXPECT_EQ(p.colors[0], (Rgb{0, 0, 0}));         // the background stays black
  const Palette builtin = default_palette();
  for (int r = 4; r < kRamps; ++r) {
    EXPECT_EQ(p.ramp_names[r], builtin.ramp_names[r]);
    for (int s = 0; s < kShadesPerRamp; ++s) EXPECT_EQ(p.colors[palette_index(r, s)], builtin.colors[palette_index(r, s)]);
  }
  // The lit end is the Kd, in sRGB.
  const Rgb lit = p.colors[palette_index(1, kMaxShade)];
  EXPECT_EQ(lit.r, std::lround(255 * linear_to_srgb(0.8)));
  EXPECT_EQ(lit.g, std::lround(255 * linear_to_srgb(0.1)));
  EXPECT_EQ(lit.b, std::lround(255 * linear_to_srgb(0.05)));
  // Rendering with that palette: each material by name.
  MeshData again = cube;
  const std::vector<MaterialRamp> ramps = assign_ramps(again, p, {}, false);
  for (size_t k = 0; k < ramps.size(); ++k) {
    EXPECT_EQ(ramps[k].ramp, k + 1);
    EXPECT_EQ(ramps[k].reason, RampReason::Name);
  }
}

TEST(Materials, SpecFromMaterialsMergesTheNearestBeyondSixteen) {
  std::vector<MaterialData> many;
  for (int k = 0; k < 18; ++k) many.push_back(material("m" + std::to_string(k), {k / 17.0, 0.5, 1 - k / 17.0}));
  many[17].kd = many[3].kd;  // the nearest pair: merged first
  many[17].kd[0] += 1e-3;
  MeshData mesh = builtin_shape("torus");
  mesh.materials = many;
  for (size_t k = 0; k < mesh.polygons.size(); ++k) mesh.polygons[k].material = static_cast<int32_t>(k % many.size());
  Warnings merged;
  const RampSpec spec = spec_from_materials(mesh, merged);
  ASSERT_EQ(merged.size(), 2u);  // 18 into 16: two merges
  EXPECT_NE(merged[0].find("m3, m17"), std::string::npos) << merged[0];
  std::set<std::string> names;
  for (const RampDef& r : spec.ramps) names.insert(r.name);
  EXPECT_EQ(names.size(), 16u);
  EXPECT_EQ(names.count("m17"), 0u);
  EXPECT_NO_THROW(build_palette(parse_ramp_spec(format_ramp_spec(spec), "merged.toml")));
}

TEST(Materials, SpecFromMaterialsUsesOnlyTheMaterialsDrawn) {
  MeshData cube = coloured_cube({material("Used", {1, 0, 0})});
  cube.materials.push_back(material("Unused", {0, 1, 0}));
  Warnings merged;
  const RampSpec spec = spec_from_materials(cube, merged);
  EXPECT_EQ(spec.ramps[1].name, "Used");
  EXPECT_EQ(spec.ramps[2].name, default_ramp_spec().ramps[2].name);
  MeshData bare = builtin_shape("cube");
  EXPECT_THROW(spec_from_materials(bare, merged), LoadError);
}

// Each pixel takes its polygon's ramp, and its shade is the one the uncoloured mesh draws:
// the colour is the polygon's alone, the light the vertex's (shared across ramps).
TEST(Materials, EachPixelTakesItsPolygonsRampAndKeepsItsShade) {
  auto frame = std::make_unique<Frame>();
  auto plain = std::make_unique<Frame>();
  auto single = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  Workspace work;
  for (const char* shape : {"cube", "sphere", "torus"}) {
    for (const Shading shading : {Shading::Flat, Shading::Gouraud}) {
      MeshData data = builtin_shape(shape);
      const Mesh uncoloured = prepare_mesh(data, {});
      for (size_t k = 0; k < data.polygons.size(); ++k) data.polygons[k].ramp = static_cast<uint8_t>(2 + k % 7);
      const Mesh coloured = prepare_mesh(data, {});
      std::set<int> seen;  // over every pose (the cube may show one face at a time)
      for (int pose = 0; pose < 12; ++pose) {
        SceneOptions o;
        o.shading = shading;
        o.yaw = 37.0 * pose;
        o.pitch = 23.0 * pose;
        const DrawParams params = draw_params(o, pose);
        render_frame(uncoloured, params, 0, *plain, *depth, work);
        render_frame(coloured, params, 0, *frame, *depth, work);
        int drawn = 0;
        for (int i = 0; i < kFramePixels; ++i) {
          ASSERT_EQ(frame->pixels[i] == 0, plain->pixels[i] == 0) << shape << " pixel " << i;
          ASSERT_EQ(frame->pixels[i] % 16, plain->pixels[i] % 16) << shape << " pixel " << i;
          if (plain->pixels[i] == 0) continue;
          ++drawn;
          seen.insert(frame->pixels[i] / 16);
        }
        EXPECT_GT(drawn, 100);
      }
      EXPECT_GE(seen.size(), std::min<size_t>(data.polygons.size(), 7) - 1) << shape;
      for (int r : seen) EXPECT_TRUE(r >= 2 && r <= 8) << r;
      // Which polygon drew a pixel: draw one polygon in ramp 15, every other in ramp 14.
      SceneOptions o;
      o.shading = shading;
      o.yaw = 30;
      o.pitch = 20;
      const DrawParams params = draw_params(o, 0);
      render_frame(coloured, params, 0, *frame, *depth, work);
      const size_t probes = std::min<size_t>(data.polygons.size(), 24);
      for (size_t k = 0; k < probes; ++k) {
        MeshData one = data;
        for (size_t j = 0; j < one.polygons.size(); ++j) one.polygons[j].ramp = j == k ? 15 : 14;
        render_frame(prepare_mesh(one, {}), params, 0, *single, *depth, work);
        for (int i = 0; i < kFramePixels; ++i) {
          if (single->pixels[i] / 16 != 15) continue;
          ASSERT_EQ(frame->pixels[i] / 16, data.polygons[k].ramp) << shape << " polygon " << k;
        }
      }
    }
  }
}

TEST(Materials, AMeshWithoutMaterialsDrawsInTheObjectsRamp) {
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  Workspace work;
  const Mesh mesh = prepare_mesh(builtin_shape("torus"), {});
  for (const Polygon& p : mesh.polygons) ASSERT_EQ(p.ramp, kObjectRamp);
  SceneOptions o;
  o.ramp = 9;
  render_frame(mesh, draw_params(o, 3), 0, *frame, *depth, work);
  int drawn = 0;
  for (uint8_t v : frame->pixels) {
    if (v == 0) continue;
    ++drawn;
    EXPECT_EQ(v / 16, 9);
  }
  EXPECT_GT(drawn, 1000);
}

// The reference renderer takes the polygons' ramps, and the engine's frame agrees with it
// wherever both draw (a polygon's pixels may differ only where the two disagree on coverage).
TEST(Materials, TheReferenceTakesEachPolygonsRamp) {
  MeshData data = builtin_shape("sphere");
  for (size_t k = 0; k < data.polygons.size(); ++k) data.polygons[k].ramp = static_cast<uint8_t>(k % 5 == 0 ? kObjectRamp : 1 + k % 15);
  const Mesh mesh = prepare_mesh(data, {});
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  Workspace work;
  for (int pose = 0; pose < 6; ++pose) {
    SceneOptions o;
    o.yaw = 50.0 * pose;
    o.pitch = 31.0 * pose;
    o.ramp = 4;
    render_frame(mesh, draw_params(o, 0), 0, *frame, *depth, work);
    ReferenceScene scene;
    scene.mesh = &data;
    scene.yaw = o.yaw;
    scene.pitch = o.pitch;
    scene.ramp = 4;
    const ReferenceFrame reference = render_reference(scene);
    const FrameError error = compare_images(shade_image(*frame), reference.image);
    EXPECT_GT(error.covered_both, 5000);
    // Pixels on an edge between two polygons may be given to either by rounding.
    EXPECT_LT(error.ramp_mismatch, error.covered_both / 50) << "pose " << pose;
    int ramp4 = 0;
    for (int i = 0; i < kFramePixels; ++i) ramp4 += reference.image.covered[i] && reference.image.ramp[i] == 4;
    EXPECT_GT(ramp4, 100);  // the object's ramp where a polygon has none
  }
}
