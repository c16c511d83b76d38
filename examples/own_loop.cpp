// own_loop: your own main loop in the engine's window. Two objects move on paths (an OBJ
// mesh and a built-in shape), a point light circles them, Enter switches flat and Gouraud
// shading, and a line of text is drawn with the overlay's font. Escape or closing the
// window ends it.
//   own_loop MESH.obj [--frames N]     (--frames: end by itself after N frames)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>

#include <mode13/mode13.hpp>

using namespace mode13;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: own_loop MESH.obj [--frames N]\n");
    return 2;
  }
  const int frames = argc > 3 && std::strcmp(argv[2], "--frames") == 0 ? std::atoi(argv[3]) : -1;

  // Initialise. Meshes are loaded once; LoadError names file:line when a file is bad.
  Mesh obj, cube;
  try {
    Warnings warnings;
    MeshData data = load_obj(argv[1], warnings);
    fit_unit(data);  // centred, radius 1
    obj = prepare_mesh(data);
    cube = prepare_mesh(make_cube());
  } catch (const LoadError& e) {
    std::fprintf(stderr, "own_loop: %s\n", e.what());
    return 1;
  }
  std::string no_display;
  auto window = platform::Window::open("mode13: own loop", 960, 720, no_display);
  if (!window) {
    std::fprintf(stderr, "own_loop: no window: %s\n", no_display.c_str());
    return 1;
  }
  Presenter presenter(window->get_proc());  // GL: the window's context
  const Palette palette = default_palette();
  presenter.set_palette(palette);

  Shading shading = Shading::Gouraud;
  window->events.key = [&](platform::Key key, bool) {
    if (key == platform::Key::Enter)
      shading = shading == Shading::Gouraud ? Shading::Flat : Shading::Gouraud;
    if (key == platform::Key::Escape) window->close();
  };

  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  Workspace work;
  int i = 0;
  for (; !window->should_close() && i != frames; ++i) {
    // Update: positions in units (pos_from_units), angles in degrees (angle_from_degrees).
    const double t = i / 60.0;  // seconds at 60 frames a second
    SceneItem items[2] = {{&obj, {}}, {&cube, {}}};
    items[0].params.position =
        Vec3Pos{pos_from_units(-1.3 + 0.4 * std::sin(t)), pos_from_units(0.3 * std::cos(2 * t)),
                pos_from_units(-5)};
    items[0].params.yaw = angle_from_degrees(40 * t);
    items[1].params.position =
        Vec3Pos{pos_from_units(1.4), pos_from_units(0.8 * std::sin(1.5 * t)), pos_from_units(-5.5)};
    items[1].params.pitch = angle_from_degrees(25 * t);
    items[1].params.yaw = angle_from_degrees(60 * t);
    items[1].params.ramp = 5;
    for (SceneItem& item : items) {
      item.params.shading = shading;
      item.params.light.kind = LightKind::Point;  // circling the pair, above them
      item.params.light.position = {pos_from_units(3 * std::cos(t)), pos_from_units(1.5),
                                    pos_from_units(-5 + 3 * std::sin(t))};
    }

    // Draw: the scene into the index frame, text over it, the frame into the window.
    render_scene(items, /*background=*/0, *frame, *depth, work);
    platform::draw_text(*frame, 4, 4,
                        shading == Shading::Gouraud ? "Gouraud (Enter: flat)" : "flat (Enter: Gouraud)",
                        palette_index(0, 15), palette_index(0, 0));
    int width = 0, height = 0;
    window->framebuffer_size(width, height);
    presenter.draw(*frame, width, height, Aspect::Display4x3);
    window->swap_buffers();
    window->poll_events();
  }
  // Close: the window and its context go with their objects (presenter first).
  std::printf("own_loop: %d frames\n", i);
  return 0;
}
