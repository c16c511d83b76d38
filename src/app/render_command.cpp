// `mode13 render`: draws frames of the spin animation offscreen and writes the last one.
#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "mode13/image_io.hpp"
#include "mode13/pipeline.hpp"

namespace mode13::app {
namespace {

const CLI::Validator kVec3{[](std::string& text) {
                             Vec3d ignored;
                             return parse_vec3(text, ignored)
                                        ? std::string{}
                                        : "expected three numbers X,Y,Z, got '" + text + "'";
                           },
                           "X,Y,Z"};

}  // namespace

void print_warnings(const Warnings& warnings) {
  for (const std::string& w : warnings) std::cerr << "mode13: warning: " << w << '\n';
}

void add_scene_options(CLI::App& c, SceneOptions& o) {
  // Files are not checked here: a missing or unreadable file is bad input (exit 1, named by
  // the loader), not bad usage.
  auto* mesh = c.add_option("--mesh", o.mesh_path, "Wavefront OBJ file to draw");
  c.add_option("--shape", o.shape, "built-in shape (default: torus)")
      ->check(CLI::IsMember({"torus", "sphere", "cube"}))
      ->excludes(mesh);
  c.add_option("--shading", o.shading, "flat or gouraud (default: gouraud)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, Shading>{{"flat", Shading::Flat}, {"gouraud", Shading::Gouraud}}));
  c.add_option("--yaw", o.yaw, "turn about y, degrees")->check(CLI::Range(-1e6, 1e6));
  c.add_option("--pitch", o.pitch, "turn about x, degrees")->check(CLI::Range(-1e6, 1e6));
  c.add_option("--roll", o.roll, "turn about z, degrees")->check(CLI::Range(-1e6, 1e6));
  c.add_option("--distance", o.distance, "object centre's distance from the camera (default: 3)")
      ->check(CLI::Range(0.0, 10000.0));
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
  c.add_option("--ramp", o.ramp, "the object's colour ramp 0..15 (default: 1)")->check(CLI::Range(0, 15));
  c.add_option("--palette", o.palette_path, "palette file: .gpl, JASC .pal, or a .toml ramp spec");
  c.add_flag("--no-fit{false}", o.fit, "keep the OBJ file's coordinates (no centring or scaling)");
}

Command add_render_command(CLI::App& app) {
  struct State {
    SceneOptions scene;
    int frames = 1;
    std::string out, indices;
  };
  auto state = std::make_shared<State>();
  CLI::App* c = app.add_subcommand("render", "draw frames offscreen; write the last as PNG and/or raw indices");
  add_scene_options(*c, state->scene);
  c->add_option("--frames", state->frames, "frames of the spin to draw; the last is written (default: 1)")
      ->check(CLI::Range(1, 10000000));
  c->add_option("--out", state->out, "PNG file for the frame (default: mode13.png when no --indices)");
  c->add_option("--indices", state->indices, "raw 64000-byte index frame");

  return [state] {
    State& s = *state;
    try {
      Warnings warnings;
      const Mesh mesh = load_scene_mesh(s.scene, warnings);
      print_warnings(warnings);
      const Palette palette = load_scene_palette(s.scene);
      auto frame = std::make_unique<Frame>();
      auto depth = std::make_unique<DepthBuffer>();
      Workspace work;
      for (int i = 0; i < s.frames; ++i)
        render_frame(mesh, draw_params(s.scene, i), 0, *frame, *depth, work);
      if (s.out.empty() && s.indices.empty()) s.out = "mode13.png";
      if (!s.out.empty()) {
        write_png(s.out, *frame, palette);
        std::cout << "wrote " << s.out << '\n';
      }
      if (!s.indices.empty()) {
        write_indices(s.indices, *frame);
        std::cout << "wrote " << s.indices << '\n';
      }
      return kExitOk;
    } catch (const LoadError& e) {
      std::cerr << "mode13: " << e.what() << '\n';
    } catch (const IoError& e) {
      std::cerr << "mode13: " << e.what() << '\n';
    } catch (const std::invalid_argument& e) {  // options that cannot be drawn together
      std::cerr << "mode13 render: " << e.what() << '\n';
      return kExitUsage;
    }
    return kExitBadInput;
  };
}

}  // namespace mode13::app
