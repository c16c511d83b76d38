#pragma once
// src/app/bench_plot.hpp — mode13 bench's summary of each quality setting, its Pareto front
// and its plot (gnuplot, run without a shell in a scratch folder).
#include <string>
#include <vector>

namespace mode13::app {

// Aggregate of one setting over the scenes measured: the sum of the median times (one frame
// of each scene) and the mean errors.
struct Summary {
  std::string setting;
  double time_ns = 0, spread_percent = 0;
  double shade = 0, box = 0, coverage = 0;
  bool pareto = false;
};

// A setting is on the front when no other is as fast (within 3 %, the noise) and at least as
// good in per-pixel shade error and in coverage, and better in one of the three.
void mark_pareto(std::vector<Summary>& s);

// Two panels, per-pixel and 4x4-box shade error against the summed run time; the Pareto
// front (mark_pareto) drawn as a line through its points, the points named by plot_labels.
// The plot's PNG bytes (IoError naming `png`, the file they are for). gnuplot works in a
// scratch folder on files of fixed names: neither `png` nor any other path given reaches
// its script (gnuplot has `system` too); the caller writes the bytes through the writer.
std::string plot(const std::string& png, const std::vector<Summary>& summary, const std::string& title);

}  // namespace mode13::app
