// Hostile input to the loaders (issue 28): inputs built to crash, hang or exhaust memory are
// refused early with FILE:LINE, or loaded right, within bounds written in docs/limits.md.
#include <gtest/gtest.h>

#include <strings.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <string>

#include "mode13/materials.hpp"
#include "mode13/obj.hpp"
#include "mode13/palette.hpp"
#include "mode13/prepare.hpp"
#include "mode13/ramp_spec.hpp"
#include "mode13/scene_file.hpp"
#include "shown.hpp"
#include "support.hpp"
#include "toml_support.hpp"

using namespace mode13;

namespace {

// How deep below `node` its deepest value lies, as toml_depth counts: a table's values (of
// any kind) one deeper than the table, an array's tables and arrays one deeper than it.
int tree_depth(const toml::node& node) {
  int deepest = 0;
  if (const toml::table* t = node.as_table()) {
    for (auto&& [key, value] : *t) deepest = std::max(deepest, 1 + tree_depth(value));
  } else if (const toml::array* a = node.as_array()) {
    for (const toml::node& value : *a)
      if (value.is_table() || value.is_array()) deepest = std::max(deepest, 1 + tree_depth(value));
  }
  return deepest;
}

std::string repeat(const std::string& s, int n) {
  std::string out;
  for (int i = 0; i < n; ++i) out += s;
  return out;
}

std::string load_error(const std::function<void()>& load) {
  try {
    load();
  } catch (const LoadError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(TomlDepth, MeasuresWhatTomlPlusPlusBuilds) {
  const char* const documents[] = {
      "a = 1\n",
      "a.b.c = 1\n",
      "[a.b]\nc = 1\n",
      "[a]\nb.c.d = 'x.y.z'\n",
      "[[a.b]]\nc = 1\n[[a.b]]\nd = [1, [2, [3]]]\n",
      "a = { b = { c.d = 1 }, e = [ { f = 1 } ] }\n",
      "\"a.b\".c = 1  # a quoted part's dot is text: 2 deep\n",
      "'x.y'.z = '''\n[not.a.header]\n'''\nw = \"\"\"\na.b.c = \\\"\n\"\"\"\n",
      "a = [\n  [1, 2],  # comment [ with ] brackets\n  [3, [4]],\n]\n",
      "[ a . b . c ]\nd = 1\n",
      "a = \"[{\"\nb = '{['\n",
      "",
      "# just a comment\n",
  };
  for (const char* text : documents) {
    const toml::table root = toml::parse(text);
    EXPECT_EQ(toml_support::toml_depth(text).depth, tree_depth(root)) << text;
  }
}

// Random valid documents: dotted and quoted keys, headers, arrays of tables, inline tables,
// nested arrays, and strings of every kind holding brackets, dots, quotes and line ends.
class RandomToml {
 public:
  explicit RandomToml(unsigned seed) : rng_(seed) {}

  std::string document() {
    std::string text;
    for (int k = pick(6); k >= 0; --k) text += key() + " = " + value(0) + "\n";
    for (int h = pick(4); h >= 0; --h) {
      text += pick(2) ? "[" + key() + "]\n" : "[[" + key() + "]]\n";
      for (int k = pick(4); k >= 0; --k) text += key() + " = " + value(0) + "  # [a.b] {c}\n";
    }
    return text;
  }

 private:
  int pick(int n) { return static_cast<int>(rng_() % static_cast<unsigned>(n)); }
  std::string name() {
    const std::string n = "k" + std::to_string(++names_);
    switch (pick(4)) {
      case 0: return "\"" + n + ".q[\"";
      case 1: return "'" + n + ".{'";
      default: return n;
    }
  }
  std::string key() {
    std::string k = name();
    for (int i = pick(4); i > 0; --i) k += (pick(2) ? "." : " . ") + name();
    return k;
  }
  std::string value(int depth) {
    switch (depth > 6 ? pick(5) : pick(8)) {
      case 0: return std::to_string(pick(1000)) + ".5";
      case 1: return R"("a.b[c]{d}\"e")";
      case 2: return "'x[y.z'";
      case 3: return "\"\"\"\n[not.a.table]\n\"\\\"\"\\\n  x\"\"\"";
      case 4: return "'''\n{ ]] '' ['''";
      case 5: {
        std::string a = "[";
        for (int i = pick(4); i > 0; --i) a += value(depth + 1) + (pick(2) ? ",\n  " : ", ");
        return a + "]";
      }
      default: {
        std::string t = "{";
        for (int i = pick(3); i > 0; --i) t += (t.size() > 1 ? ", " : " ") + key() + " = " + value(depth + 1);
        return t + " }";
      }
    }
  }
  std::mt19937 rng_;
  int names_ = 0;
};

TEST(TomlDepth, MeasuresRandomDocumentsAsTheyParse) {
  RandomToml random(28);
  for (int i = 0; i < 2000; ++i) {
    const std::string text = random.document();
    toml::table root;
    try {
      root = toml::parse(text);
    } catch (const toml::parse_error& e) {
      FAIL() << "the generator wrote invalid TOML: " << e.description() << "\n" << text;
    }
    ASSERT_EQ(toml_support::toml_depth(text).depth, tree_depth(root)) << text;
  }
}

TEST(TomlDepth, NamesTheLineWhereTheDepthIsReached) {
  const std::string text = "a = 1\n[b]\nc = 2\nd.e.f.g = 3\n";
  const toml_support::TomlDepth d = toml_support::toml_depth(text);
  EXPECT_EQ(d.depth, 5);
  EXPECT_EQ(d.line, 4);
}

// Each of these overflowed toml++'s stack (SIGSEGV) at some 50 000 levels; they are refused
// before parsing, by scene files and ramp specs alike, naming the line.
TEST(TomlDepth, DeepDocumentsAreRefusedBeforeParsing) {
  constexpr int kLevels = 60000;
  const std::string documents[] = {
      "a" + repeat(".a", kLevels) + " = 1\n",
      "[a" + repeat(".a", kLevels) + "]\n",
      "[[a" + repeat(".a", kLevels) + "]]\n",
      "\n\nx = " + repeat("[", kLevels) + repeat("]", kLevels) + "\n",
      "x = " + repeat("{a=", kLevels) + "1" + repeat("}", kLevels) + "\n",
      "x = " + repeat("{a.b.c.d=", kLevels / 4) + "1" + repeat("}", kLevels / 4) + "\n",
  };
  for (const std::string& text : documents) {
    const std::string scene = load_error([&] { parse_scene_file(text, "deep.toml"); });
    EXPECT_NE(scene.find("deep.toml:"), std::string::npos) << scene.substr(0, 200);
    EXPECT_NE(scene.find("nested at most 64 deep"), std::string::npos) << scene.substr(0, 200);
    EXPECT_LT(scene.size(), 200u);
    const std::string spec = load_error([&] { parse_ramp_spec(text, "deep.toml"); });
    EXPECT_NE(spec.find("deep.toml:"), std::string::npos) << spec.substr(0, 200);
    EXPECT_NE(spec.find("nested at most 64 deep"), std::string::npos) << spec.substr(0, 200);
  }
  // The line of the deepest point: the third.
  EXPECT_NE(load_error([&] { parse_scene_file(documents[3], "deep.toml"); }).find("deep.toml:3:"),
            std::string::npos);
}

TEST(TomlDepth, TheLimitItselfStillParses) {
  const std::string at_limit = "a" + repeat(".a", toml_support::kMaxTomlDepth - 1) + " = 1\n";
  EXPECT_EQ(toml_support::toml_depth(at_limit).depth, toml_support::kMaxTomlDepth);
  // Parsed, then refused as a scene for its unknown key, not for its depth.
  const std::string message = load_error([&] { parse_scene_file(at_limit, "limit.toml"); });
  EXPECT_NE(message.find("unknown key 'a'"), std::string::npos) << message;
  const std::string beyond = "a" + repeat(".a", toml_support::kMaxTomlDepth) + " = 1\n";
  EXPECT_NE(load_error([&] { parse_scene_file(beyond, "limit.toml"); }).find("nested 65 deep"),
            std::string::npos);
}

// 64 objects of one OBJ, spelled four ways, share one mesh (each once took its own copy:
// gigabytes for a large file), and draw exactly what 64 meshes loaded apart draw.
TEST(SceneMeshes, ObjectsOfOneFileShareOneMesh) {
  mode13::testing::TempDir dir;
  std::filesystem::create_directory(dir / "sub");
  std::filesystem::copy_file(std::string(MODE13_SOURCE_DIR) + "/assets/l_prism.obj", dir / "prism.obj");
  const std::string spellings[] = {"prism.obj", "./prism.obj", "sub/../prism.obj", dir / "prism.obj"};
  std::string text = "[light]\npoint = [1, 2, 2]\n";
  for (int k = 0; k < kMaxSceneObjects; ++k) {
    char object[200];
    std::snprintf(object, sizeof object, "[[object]]\nmesh = \"%s\"\nposition = [%.2f, %.2f, -9]\nangles = [%d, %d, 0]\n",
                  spellings[k % 4].c_str(), (k % 8 - 3.5) * 1.1, (k / 8 - 3.5) * 0.8, k * 7, k * 3);
    text += object;
  }
  const SceneFile scene = parse_scene_file(text, dir / "many.toml");
  Warnings warnings;
  const SceneMeshes shared = load_scene_file_meshes(scene, warnings);
  ASSERT_EQ(shared.meshes.size(), 1u);
  ASSERT_EQ(shared.size(), scene.objects.size());

  SceneMeshes apart;
  for (const SceneObject& o : scene.objects) {
    MeshData data = load_obj(o.mesh_path, warnings);
    fit_unit(data);
    assign_ramps(data, default_palette(), {}, false);
    apart.of_object.push_back(static_cast<uint32_t>(apart.meshes.size()));
    apart.meshes.push_back(prepare_mesh(data));
  }
  auto frame_of = [&](const SceneMeshes& meshes) {
    auto frame = std::make_unique<Frame>();
    auto depth = std::make_unique<DepthBuffer>();
    Workspace work;
    render_scene(scene_items(scene, meshes, 3), 0, *frame, *depth, work);
    return std::string(frame->pixels.begin(), frame->pixels.end());
  };
  const std::string frame = frame_of(shared);
  EXPECT_EQ(frame, frame_of(apart));
  EXPECT_GT(std::count_if(frame.begin(), frame.end(), [](char c) { return c != 0; }), 5000);
}

// Loaded otherwise, the same file is two meshes: flat and Gouraud (vertex normals), fitted
// and not, whole in one ramp and by its materials.
TEST(SceneMeshes, ObjectsLoadedOtherwiseHaveTheirOwn) {
  const std::string obj = std::string(MODE13_SOURCE_DIR) + "/assets/colour_cube.obj";
  const std::string base = "[[object]]\nmesh = \"" + obj + "\"\nposition = [0, 0, -5]\n";
  const std::string variants[] = {"", "shading = \"flat\"\n", "fit = false\n", "ramp = 3\n",
                                  "materials = { Right = 5 }\n", "shading = \"flat\"\n"};
  std::string text;
  for (const std::string& v : variants) text += base + v;
  Warnings warnings;
  const SceneMeshes meshes = load_scene_file_meshes(parse_scene_file(text, "variants.toml"), warnings);
  EXPECT_EQ(meshes.meshes.size(), 5u);
  EXPECT_EQ(meshes.of_object.back(), meshes.of_object[1]);  // the second flat one shares the first's
}

namespace {

// A flat grid of at least `triangles` triangles, two a cell of 1000 columns, as OBJ text.
std::string grid_obj(size_t triangles, double z) {
  const size_t columns = 1000, rows = (triangles + 2 * columns - 1) / (2 * columns);
  std::string text;
  char line[96];
  for (size_t r = 0; r <= rows; ++r) {
    for (size_t c = 0; c <= columns; ++c) {
      std::snprintf(line, sizeof line, "v %.3f %.3f %.1f\n", static_cast<double>(c) * 0.001,
                    static_cast<double>(r) * 0.001, z);
      text += line;
    }
  }
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < columns; ++c) {
      const size_t a = r * (columns + 1) + c + 1, b = a + 1, d = a + columns + 1, e = d + 1;
      std::snprintf(line, sizeof line, "f %zu %zu %zu\nf %zu %zu %zu\n", a, b, e, a, e, d);
      text += line;
    }
  }
  return text;
}

}  // namespace

