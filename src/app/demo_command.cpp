// `mode13 demo`: the spinning object in a window, through the presenter, with keys, mouse,
// an overlay drawn into the index frame, OBJ drop, palette reload and the ramp editor
// (LivePalette: the same reload and edit code the tests drive without a window).
//
// Per frame the app turns degrees into the pipeline's DrawParams (draw_params, load-level
// code with doubles) and the integer core draws; the spin follows the clock, not the frame
// count: kSpinFramesPerSecond spin frames (docs/design.md's 0.7 and 0.45 degrees) a second.
//
// With a scene file (--scene) it shows the file through FrameSource: the light, ambient,
// drag and F (shading) apply to every object; shapes (1-3) and OBJ drop are off.
//
// The ramp keys (R, ], [): an object of one ramp is recoloured, all 16 in turn; an object
// of several (materials) or a scene file keeps its colours, and the keys step through the
// ramps it uses, choosing the one the editor works on and the chart marks.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "mode13/platform/overlay.hpp"
#include "mode13/platform/window.hpp"
#include "commands.hpp"
#include "demo_overlay.hpp"
#include "mode13/files.hpp"
#include "mode13/image_io.hpp"
#include "mode13/live_palette.hpp"
#include "mode13/present.hpp"

#ifdef __EMSCRIPTEN__
#include <emscripten.h>
#endif

namespace mode13::app {
namespace {

using platform::Key;

constexpr double kDegreesPerDragPixel = 0.5;
constexpr double kLightStep = 0.25;          // view-space units an arrow key moves the light
constexpr double kPaletteCheckSeconds = 0.5;
constexpr double kMessageSeconds = 6;
constexpr double kFpsWindowSeconds = 0.5;
constexpr int kColourStep = 4;         // sRGB steps a ramp editor key moves a channel
constexpr double kGammaStep = 1.1;     // factor a ramp editor key turns the gamma by

constexpr const char* kHelp =
    "F flat/gouraud  arrows move the light\n"
    "+/- ambient  R next ramp  1-3 shapes\n"
    "Space pause  S screenshot  H overlay\n"
    "drag: turn  F11/Alt+Enter fullscreen\n"
    "drop an OBJ file to load it  Esc quit\n"
    "P palette  E ramp editor  [ ] ramp\n"
    "editor: r/R g/G b/B less/more colour\n"
    "D dark/lit end  c/C gamma  W write";
// With a scene file: the keys that act on every object, without those that are off there.
constexpr const char* kSceneHelp =
    "F file/flat/gouraud  arrows move light\n"
    "+/- ambient  R [ ] ramp to edit\n"
    "Space pause  S screenshot  H overlay\n"
    "drag: turn  F11/Alt+Enter fullscreen\n"
    "P palette  E ramp editor  Esc quit\n"
    "editor: r/R g/G b/B less/more colour\n"
    "D dark/lit end  c/C gamma  W write";

long microseconds_since(std::chrono::steady_clock::time_point start) {
  return static_cast<long>(
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - start).count());
}

std::string free_screenshot_path() {
  for (int i = 0;; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "mode13-%04d.png", i);
    std::error_code error;  // a folder that cannot be looked into: the write will say why
    if (!std::filesystem::exists(name, error) || error) return std::filesystem::absolute(name, error).string();
  }
}

struct Demo {
  SceneOptions scene;  // with a scene file: its light and ambient, and the editor's ramp
  std::string scene_path;
  double quit_after = 0;    // --quit-after: seconds, > 0; 0 (not given): never
  int start_frame = 0;      // --frame: the spin frame shown first
  bool no_overlay = false;  // --no-overlay: start with the overlay off (H brings it back)

  std::unique_ptr<FrameSource> source;  // a scene file's objects, when scene_path is set
  std::optional<Shading> all_shading;   // a scene file's: every object's, else the file's

  Mesh mesh;
  std::vector<int> used;  // the ramps drawn (ramps_used), ascending
  int edit_ramp = 1;      // the ramp the editor works on and the chart marks
  std::unique_ptr<LivePalette> live;  // the palette, followed on disk and edited
  bool palette_edited = false;        // to be sent to the presenter
  bool show_chart = false, editing = false;
  RampEnd edit_end = RampEnd::Lit;
  std::unique_ptr<Frame> frame = std::make_unique<Frame>();
  std::unique_ptr<DepthBuffer> depth = std::make_unique<DepthBuffer>();
  Workspace work;

