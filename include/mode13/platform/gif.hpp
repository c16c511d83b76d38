#pragma once
// mode13/platform/gif.hpp (mode13::platform)
// Animated GIF output (giflib). The palette is the GIF's global colour table as it is, so a
// frame's palette indices are the GIF's pixel values: no quantising, no dithering.
//   Sizes     width and height 1..kMaxImageSide (aspect.hpp). Frames go in as a Frame,
//             scaled by aspect.hpp's rule to the GIF's size, which must then be 4:3 or 16:10
//             (640x480 for a 4:3 display, 320x200 or 640x400 with square pixels); or as
//             width x height indices of any size, top row first.
//   Errors    a size, delay or index count that does not fit: std::invalid_argument naming
//             it; writing a GIF of no frames, or adding to or writing one already written:
//             std::logic_error; a failure of giflib or of the file: IoError.
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "mode13/aspect.hpp"
#include "mode13/frame.hpp"
#include "mode13/palette.hpp"

namespace mode13::platform {

class GifWriter {
 public:
  // Collects frames of width x height pixels, shown `delay_cs` hundredths of a second
  // (0..65535) each, looping forever.
  GifWriter(int width, int height, const Palette& palette, int delay_cs);
  // The same for frames of `aspect` at `scale` times 320 pixels wide (1..51): 4:3 at scale
  // 2 is 640x480, Square at scale 1 is 320x200.
  GifWriter(Aspect aspect, int scale, const Palette& palette, int delay_cs);
  ~GifWriter();
  GifWriter(const GifWriter&) = delete;
  GifWriter& operator=(const GifWriter&) = delete;

  int width() const;
  int height() const;
  int frames() const;

  // One frame, scaled to the GIF's size (which must be 4:3 or 16:10).
  void add_frame(const Frame& frame);
  // One frame with its own palette (a local colour table): palette effects, the indices
  // unchanged from frame to frame.
  void add_frame(const Frame& frame, const Palette& palette);
  // One frame of exactly width x height indices.
  void add_frame(std::span<const uint8_t> indices);
  void add_frame(std::span<const uint8_t> indices, const Palette& palette);

  // Writes the file atomically (IoError "PATH: cannot write: ..."); at least one frame.
  void write(const std::string& path);

 private:
  void add_frame_with(std::span<const uint8_t> indices, const Palette* palette);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mode13::platform
