// `mode13 render`: draws frames of the spin animation offscreen and writes the last one.
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "commands.hpp"
#include "mode13/image_io.hpp"
#include "mode13/measure.hpp"
#include "mode13/pipeline.hpp"
#include "mode13/raster.hpp"

namespace mode13::app {
namespace {

const CLI::Validator kVec3{[](std::string& text) {
                             Vec3d ignored;
                             return parse_vec3(text, ignored)
                                        ? std::string{}
                                        : "expected three numbers X,Y,Z, got '" + text + "'";
                           },
                           "X,Y,Z"};

// A bound as the help shows it: whole numbers without an exponent.
std::string bound_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, std::fabs(v) < 1e15 && v == std::floor(v) ? "%.0f" : "%g", v);
  return text;
}

// Where the object's light vector is taken, and why (Quality::light_mode; LightMode::Auto's
// bound: pipeline.hpp, light_per_object).
std::string light_choice(const Mesh& mesh, const DrawParams& params) {
  const Light& light = params.light;
  if (light.kind == LightKind::Sun) return "a sun, one vector per object (exact)";
  const LightMode mode = params.quality.light_mode;
  const Vec3Pos c = object_position(params);
  const double dx = static_cast<double>(light.position.x) - c.x;
  const double dy = static_cast<double>(light.position.y) - c.y;
  const double dz = static_cast<double>(light.position.z) - c.z;
  const double distance = std::sqrt(dx * dx + dy * dy + dz * dz) / kPosOne;
  const double least = std::ldexp(static_cast<double>(auto_light_distance(mesh)), -mesh.pos_bits);
  std::ostringstream out;
  out.precision(3);
  if (light_per_object(mesh, params)) {
    if (mode != LightMode::Auto) return "per object (LightMode::PerObject, the seed's rule)";
    out << "per object (within half a shade: distance " << distance << " >= " << least << " units)";
    return out.str();
  }
  out << (params.shading == Shading::Gouraud && mode != LightMode::PerPolygon ? "per vertex"
                                                                               : "per polygon centroid");
  if (mode == LightMode::Auto) out << " (distance " << distance << " < " << least << " units)";
  return out.str();
}

// 64-bit FNV-1a of the frame's 64000 index bytes, row 0 first: `render --hash`. Byte-wise
// and unsigned (wrapping by definition), so every machine computes the same value.
uint64_t frame_hash(const Frame& frame) {
  uint64_t h = 0xcbf29ce484222325u;
  for (int y = 0; y < kFrameHeight; ++y) {
    const uint8_t* row = frame.row(y);
    for (int x = 0; x < kFrameWidth; ++x) h = (h ^ row[x]) * 0x100000001b3u;
  }
  return h;
}

}  // namespace

void print_warnings(const Warnings& warnings) {
  for (const std::string& w : grouped_warnings(warnings)) std::cerr << "mode13: warning: " << w << '\n';
}

CLI::Validator finite_range(double low, double high) {
  const std::string range = bound_text(low) + ".." + bound_text(high);
  return CLI::Validator(
      [low, high, range](std::string& text) {
        double v = 0;
        if (CLI::detail::lexical_cast(text, v) && v >= low && v <= high) return std::string{};  // false for NaN
        return "expected a number in " + range + ", got '" + text + "'";
      },
      "NUMBER in " + range);
}

CLI::Validator not_empty() {
  return CLI::Validator([](std::string& text) { return text.empty() ? "empty path" : std::string{}; }, "");
}