  double spin = 0;             // spin frames elapsed (fractional)
  double drag_yaw = 0, drag_pitch = 0;
  bool paused = false;
  int overlay = 0;             // 0 stats, 1 stats and keys, 2 nothing
  bool screenshot = false;
  std::string message;
  double message_until = 0, now = 0;
  double palette_checked = 0;

  void say(const std::string& text, bool error) {
    (error ? std::cerr : std::cout) << "mode13 demo: " << text << std::endl;
    message = text;
    message_until = now + kMessageSeconds;
  }

  // A scene file as the keys and the clock show it now.
  LiveView view() const {
    LiveView v;
    v.spin = spin;
    v.turn = {drag_yaw, drag_pitch, 0};
    v.ambient = scene.ambient;
    v.light_kind = scene.light_kind;
    v.light = scene.light;
    v.shading = all_shading;
    return v;
  }

  // Changes the scene through `change`; keeps the old scene when the new one cannot be
  // drawn (a zero sun direction, a light at an object's centre).
  template <class F>
  void adjust(F change) {
    SceneOptions before = scene;
    change(scene);
    try {
      if (source)
        source->items(view());
      else
        draw_params(scene, 0);
    } catch (const std::invalid_argument& e) {
      scene = before;
      say(e.what(), true);
    } catch (const LoadError& e) {
      scene = before;
      say(e.what(), true);
    }
  }

  // Whether the ramp keys recolour the object (one object of one ramp) or pick among `used`.
  bool recolours() const { return !source && used.size() == 1; }

  // The ramp keys, one step forward (+1) or back (-1).
  void step_ramp(int step) {
    if (recolours()) {
      scene.ramp = (scene.ramp + step + kRamps) % kRamps;
      edit_ramp = scene.ramp;
      used = ramps_used(mesh, scene.ramp);
      return;
    }
    auto at = std::find(used.begin(), used.end(), edit_ramp);
    const int k = at == used.end() ? 0 : static_cast<int>(at - used.begin());
    const int n = static_cast<int>(used.size());
    edit_ramp = used[((k + step) % n + n) % n];
    say("ramp " + std::to_string(edit_ramp) + " " + live->palette().ramp_names[edit_ramp] + " picked for the editor (" +
            std::to_string(n) + " ramps drawn; objects keep their colours)",
        false);
  }

  // The ramps drawn, after a load; the editor takes the first unless it is on one of them.
  void find_used() {
    used.clear();
    if (source) {
      unsigned bits = 0;
      for (const SceneItem& item : source->items(0))
        for (int r : ramps_used(*item.mesh, item.params.ramp)) bits |= 1u << r;
      for (int r = 0; r < kRamps; ++r)
        if ((bits >> r) & 1) used.push_back(r);
    } else {
      used = ramps_used(mesh, scene.ramp);
    }
    if (std::find(used.begin(), used.end(), edit_ramp) == used.end()) edit_ramp = used.front();
  }

  unsigned used_bits() const {
    unsigned bits = 0;
    for (int r : used) bits |= 1u << r;
    return bits;
  }

  void load_mesh(SceneOptions options) {
    try {
      Warnings warnings;
      Mesh loaded = load_scene_mesh(options, live->palette(), warnings);
      print_warnings(warnings);
      mesh = std::move(loaded);
      scene = options;
      find_used();
      const std::string colours = used.size() > 1 ? " (" + std::to_string(used.size()) + " ramps)" : "";
      say((options.mesh_path.empty() ? "shape: " + options.shape : "loaded " + options.mesh_path) + colours,
          false);
    } catch (const LoadError& e) {
      say(e.what(), true);  // the old mesh stays
    } catch (const std::invalid_argument& e) {
      say(e.what(), true);
    }
  }