TEST(SceneMeshes, AScenesDistinctMeshesAreBoundedInAll) {
  mode13::testing::TempDir dir;
  const size_t half = kMaxScenePolygons / 2 + 1;  // 502 000: two grids of 251 rows
  dir.write("a.obj", grid_obj(half, 0));
  dir.write("b.obj", grid_obj(half, 0.5));
  const std::string text = "[[object]]\nmesh = \"a.obj\"\n\n[[object]]\nmesh = \"a.obj\"\nposition = [1, 0, -4]\n\n"
                           "[[object]]\nmesh = \"b.obj\"\n";
  Warnings warnings;
  const std::string message = load_error([&] { load_scene_file_meshes(parse_scene_file(text, dir / "big.toml"), warnings); });
  EXPECT_NE(message.find(dir / "big.toml:8: the scene's meshes hold " + std::to_string(2 * 502000) + " polygons"),
            std::string::npos) << message;
}

namespace {

// spec_from_materials' merging as it is specified: every pair searched each time (the O(N^3)
// form it once had), ties to the first pair in order. Returns each group's member names.
std::vector<std::vector<std::string>> merged_by_search(const std::vector<MaterialData>& materials) {
  struct Group {
    std::vector<std::string> names;
    Vec3d linear;
  };
  std::vector<Group> groups;
  for (const MaterialData& m : materials) groups.push_back({{m.name}, m.kd});
  const auto d2 = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]);
  };
  while (groups.size() > static_cast<size_t>(kRamps)) {
    size_t a = 0, b = 1;
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < groups.size(); ++i)
      for (size_t j = i + 1; j < groups.size(); ++j) {
        const double d = d2(oklab_from_linear(groups[i].linear), oklab_from_linear(groups[j].linear));
        if (d < best) best = d, a = i, b = j;
      }
    const double na = static_cast<double>(groups[a].names.size()), nb = static_cast<double>(groups[b].names.size());
    for (int c = 0; c < 3; ++c) groups[a].linear[c] = (groups[a].linear[c] * na + groups[b].linear[c] * nb) / (na + nb);
    groups[a].names.insert(groups[a].names.end(), groups[b].names.begin(), groups[b].names.end());
    groups.erase(groups.begin() + static_cast<std::ptrdiff_t>(b));
  }
  std::vector<std::vector<std::string>> out;
  for (const Group& g : groups) out.push_back(g.names);
  return out;
}

