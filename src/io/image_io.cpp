// image_io.cpp — RGB images to PNG in memory by libpng. Frames (through their palette), raw
// index files and writing them: frame_files.cpp.
#include "mode13/image_io.hpp"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <new>
#include <string>

namespace mode13 {
namespace {

// ---- PNG encoding into memory ----------------------------------------------------------
// libpng reports errors by longjmp (its documented mechanism); throwing a C++ exception
// through libpng's C frames is not safe. So the encoder below keeps only trivially
// destructible locals between setjmp and any libpng call, and the output goes into memory:
// a file is written only once the whole PNG exists.

struct PngState {
  std::string* out;
  char message[200];  // libpng's error text, if any
};

void png_error_fn(png_structp png, png_const_charp message) {
  auto* state = static_cast<PngState*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message ? message : "libpng error");
  png_longjmp(png, 1);
}

void png_warning_fn(png_structp, png_const_charp) {}

void png_write_fn(png_structp png, png_bytep data, png_size_t length) {
  auto* state = static_cast<PngState*>(png_get_io_ptr(png));
  bool ok = true;
  try {
    state->out->append(reinterpret_cast<const char*>(data), length);
  } catch (const std::bad_alloc&) {
    ok = false;  // no exception may cross libpng; report through png_error instead
  }
  if (!ok) png_error(png, "out of memory");
}

void png_flush_fn(png_structp) {}

// Encodes 8-bit RGB rows as a PNG into state.out; false (with state.message) on failure.
bool encode_png_into(PngState& state, const uint8_t* rgb, int width, int height) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, png_error_fn,
                                            png_warning_fn);
  if (png == nullptr) {
    std::snprintf(state.message, sizeof state.message, "cannot create PNG writer");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(state.message, sizeof state.message, "cannot create PNG info");
    return false;
  }
  // png and info are not modified after setjmp, so they keep their values after longjmp.
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_set_write_fn(png, &state, png_write_fn, png_flush_fn);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height),
               8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const size_t stride = static_cast<size_t>(width) * 3;
  for (int y = 0; y < height; ++y) {
    // libpng's row pointer is non-const but it does not write through it.
    png_write_row(png, const_cast<png_bytep>(rgb + static_cast<size_t>(y) * stride));
  }
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::string encode_png_rgb(const uint8_t* rgb, int width, int height) {
  if (rgb == nullptr || width <= 0 || height <= 0)
    throw IoError("bad image " + std::to_string(width) + "x" + std::to_string(height) +
                  (rgb == nullptr ? " (no pixels)" : ""));
  std::string bytes;
  PngState state{&bytes, {}};
  if (!encode_png_into(state, rgb, width, height)) throw IoError(state.message);
  return bytes;
}

}  // namespace mode13
