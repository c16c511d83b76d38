// `mode13 capture`: N frames of the spin, headless, through OSMesa and the presenter, to a
// folder of PNGs or one animated GIF.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "mode13/platform/gif.hpp"
#include "mode13/platform/offscreen.hpp"
#include "commands.hpp"
#include "mode13/image_io.hpp"
#include "mode13/present.hpp"

namespace mode13::app {
namespace {

bool ends_with_gif(const std::string& path) {
  if (path.size() < 4) return false;
  std::string tail = path.substr(path.size() - 4);
  std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return std::tolower(c); });
  return tail == ".gif";
}

// The presenter's exact-scaling limit (presenter_gl.cpp).
constexpr int kMaxCaptureSide = 4096;

// "WxH" with 1 <= W, H <= kMaxCaptureSide.
bool parse_size(const std::string& text, int& width, int& height) {
  char x = 0;
  char rest = 0;
  return std::sscanf(text.c_str(), "%d%c%d%c", &width, &x, &height, &rest) == 3 && x == 'x' &&
         width >= 1 && height >= 1 && width <= kMaxCaptureSide && height <= kMaxCaptureSide;
}

long median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return static_cast<long>(values[values.size() / 2]);
}

std::string frame_name(int i) {
  char name[32];
  std::snprintf(name, sizeof name, "frame-%04d.png", i);
  return name;
}

}  // namespace

Command add_capture_command(CLI::App& app) {
  struct State {
    SceneOptions scene;
    std::string scene_file;
    int frames = 1;
    std::string out;
    std::string size = "640x480";
    Aspect aspect = Aspect::Display4x3;
    bool timing = false;
    SkipOptions skips;
  };
  auto state = std::make_shared<State>();
  CLI::App* c = app.add_subcommand(
      "capture", "render frames of the spin headless (OSMesa) to PNGs in a folder or one GIF");
  add_scene_options(*c, state->scene);
  add_scene_file_option(*c, state->scene_file);
  c->add_option("--frames", state->frames, "frames of the spin (default: 1)")
      ->check(CLI::Range(1, 100000));
  c->add_option("--out", state->out, "FILE.gif for one animated GIF, else a folder for frame-0000.png, ...")
      ->required();
  c->add_option("--size", state->size, "output size WxH (default: 640x480)")
      ->check(CLI::Validator(
          [](std::string& t) {
            int w = 0, h = 0;
            return parse_size(t, w, h) ? std::string{}
                                       : "expected WxH, each 1.." + std::to_string(kMaxCaptureSide) +
                                             ", got '" + t + "'";
          },
          "WxH"));
  c->add_option("--aspect", state->aspect, "4:3 (mode 13h's display, default) or square (1:1 pixels)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, Aspect>{{"4:3", Aspect::Display4x3}, {"square", Aspect::Square}}));
  c->add_flag("--timing", state->timing, "print the median times of present (draw calls, glFinish) and read-back");
  add_skip_options(*c, state->skips);

  return [state] {
    State& s = *state;
    int width = 0, height = 0;
    parse_size(s.size, width, height);
    const bool gif = ends_with_gif(s.out);
    return run_reporting("capture", [&] {
      Warnings warnings;
      FrameSource source(s.scene, s.scene_file, warnings);
      print_warnings(warnings);
      apply_skip_options(source, s.skips);
      const Palette& palette = source.palette();
      if (!gif) {
        std::error_code e;
        std::filesystem::create_directories(s.out, e);
        if (!std::filesystem::is_directory(s.out))
          throw IoError(s.out + ": cannot make the folder" + (e ? ": " + e.message() : ""));
      }

      platform::Offscreen target(width, height);
      Presenter presenter(target.get_proc());
      // A GIF takes the indices: present through the identity palette, read red back.
      presenter.set_palette(gif ? index_palette() : palette);
      std::unique_ptr<platform::GifWriter> writer;
      if (gif) writer = std::make_unique<platform::GifWriter>(width, height, palette, kGifDelayCs);

      auto frame = std::make_unique<Frame>();
      auto depth = std::make_unique<DepthBuffer>();
      Workspace work;
      std::vector<uint8_t> indices(static_cast<size_t>(width) * height);
      std::vector<double> present_us, calls_us, finish_us, read_us;  // --timing
      for (int i = 0; i < s.frames; ++i) {
        source.render(i, *frame, *depth, work);
        const auto start = std::chrono::steady_clock::now();
        presenter.draw(*frame, width, height, s.aspect);
        const auto called = std::chrono::steady_clock::now();
        presenter.finish();
        const auto drawn = std::chrono::steady_clock::now();
        calls_us.push_back(std::chrono::duration<double, std::micro>(called - start).count());
        finish_us.push_back(std::chrono::duration<double, std::micro>(drawn - called).count());
        const RgbImage image = presenter.read_rgb(width, height);
        present_us.push_back(std::chrono::duration<double, std::micro>(drawn - start).count());
        read_us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - drawn).count());
        if (gif) {
          for (size_t p = 0; p < indices.size(); ++p) indices[p] = image.rgb[3 * p];
          writer->add_frame(indices);
        } else {
          write_png_rgb((std::filesystem::path(s.out) / frame_name(i)).string(), image.rgb.data(), width, height);
        }
      }
      if (gif) writer->write(s.out);
      std::cout << "wrote " << s.frames << (s.frames == 1 ? " frame" : " frames") << " to " << s.out
                << '\n';
      if (s.timing) {
        std::vector<double> total(present_us.size());
        for (size_t i = 0; i < total.size(); ++i) total[i] = present_us[i] + read_us[i];
        std::cout << "present + read-back at " << width << "x" << height << ", median of "
                  << total.size() << " frames: " << median(total) << " us (present " << median(present_us)
                  << " us, read-back " << median(read_us) << " us; of present: draw calls " << median(calls_us)
                  << " us, glFinish " << median(finish_us) << " us; " << presenter.renderer() << ")\n";
      }
      return kExitOk;
    });
  };
}

}  // namespace mode13::app
