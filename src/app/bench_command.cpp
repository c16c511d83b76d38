// `mode13 bench`: run time against error. For each scene and quality setting (measure.hpp)
// it times render_frame (clear and draw; single thread, warmed up, the median of repeated
// runs with their spread) and measures the error against the double-precision reference,
// prints a table, and optionally writes it as CSV and plots time against error with the
// Pareto front marked (bench_plot.cpp). With --scene it times the frames of one scene file
// instead, its skips (SceneSkips) on and off, and the presenter.
#include <algorithm>
#include <cinttypes>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

#include "bench_plot.hpp"
#include "commands.hpp"
#include "mode13/files.hpp"
#include "mode13/measure.hpp"
#include "mode13/present.hpp"
#include "mode13/raster.hpp"
#include "kernels/choice.hpp"
#include "../platform/llvmpipe_timer.hpp"
#include "mode13/platform/offscreen.hpp"

namespace mode13::app {
namespace {

struct Timing {
  double median = 0, low = 0, high = 0;  // ns per frame: median, fastest and slowest run
};

Timing timing_of(std::vector<double> t) {
  std::sort(t.begin(), t.end());
  return Timing{t[t.size() / 2], t.front(), t.back()};
}

// Slowest minus fastest run, over the median.
double spread_percent(const Timing& t) { return 100 * (t.high - t.low) / t.median; }

struct Row {
  std::string scene, setting;
  Timing time;
  SettingError error;
};

// Times render_frame on one scene for every setting: each run draws every pose `repeat`
// times; the settings take turns run by run (after a warm-up run each), so that a burst of
// load on a shared machine falls on all of them alike. ns per frame: median and range.
std::vector<Timing> time_settings(Yardstick& yard, const std::vector<Setting>& settings, int runs,
                                  double min_run_ns) {
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  Workspace work;
  std::vector<std::vector<DrawParams>> params(settings.size());
  for (size_t k = 0; k < settings.size(); ++k)
    for (size_t i = 0; i < yard.scene().poses.size(); ++i)
      params[k].push_back(yard.params(i, settings[k].quality));
  auto run = [&](size_t k, int repeat) {
    return time_frames(yard.mesh(settings[k].pos_bits), params[k], repeat, *frame, *depth, work);
  };
  // Warm up, and choose the repeat count that makes a run of the defaults last min_run_ns.
  for (size_t k = 0; k < settings.size(); ++k) run(k, 1);
  const double once = std::max(1.0, run(0, 1) * params[0].size());
  const int repeat = std::max(1, static_cast<int>(min_run_ns / once));
  std::vector<std::vector<double>> per_frame(settings.size());
  for (int i = 0; i < runs; ++i)
    for (size_t k = 0; k < settings.size(); ++k) per_frame[k].push_back(run(k, repeat));
  std::vector<Timing> out;
  for (const std::vector<double>& t : per_frame) out.push_back(timing_of(t));
  return out;
}

// mode13 (default setting) against Mesa's llvmpipe on one thread, the same scene, runs
// taking turns so that load on a shared machine falls on both alike.
struct SideBySide {
  std::string scene, renderer;
  Timing mode13, llvmpipe;
};

SideBySide time_against_llvmpipe(Yardstick& yard, int runs, double min_run_ns) {
  const MeasureScene& scene = yard.scene();
  platform::FixedFunctionScene gl_scene;
  gl_scene.mesh = &scene.mesh;
  gl_scene.gouraud = scene.shading == Shading::Gouraud;
  gl_scene.point_light = scene.light_kind == LightKind::Point;
  gl_scene.light = scene.light;
  gl_scene.ambient = scene.ambient;
  gl_scene.distance = scene.distance;
  gl_scene.poses = scene.poses;
  // The first llvmpipe context of a process draws the heavy torus far slower than any after
  // it, for as long as it lives (docs/performance.md): one is made and dropped first, so
  // that a scene is timed against llvmpipe at its best whether it comes first or not.
  static const bool warmed = [&] {
    platform::LlvmpipeTimer first(gl_scene);
    first.run(1);
    return true;
  }();
  (void)warmed;
  platform::LlvmpipeTimer gl(gl_scene);
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  Workspace work;
  std::vector<DrawParams> params;
  for (size_t i = 0; i < scene.poses.size(); ++i) params.push_back(yard.params(i, Quality{}));
  const Mesh& mesh = yard.mesh(kPosBits);
  auto run_mode13 = [&](int repeat) { return time_frames(mesh, params, repeat, *frame, *depth, work); };
  const double once13 = std::max(1.0, run_mode13(1) * params.size());
  const double once_gl = std::max(1.0, gl.run(1) * params.size());
  const int repeat13 = std::max(1, static_cast<int>(min_run_ns / once13));
  const int repeat_gl = std::max(1, static_cast<int>(min_run_ns / once_gl));
  std::vector<double> t13, tgl;
  for (int i = 0; i < runs; ++i) {
    t13.push_back(run_mode13(repeat13));
    tgl.push_back(gl.run(repeat_gl));
  }
  if (gl.covered_pixels() == 0) throw GlError("llvmpipe drew nothing");
  return {scene.name, gl.renderer(), timing_of(t13), timing_of(tgl)};
}

std::string fixed(double v, int digits) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(digits) << v;
  return o.str();
}

const char* kCsvHeader =
    "scene,setting,ns_median,ns_min,ns_max,coverage_mismatch_pct,shade_mean,shade_p99,"
    "shade_max,box_mean,box_p99,box_max,pos_err_mean_px,pos_err_max_px,normal_err_mean_deg,"
    "normal_err_max_deg";

std::string csv_line(const Row& r) {
  std::ostringstream o;
  o << r.scene << ',' << r.setting << ',' << fixed(r.time.median, 0) << ',' << fixed(r.time.low, 0)
    << ',' << fixed(r.time.high, 0) << ',' << fixed(r.error.coverage_percent, 4) << ','
    << fixed(r.error.shade.mean, 4) << ',' << fixed(r.error.shade.p99, 4) << ','
    << fixed(r.error.shade.max, 4) << ',' << fixed(r.error.box.mean, 4) << ','
    << fixed(r.error.box.p99, 4) << ',' << fixed(r.error.box.max, 4) << ','
    << fixed(r.error.position_mean_px, 5) << ',' << fixed(r.error.position_max_px, 5) << ','
    << fixed(r.error.normal_mean_deg, 4) << ',' << fixed(r.error.normal_max_deg, 4);
  return o.str();
}

void print_table(const std::vector<Row>& rows) {
  std::printf("%-12s %-24s %10s %7s %7s %6s %6s %6s %6s %6s %7s %7s %6s %6s\n", "scene",
              "setting", "us/frame", "spread", "cover%", "mean", "p99", "max", "box", "boxp99",
              "pos_px", "posmax", "n_deg", "nmax");
  for (const Row& r : rows) {
    const double spread = spread_percent(r.time);
    std::printf("%-12s %-24s %10.1f %6.1f%% %7.3f %6.3f %6.3f %6.3f %6.3f %6.3f %7.4f %7.4f %6.3f %6.3f\n",
                r.scene.c_str(), r.setting.c_str(), r.time.median / 1000, spread,
                r.error.coverage_percent, r.error.shade.mean, r.error.shade.p99, r.error.shade.max,
                r.error.box.mean, r.error.box.p99, r.error.position_mean_px,
                r.error.position_max_px, r.error.normal_mean_deg, r.error.normal_max_deg);
  }
}

// The present size of bench --scene: capture's default, mode 13h's 4:3.
constexpr int kPresentWidth = 640, kPresentHeight = 480;

// bench --scene: frames 0, 50, 100, ... of a scene file (one a second of the demo's spin),
// drawn through FrameSource with the skips on and off, runs taking turns; then the
// presenter (OSMesa, draw + glFinish) on the same frames.
int bench_scene(const std::string& path, bool quick) {
  const int poses = quick ? 2 : 8;
  const int runs = quick ? 3 : 11;
  const double min_run_ns = quick ? 1e6 : 2e7;
  Warnings warnings;
  const SceneOptions no_options;
  FrameSource source(no_options, path, warnings);
  print_warnings(warnings);
  std::vector<std::vector<SceneItem>> frames;
  for (int i = 0; i < poses; ++i) frames.push_back(source.items(i * kSpinFramesPerSecond));

  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  Workspace work;
  using Clock = std::chrono::steady_clock;
  auto run = [&](bool skips, int repeat) {
    source.set_skips(skips);
    const auto start = Clock::now();
    for (int r = 0; r < repeat; ++r)
      for (const std::vector<SceneItem>& items : frames) source.render_items(items, *frame, *depth, work);
    return std::chrono::duration<double, std::nano>(Clock::now() - start).count() /
           (repeat * double(frames.size()));
  };

  // The skips promise the same bytes; check it on these frames while warming up.
  bool same = true;
  auto other = std::make_unique<Frame>();
  for (const std::vector<SceneItem>& items : frames) {
    source.set_skips(true);
    source.render_items(items, *frame, *depth, work);
    source.set_skips(false);
    source.render_items(items, *other, *depth, work);
    same = same && frame->pixels == other->pixels;
  }
  run(true, 1);
  run(false, 1);
  const double once = std::max(1.0, run(true, 1) * frames.size());
  const int repeat = std::max(1, static_cast<int>(min_run_ns / once));
  std::vector<double> on_ns, off_ns;
  for (int i = 0; i < runs; ++i) {
    on_ns.push_back(run(true, repeat));
    off_ns.push_back(run(false, repeat));
  }
  const Timing on = timing_of(on_ns), off = timing_of(off_ns);

  const size_t objects = source.file().objects.size();
  std::string which;
  for (int i = 0; i < poses; ++i) {
    if (poses > 3 && i == 2) which += ", ...", i = poses - 1;
    which += (i == 0 ? "" : ", ") + std::to_string(i * kSpinFramesPerSecond);
  }
  std::printf("scene %s: %zu %s, frames %s (a second of spin apart), %d runs taking turns: "
              "us per frame (median, spread)\n",
              path.c_str(), objects, objects == 1 ? "object" : "objects", which.c_str(), runs);
  std::printf("%-12s %10s %8s\n", "skips", "us/frame", "spread");
  std::printf("%-12s %10.1f %7.1f%%\n", "on", on.median / 1000, spread_percent(on));
  std::printf("%-12s %10.1f %7.1f%%\n", "off", off.median / 1000, spread_percent(off));
  std::printf("%-12s %9.2fx   (frames byte for byte the same both ways: %s)\n", "off / on",
              off.median / on.median, same ? "yes" : "NO");

  // The presenter on the frames just drawn, skips on: one sample per frame and run.
  try {
    platform::Offscreen target(kPresentWidth, kPresentHeight);
    Presenter presenter(target.get_proc());
    presenter.set_palette(source.palette());
    source.set_skips(true);
    std::vector<double> present_ns;
    for (int i = 0; i <= runs; ++i)
      for (const std::vector<SceneItem>& items : frames) {
        source.render_items(items, *frame, *depth, work);
        // A frame the presenter already holds is not uploaded again (a static scene's
        // frames are all one): setting the palette makes every sample a whole present, as a
        // spinning demo's frames are.
        presenter.set_palette(source.palette());
        const auto start = Clock::now();
        presenter.draw(*frame, kPresentWidth, kPresentHeight, Aspect::Display4x3);
        presenter.finish();
        if (i > 0) present_ns.push_back(std::chrono::duration<double, std::nano>(Clock::now() - start).count());
      }
    const Timing present = timing_of(present_ns);
    std::printf("%-12s %10.1f %7.1f%%   (%dx%d 4:3, draw + glFinish, %zu samples; %s)\n", "present",
                present.median / 1000, spread_percent(present), kPresentWidth, kPresentHeight,
                present_ns.size(), presenter.renderer().c_str());
  } catch (const GlError& e) {
    std::printf("%-12s not measured: %s\n", "present", e.what());
  }
  return kExitOk;
}

// bench --demo: whole playbacks of a demo file, each frame shown as DemoPlayer shows it, with
// the skip of frames whose geometry did not change and without it, runs taking turns.
int bench_demo(const std::string& path, bool quick) {
  const int runs = quick ? 3 : 11;
  Warnings warnings;
  DemoPlayer with(path, warnings, true), without(path, warnings, false);
  print_warnings(warnings);
  const int64_t frames = with.demo().frames;
  using Clock = std::chrono::steady_clock;
  // The frames are the same both ways: checked on the first playback, which warms up too.
  bool same = true;
  for (int64_t n = 0; n < frames; ++n) {
    with.show(n);
    without.show(n);
    same = same && with.hash() == without.hash();
  }
  const std::string counts = with.explain();
  auto run = [&](DemoPlayer& player) {
    const auto start = Clock::now();
    for (int64_t n = 0; n < frames; ++n) player.show(n);
    return std::chrono::duration<double, std::nano>(Clock::now() - start).count() / static_cast<double>(frames);
  };
  std::vector<double> on_ns, off_ns;
  for (int i = 0; i < runs; ++i) {
    on_ns.push_back(run(with));
    off_ns.push_back(run(without));
  }
  const Timing on = timing_of(on_ns), off = timing_of(off_ns);
  std::printf("demo %s: %" PRId64 " frames a playback, %d playbacks taking turns: us per frame shown (median, spread)\n",
              path.c_str(), frames, runs);
  std::printf("%s", counts.c_str());
  std::printf("%-24s %10s %8s\n", "frames", "us/frame", "spread");
  std::printf("%-24s %10.1f %7.1f%%\n", "palette-only not drawn", on.median / 1000, spread_percent(on));
  std::printf("%-24s %10.1f %7.1f%%\n", "every frame drawn", off.median / 1000, spread_percent(off));
  std::printf("%-24s %9.2fx   (frames byte for byte the same both ways: %s)\n", "drawn / not", off.median / on.median,
              same ? "yes" : "NO");
  return kExitOk;
}

}  // namespace

