// tests/test_bench.cpp — `mode13 bench --quick` runs, and its CSV has every column filled
// for every scene and setting; `mode13 bench --scene` times a scene file's frames with the
// skips on and off. The structure of the output is checked, never the times.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <vector>

#include "mode13/raster.hpp"
#include "kernels/choice.hpp"
#include "support.hpp"

using namespace mode13;
using namespace mode13::testing;

TEST(Bench, QuickWritesACompleteCsvAndAPlot) {
  TempDir dir;
  const RunResult r = run_mode13({"bench", "--quick", "--csv", dir / "bench.csv", "--plot", dir / "bench.png"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("Pareto"), std::string::npos);
  EXPECT_EQ(read_file(dir / "bench.png").substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "bench.png.plot.d")) << "the plot's working files are left behind";
  std::istringstream csv(read_file(dir / "bench.csv"));
  std::string header;
  std::getline(csv, header);
  const size_t columns = std::count(header.begin(), header.end(), ',') + 1;
  EXPECT_EQ(columns, 16u);
  EXPECT_EQ(header.rfind("scene,setting,ns_median", 0), 0u);
  int rows = 0;
  std::set<std::string> scenes;
  for (std::string line; std::getline(csv, line);) {
    ++rows;
    std::vector<std::string> cells;
    std::stringstream fields(line);
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    ASSERT_EQ(cells.size(), columns) << line;
    for (const std::string& cell : cells) EXPECT_FALSE(cell.empty()) << line;
    EXPECT_GT(std::stod(cells[2]), 0) << line;  // a run time was measured
    scenes.insert(cells[0]);
  }
  EXPECT_EQ(scenes, (std::set<std::string>{"torus", "heavy_torus", "sphere", "cube", "l_prism"}));
  EXPECT_GE(rows, 5 * 10);
}

// --lanes picks the span loop's copy (raster.hpp); the output says which ran.
TEST(Bench, LanesPicksTheSpanLoop) {
  const RunResult four = run_mode13({"bench", "--quick", "--scenes", "cube", "--no-llvmpipe", "--lanes", "4"});
  ASSERT_EQ(four.status, 0) << four.err;
  EXPECT_NE(four.out.find("span loop: 4 lanes\n"), std::string::npos) << four.out;
  const RunResult widest = run_mode13({"bench", "--quick", "--scenes", "cube", "--no-llvmpipe"});
  ASSERT_EQ(widest.status, 0) << widest.err;
  EXPECT_NE(widest.out.find("span loop: " + std::to_string(kernels::lanes(kernels::widest())) + " lanes"), std::string::npos)
      << widest.out;
  EXPECT_EQ(run_mode13({"bench", "--quick", "--lanes", "5"}).status, 2);
}

TEST(Bench, UnknownSceneIsAUsageError) {
  const RunResult r = run_mode13({"bench", "--quick", "--scenes", "teapot"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown scene"), std::string::npos);
}

namespace {

std::string scene_path(const std::string& name) {
  return std::string(MODE13_SOURCE_DIR) + "/assets/scenes/" + name + ".toml";
}

// The number after `label` at the start of a line of `text`, or -1.
double number_after(const std::string& text, const std::string& label) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(label, 0) != 0) continue;
    std::istringstream rest(line.substr(label.size()));
    double v = -1;
    rest >> v;
    return v;
  }
  return -1;
}

}  // namespace

TEST(Bench, SceneTimesSkipsOnAndOffAndThePresenter) {
  const std::string path = scene_path("several");
  const RunResult r = run_mode13({"bench", "--scene", path, "--quick"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("scene " + path + ": 4 objects"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("us/frame"), std::string::npos) << r.out;
  EXPECT_GT(number_after(r.out, "on "), 0) << r.out;
  EXPECT_GT(number_after(r.out, "off "), 0) << r.out;
  EXPECT_GT(number_after(r.out, "off / on "), 0) << r.out;
  EXPECT_NE(r.out.find("the same both ways: yes"), std::string::npos) << r.out;
  // The presenter is timed through OSMesa, or the line says why not.
  EXPECT_TRUE(number_after(r.out, "present ") > 0 || r.out.find("present      not measured") != std::string::npos)
      << r.out;
  // Not the quality table of bench without --scene.
  EXPECT_EQ(r.out.find("Pareto"), std::string::npos);
}

TEST(Bench, ABadSceneFileIsBadInputNamingItsLine) {
  TempDir dir;
  const std::string bad = dir.write("bad.toml", "ambient = 3\n\n[[object]]\nramp = 16\n");
  const RunResult r = run_mode13({"bench", "--scene", bad, "--quick"});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("bad.toml:4"), std::string::npos) << r.err;
  const RunResult missing = run_mode13({"bench", "--scene", dir / "missing.toml"});
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("missing.toml"), std::string::npos) << missing.err;
}

TEST(Bench, SceneWithOtherOptionsIsAUsageError) {
  const std::string path = scene_path("several");
  EXPECT_EQ(run_mode13({"bench", "--scene", path, "--shape", "torus"}).status, 2);
  EXPECT_EQ(run_mode13({"bench", "--scene", path, "--scenes", "torus"}).status, 2);
  EXPECT_EQ(run_mode13({"bench", "--scene", path, "--csv", "x.csv"}).status, 2);
  EXPECT_EQ(run_mode13({"bench", "--scene", path, "--no-llvmpipe"}).status, 2);
}
