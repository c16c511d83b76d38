// palette_effects: indexed-colour effects done by changing only the palette, as VGA demos
// did: the frame is drawn once, then every GIF frame shows it through another palette —
// a fade from black, a ramp cycling, a fade to white. The GIF is 640x480: 4:3, as the frame
// looked on a VGA display.
//   palette_effects OUT.gif
#include <cstdio>
#include <memory>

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

  // Loop: the same frame, a palette per GIF frame (4/100 s each), scaled to 4:3 at twice
  // 320 pixels wide.
  const Palette base = default_palette();
  platform::GifWriter gif(Aspect::Display4x3, 2, base, 4);
  for (int w = kBlendOne; w >= 0; w -= 32)  // fade from black
    gif.add_frame(*frame, fade_palette(base, {0, 0, 0}, w));
  for (int step = 1; step <= 30; ++step)  // ramp 3 cycling, its darkest shade kept
    gif.add_frame(*frame, cycle_ramp(base, 3, step, 1));
  for (int w = 0; w <= kBlendOne; w += 32)  // fade to white
    gif.add_frame(*frame, fade_palette(base, {255, 255, 255}, w));

  // Close: the file is written whole or not at all.
  gif.write(argv[1]);
  std::printf("palette_effects: wrote %s\n", argv[1]);
  return 0;
}