Command add_bench_command(CLI::App& app) {
  struct State {
    std::string scenes = "torus,heavy_torus,sphere,cube,l_prism";
    bool quick = false, llvmpipe = true;
    std::string csv, png, assets = data_dir();  // empty: none found
    std::string scene_file, demo_file;
    int lanes = 0;  // 0: the widest span loop the processor runs
  };
  auto state = std::make_shared<State>();
  CLI::App* c = app.add_subcommand(
      "bench", "run time against error: every quality setting on every scene, against the "
               "double-precision reference");
  CLI::Option* scenes = c->add_option(
      "--scenes", state->scenes, "comma-separated: torus, heavy_torus, sphere, cube, l_prism (default: all)");
  c->add_flag("--quick", state->quick, "fewer poses and runs (well under a minute)");
  CLI::Option* csv = c->add_option("--csv", state->csv, "write the table as CSV")->check(not_empty());
  CLI::Option* png =
      c->add_option("--plot", state->png, "plot run time against error as PNG (gnuplot)")->check(not_empty());
  c->add_option("--assets", state->assets, "the folder of l_prism.obj (default: the installed run-time files)")
      ->check(not_empty());
  CLI::Option* llvmpipe = c->add_flag("!--no-llvmpipe", state->llvmpipe,
                                      "skip the side-by-side with Mesa's llvmpipe (OSMesa, one thread)");
  c->add_option("--lanes", state->lanes,
                "the span loop's lanes: 4 (SSE2) or 8 (AVX2); default the widest this processor runs")
      ->check(CLI::IsMember({4, 8}));
  CLI::Option* demo = c->add_option("--demo", state->demo_file, "time whole playbacks of this demo file, with and without skipping palette-only frames")
                          ->check(not_empty())
                          ->excludes(scenes)
                          ->excludes(csv)
                          ->excludes(png)
                          ->excludes(llvmpipe);
  c->add_option("--scene", state->scene_file,
                "time the frames of this TOML scene file instead, skips on and off, and the presenter")
      ->check(not_empty())
      ->excludes(scenes)
      ->excludes(csv)
      ->excludes(png)
      ->excludes(llvmpipe)
      ->excludes(demo);

  return [state] {
    State& s = *state;
    return run_reporting("bench", [&] {
      const kernels::KernelSet set = s.lanes == 0 ? kernels::widest() : kernels::widest_with_lanes(s.lanes);
      if ((s.lanes != 0 && kernels::lanes(set) != s.lanes) || !kernels::choose(set)) {
        std::cerr << "mode13 bench: --lanes 8 needs AVX2, which this processor does not have\n";
        return kExitUsage;
      }
      std::printf("span loop: %d lanes%s\n", kernels::lanes(set), kernels::lanes(set) == 8 ? " (AVX2)" : "");
      if (!s.scene_file.empty()) return bench_scene(s.scene_file, s.quick);
      if (!s.demo_file.empty()) return bench_demo(s.demo_file, s.quick);
      const int poses = s.quick ? 2 : 8;
      const int runs = s.quick ? 3 : 11;
      const double min_run_ns = s.quick ? 1e6 : 2e7;
      std::vector<std::string> wanted;
      for (std::stringstream list(s.scenes); list.good();) {
        std::string name;
        std::getline(list, name, ',');
        if (!name.empty()) wanted.push_back(name);
      }
      if (s.assets.empty()) {
        std::cerr << "mode13 bench: cannot find the run-time files (share/mode13 beside the "
                     "executable or ../share/mode13); name their folder with --assets\n";
        return kExitBadInput;
      }
      std::vector<MeasureScene> scenes;
      for (MeasureScene& scene : standard_scenes(s.assets, poses)) {
        if (std::find(wanted.begin(), wanted.end(), scene.name) != wanted.end())
          scenes.push_back(std::move(scene));
      }
      if (scenes.size() != wanted.size()) {
        std::cerr << "mode13 bench: unknown scene in '" << s.scenes
                  << "' (expected torus, heavy_torus, sphere, cube, l_prism)\n";
        return kExitUsage;
      }
      {  // outputs that cannot be written fail now, not after minutes of measuring
        OutputFiles check;
        if (!s.csv.empty()) check.add(s.csv, "");
        if (!s.png.empty()) check.add(s.png, "");
      }
      const std::vector<Setting> settings = standard_settings();
      std::vector<Row> rows;
      std::vector<SideBySide> versus;
      std::string versus_note;
      const size_t total = scenes.size() * settings.size();
      for (MeasureScene& scene : scenes) {
        std::cerr << "mode13 bench: reference frames of " << scene.name << "...\r" << std::flush;
        Yardstick yard(std::move(scene));
        const size_t first = rows.size();
        for (const Setting& setting : settings) {
          std::cerr << "mode13 bench: [" << rows.size() + 1 << "/" << total << "] error of "
                    << yard.scene().name << " " << setting.name << "                    \r"
                    << std::flush;
          Row row;
          row.scene = yard.scene().name;
          row.setting = setting.name;
          row.error = yard.measure(setting);
          rows.push_back(row);
        }
        std::cerr << "mode13 bench: timing " << yard.scene().name << ", " << settings.size()
                  << " settings x " << runs << " runs" << std::string(30, ' ') << "\r" << std::flush;
        const std::vector<Timing> times = time_settings(yard, settings, runs, min_run_ns);
        for (size_t k = 0; k < settings.size(); ++k) rows[first + k].time = times[k];
        if (s.llvmpipe && versus_note.empty()) {
          std::cerr << "mode13 bench: " << yard.scene().name << " against llvmpipe" << std::string(30, ' ')
                    << "\r" << std::flush;
          try {
            versus.push_back(time_against_llvmpipe(yard, runs, min_run_ns));
          } catch (const GlError& e) {
            versus_note = e.what();
          }
        }
      }
      std::cerr << "mode13 bench: " << rows.size() << " measurements done" << std::string(30, ' ')
                << "\n";
      print_table(rows);

      std::vector<Summary> summary;
      for (const Setting& setting : settings) {
        Summary sum;
        sum.setting = setting.name;
        double spread = 0;
        for (const Row& r : rows) {
          if (r.setting != setting.name) continue;
          sum.time_ns += r.time.median;
          spread = std::max(spread, (r.time.high - r.time.low) / r.time.median);
          sum.shade += r.error.shade.mean / scenes.size();
          sum.box += r.error.box.mean / scenes.size();
          sum.coverage += r.error.coverage_percent / scenes.size();
        }
        sum.spread_percent = 100 * spread;
        summary.push_back(sum);
      }
      mark_pareto(summary);
      std::printf("\nover the scenes: run time of one frame of each (sum of medians), mean errors\n");
      std::printf("%-24s %10s %8s %7s %7s %7s  %s\n", "setting", "us", "spread", "cover%",
                  "shade", "box", "Pareto");
      for (const Summary& sum : summary)
        std::printf("%-24s %10.1f %7.1f%% %7.3f %7.4f %7.4f  %s\n", sum.setting.c_str(),
                    sum.time_ns / 1000, sum.spread_percent, sum.coverage, sum.shade, sum.box,
                    sum.pareto ? "*" : "");

      if (s.llvmpipe) {
        std::printf("\nagainst Mesa's llvmpipe, one thread (LP_NUM_THREADS=0), the same scenes, "
                    "default setting, runs taking turns: us per frame (median, spread)\n");
        if (!versus_note.empty()) std::printf("  not measured: %s\n", versus_note.c_str());
        if (!versus.empty()) std::printf("  GL_RENDERER: %s\n", versus.front().renderer.c_str());
        std::printf("%-12s %10s %8s %10s %8s %8s\n", "scene", "mode13", "spread", "llvmpipe",
                    "spread", "ratio");
        for (const SideBySide& v : versus)
          std::printf("%-12s %10.1f %7.1f%% %10.1f %7.1f%% %7.2fx\n", v.scene.c_str(),
                      v.mode13.median / 1000, spread_percent(v.mode13), v.llvmpipe.median / 1000,
                      spread_percent(v.llvmpipe), v.llvmpipe.median / v.mode13.median);
      }

      OutputFiles outputs;  // the table and the plot together, or neither
      if (!s.csv.empty()) {
        std::string text = std::string(kCsvHeader) + "\n";
        for (const Row& r : rows) text += csv_line(r) + "\n";
        outputs.add(s.csv, text);
      }
      if (!s.png.empty()) {
        std::string names;  // known scene names, each checked above
        for (const std::string& name : wanted) names += (names.empty() ? "" : ",") + name;
        outputs.add(s.png, plot(s.png, summary, "mode13 bench: run time against error (" + names + ")"));
      }
      outputs.commit();
      if (!s.csv.empty()) std::cout << "wrote " << s.csv << '\n';
      if (!s.png.empty()) std::cout << "wrote " << s.png << '\n';
      return kExitOk;
    });
  };
}

}  // namespace mode13::app