void add_scene_options(CLI::App& c, SceneOptions& o) {
  // Files are not checked here: a missing or unreadable file is bad input (exit 1, named by
  // the loader), not bad usage.
  auto* mesh = c.add_option("--mesh", o.mesh_path, "Wavefront OBJ file to draw")->check(not_empty());
  c.add_option("--shape", o.shape, "built-in shape (default: torus)")
      ->check(CLI::IsMember({"torus", "sphere", "cube"}))
      ->excludes(mesh);
  c.add_option("--shading", o.shading, "flat or gouraud (default: gouraud)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, Shading>{{"flat", Shading::Flat}, {"gouraud", Shading::Gouraud}}));
  c.add_option("--yaw", o.yaw, "turn about y, degrees")->check(finite_range(-1e6, 1e6));
  c.add_option("--pitch", o.pitch, "turn about x, degrees")->check(finite_range(-1e6, 1e6));
  c.add_option("--roll", o.roll, "turn about z, degrees")->check(finite_range(-1e6, 1e6));
  c.add_option("--distance", o.distance, "object centre's distance from the camera (default: 3)")
      ->check(finite_range(0.0, 10000.0));
  auto* light = c.add_option_function<std::string>(
                     "--light",
                     [&o](const std::string& t) {
                       parse_vec3(t, o.light);
                       o.light_kind = LightKind::Point;
                     },
                     "point light position X,Y,Z in view space")
                    ->check(kVec3);
  c.add_option_function<std::string>(
       "--sun",
       [&o](const std::string& t) {
         parse_vec3(t, o.light);
         o.light_kind = LightKind::Sun;
       },
       "directional light X,Y,Z (towards the light), view space (default: -1,1,1)")
      ->check(kVec3)
      ->excludes(light);
  c.add_option("--ambient", o.ambient, "ambient shade 0..15 (default: 3)")->check(CLI::Range(0, 15));
  c.add_option_function<int>(
       "--ramp",
       [&o](int ramp) {
         o.ramp = ramp;
         o.ramp_given = true;
       },
       "the object's colour ramp 0..15 (default: 1); given, the whole object is drawn in it")
      ->check(CLI::Range(0, 15));
  c.add_option_function<std::vector<std::string>>(
       "--material",
       [&o](const std::vector<std::string>& texts) {
         for (const std::string& t : texts) parse_material_choice(t, o.materials.emplace_back());
       },
       "a material's ramp, NAME=RAMP (RAMP 0..15 or a ramp name); repeatable")
      ->check(CLI::Validator(
          [](std::string& text) {
            MaterialChoice ignored;
            return parse_material_choice(text, ignored) ? std::string{}
                                                        : "expected NAME=RAMP, got '" + text + "'";
          },
          "NAME=RAMP"));
  c.add_option("--palette", o.palette_path, "palette file: .gpl, JASC .pal, or a .toml ramp spec")
      ->check(not_empty());
  c.add_flag("--no-fit{false}", o.fit, "keep the OBJ file's coordinates (no centring or scaling)");
}

void add_scene_file_option(CLI::App& c, std::string& path, bool positional) {
  CLI::Option* scene = c.add_option(positional ? "scene,--scene" : "--scene", path,
                                    "TOML scene file: several objects, a light (docs/scenes.md)")
                          ->check(not_empty());
  for (const char* name : {"--mesh", "--shape", "--shading", "--yaw", "--pitch", "--roll", "--distance",
                           "--light", "--sun", "--ambient", "--ramp", "--material", "--palette", "--no-fit"})
    scene->excludes(c.get_option(name));
}

FrameSource::FrameSource(const SceneOptions& options, const std::string& scene_path, Warnings& warnings,
                         bool any_shading)
    : options_(options), from_file_(!scene_path.empty()) {
  if (from_file_) {
    file_ = load_scene_file(scene_path);
    SceneFile loading = file_;  // the loader skips the vertex normals of flat objects
    if (any_shading)
      for (SceneObject& o : loading.objects) o.shading = Shading::Gouraud;
    palette_ = load_scene_file_palette(file_);
    meshes_ = load_scene_file_meshes(loading, palette_, warnings);
    scene_items(file_, meshes_, 0);  // a bad light fails here, before anything is drawn
  } else {
    palette_ = load_scene_palette(options);
    meshes_.meshes.push_back(load_scene_mesh(options, palette_, warnings, &material_ramps_));
    meshes_.of_object = {0};
    draw_params(options, 0);  // a bad light fails here, before anything is drawn or written
  }
}

DrawStats FrameSource::render(int frame_index, Frame& frame, DepthBuffer& depth, Workspace& work) const {
  if (!from_file_) return render_frame(meshes_[0], draw_params(options_, frame_index), 0, frame, depth, work);
  return render_items(items(frame_index), frame, depth, work);
}

std::vector<SceneItem> FrameSource::items(int frame_index) const { return scene_items(file_, meshes_, frame_index); }

std::vector<SceneItem> FrameSource::items(const LiveView& view) const {
  // Frame 0 of a copy whose angles are the view's: angles + spin * view.spin + turn, so
  // that a whole view.spin with no turn is exactly items(view.spin).
  SceneFile live = file_;
  live.ambient = view.ambient;
  live.light_kind = view.light_kind;
  live.light = view.light;
  for (size_t k = 0; k < live.objects.size(); ++k) {
    SceneObject& o = live.objects[k];
    for (int a = 0; a < 3; ++a) o.angles[a] = o.angles[a] + o.spin[a] * view.spin + view.turn[a];
    if (view.shading) o.shading = *view.shading;
    // Gouraud reads a normal per vertex: an object loaded flat has none to read.
    if (o.shading == Shading::Gouraud && meshes_[k].vertex_normals.empty())
      throw std::logic_error("object " + std::to_string(k + 1) + " has no vertex normals to draw it Gouraud");
  }
  return scene_items(live, meshes_, 0);
}

DrawStats FrameSource::render_items(std::span<const SceneItem> items, Frame& frame, DepthBuffer& depth,
                                    Workspace& work) const {
  return render_scene(items, static_cast<uint8_t>(file_.background), frame, depth, work, skips_);
}

std::string FrameSource::explain() const {
  std::ostringstream out;
  std::vector<SceneItem> items;
  std::vector<std::string> names;
  if (from_file_) {
    items = scene_items(file_, meshes_, 0);
    for (const SceneObject& o : file_.objects)
      names.push_back(o.mesh_path.empty() ? o.shape : o.mesh_path);
  } else {
    items.push_back({&meshes_[0], draw_params(options_, 0)});
    names.push_back(options_.mesh_path.empty() ? options_.shape : options_.mesh_path);
  }
  const bool skipping = !from_file_ ? false : skips_.bounds;
  out << items.size() << (items.size() == 1 ? " object" : " objects") << '\n';
  bool any_depth = false;
  for (size_t k = 0; k < items.size(); ++k) {
    const SceneItem& item = items[k];
    const bool gouraud = item.params.shading == Shading::Gouraud;
    const bool depth = scene_uses_depth_test(*item.mesh, item.params, items.size());
    any_depth = any_depth || depth;
    out << "object " << k + 1 << " (" << names[k] << "): vertex normals "
        << (gouraud ? "computed (Gouraud)" : "skipped (flat)") << "; depth test "
        << (depth ? (items.size() > 1 ? "on (it shares the frame)" : "on (not closed convex)")
                  : "off (closed convex: culling alone is exact)");
    if (from_file_) {
      out << "; ";
      switch (object_bounds(*item.mesh, item.params)) {
        case Bounds::Inside: out << "inside the clip volume (near plane, guard band): clip tests "; break;
        case Bounds::Outside: out << "outside the view (behind the near plane or off screen): the whole object "; break;
        case Bounds::Crossing: out << "crosses a clip plane: clipped as usual"; break;
      }
      if (object_bounds(*item.mesh, item.params) != Bounds::Crossing)
        out << (skipping ? "skipped" : "not skipped (--no-skips)");
    }
    out << "; light: " << light_choice(*item.mesh, item.params);
    if (gouraud && from_file_ && item.params.quality.normal_mode == NormalMode::LightInObjectSpace)
      out << "; relight: " << (skips_.relight ? "skipped while its light in object space is unchanged"
                                              : "every frame (--no-skips)");
    const std::vector<int> ramps = ramps_used(*item.mesh, item.params.ramp);
    out << "; " << (ramps.size() == 1 ? "ramp" : "ramps");
    for (size_t r = 0; r < ramps.size(); ++r) out << (r ? ", " : " ") << ramps[r];
    out << '\n';
  }
  out << describe(material_ramps_, palette_);
  out << "z-buffer: " << (any_depth ? "cleared and tested" : "skipped (one closed convex object)") << '\n';
  if (from_file_) {
    // Frame 0 drawn to see whether one polygon covers it (SceneSkips::background).
    auto frame = std::make_unique<Frame>();
    auto depth = std::make_unique<DepthBuffer>();
    Workspace work;
    const bool covered = render_items(items, *frame, *depth, work).covered;
    out << "background clear: ";
    if (!skips_.background) out << "every frame (--no-skips)";
    else if (covered) out << "skipped while one polygon covers the whole frame (frame 0: one does)";
    else out << "cleared (frame 0 has no polygon covering the whole frame; each frame is checked)";
    out << '\n';
  }
  return out.str();
}

void add_skip_options(CLI::App& c, SkipOptions& options) {
  c.add_flag("--explain", options.explain, "print what the scene's analysis skips, per object");
  c.add_flag("--no-skips", options.no_skips, "with --scene: draw every object fully (the frames are the same)");
}

void apply_skip_options(FrameSource& source, const SkipOptions& options) {
  source.set_skips(!options.no_skips);
  if (options.explain) std::cout << source.explain();
}

Command add_render_command(CLI::App& app) {
  struct State {
    SceneOptions scene;
    int frames = 1;
    std::string out, indices;
    std::string scene_file;
    SkipOptions skips;
    bool hash = false;
    std::string lanes = "widest";
    std::string quality;
    RenderDemo demo;
  };
  auto state = std::make_shared<State>();
  CLI::App* c = app.add_subcommand("render", "draw frames offscreen; write the last as PNG and/or raw indices");
  add_scene_options(*c, state->scene);
  add_scene_file_option(*c, state->scene_file);
  add_skip_options(*c, state->skips);
  c->add_option("--frames", state->frames, "frames of the spin to draw; the last is written (default: 1)")
      ->check(CLI::Range(1, 10000000));
  c->add_option("--out", state->out, "PNG file for the frame (default: mode13.png when no --indices)")
      ->check(not_empty());
  c->add_option("--indices", state->indices, "raw 64000-byte index frame")->check(not_empty());
  c->add_flag("--hash", state->hash,
              "print each frame's hash, \"FRAME HASH\" (64-bit FNV-1a of its 64000 indices, hex); "
              "writes no PNG unless --out");
  CLI::Option* demo = c->add_option("--demo", state->demo.path, "TOML demo file: parts, tracks, palette effects (docs/demos.md)")
                          ->check(not_empty());
  for (const char* name : {"--mesh", "--shape", "--shading", "--yaw", "--pitch", "--roll", "--distance", "--light", "--sun",
                           "--ambient", "--ramp", "--material", "--palette", "--no-fit", "--scene", "--frames", "--no-skips"})
    demo->excludes(c->get_option(name));
  c->add_option("--frame", state->demo.frame, "with --demo: the frame to write (default: 0)")
      ->check(CLI::Range(int64_t{0}, kMaxDemoFrames - 1))
      ->needs(demo);
  c->add_option("--hashes", state->demo.hashes, "with --demo: write every frame's \"FRAME HASH\" of a whole playback")
      ->check(not_empty())
      ->needs(demo);
  std::vector<std::string> settings;
  for (const Setting& setting : standard_settings()) settings.push_back(setting.name);
  c->add_option("--quality", state->quality, "one of mode13 bench's quality settings, by its name (default: default)")
      ->check(CLI::IsMember(settings))
      ->excludes(c->get_option("--scene"));
  // Hidden: which copy of the span loop draws (raster.hpp), for tools/cross, which holds the
  // three copies' frames equal. 8 needs AVX2; plain is the copy without intrinsics.
  c->add_option("--lanes", state->lanes, "the span loop's copy: widest, 8 (AVX2), 4 (SSE2) or plain")
      ->check(CLI::IsMember({"widest", "8", "4", "plain"}))
      ->group("");

  return [state] {
    State& s = *state;
    return run_reporting("render", [&] {
      if (s.lanes == "8" && widest_span_lanes() < 8) {
        std::cerr << "mode13 render: --lanes 8 needs AVX2, which this processor does not have\n";
        return kExitUsage;
      }
      set_span_plain(s.lanes == "plain");
      set_span_lanes(s.lanes == "8" || s.lanes == "widest" ? widest_span_lanes() : 4);
      if (!s.demo.path.empty()) {
        s.demo.out = s.out;
        s.demo.indices = s.indices;
        s.demo.hash = s.hash;
        s.demo.explain = s.skips.explain;
        if (s.demo.out.empty() && s.demo.indices.empty() && !s.demo.hash && s.demo.hashes.empty() && !s.demo.explain)
          s.demo.out = "mode13.png";
        return render_demo(s.demo);
      }
      for (const Setting& setting : standard_settings())
        if (setting.name == s.quality) {
          s.scene.quality = setting.quality;
          s.scene.pos_bits = setting.pos_bits;
        }
      Warnings warnings;
      FrameSource source(s.scene, s.scene_file, warnings);
      print_warnings(warnings);
      apply_skip_options(source, s.skips);
      const Palette& palette = source.palette();
      auto frame = std::make_unique<Frame>();
      auto depth = std::make_unique<DepthBuffer>();
      Workspace work;
      for (int i = 0; i < s.frames; ++i) {
        source.render(i, *frame, *depth, work);
        if (s.hash) std::printf("%d %016" PRIx64 "\n", i, frame_hash(*frame));
      }
      if (s.out.empty() && s.indices.empty() && !s.hash) s.out = "mode13.png";
      OutputFiles outputs;  // the PNG and the indices together, or neither
      if (!s.out.empty()) outputs.add(s.out, encode_png(*frame, palette));
      if (!s.indices.empty()) outputs.add(s.indices, index_bytes(*frame));
      outputs.commit();
      if (!s.out.empty()) std::cout << "wrote " << s.out << '\n';
      if (!s.indices.empty()) std::cout << "wrote " << s.indices << '\n';
      return kExitOk;
    });
  };
}

}  // namespace mode13::app