MeshData mesh_of_materials(const std::vector<MaterialData>& materials) {
  MeshData mesh;
  mesh.source = "many.obj";
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.materials = materials;
  for (size_t k = 0; k < materials.size(); ++k)
    mesh.polygons.push_back({{0, 1, 2}, static_cast<int>(k + 1), static_cast<int32_t>(k)});
  return mesh;
}

// The merged groups as spec_from_materials reports them: one line of `merged` per group of
// more than one ("materials A, B share ramp …"), the rest alone.
std::vector<std::string> reported_groups(const Warnings& merged) {
  std::vector<std::string> out;
  for (const std::string& line : merged) out.push_back(line.substr(0, line.find(" share ramp")));
  return out;
}

}  // namespace

TEST(FromObj, MergesTheNearestColoursAsSearchingEveryPairDoes) {
  std::mt19937 rng(2028);
  for (int round = 0; round < 40; ++round) {
    // Colours on a coarse grid (so that many pairs tie) or anywhere.
    const bool coarse = round % 2 == 0;
    const int count = 17 + static_cast<int>(rng() % 90);
    std::vector<MaterialData> materials;
    for (int k = 0; k < count; ++k) {
      Vec3d kd;
      for (double& c : kd) c = coarse ? static_cast<double>(rng() % 4) / 3 : static_cast<double>(rng() % 1000) / 999;
      materials.push_back({"m" + std::to_string(k), kd, "many.mtl", k + 1});
    }
    Warnings merged;
    spec_from_materials(mesh_of_materials(materials), merged);
    std::vector<std::string> expected;
    for (const auto& group : merged_by_search(materials))
      if (group.size() > 1) expected.push_back("materials " + listed(group));
    ASSERT_EQ(reported_groups(merged), expected) << "round " << round;
  }
}

