// own_loop: your own main loop in the engine's window. Two objects move on paths (an OBJ
// mesh and a built-in shape), a point light circles them, Enter switches flat and Gouraud
// shading, and a line of text is drawn with the overlay's font. The loop runs at 70 frames
// a second (mode 13h's rate), whatever the display's; Escape or closing the window ends it.
//   own_loop MESH.obj [--frames N]     (--frames: end by itself after N frames)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <mode13/mode13.hpp>

using namespace mode13;
using namespace mode13::literals;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: own_loop MESH.obj [--frames N]\n");
    return 2;
  }
  const int frames = argc > 3 && std::strcmp(argv[2], "--frames") == 0 ? std::atoi(argv[3]) : -1;

  // Initialise. Models are loaded once, their materials mapped to the scene's palette;
  // LoadError names file:line when a file is bad.
  Scene scene;
  try {
    scene.add(load_mesh(argv[1], scene.palette), {-1.3_units, 0_units, -5_units});
    scene.add(shape_model("cube"), {1.4_units, 0_units, -5.5_units}).ramp = 5;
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
  presenter.set_palette(scene.palette);
  platform::MainLoop loop(*window);  // 70 frames a second; Escape closes the window
  Renderer renderer;                 // the frame, its depth buffer and scratch space

  Shading shading = Shading::Gouraud;
  int drawn = 0;
  const auto began = std::chrono::steady_clock::now();
  while (drawn != frames && loop.next()) {
    // Update: what the frame shows is a function of the clock's frame number alone.
    if (loop.key_pressed(platform::Key::Enter)) {
      shading = shading == Shading::Gouraud ? Shading::Flat : Shading::Gouraud;
      std::printf("own_loop: shading %s\n", shading == Shading::Flat ? "flat" : "Gouraud");
    }
    const double t = static_cast<double>(loop.frame()) * loop.step_seconds();  // seconds
    Object& mesh = scene.objects[0];
    mesh.place = {Units(-1.3 + 0.4 * std::sin(t)), Units(0.3 * std::cos(2 * t)), -5_units};
    mesh.yaw = Degrees(40 * t);
    Object& cube = scene.objects[1];
    cube.place.y = Units(0.8 * std::sin(1.5 * t));
    cube.pitch = Degrees(25 * t);
    cube.yaw = Degrees(60 * t);
    for (Object& o : scene.objects) o.shading = shading;
    scene.light = point_light({Units(3 * std::cos(t)), 1.5_units, Units(-5 + 3 * std::sin(t))});

    // Draw: the scene into the index frame, text over it, the frame into the window.
    renderer.draw(scene);
    platform::draw_text(renderer.frame(), 4, 4,
                        shading == Shading::Gouraud ? "Gouraud (Enter: flat)" : "flat (Enter: Gouraud)",
                        palette_index(0, 15), palette_index(0, 0));
    int width = 0, height = 0;
    window->framebuffer_size(width, height);
    presenter.draw(renderer.frame(), width, height, Aspect::Display4x3);
    window->swap_buffers();
    ++drawn;
  }
  // Close: the window and its context go with their objects.
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
  std::printf("own_loop: %d frames in %.2f s\n", drawn, seconds);
  return 0;
}
