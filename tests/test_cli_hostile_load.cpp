// Hostile input files at the command line (issue 28): what once crashed, hung, ate gigabytes
// or drew a wrong frame with exit 0 now exits 1 with FILE:LINE and a short message, or draws
// right. Each run has a generous hang guard, so that a regression fails instead of hanging.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support.hpp"

using namespace mode13::testing;

namespace {

constexpr unsigned kHangSeconds = 120;

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

RunResult run(const std::vector<std::string>& args) { return run_mode13(args, MODE13_SOURCE_DIR, kHangSeconds); }

std::string repeat(const std::string& s, size_t n) {
  std::string out;
  out.reserve(s.size() * n);
  for (size_t i = 0; i < n; ++i) out += s;
  return out;
}

}  // namespace

// 50 000 levels of dotted keys or headers overflowed toml++'s stack (SIGSEGV) in every
// reader of TOML: scene files, ramp specs as palettes, palette check.
TEST(CliHostileLoad, DeeplyNestedTomlExitsOneNamingItsLine) {
  TempDir dir;
  const std::string dotted = dir.write("dotted.toml", "\n" + repeat("a.", 50000) + "a = 1\n");
  const std::string headers = dir.write("headers.toml", "[[ramp" + repeat(".a", 50000) + "]]\n");
  const std::vector<std::vector<std::string>> runs = {
      {"render", "--scene", dotted, "--out", dir / "out.png"},
      {"render", "--palette", dotted, "--out", dir / "out.png"},
      {"render", "--palette", headers, "--out", dir / "out.png"},
      {"palette", "check", headers},
      {"bench", "--quick", "--scene", dotted},
  };
  for (const auto& args : runs) {
    const RunResult r = run(args);
    EXPECT_EQ(r.status, 1) << args[2] << "\n" << r.err.substr(0, 300);
    EXPECT_TRUE(contains(r.err, ": tables and arrays nested 5000")) << r.err.substr(0, 300);
    EXPECT_TRUE(contains(r.err, " deep (expected a TOML")) << r.err.substr(0, 300);
    EXPECT_TRUE(contains(r.err, (args[2] == dotted || args[3] == dotted ? dotted + ":2:" : headers + ":1:")))
        << r.err.substr(0, 300);
    EXPECT_LT(r.err.size(), 300u);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out.png"));
}

// A byte order mark dropped the first vertex: a different frame, exit 0.
TEST(CliHostileLoad, AnObjWithAByteOrderMarkDrawsTheSameFrame) {
  TempDir dir;
  const std::string text = read_file(std::string(MODE13_SOURCE_DIR) + "/assets/l_prism.obj");
  const std::string marked = dir.write("marked.obj", "\xEF\xBB\xBF" + text);
  const RunResult plain = run({"render", "--mesh", "assets/l_prism.obj", "--hash"});
  const RunResult with_mark = run({"render", "--mesh", marked, "--hash"});
  ASSERT_EQ(plain.status, 0) << plain.err;
  ASSERT_EQ(with_mark.status, 0) << with_mark.err;
  EXPECT_EQ(with_mark.out, plain.out);
}

TEST(CliHostileLoad, OversizedObjFilesExitOneAtTheRecordTooMany) {
  TempDir dir;
  const std::string faces = dir.write("faces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n" + repeat("f 1 2 3\n", 1'000'001));
  RunResult r = run({"render", "--mesh", faces, "--out", dir / "out.png"});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "mode13: " + faces + ":1000004: more than 1000000 polygons (expected at most 1000000)\n");
  // A face of 20 million corners (40 MB): dropped with one warning, the rest drawn.
  const std::string corners = dir.write(
      "corners.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf" + repeat(" 1 2", 10'000'000) + "\nf 1 2 3\n");
  r = run({"render", "--mesh", corners, "--out", dir / "out.png"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.err, corners + ":4: face with 20000000 corners dropped (expected at most 4096)")) << r.err;
  // A .mtl of 100 000 materials took minutes.
  std::string mtl;
  for (int i = 0; i < 100'000; ++i) mtl += "newmtl m" + std::to_string(i) + "\nKd 0.5 0.5 0.5\n";
  dir.write("many.mtl", mtl);
  const std::string many = dir.write("many.obj", "mtllib many.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  r = run({"render", "--mesh", many, "--out", dir / "out.png"});
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.err, "mode13: " + dir / "many.mtl:32769: more than 16384 materials (expected at most 16384)\n");
}

// A spiral of 4096 corners took 10 s to split, fifty of them minutes.
TEST(CliHostileLoad, SpiralPolygonsSplitAndDraw) {
  TempDir dir;
  std::string obj;
  char line[96];
  for (int side = 0; side < 2; ++side)
    for (int k = 0; k < 2048; ++k) {
      const int at = side == 0 ? k : 2047 - k;
      const double t = at * 12 * 3.14159265358979 / 2047, radius = 0.2 + 0.1 * t - side * 0.05;
      std::snprintf(line, sizeof line, "v %.6f %.6f 0\n", radius * std::cos(t), radius * std::sin(t));
      obj += line;
    }
  obj += "f";
  for (int k = 1; k <= 4096; ++k) obj += " " + std::to_string(k);
  const std::string path = dir.write("spiral.obj", obj + "\n");
  const RunResult r = run({"render", "--mesh", path, "--indices", dir / "spiral.raw"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.err, path + ":4097: non-convex polygon split into 4094 triangles")) << r.err;
  const std::string frame = read_file(dir / "spiral.raw");
  ASSERT_EQ(frame.size(), 64000u);
  EXPECT_GT(std::count_if(frame.begin(), frame.end(), [](char c) { return c != 0; }), 500);
}

// palette from-obj merged 2000 materials in O(N^3) (over a minute), and it and palette
// convert wrote names palette check refused.
TEST(CliHostileLoad, PaletteSpecsFromAnyInputPassPaletteCheck) {
  TempDir dir;
  std::string mtl, obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (int i = 0; i < 2000; ++i) {
    char kd[64];
    std::snprintf(kd, sizeof kd, "Kd %.3f %.3f %.3f\n", (i % 13) / 12.0, (i % 7) / 6.0, (i % 101) / 100.0);
    // Latin-1, and names alike in their first 32 bytes.
    const std::string name = "caf\xE9 " + std::string(40, 'x') + std::to_string(i);
    mtl += "newmtl " + name + "\n" + kd;
    obj += "usemtl " + name + "\nf 1 2 3\n";
  }
  dir.write("m.mtl", mtl);
  const std::string mesh = dir.write("m.obj", obj);
  RunResult r = run({"palette", "from-obj", mesh, "--out", dir / "m.toml"});
  ASSERT_EQ(r.status, 0) << r.err.substr(0, 500);
  r = run({"palette", "check", dir / "m.toml"});
  EXPECT_EQ(r.status, 0) << r.err;

  std::string gpl = "GIMP Palette\nName: awkward\n#\n";
  const std::string names[] = {"ramp 5", "", "caf\xE9", "tab\there", "\x01\x02", "ramp 5",
                               "ramp 1", "\xE2\x82", "", "RAMP 5", "x", "y", "z", "w", "v", std::string(40, 'n')};
  for (int i = 0; i < 256; ++i) gpl += "0 0 " + std::to_string(i) + " " + (i % 16 == 0 ? names[i / 16] : "") + "\n";
  const std::string awkward = dir.write("awkward.gpl", gpl);
  r = run({"palette", "convert", awkward, dir / "awkward.toml"});
  ASSERT_EQ(r.status, 0) << r.err;
  r = run({"palette", "check", dir / "awkward.toml"});
  EXPECT_EQ(r.status, 0) << r.err;
}

TEST(CliHostileLoad, MessagesSayWhatIsWrongInFewWords) {
  TempDir dir;
  struct Case {
    std::string file, text, says;
  };
  const std::string huge(900'000, '7');
  const Case cases[] = {
      {"far.obj", "v 0 0 0\nv 1e300 0 0\nv 0 1 0\nf 1 2 3\n", ":4: polygon of no area in the mesh as scaled"},
      {"spin.toml", "[[object]]\nshape = \"cube\"\nspin = [360.0001, 0, 0]\n",
       ":3: spin value 360.0001 is out of range (expected a number from -360 to 360)"},
      {"nul.toml", "[[object]]\nmesh = \"../sphere.obj\\u0000.png\"\n", ":2: mesh holds control character 0 (expected a file name)"},
      {"long.gpl", "GIMP Palette\n1 2 " + huge + "\n", ":2: blue value 7777777777777777777777777777777777777777... is out of range"},
      {"long_name.toml", "[[object]]\nmesh = \"" + std::string(5000, 'm') + ".obj\"\n",
       ":2: mesh is 5004 bytes long (expected a file name of at most 4096)"},
  };
  for (const Case& c : cases) {
    const std::string path = dir.write(c.file, c.text);
    const std::string option = c.file.ends_with(".obj") ? "--mesh" : c.file.ends_with(".gpl") ? "--palette" : "--scene";
    const RunResult r = run({"render", option, path, "--out", dir / "out.png"});
    EXPECT_EQ(r.status, 1) << c.file << "\n" << r.err.substr(0, 300);
    EXPECT_TRUE(contains(r.err, path + c.says)) << c.file << "\n" << r.err.substr(0, 300);
    EXPECT_FALSE(contains(r.err, "clean_polygons")) << r.err;
    EXPECT_LT(r.err.size(), 400u) << c.file;
  }
  // A material not in a mesh of 20 000: the first few named, then how many more.
  std::string mtl, obj = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  for (int i = 0; i < 16000; ++i) mtl += "newmtl material_" + std::to_string(i) + "\n";
  dir.write("m.mtl", mtl);
  const RunResult r = run({"render", "--mesh", dir.write("m.obj", obj), "--material", "nope=3", "--out", dir / "out.png"});
  EXPECT_EQ(r.status, 2) << r.err.substr(0, 300);
  EXPECT_TRUE(contains(r.err, "has no material 'nope' (expected one of: material_0, material_1,")) << r.err.substr(0, 300);
  EXPECT_TRUE(contains(r.err, "material_7 and 15992 more)")) << r.err.substr(0, 300);
  EXPECT_LT(r.err.size(), 400u);
}
