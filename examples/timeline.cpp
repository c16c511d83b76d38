// timeline: a demo file (docs/demos.md) played without a window, one frame a second written
// as a PNG in that frame's own palette.
//   timeline DEMO.toml [PREFIX]      (PREFIX-0000.png, PREFIX-0070.png, …; default: demo)
#include <cstdio>
#include <iostream>
#include <memory>

#include <mode13/mode13.hpp>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: timeline DEMO.toml [PREFIX]\n";
    return 2;
  }
  try {
    // Initialise: the demo and every part's meshes, loaded once; a frame and scratch space.
    mode13::Warnings warnings;
    const mode13::Demo demo = mode13::load_demo(argv[1], warnings);
    const mode13::DemoMeshes meshes = mode13::load_demo_meshes(demo, warnings);
    for (const std::string& w : warnings) std::cerr << "warning: " << w << '\n';
    auto frame = std::make_unique<mode13::Frame>();
    auto depth = std::make_unique<mode13::DepthBuffer>();
    mode13::Workspace work;

    // Loop: any frame, in any order, from its number alone.
    for (int64_t n = 0; n < demo.frames; n += demo.clock.rate) {
      const mode13::DemoFrame shown = mode13::demo_frame(demo, meshes, n);
      mode13::render_scene(shown.items, shown.background, *frame, *depth, work);
      char name[64];
      std::snprintf(name, sizeof name, "%s-%04lld.png", argc > 2 ? argv[2] : "demo", static_cast<long long>(n));
      mode13::write_png(name, *frame, shown.palette);  // the palette carries the fades
    }
    std::cout << "timeline: " << (demo.frames + demo.clock.rate - 1) / demo.clock.rate << " frames of "
              << demo.parts.size() << " parts\n";
  } catch (const std::exception& e) {  // LoadError names the file and line
    std::cerr << e.what() << '\n';
    return 1;
  }
}
