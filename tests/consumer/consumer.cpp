// A program written against the installed library: draws the built-in torus with the default
// DrawParams, labels it with the overlay font, writes a PNG, and says what it drew. Exits 1
// unless the frame holds the lit torus and the label.
#include <cstdio>
#include <memory>

#include <mode13/mode13.hpp>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer OUT.png\n");
    return 2;
  }
  const mode13::Mesh mesh = mode13::prepare_mesh(mode13::make_torus());
  auto frame = std::make_unique<mode13::Frame>();
  auto depth = std::make_unique<mode13::DepthBuffer>();
  mode13::Workspace work;
  const mode13::DrawStats stats =
      mode13::render_frame(mesh, mode13::DrawParams{}, 0, *frame, *depth, work);
  mode13::platform::draw_text(*frame, 4, 4, "consumer", 255);
  mode13::write_png(argv[1], *frame, mode13::default_palette());
  int lit = 0, ink = 0;
  for (uint8_t i : frame->pixels) {
    lit += i > mode13::palette_index(1, 3) && i < 255;
    ink += i == 255;
  }
  std::printf("mode13 %s: %d polygons drawn, %d lit pixels\n", mode13::kVersionString, stats.drawn,
              lit);
  return stats.drawn > 100 && lit > 1000 && ink > 50 ? 0 : 1;
}
