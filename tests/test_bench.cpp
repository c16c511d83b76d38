// tests/test_bench.cpp — `mode13 bench --quick` runs, and its CSV has every column filled
// for every scene and setting.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <set>
#include <sstream>
#include <vector>

#include "support.hpp"

using namespace mode13::testing;

TEST(Bench, QuickWritesACompleteCsv) {
  TempDir dir;
  const auto start = std::chrono::steady_clock::now();
  const RunResult r = run_mode13({"bench", "--quick", "--csv", dir / "bench.csv"});
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_LT(seconds, 60) << "--quick must finish in under a minute";
  EXPECT_NE(r.out.find("Pareto"), std::string::npos);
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

TEST(Bench, UnknownSceneIsAUsageError) {
  const RunResult r = run_mode13({"bench", "--quick", "--scenes", "teapot"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown scene"), std::string::npos);
}