  // Reloads the palette when its file changed; a file that does not load leaves the old one.
  // True when the palette or the message changed (the window must be drawn again).
  bool check_palette(Presenter& presenter) {
    bool changed = false;
    if (palette_edited) presenter.set_palette(live->palette()), palette_edited = false, changed = true;
    if (now - palette_checked < kPaletteCheckSeconds) return changed;
    palette_checked = now;
    if (const auto change = live->poll()) {
      if (!change->error) presenter.set_palette(live->palette());
      say(change->message, change->error);
      changed = true;
    }
    return changed;
  }

  // The ramp editor's keys (on the object's ramp); false for a key it does not take.
  bool on_editor_text(char32_t c) {
    const int channel = c == 'r' || c == 'R' ? 0 : c == 'g' || c == 'G' ? 1 : c == 'b' || c == 'B' ? 2 : -1;
    if (channel >= 0) {
      live->nudge(edit_ramp, edit_end, channel, c < 'a' ? kColourStep : -kColourStep);
    } else if (c == 'c' || c == 'C') {
      live->nudge_gamma(edit_ramp, c == 'C' ? kGammaStep : 1 / kGammaStep);
    } else if (c == 'd' || c == 'D') {
      edit_end = edit_end == RampEnd::Lit ? RampEnd::Dark : RampEnd::Lit;
      return true;
    } else if (c == 'w' || c == 'W') {
      try {
        const bool was_spec = live->is_spec();
        const std::string path = live->write_spec();
        say("wrote " + path + (was_spec ? "" : " (a new spec; now following it)"), false);
      } catch (const IoError& e) {
        say(e.what(), true);
      }
      return true;
    } else {
      return false;
    }
    palette_edited = true;
    return true;
  }

  void on_key(Key key, bool alt, platform::Window& window) {
    switch (key) {
      case Key::Escape: window.close(); break;
      case Key::F11: window.toggle_fullscreen(); break;
      case Key::Enter:
        if (alt) window.toggle_fullscreen();
        break;
      case Key::Left: adjust([](SceneOptions& s) { s.light[0] -= kLightStep; }); break;
      case Key::Right: adjust([](SceneOptions& s) { s.light[0] += kLightStep; }); break;
      case Key::Up: adjust([](SceneOptions& s) { s.light[1] += kLightStep; }); break;
      case Key::Down: adjust([](SceneOptions& s) { s.light[1] -= kLightStep; }); break;
      default: break;  // the demo's other keys come as text (on_text)
    }
  }

  void on_text(char32_t c) {
    if (editing && on_editor_text(c)) return;
    switch (c) {
      case 'f': case 'F':
        if (source) {  // every object: as in the file -> all flat -> all Gouraud -> as in the file
          all_shading = !all_shading                       ? std::optional(Shading::Flat)
                        : *all_shading == Shading::Flat ? std::optional(Shading::Gouraud)
                                                        : std::nullopt;
          say(std::string("shading: ") + shading_name(), false);
        } else {
          scene.shading = scene.shading == Shading::Flat ? Shading::Gouraud : Shading::Flat;
        }
        break;
      case '+': case '=':
        if (scene.ambient < kMaxShade) ++scene.ambient;
        break;
      case '-': case '_':
        if (scene.ambient > 0) --scene.ambient;
        break;
      case 'r': case 'R': step_ramp(1); break;
      case '1': case '2': case '3': {
        if (source) {
          say("the scene file sets the shapes: keys 1-3 are off", false);
          break;
        }
        SceneOptions o = scene;
        o.mesh_path.clear();
        o.shape = c == '1' ? "torus" : c == '2' ? "sphere" : "cube";
        o.materials.clear();  // a built-in shape has none
        load_mesh(o);
        break;
      }
      case ' ': paused = !paused; break;
      case 's': case 'S': screenshot = true; break;
      case 'h': case 'H': overlay = (overlay + 1) % 3; break;
      case '[': step_ramp(-1); break;
      case ']': step_ramp(1); break;
      case 'p': case 'P': show_chart = !show_chart; break;
      case 'e': case 'E': editing = !editing; break;
      default: break;
    }
  }

  const char* shading_name() const {
    if (source && !all_shading) return "as in the file";
    return (source ? *all_shading : scene.shading) == Shading::Flat ? "flat" : "gouraud";
  }

