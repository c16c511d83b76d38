// `mode13 capture`: N frames of the spin, headless, through OSMesa and the presenter, to a
// folder of PNGs or one animated GIF; a demo file also to a video with its music
// (video.hpp), its frames scaled in software, with no GL.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string_view>

#include <unistd.h>

#include "mode13/platform/gif.hpp"
#include "mode13/platform/offscreen.hpp"
#include "commands.hpp"
#include "mode13/image_io.hpp"
#include "mode13/music.hpp"
#include "mode13/present.hpp"
#include "mode13/video.hpp"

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

// One side of a size: decimal digits only (no sign, space or exponent), at most five of
// them, so that no value can wrap; 1..kMaxCaptureSide.
bool parse_side(std::string_view text, int& side) {
  if (text.empty() || text.size() > 5) return false;
  side = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') return false;
    side = side * 10 + (c - '0');
  }
  return side >= 1 && side <= kMaxCaptureSide;
}

// "WxH" with 1 <= W, H <= kMaxCaptureSide.
bool parse_size(const std::string& text, int& width, int& height) {
  const size_t x = text.find('x');
  return x != std::string::npos && parse_side(std::string_view(text).substr(0, x), width) &&
         parse_side(std::string_view(text).substr(x + 1), height);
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

bool is_video(const std::string& path) {
  try {
    video_format(path);
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

// "frame N of M" on stderr, one line rewritten in place, when stderr is a terminal (a log or
// a test sees nothing); at most a hundred updates and a final newline.
class Progress {
 public:
  Progress(const std::string& out, int64_t count) : out_(out), count_(count), shown_(::isatty(STDERR_FILENO) == 1) {}
  ~Progress() {
    if (shown_ && last_ >= 0) std::cerr << '\n';
  }
  void at(int64_t frame) {
    const int64_t percent = (frame + 1) * 100 / count_;
    if (!shown_ || percent == last_) return;
    last_ = percent;
    std::cerr << "\rmode13 capture: " << out_ << ": frame " << frame + 1 << " of " << count_ << " (" << percent
              << "%)" << std::flush;
  }

 private:
  std::string out_;
  int64_t count_;
  bool shown_;
  int64_t last_ = -1;
};

// `capture --demo` to a video: at `fps` frames a second (frame k shows the demo's frame
// k * rate / fps), and the demo's music rendered from its start alongside, frame k carrying
// exactly its own samples (video.hpp), so that sound and pictures end together.
void capture_video(DemoPlayer& player, const std::string& out, int width, int height, int fps, bool explain) {
  const Demo& demo = player.demo();
  if (fps == 0) fps = demo.clock.rate;
  std::optional<Music> music;
  if (!demo.music.empty()) music = load_demo_music(demo);  // a bad module fails before any output
  VideoWriter writer(out, VideoOptions{.width = width, .height = height, .rate = fps, .sound = music.has_value()});
  const int64_t count = (demo.frames * fps + demo.clock.rate - 1) / demo.clock.rate;
  Progress progress(out, count);
  std::vector<int16_t> samples;
  for (int64_t k = 0; k < count; ++k) {
    player.show(k * demo.clock.rate / fps);
    samples.resize(writer.samples_for(k));
    if (music) music->render(samples);
    writer.add_frame(player.frame(), player.palette(), samples);
    progress.at(k);
  }
  writer.finish();
  if (explain) std::cout << player.explain();
  std::cout << "wrote " << count << (count == 1 ? " frame" : " frames") << (music ? " and their music" : "")
            << " to " << out << '\n';
}

}  // namespace

// `capture --demo`: the demo at `fps` frames a second (frame k shows the demo's frame
// k * rate / fps), each drawn, presented or reused as DemoPlayer::show says.
void capture_demo(const std::string& path, const std::string& out, int width, int height, Aspect aspect, int fps,
                  bool explain) {
  Warnings warnings;
  DemoPlayer player(path, warnings);
  print_warnings(warnings);
  if (is_video(out)) return capture_video(player, out, width, height, fps, explain);
  const Demo& demo = player.demo();
  const bool gif = ends_with_gif(out);
  if (fps == 0) fps = gif ? 25 : demo.clock.rate;
  platform::Offscreen target(width, height);
  Presenter presenter(target.get_proc());
  if (gif) presenter.set_palette(index_palette());  // a GIF takes the indices, each frame its palette
  std::unique_ptr<platform::GifWriter> writer;
  if (gif) writer = std::make_unique<platform::GifWriter>(width, height, player.palette(), 100 / fps);
  OutputFiles outputs;
  if (!gif) outputs.make_folder(out);
  const int64_t count = (demo.frames * fps + demo.clock.rate - 1) / demo.clock.rate;
  std::vector<uint8_t> indices(static_cast<size_t>(width) * height);
  RgbImage image;
  for (int64_t k = 0; k < count; ++k) {
    const DemoPlayer::Step step = player.show(k * demo.clock.rate / fps);
    if (k == 0 || step != DemoPlayer::Step::Skipped) {
      if (!gif) presenter.set_palette(player.palette());
      presenter.draw(player.frame(), width, height, aspect);
      presenter.finish();
      image = presenter.read_rgb(width, height);
    }
    if (gif) {
      for (size_t p = 0; p < indices.size(); ++p) indices[p] = image.rgb[3 * p];
      writer->add_frame(indices, player.palette());
    } else {
      outputs.add((std::filesystem::path(out) / frame_name(static_cast<int>(k))).string(),
                  encode_png_rgb(image.rgb.data(), width, height));
    }
  }
  if (gif) writer->write(out);
  outputs.commit();
  if (explain) std::cout << player.explain();
  std::cout << "wrote " << count << (count == 1 ? " frame" : " frames") << " to " << out << '\n';
}

Command add_capture_command(CLI::App& app) {
  struct State {
    SceneOptions scene;
    std::string scene_file;
    int frames = 1;
    std::string out;
    std::string size;  // default: 640x480, or for a video 1280x960 (1280x800 square)
    Aspect aspect = Aspect::Display4x3;
    bool timing = false;
    SkipOptions skips;
    std::string demo;
    int fps = 0;
  };
  auto state = std::make_shared<State>();
  CLI::App* c = app.add_subcommand(
      "capture", "render frames of the spin headless (OSMesa) to PNGs in a folder or one GIF");
  add_scene_options(*c, state->scene);
  add_scene_file_option(*c, state->scene_file);
  c->add_option("--frames", state->frames, "frames of the spin (default: 1)")
      ->check(CLI::Range(1, 100000));
  c->add_option("--out", state->out,
                "FILE.gif for one animated GIF; with --demo FILE.mp4, .webm or .mkv for a video with its music; "
                "else a folder for frame-0000.png, ...")
      ->required()
      ->check(not_empty());
  c->add_option("--size", state->size,
                "output size WxH (default: 640x480; a video: 1280x960, or 1280x800 with --aspect square, and "
                "320k x 240k or 320k x 200k)")
      ->check(CLI::Validator(
          [](std::string& t) {
            int w = 0, h = 0;
            return parse_size(t, w, h) ? std::string{}
                                       : "expected WxH, each 1.." + std::to_string(kMaxCaptureSide) +
                                             ", got '" + t + "'";
          },
          "WxH"));
  CLI::Option* aspect = c->add_option("--aspect", state->aspect,
                                       "4:3 (mode 13h's display, default) or square (1:1 pixels); a video's is its size's")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, Aspect>{{"4:3", Aspect::Display4x3}, {"square", Aspect::Square}}));
  c->add_flag("--timing", state->timing, "print the median times of present (draw calls, glFinish) and read-back");
  add_skip_options(*c, state->skips);
  CLI::Option* demo = c->add_option("--demo", state->demo, "TOML demo file to capture whole (docs/demos.md)")->check(not_empty());
  for (const char* name : {"--mesh", "--shape", "--shading", "--yaw", "--pitch", "--roll", "--distance", "--light", "--sun",
                           "--ambient", "--ramp", "--material", "--palette", "--no-fit", "--scene", "--frames", "--no-skips",
                           "--timing"})
    demo->excludes(c->get_option(name));
  c->add_option("--fps", state->fps, "with --demo: frames a second captured (default: 25 for a GIF, else the demo's rate)")
      ->check(CLI::Range(1, 100))
      ->needs(demo);

  return [state, aspect] {
    State& s = *state;
    const bool gif = ends_with_gif(s.out), video = is_video(s.out);
    return run_reporting("capture", [&] {
      if (video && s.demo.empty())
        throw std::invalid_argument("--out " + s.out + ": a video is made of a demo file (--demo DEMO.toml)");
      std::string size = s.size;
      if (size.empty()) size = !video ? "640x480" : s.aspect == Aspect::Square ? "1280x800" : "1280x960";
      int width = 0, height = 0;
      parse_size(size, width, height);
      if (video) {
        try {
          const Aspect of_size = video_aspect(width, height);
          if (aspect->count() > 0 && of_size != s.aspect)
            throw std::invalid_argument(size + " is " + (of_size == Aspect::Square ? "square" : "4:3") +
                                        ", not the --aspect given");
        } catch (const std::invalid_argument& e) {
          throw std::invalid_argument(std::string("--size ") + e.what());
        }
      }
      if (!s.demo.empty()) {
        capture_demo(s.demo, s.out, width, height, s.aspect, s.fps, s.skips.explain);
        return kExitOk;
      }
      // Whatever can fail on bad input or a missing GL fails before any output exists.
      Warnings warnings;
      FrameSource source(s.scene, s.scene_file, warnings);
      print_warnings(warnings);
      apply_skip_options(source, s.skips);
      const Palette& palette = source.palette();
      platform::Offscreen target(width, height);
      Presenter presenter(target.get_proc());
      // A GIF takes the indices: present through the identity palette, read red back.
      presenter.set_palette(gif ? index_palette() : palette);
      std::unique_ptr<platform::GifWriter> writer;
      if (gif) writer = std::make_unique<platform::GifWriter>(width, height, palette, kGifDelayCs);
      // The frames' PNGs are put in place together once all are written; a failure removes
      // them, and the folder if this made it.
      OutputFiles outputs;
      if (!gif) outputs.make_folder(s.out);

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
          outputs.add((std::filesystem::path(s.out) / frame_name(i)).string(),
                      encode_png_rgb(image.rgb.data(), width, height));
        }
      }
      if (gif) writer->write(s.out);
      outputs.commit();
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