// 2000 materials took over a minute when every pair was searched at every merge.
TEST(FromObj, TwoThousandMaterialsMergeIntoSixteenRamps) {
  std::vector<MaterialData> materials;
  for (int k = 0; k < 2000; ++k)
    materials.push_back({"m" + std::to_string(k), {(k % 13) / 12.0, (k % 7) / 6.0, (k % 101) / 100.0}, "many.mtl", k + 1});
  Warnings merged;
  const RampSpec spec = spec_from_materials(mesh_of_materials(materials), merged);
  EXPECT_EQ(spec.ramps.size(), 16u);
  // "materials a, b, … h and N more share ramp R (…)": every material in one group or alone.
  size_t members = 16 - merged.size();
  for (const std::string& line : merged) {
    const std::string names = line.substr(0, line.find(" share"));
    members += std::count(names.begin(), names.end(), ',') + 1;
    if (const size_t more = names.find(" and "); more != std::string::npos) members += std::stoul(names.substr(more + 5));
    EXPECT_LT(line.size(), 500u);
  }
  EXPECT_EQ(members, 2000u);
}

TEST(RampNames, MadeFromAnyTextTheyAreValidAndUnique) {
  EXPECT_EQ(ramp_name_from("red", {}, "x"), "red");
  EXPECT_EQ(ramp_name_from("caf\xE9", {}, "x"), "caf\xC3\xA9");          // Latin-1 é as UTF-8
  EXPECT_EQ(ramp_name_from("a\tb\x01" "c", {}, "x"), "a b c");           // control characters
  EXPECT_EQ(ramp_name_from("", {}, "ramp 3"), "ramp 3");
  const std::string long_name = std::string(31, 'a') + "\xC3\xA9";  // é would end at byte 33
  EXPECT_EQ(ramp_name_from(long_name, {}, "x"), std::string(31, 'a'));
  const std::vector<std::string> taken = {"Red", "red 2"};
  EXPECT_EQ(ramp_name_from("RED", taken, "x"), "RED 3");
  const std::vector<std::string> full = {std::string(32, 'Z')};
  EXPECT_EQ(ramp_name_from(std::string(32, 'z'), full, "x"), std::string(30, 'z') + " 2");
  // Random bytes, and names that collide: always valid, never one taken.
  std::mt19937 rng(28);
  std::vector<std::string> names;
  for (int i = 0; i < 3000; ++i) {
    std::string text(rng() % 48, '\0');
    for (char& c : text) c = static_cast<char>(i % 3 == 0 ? 'a' + rng() % 2 : rng());
    const std::string name = ramp_name_from(text, names, "ramp");
    ASSERT_TRUE(is_ramp_name(name)) << name;
    for (const std::string& t : names) ASSERT_FALSE(strcasecmp(t.c_str(), name.c_str()) == 0) << name;
    if (names.size() < 200) names.push_back(name);
  }
}

