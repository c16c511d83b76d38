#pragma once
// mode13/platform/gif.hpp (mode13::platform)
// Animated GIF output (giflib). The palette is the GIF's global colour table as it is, so a
// frame's palette indices are the GIF's pixel values: no quantising, no dithering.
#include <cstdint>
#include <memory>
#include <string>

#include "mode13/palette.hpp"

namespace mode13::platform {

class GifWriter {
 public:
  // Collects frames of width x height indices, shown `delay_cs` hundredths of a second
  // each, looping forever. Throws IoError.
  GifWriter(int width, int height, const Palette& palette, int delay_cs);
  ~GifWriter();
  GifWriter(const GifWriter&) = delete;
  GifWriter& operator=(const GifWriter&) = delete;

  // One frame, width x height indices, top row first.
  void add_frame(const uint8_t* indices);
  // One frame with its own palette (a local colour table): palette effects, the indices
  // unchanged from frame to frame.
  void add_frame(const uint8_t* indices, const Palette& palette);

  // Writes the file atomically (IoError "PATH: cannot write: ...").
  void write(const std::string& path);

 private:
  void add_frame_with(const uint8_t* indices, const Palette* palette);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mode13::platform
