#pragma once
// mode13/image_io.hpp — frames to files, and to the bytes of files. Every writer goes through
// write_file_atomically (files.hpp: a regular target is replaced by a rename, so a failed
// write leaves nothing half-written; a FIFO or device is written through); failures throw
// IoError naming the path. The encoders are for outputs written together (OutputFiles).
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

#include "mode13/aspect.hpp"
#include "mode13/files.hpp"  // IoError, write_file_atomically
#include "mode13/frame.hpp"
#include "mode13/palette.hpp"

namespace mode13 {

// 320x200 8-bit RGB PNG: the frame expanded through the palette (libpng).
void write_png(const std::string& path, const Frame& frame, const Palette& palette);

// The frame scaled to width x height by aspect.hpp's rule, then through the palette: 4:3
// (640x480, 1280x960: how the frame looked on a 4:3 display) or 16:10 (square pixels).
// std::invalid_argument (aspect.hpp, image_aspect) for any other size.
void write_png(const std::string& path, const Frame& frame, const Palette& palette, int width,
               int height);

// RGB PNG of any size from 8-bit RGB rows, top row first: exactly width x height x 3 bytes
// (std::invalid_argument naming the sizes otherwise).
void write_png_rgb(const std::string& path, std::span<const uint8_t> rgb, int width, int height);
// The same from a pointer to width x height x 3 bytes (the caller vouches for the size).
void write_png_rgb(const std::string& path, const uint8_t* rgb, int width, int height);

// The raw 64000-byte index frame.
void write_indices(const std::string& path, const Frame& frame);

// The bytes of the files above: a PNG of 8-bit RGB rows (IoError "bad image WxH" for a
// size below 1 or no pixels), the frame's PNG, its raw indices.
std::string encode_png_rgb(const uint8_t* rgb, int width, int height);
std::string encode_png(const Frame& frame, const Palette& palette);
std::string index_bytes(const Frame& frame);

}  // namespace mode13