// What palette convert writes from a .gpl of awkward colour names, palette check reads.
TEST(RampNames, ASpecWrittenFromAnyPaletteReadsBack) {
  std::string gpl = "GIMP Palette\nName: awkward\n#\n";
  const char* const names[] = {"ramp 5", "", "caf\xE9", "tab\there", "\x01\x02", "ramp 5",
                               "ramp 1", "\xE2\x82", "", "RAMP 5", "x", "y", "z", "w", "v", "u"};
  for (int i = 0; i < 256; ++i) gpl += "0 0 " + std::to_string(i) + " " + (i % 16 == 0 ? names[i / 16] : "") + "\n";
  const Palette palette = parse_palette(gpl, "awkward.gpl");
  const RampSpec spec = spec_from_palette(palette);
  const RampSpec again = parse_ramp_spec(format_ramp_spec(spec), "again.toml");
  EXPECT_EQ(again, spec);
  EXPECT_EQ(build_palette(again).colors, palette.colors);
}

// A UTF-8 byte order mark before the first record silently dropped the first vertex.
TEST(ObjLimits, AByteOrderMarkIsSkipped) {
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nmtllib m.mtl\nusemtl A\nf 1 2 3\n";
  const MtlReader read_mtl = [](const std::string&) {
    return MtlText{true, "m.mtl", "\xEF\xBB\xBFnewmtl A\nKd 1 0 0\n"};
  };
  Warnings warnings;
  const MeshData plain = parse_obj(obj, "plain.obj", warnings, read_mtl);
  const MeshData marked = parse_obj("\xEF\xBB\xBF" + obj, "marked.obj", warnings, read_mtl);
  EXPECT_EQ(marked.positions, plain.positions);
  ASSERT_EQ(marked.materials.size(), 1u);
  EXPECT_EQ(marked.materials[0].name, "A");
  EXPECT_EQ(marked.polygons[0].material, 0);
  EXPECT_TRUE(warnings.empty()) << warnings[0];
}

