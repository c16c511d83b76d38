// render_frame timed in WebAssembly on the scenes of `mode13 bench` (standard_scenes), the
// default quality, the way bench times them: every pose per run after a warm-up, runs long
// enough to read a clock, the median over the runs. Run by Node (tools/web --bench):
//   node build-web/mode13_bench.js ASSETS_DIR [--quick]
// and set beside `mode13 bench`'s default rows, the same scenes natively.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "mode13/measure.hpp"
#include "mode13/raster.hpp"
#include "kernels/choice.hpp"

int main(int argc, char** argv) {
  using namespace mode13;
  if (argc < 2) {
    std::fprintf(stderr, "usage: mode13_bench ASSETS_DIR [--quick]\n");
    return 2;
  }
  const bool quick = argc > 2 && std::strcmp(argv[2], "--quick") == 0;
  const int poses = quick ? 2 : 8, runs = quick ? 3 : 11;  // as mode13 bench
  const double min_run_ns = quick ? 1e6 : 2e7;
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  Workspace work;
  std::printf("scene,lanes,ns_median,ns_min,ns_max\n");
  for (MeasureScene& scene : standard_scenes(argv[1], poses)) {
    Yardstick yard(std::move(scene));
    std::vector<DrawParams> params;
    for (size_t i = 0; i < yard.scene().poses.size(); ++i) params.push_back(yard.params(i, Quality{}));
    const Mesh& mesh = yard.mesh(kPosBits);
    auto run = [&](int repeat) { return time_frames(mesh, params, repeat, *frame, *depth, work); };
    const double once = std::max(1.0, run(1) * params.size());
    const int repeat = std::max(1, static_cast<int>(min_run_ns / once));
    std::vector<double> t;
    for (int i = 0; i < runs; ++i) t.push_back(run(repeat));
    std::sort(t.begin(), t.end());
    std::printf("%s,%d,%.0f,%.0f,%.0f\n", yard.scene().name.c_str(), kernels::lanes(kernels::chosen()), t[t.size() / 2],
                t.front(), t.back());
    std::fflush(stdout);
  }
  return 0;
}
