// frame_files.cpp — a frame to a PNG through its palette, and to a raw index file: one copy
// for the native build (write_png_rgb by libpng, image_io.cpp) and the browser's
// (image_io_web.cpp).
#include <vector>

#include "mode13/files.hpp"
#include "mode13/image_io.hpp"

namespace mode13 {

void write_png(const std::string& path, const Frame& frame, const Palette& palette) {
  std::vector<uint8_t> rgb(static_cast<size_t>(kFramePixels) * 3);
  for (int i = 0; i < kFramePixels; ++i) {
    const Rgb c = palette.colors[frame.pixels[i]];
    rgb[3 * i + 0] = c.r;
    rgb[3 * i + 1] = c.g;
    rgb[3 * i + 2] = c.b;
  }
  write_png_rgb(path, rgb.data(), kFrameWidth, kFrameHeight);
}

void write_indices(const std::string& path, const Frame& frame) {
  write_file_atomically(path, std::string(frame.pixels.begin(), frame.pixels.end()));
}

}  // namespace mode13