  // render_us and present_us (draw and glFinish, before the swap) are the means over the
  // last fps window, as fps is: a single frame's present jumps with llvmpipe's threads.
  void draw_overlay(double fps, long render_us, long present_us, const DrawStats& stats) {
    if (overlay < 2) {
      std::ostringstream s;
      // No fps yet (a paused demo draws only when something changes): a dash.
      s << (fps > 0 ? std::to_string(static_cast<int>(fps + 0.5)) : std::string("-")) << " fps  render " << render_us << " us  present " << present_us
        << " us\n"
        << stats.drawn << " drawn  " << stats.culled << " culled\n"
        << (source && !all_shading ? "file shading" : shading_name()) << "  ambient " << scene.ambient
        << "  ramp " << edit_ramp;
      if (used.size() > 1) s << " of " << used.size();
      s << (paused ? "  paused" : "");
      platform::draw_text(*frame, 2, 2, s.str(), kInk, kShadow);
    }
    if (overlay == 1) {
      platform::draw_text(*frame, 2, 4 * platform::kTextLineHeight, source ? kSceneHelp : kHelp, kInk, kShadow);
    } else {
      if (show_chart)
        platform::draw_palette_chart(*frame, 0, 4 * platform::kTextLineHeight,
                                     live->palette().ramp_names, editing ? edit_ramp : -1, kInk, used_bits());
      if (editing) draw_ramp_editor(*frame, *live, edit_ramp, edit_end, 4 * platform::kTextLineHeight);
    }
    if (now < message_until) draw_message(*frame, message);
  }

  // The loop's state between frames: step() is one turn of the loop, called by the
  // desktop's while loop and, in the browser, by emscripten_set_main_loop.
  std::unique_ptr<platform::Window> window;
  std::unique_ptr<Presenter> presenter;
  bool redraw = true;  // something changed since the last frame drawn
  double last = 0, fps_since = 0, fps = 0;
  int fps_frames = 0;
  long render_us = 0, present_us = 0;  // shown: means over the last window
  long render_sum_us = 0, present_sum_us = 0, present_samples = 0;
  bool first = true, message_shown = false;
  int drawn_width = 0, drawn_height = 0;

  // Loads the scene and opens the window. kExitOk, or kExitBadInput with no display.
  int start() {
    Warnings warnings;
    if (!scene_path.empty()) {
      source = std::make_unique<FrameSource>(scene, scene_path, warnings, /*any_shading=*/true);
      print_warnings(warnings);
      const SceneFile& file = source->file();
      scene.ambient = file.ambient;
      scene.light_kind = file.light_kind;
      scene.light = file.light;
      live = std::make_unique<LivePalette>(file.palette_path);  // as load_scene_file_palette
      edit_ramp = file.objects.front().ramp;
    } else {
      live = std::make_unique<LivePalette>(scene.palette_path);  // as load_scene_palette
      mesh = load_scene_mesh(scene, live->palette(), warnings);
      print_warnings(warnings);
      draw_params(scene, 0);  // an impossible light is a usage error before any window opens
      edit_ramp = scene.ramp;
    }
    find_used();

    std::string no_display;
    window = platform::Window::open("mode13", 4 * kFrameWidth, 4 * kFrameWidth * 3 / 4, no_display);
    if (!window) {
      std::cerr << "mode13 demo: no display to open a window on (" << no_display << ").\n"
                << "To render without a display, use mode13 capture, e.g.\n"
                << "  mode13 capture " << (scene_path.empty() ? "" : "--scene " + scene_path + " ")
                << "--frames 120 --out spin.gif\n";
      return kExitBadInput;
    }
    presenter = std::make_unique<Presenter>(window->get_proc());
    presenter->set_palette(live->palette());
    // Paused, with nothing changed since the last frame drawn, the demo neither renders nor
    // presents: it sleeps until an event (any of these) or the next palette check.
    window->events.key = [this](Key k, bool alt) { redraw = true; on_key(k, alt, *window); };
    window->events.text = [this](char32_t c) { redraw = true; on_text(c); };
    window->events.refresh = [this] { redraw = true; };
    window->events.drag = [this](double dx, double dy) {
      redraw = true;
      drag_yaw += dx * kDegreesPerDragPixel;
      drag_pitch += dy * kDegreesPerDragPixel;
    };
    window->events.drop = [this](const std::string& path) {
      redraw = true;
      if (source) {
        say("the scene file sets the meshes: dropping an OBJ is off (" + path + ")", false);
        return;
      }
      SceneOptions o = scene;
      o.mesh_path = path;
      o.ramp_given = false;  // a dropped file shows its own colours; the choices were the old file's
      o.materials.clear();
      load_mesh(o);
    };
    spin = start_frame;
    if (no_overlay) overlay = 2;
    last = fps_since = window->time();
    return kExitOk;
  }

