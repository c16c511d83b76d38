// Animated GIF through giflib's encoder, into memory, then written atomically.
#include "mode13/platform/gif.hpp"

#include <gif_lib.h>

#include <array>
#include <cstring>

#include "mode13/files.hpp"

namespace mode13::platform {

struct GifWriter::Impl {
  GifFileType* gif = nullptr;
  std::string bytes;
  int width = 0, height = 0, delay_cs = 0;
  bool closed = false;

  static int output(GifFileType* gif, const GifByteType* data, int length) {
    static_cast<Impl*>(gif->UserData)->bytes.append(reinterpret_cast<const char*>(data), length);
    return length;
  }

  void fail(const char* what, int code) const {
    throw IoError(std::string("GIF: ") + what + ": " + GifErrorString(code));
  }
};

GifWriter::GifWriter(int width, int height, const Palette& palette, int delay_cs)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.width = width;
  m.height = height;
  m.delay_cs = delay_cs;
  int error = 0;
  m.gif = EGifOpen(&m, &Impl::output, &error);
  if (!m.gif) m.fail("cannot start", error);
  EGifSetGifVersion(m.gif, true);  // GIF89a: delays and the loop extension

  std::array<GifColorType, 256> colors{};
  for (int i = 0; i < 256; ++i)
    colors[i] = {palette.colors[i].r, palette.colors[i].g, palette.colors[i].b};
  ColorMapObject* map = GifMakeMapObject(256, colors.data());
  const int put = EGifPutScreenDesc(m.gif, width, height, 8, 0, map);
  GifFreeMapObject(map);
  if (put != GIF_OK) m.fail("screen descriptor", m.gif->Error);

  // NETSCAPE2.0 application extension: loop count 0, forever.
  const GifByteType loop[3] = {1, 0, 0};
  if (EGifPutExtensionLeader(m.gif, APPLICATION_EXT_FUNC_CODE) != GIF_OK ||
      EGifPutExtensionBlock(m.gif, 11, "NETSCAPE2.0") != GIF_OK ||
      EGifPutExtensionBlock(m.gif, 3, loop) != GIF_OK || EGifPutExtensionTrailer(m.gif) != GIF_OK)
    m.fail("loop extension", m.gif->Error);
}

GifWriter::~GifWriter() {
  if (!impl_->closed) {
    int ignored = 0;
    EGifCloseFile(impl_->gif, &ignored);
  }
}

void GifWriter::add_frame(const uint8_t* indices) { add_frame_with(indices, nullptr); }

void GifWriter::add_frame(const uint8_t* indices, const Palette& palette) {
  add_frame_with(indices, &palette);
}

void GifWriter::add_frame_with(const uint8_t* indices, const Palette* palette) {
  Impl& m = *impl_;
  GraphicsControlBlock control{};
  control.DisposalMode = DISPOSE_DO_NOT;
  control.DelayTime = m.delay_cs;
  control.TransparentColor = NO_TRANSPARENT_COLOR;
  GifByteType extension[4];
  EGifGCBToExtension(&control, extension);
  if (EGifPutExtension(m.gif, GRAPHICS_EXT_FUNC_CODE, 4, extension) != GIF_OK)
    m.fail("frame delay", m.gif->Error);
  ColorMapObject* local = nullptr;
  if (palette) {
    std::array<GifColorType, 256> colors{};
    for (int i = 0; i < 256; ++i)
      colors[i] = {palette->colors[i].r, palette->colors[i].g, palette->colors[i].b};
    local = GifMakeMapObject(256, colors.data());
  }
  const int put = EGifPutImageDesc(m.gif, 0, 0, m.width, m.height, false, local);
  GifFreeMapObject(local);
  if (put != GIF_OK) m.fail("image descriptor", m.gif->Error);
  for (int y = 0; y < m.height; ++y) {
    // giflib takes a non-const row but does not write to it.
    auto* row = const_cast<GifPixelType*>(indices + static_cast<size_t>(y) * m.width);
    if (EGifPutLine(m.gif, row, m.width) != GIF_OK) m.fail("image data", m.gif->Error);
  }
}

void GifWriter::write(const std::string& path) {
  Impl& m = *impl_;
  int error = 0;
  m.closed = true;
  if (EGifCloseFile(m.gif, &error) != GIF_OK) m.fail("cannot finish", error);
  write_file_atomically(path, m.bytes);
}

}  // namespace mode13::platform
