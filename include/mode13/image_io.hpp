#pragma once
// mode13/image_io.hpp — frames to files. Every writer writes a temporary file beside the
// target and renames it into place, so a failed write leaves nothing half-written; failures
// throw IoError naming the path.
#include <stdexcept>
#include <string>

#include "mode13/files.hpp"  // IoError, write_file_atomically
#include "mode13/frame.hpp"
#include "mode13/palette.hpp"

namespace mode13 {

// 320x200 8-bit RGB PNG: the frame expanded through the palette (libpng).
void write_png(const std::string& path, const Frame& frame, const Palette& palette);

// RGB PNG of any size from 8-bit RGB rows (used by captures and screenshots).
void write_png_rgb(const std::string& path, const uint8_t* rgb, int width, int height);

// The raw 64000-byte index frame.
void write_indices(const std::string& path, const Frame& frame);

}  // namespace mode13