// Files within the size limit but of tens of millions of records were refused only after
// parsing them whole (3.6 GB before std::bad_alloc): now at the first record too many.
TEST(ObjLimits, VerticesAndPolygonsAreCountedAsTheyAreRead) {
  Warnings warnings;
  std::string vertices;
  for (size_t i = 0; i <= kMaxPositions; ++i) vertices += "v 0 0 0\n";
  EXPECT_EQ(load_error([&] { parse_obj(vertices + "f 1 2 3\n", "v.obj", warnings); }),
            "v.obj:1000001: more than 1000000 vertices (expected at most 1000000)");
  std::string faces = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (size_t i = 0; i <= kMaxPolygons; ++i) faces += i % 2 ? "f 1 2 3\n" : "f -3 -2 -1 # the general path\n";
  EXPECT_EQ(load_error([&] { parse_obj(faces, "f.obj", warnings); }),
            "f.obj:1000004: more than 1000000 polygons (expected at most 1000000)");
}

TEST(ObjLimits, CornersAreBoundedPerFaceAndInAll) {
  std::string corners;
  for (size_t i = 1; i < kMaxFaceCorners; ++i) corners += i % 2 ? " 2" : " 1";
  // Whole faces of the most corners a face may have, until the corners in all are too many.
  std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const size_t faces = kMaxCorners / kMaxFaceCorners + 1;
  for (size_t i = 0; i < faces; ++i) text += "f 3" + corners + "\n";
  Warnings warnings;
  EXPECT_EQ(load_error([&] { parse_obj(text, "c.obj", warnings); }),
            "c.obj:" + std::to_string(3 + faces) + ": more than 16000000 polygon corners in all (expected at most 16000000)");

  // One face of ten million corners is read to its end and dropped; the rest loads.
  std::string huge = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf";
  for (int i = 0; i < 10'000'000; ++i) huge += i % 3 == 0 ? " 1" : i % 3 == 1 ? " 2" : " 3";
  huge += "\nf 1 2 4\n";
  warnings.clear();
  const MeshData mesh = parse_obj(huge, "h.obj", warnings);
  ASSERT_EQ(mesh.polygons.size(), 1u);
  EXPECT_EQ(mesh.polygons[0].line, 6);
  ASSERT_FALSE(warnings.empty());
  EXPECT_EQ(warnings[0], "h.obj:5: face with 10000000 corners dropped (expected at most 4096)");
  // A bad index anywhere in it is still an error.
  EXPECT_NE(load_error([&] { parse_obj(huge.substr(0, huge.size() - 12) + " 9\n", "h.obj", warnings); })
                .find("h.obj:5: vertex index 9 out of range"),
            std::string::npos);
}

TEST(MtlLimits, MaterialsAreCountedAsTheyAreRead) {
  std::string mtl;
  for (size_t i = 0; i <= kMaxMaterials; ++i) mtl += "newmtl m" + std::to_string(i) + "\nKd 0.5 0.5 0.5\n";
  Warnings warnings;
  EXPECT_EQ(load_error([&] { parse_mtl(mtl, "big.mtl", warnings); }),
            "big.mtl:" + std::to_string(2 * kMaxMaterials + 1) + ": more than 16384 materials (expected at most 16384)");
  // Libraries of fewer each, but more in all.
  const std::string half = mtl.substr(0, mtl.find("newmtl m" + std::to_string(kMaxMaterials / 2 + 1) + "\n"));
  const MtlReader read_mtl = [&](const std::string& library) {
    std::string text = half;
    for (size_t at = 0; (at = text.find("newmtl m", at)) != std::string::npos; at += 8) text.insert(at + 7, library);
    return MtlText{true, library, text};
  };
  const std::string obj = "mtllib a b\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_NE(load_error([&] { parse_obj(obj, "two.obj", warnings, read_mtl); }).find("b:"), std::string::npos);
}

