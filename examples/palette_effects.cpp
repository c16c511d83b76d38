// palette_effects: indexed-colour effects done by changing only the palette, as VGA demos
// did: the frame is drawn once, then every GIF frame shows it through another palette —
// a fade from black, a ramp cycling, a fade to white. Captured through the offscreen target
// (OSMesa, no display) at 640x480.
//   palette_effects OUT.gif
#include <cstdio>
#include <memory>
#include <vector>

#include <mode13/mode13.hpp>

using namespace mode13;

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: palette_effects OUT.gif\n");
    return 2;
  }
  // Initialise: one frame of the torus in ramp 3, drawn once.
  const Mesh torus = prepare_mesh(make_torus());
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  Workspace work;
  DrawParams params;
  params.pitch = angle_from_degrees(50);
  params.ramp = 3;
  render_frame(torus, params, 0, *frame, *depth, work);

  // The offscreen target scales the frame to 4:3; presented through index_palette (index i
  // shows as grey i), its red channel read back is the scaled frame's indices.
  constexpr int kWidth = 640, kHeight = 480;
  platform::Offscreen target(kWidth, kHeight);
  Presenter presenter(target.get_proc());
  presenter.set_palette(index_palette());
  presenter.draw(*frame, kWidth, kHeight, Aspect::Display4x3);
  const RgbImage image = presenter.read_rgb(kWidth, kHeight);
  std::vector<uint8_t> indices(kWidth * kHeight);
  for (size_t p = 0; p < indices.size(); ++p) indices[p] = image.rgb[3 * p];

  // Loop: the same indices, a palette per GIF frame (4/100 s each).
  const Palette base = default_palette();
  platform::GifWriter gif(kWidth, kHeight, base, 4);
  for (int w = kBlendOne; w >= 0; w -= 32)  // fade from black
    gif.add_frame(indices.data(), fade_palette(base, {0, 0, 0}, w));
  for (int step = 1; step <= 30; ++step)  // ramp 3 cycling, its darkest shade kept
    gif.add_frame(indices.data(), cycle_ramp(base, 3, step, 1));
  for (int w = 0; w <= kBlendOne; w += 32)  // fade to white
    gif.add_frame(indices.data(), fade_palette(base, {255, 255, 255}, w));

  // Close: the file is written whole or not at all.
  gif.write(argv[1]);
  std::printf("palette_effects: wrote %s\n", argv[1]);
  return 0;
}
