// frame_files.cpp — a frame to a PNG through its palette (as it is, or scaled to 4:3 or 16:10),
// and to a raw index file, through the one writer (files.hpp): one copy for the native build
// (encode_png_rgb by libpng, image_io.cpp) and the browser's (image_io_web.cpp).
#include <stdexcept>
#include <string>
#include <vector>

#include "mode13/files.hpp"
#include "mode13/image_io.hpp"

namespace mode13 {

std::string encode_png(const Frame& frame, const Palette& palette) {
  std::vector<uint8_t> rgb(static_cast<size_t>(kFramePixels) * 3);
  for (int i = 0; i < kFramePixels; ++i) {
    const Rgb c = palette.colors[frame.pixels[i]];
    rgb[3 * i + 0] = c.r;
    rgb[3 * i + 1] = c.g;
    rgb[3 * i + 2] = c.b;
  }
  return encode_png_rgb(rgb.data(), kFrameWidth, kFrameHeight);
}

std::string index_bytes(const Frame& frame) { return std::string(frame.pixels.begin(), frame.pixels.end()); }

void write_png_rgb(const std::string& path, const uint8_t* rgb, int width, int height) {
  std::string bytes;
  try {
    bytes = encode_png_rgb(rgb, width, height);
  } catch (const IoError& e) {
    throw IoError(path + ": cannot write: " + e.what());
  }
  write_file_atomically(path, bytes);
}

void write_png(const std::string& path, const Frame& frame, const Palette& palette, int width,
               int height) {
  const std::vector<uint8_t> indices = scale_frame(frame, width, height, "write_png");
  std::vector<uint8_t> rgb(indices.size() * 3);
  for (size_t i = 0; i < indices.size(); ++i) {
    const Rgb c = palette.colors[indices[i]];
    rgb[3 * i + 0] = c.r;
    rgb[3 * i + 1] = c.g;
    rgb[3 * i + 2] = c.b;
  }
  write_png_rgb(path, rgb.data(), width, height);
}

void write_png_rgb(const std::string& path, std::span<const uint8_t> rgb, int width, int height) {
  if (width < 1 || height < 1 || width > kMaxImageSide || height > kMaxImageSide)
    throw std::invalid_argument("write_png_rgb: an image of " + std::to_string(width) + "x" +
                                std::to_string(height) + " (each side must be 1.." +
                                std::to_string(kMaxImageSide) + ")");
  const size_t want = static_cast<size_t>(width) * height * 3;
  if (rgb.size() != want)
    throw std::invalid_argument("write_png_rgb: " + std::to_string(rgb.size()) + " bytes for a " +
                                std::to_string(width) + "x" + std::to_string(height) +
                                " RGB image, which takes " + std::to_string(want));
  write_png_rgb(path, rgb.data(), width, height);
}

void write_png(const std::string& path, const Frame& frame, const Palette& palette) {
  write_file_atomically(path, encode_png(frame, palette));
}

void write_indices(const std::string& path, const Frame& frame) { write_file_atomically(path, index_bytes(frame)); }

}  // namespace mode13