// A library named again under other spellings was read again each time (and each of its
// materials warned of as defined again).
TEST(MtlLimits, ALibraryIsReadOnceHoweverItIsNamed) {
  mode13::testing::TempDir dir;
  std::filesystem::create_directory(dir / "sub");
  dir.write("a.mtl", "newmtl A\nKd 1 0 0\nnewmtl B\nKd 0 1 0\n");
  std::string names;
  for (const char* name : {"a.mtl", "./a.mtl", "././a.mtl", "sub/../a.mtl"}) names += std::string(" ") + name;
  dir.write("m.obj", "mtllib" + names + "\nmtllib a.mtl ./a.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl B\nf 1 2 3\n");
  Warnings warnings;
  const MeshData mesh = load_obj(dir / "m.obj", warnings);
  EXPECT_EQ(mesh.materials.size(), 2u);
  EXPECT_EQ(mesh.polygons[0].material, 1);
  EXPECT_TRUE(warnings.empty()) << warnings[0];
}

TEST(MtlLimits, LibrariesAreBounded) {
  std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  for (size_t i = 0; i <= kMaxMaterialLibraries; ++i) obj += "mtllib lib" + std::to_string(i) + ".mtl lib0.mtl\n";
  const MtlReader none = [](const std::string& library) { return MtlText{false, library + ": not here", {}}; };
  Warnings warnings;
  EXPECT_EQ(load_error([&] { parse_obj(obj, "libs.obj", warnings, none); }),
            "libs.obj:69: more than 64 material libraries (expected at most 64)");
}

namespace {

// `count` spiral bands of `corners` corners each, side by side: out along one Archimedean
// spiral of six turns, back along another just inside it — non-convex polygons that took
// ear clipping O(n^3) (10 s for one of 4096 corners).
std::string spirals_obj(int count, int corners) {
  std::string text;
  char line[96];
  const int half = corners / 2;
  for (int s = 0; s < count; ++s) {
    for (int side = 0; side < 2; ++side) {
      for (int k = 0; k < half; ++k) {
        const int at = side == 0 ? k : half - 1 - k;
        const double t = at * 12 * 3.14159265358979 / (half - 1), r = 0.2 + 0.1 * t - side * 0.05;
        std::snprintf(line, sizeof line, "v %.6f %.6f 0\n", r * std::cos(t) + s * 20, r * std::sin(t));
        text += line;
      }
    }
  }
  for (int s = 0; s < count; ++s) {
    text += "f";
    for (int k = 1; k <= 2 * half; ++k) text += " " + std::to_string(s * 2 * half + k);
    text += "\n";
  }
  return text;
}

double area_xy(const MeshData& m, const std::vector<uint32_t>& c) {
  double a = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    const Vec3d& p = m.positions[c[i]];
    const Vec3d& q = m.positions[c[(i + 1) % c.size()]];
    a += (p[0] * q[1] - p[1] * q[0]) / 2;
  }
  return a;
}

}  // namespace

TEST(EarClipping, SpiralsOfFourThousandCornersSplitWhole) {
  const std::string text = spirals_obj(8, 4096);
  Warnings warnings;
  const MeshData read = parse_obj(text, "spirals.obj", warnings);  // cleaned: split
  ASSERT_EQ(read.polygons.size(), 8u * 4094);
  double split = 0, expected = 0;
  for (const PolygonData& p : read.polygons) split += area_xy(read, p.corners);
  for (int s = 0; s < 8; ++s) {
    std::vector<uint32_t> c(4096);
    for (uint32_t k = 0; k < 4096; ++k) c[k] = static_cast<uint32_t>(s * 4096) + k;
    expected += area_xy(read, c);
  }
  EXPECT_NEAR(split, expected, 1e-9 * expected);
  ASSERT_EQ(warnings.size(), 8u);
  EXPECT_EQ(warnings[0], "spirals.obj:32769: non-convex polygon split into 4094 triangles");
}