  // One turn of the loop: renders and presents a frame unless paused with nothing changed.
  // False once the loop should end (the window closed, --quit-after passed).
  bool step() {
    if (window->should_close()) return false;
    now = window->time();
    if (quit_after > 0 && now >= quit_after) return false;
    if (!paused) spin += (now - last) * kSpinFramesPerSecond;
    last = now;
    if (check_palette(*presenter)) redraw = true;
    int width = 0, height = 0;
    window->framebuffer_size(width, height);
    const bool message_showing = now < message_until;
    if (paused && !redraw && !screenshot && message_showing == message_shown &&
        width == drawn_width && height == drawn_height) {
      double wait = kPaletteCheckSeconds;
      if (quit_after > 0) wait = std::min(wait, quit_after - now);
      if (message_showing) wait = std::min(wait, message_until - now);  // to take it down
      window->wait_events(std::max(0.0, wait));
      // Idle time is no frame time: the fps window starts again when drawing resumes.
      fps_since = window->time();
      fps_frames = 0;
      render_sum_us = present_sum_us = present_samples = 0;
      return true;
    }
    redraw = false;
    message_shown = message_showing;
    drawn_width = width;
    drawn_height = height;

    // Render: the integer pipeline alone, after the doubles of the pose are turned into
    // its parameters.
    DrawStats stats;
    std::chrono::steady_clock::time_point start;
    if (source) {
      const std::vector<SceneItem> items = source->items(view());
      start = std::chrono::steady_clock::now();
      stats = source->render_items(items, *frame, *depth, work);
    } else {
      SceneOptions pose = scene;
      pose.yaw += kSpinYawPerFrame * spin + drag_yaw;
      pose.pitch += kSpinPitchPerFrame * spin + drag_pitch;
      const DrawParams params = draw_params(pose, 0);
      start = std::chrono::steady_clock::now();
      stats = render_frame(mesh, params, 0, *frame, *depth, work);
    }
    render_sum_us += microseconds_since(start);
    if (fps == 0) render_us = render_sum_us / (fps_frames + 1);  // until the first window ends
    if (screenshot) {
      screenshot = false;
      const std::string path = free_screenshot_path();
      try {
        write_png(path, *frame, live->palette());
        say("screenshot: " + path, false);
      } catch (const IoError& e) {
        say(e.what(), true);
      }
    }
    draw_overlay(fps, render_us, present_us, stats);

    // Present: the presenter's draw and a glFinish, so that the GL's work is counted and
    // the swap's wait for vsync is not.
    const auto present_start = std::chrono::steady_clock::now();
    presenter->draw(*frame, width, height, Aspect::Display4x3);
    presenter->finish();
    present_sum_us += microseconds_since(present_start);
    ++present_samples;
    if (fps == 0) present_us = present_sum_us / present_samples;
    window->swap_buffers();
    if (first) {
      const std::string what =
          source ? scene_path + " (" + std::to_string(source->file().objects.size()) +
                       (source->file().objects.size() == 1 ? " object)" : " objects)")
                 : scene.mesh_path.empty() ? scene.shape : scene.mesh_path;
      std::cout << "mode13 demo: showing " << what << " through " << presenter->renderer()
                << "; press H for the keys" << std::endl;
      first = false;
    }
    window->poll_events();

    ++fps_frames;
    if (now - fps_since >= kFpsWindowSeconds) {
      fps = fps_frames / (now - fps_since);
      render_us = render_sum_us / fps_frames;
      present_us = present_samples > 0 ? present_sum_us / present_samples : 0;
      render_sum_us = present_sum_us = present_samples = 0;
      fps_frames = 0;
      fps_since = now;
    }
    return true;
  }