// The splits of one file are bounded in all (a spiral takes some 8.7 M of the 2^30 tests, a
// few seconds for them all): beyond, polygons are dropped, and say why. Fifty such spirals
// took more than two minutes.
TEST(EarClipping, AFilesSplitsAreBoundedInAll) {
  Warnings warnings;
  const MeshData read = parse_obj(spirals_obj(130, 4096), "many.obj", warnings);
  const auto dropped = std::count_if(warnings.begin(), warnings.end(), [](const std::string& w) {
    return w.find("non-convex polygon dropped: splitting the file's polygons takes more than 1073741824 corner tests") !=
           std::string::npos;
  });
  EXPECT_GT(dropped, 0);
  EXPECT_LT(dropped, 20);
  EXPECT_EQ(read.polygons.size(), static_cast<size_t>(130 - dropped) * 4094);
}

TEST(Warnings, OfOneKindTheFirstFewThenACount) {
  const Warnings warnings = {
      "a.obj:3: zero-area polygon dropped",
      "a.obj:4: non-convex polygon split into 2 triangles",
      "a.obj:5: zero-area polygon dropped",
      "a.obj:6: zero-area polygon dropped",
      "a.obj:7: non-convex polygon split into 12 triangles",
      "a.obj:8: zero-area polygon dropped",
      "b.obj:9: zero-area polygon dropped",
      "a.obj:10: zero-area polygon dropped",
      "C:\\odd:name.obj:11: usemtl `x`: no such material",
      "C:\\odd:name.obj:12: usemtl `y`: no such material",
      "C:\\odd:name.obj:13: usemtl `z`: no such material",
      "C:\\odd:name.obj:14: usemtl `w`: no such material",
      "a scene-wide warning",
      "a scene-wide warning",
      "a scene-wide warning",
      "a scene-wide warning",
  };
  const Warnings expected = {
      "a.obj:3: zero-area polygon dropped",
      "a.obj:4: non-convex polygon split into 2 triangles",
      "a.obj:5: zero-area polygon dropped",
      "a.obj: 3 more like it, lines 6 to 10",
      "a.obj:7: non-convex polygon split into 12 triangles",
      "b.obj:9: zero-area polygon dropped",
      "C:\\odd:name.obj:11: usemtl `x`: no such material",
      "C:\\odd:name.obj:12: usemtl `y`: no such material",
      "C:\\odd:name.obj: 2 more like it, lines 13 to 14",
      "a scene-wide warning",
      "a scene-wide warning",
      "a scene-wide warning",
      "a scene-wide warning",
  };
  EXPECT_EQ(grouped_warnings(warnings), expected);
}

// Blender writes an empty material slot as `newmtl ` and uses it with `usemtl `: the mesh
// loads, its polygons in the object's ramp, with one warning (it was refused).
TEST(Warnings, AnEmptyMaterialSlotLoadsWithOneWarning) {
  const MtlReader read_mtl = [](const std::string&) {
    return MtlText{true, "m.mtl", "newmtl \nKd 0.8 0.8 0.8\nnewmtl A\nKd 1 0 0\n"};
  };
  Warnings warnings;
  const MeshData mesh = parse_obj("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nusemtl \nf 1 2 3\nusemtl A\nf 2 4 3\n",
                                  "empty_mat.obj", warnings, read_mtl);
  ASSERT_EQ(mesh.materials.size(), 1u);
  EXPECT_EQ(mesh.polygons[0].material, kNoMaterial);
  EXPECT_EQ(mesh.polygons[1].material, 0);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "m.mtl:1: `newmtl` without a name (an empty material slot): its polygons take the object's ramp");
}

TEST(SceneOptions, NonFiniteAnglesAndHugeLengthsAreNamedErrors) {
  EXPECT_THROW(angle_from_degrees(std::nan("")), std::invalid_argument);
  EXPECT_THROW(angle_from_degrees(-INFINITY), std::invalid_argument);
  EXPECT_EQ(angle_from_degrees(90).raw, 1u << 30);
  try {
    pos_from_units(1e300);
    ADD_FAILURE() << "1e300 units accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_LT(std::string(e.what()).size(), 80u) << e.what();
    EXPECT_NE(std::string(e.what()).find("1e+300"), std::string::npos) << e.what();
  }
}