  int run() {
    if (const int status = start(); status != kExitOk) return status;
#ifdef __EMSCRIPTEN__
    // The browser calls step once an animation frame; run returns at once and the Demo,
    // which the caller keeps, lives on. A throw in a step ends the loop with its message.
    emscripten_set_main_loop_arg(
        [](void* self) {
          auto& demo = *static_cast<Demo*>(self);
          bool more = true;
          if (run_reporting("demo", [&] { more = demo.step(); return kExitOk; }) != kExitOk || !more)
            emscripten_cancel_main_loop();
        },
        this, 0, false);
#else
    while (step()) {
    }
    presenter.reset();  // the window closes here, as it did before step() was factored out
    window.reset();
#endif
    return kExitOk;
  }
};

}  // namespace

Command add_demo_command(CLI::App& app) {
  auto demo = std::make_shared<Demo>();
  CLI::App* c = app.add_subcommand("demo", "the spinning object in a window (keys: press H)");
  add_scene_options(*c, demo->scene);
  add_scene_file_option(*c, demo->scene_path, /*positional=*/true);
  c->add_option("--quit-after", demo->quit_after, "quit after this many seconds, more than 0 (for scripted runs)")
      ->check(CLI::Validator(
          [](std::string& text) {
            double seconds = 0;
            if (CLI::detail::lexical_cast(text, seconds) && seconds > 0 && seconds <= 1e6) return std::string{};
            return "expected seconds, more than 0 and at most 1000000, got '" + text + "'";  // NaN too
          },
          "SECONDS"));
  c->add_flag("--paused", demo->paused, "start with the spin paused (Space resumes it)");
  c->add_option("--frame", demo->start_frame, "start at this spin frame (as mode13 capture numbers them)")
      ->check(CLI::Range(0, 1000000));
  c->add_flag("--no-overlay", demo->no_overlay, "start with the overlay off (H shows it)");
  auto demo_file = std::make_shared<std::string>();
  CLI::Option* file = c->add_option("--demo", *demo_file, "a demo file to play (as the positional DEMO.toml does)")
                          ->check(not_empty());
  // A demo file's own options (demo_play.cpp).
  auto play = std::make_shared<PlayDemo>();
  c->add_flag("--mute", play->mute, "a demo file with music: play it silent, on the window's clock");
  c->add_option("--log-frames", play->log_frames,
                "a demo file: write FILE at the end, a line 'FRAME SAMPLE' for each frame shown (SAMPLE: the "
                "music's sample frame it was shown for, -1 on the window's clock)")
      ->check(not_empty());
  c->add_option("--stall", play->stall,
                "for tests: a demo file's loop sleeps this many seconds after each frame it shows, 0..10 "
                "(frames are then skipped, not slowed)")
      ->check(finite_range(0, 10));
  for (const char* name : {"--mesh", "--shape", "--shading", "--yaw", "--pitch", "--roll", "--distance", "--light", "--sun",
                           "--ambient", "--ramp", "--material", "--palette", "--no-fit", "--scene"})
    file->excludes(c->get_option(name));
  return [demo, demo_file, play] {
    return run_reporting("demo", [&] {
      // A demo file (parts and tracks) plays on its clock; a scene file is shown live.
      std::string path = *demo_file;
      if (path.empty() && !demo->scene_path.empty() && is_demo_text(read_file(demo->scene_path))) path = demo->scene_path;
      if (!path.empty()) {
        PlayDemo options = *play;
        options.path = path;
        options.start_frame = demo->start_frame;
        options.quit_after = demo->quit_after;
        options.paused = demo->paused;
        options.no_overlay = demo->no_overlay;
        return play_demo(options);
      }
      if (play->mute || !play->log_frames.empty() || play->stall > 0)
        throw std::invalid_argument("--mute, --log-frames and --stall are for a demo file (DEMO.toml)");
      return demo->run();
    });
  };
}

}  // namespace mode13::app
