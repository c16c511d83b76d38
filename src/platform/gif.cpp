// Animated GIF through giflib's encoder, into memory, then written atomically.
#include "mode13/platform/gif.hpp"

#include <gif_lib.h>

#include <array>
#include <cstring>
#include <stdexcept>
#include <utility>

#include "mode13/files.hpp"

namespace mode13::platform {

struct GifWriter::Impl {
  GifFileType* gif = nullptr;
  std::string bytes;
  int width = 0, height = 0, delay_cs = 0;
  int frames = 0;
  bool closed = false;

  static int output(GifFileType* gif, const GifByteType* data, int length) {
    static_cast<Impl*>(gif->UserData)->bytes.append(reinterpret_cast<const char*>(data), length);
    return length;
  }

  void fail(const char* what, int code) const {
    throw IoError(std::string("GIF: ") + what + ": " + GifErrorString(code));
  }
};

namespace {

int side_of(Aspect aspect, int scale, bool width) {
  if (scale < 1 || scale > kMaxImageSide / kFrameWidth)
    throw std::invalid_argument("GifWriter: scale " + std::to_string(scale) + " is outside 1.." +
                                std::to_string(kMaxImageSide / kFrameWidth));
  if (width) return kFrameWidth * scale;
  return aspect == Aspect::Display4x3 ? kFrameWidth * scale * 3 / 4 : kFrameHeight * scale;
}

}  // namespace

GifWriter::GifWriter(Aspect aspect, int scale, const Palette& palette, int delay_cs)
    : GifWriter(side_of(aspect, scale, true), side_of(aspect, scale, false), palette, delay_cs) {}

GifWriter::GifWriter(int width, int height, const Palette& palette, int delay_cs)
    : impl_(std::make_unique<Impl>()) {
  for (const auto& [name, value] : {std::pair{"width", width}, std::pair{"height", height}})
    if (value < 1 || value > kMaxImageSide)
      throw std::invalid_argument("GifWriter: " + std::string(name) + " " + std::to_string(value) +
                                  " is outside 1.." + std::to_string(kMaxImageSide));
  if (delay_cs < 0 || delay_cs > 65535)
    throw std::invalid_argument("GifWriter: delay_cs " + std::to_string(delay_cs) +
                                " is outside 0..65535 (hundredths of a second)");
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

int GifWriter::width() const { return impl_->width; }
int GifWriter::height() const { return impl_->height; }
int GifWriter::frames() const { return impl_->frames; }

void GifWriter::add_frame(const Frame& frame) {
  add_frame_with(scale_frame(frame, impl_->width, impl_->height, "GifWriter::add_frame"), nullptr);
}
void GifWriter::add_frame(const Frame& frame, const Palette& palette) {
  add_frame_with(scale_frame(frame, impl_->width, impl_->height, "GifWriter::add_frame"), &palette);
}
void GifWriter::add_frame(std::span<const uint8_t> indices) { add_frame_with(indices, nullptr); }
void GifWriter::add_frame(std::span<const uint8_t> indices, const Palette& palette) {
  add_frame_with(indices, &palette);
}

void GifWriter::add_frame_with(std::span<const uint8_t> indices, const Palette* palette) {
  Impl& m = *impl_;
  if (m.closed) throw std::logic_error("GifWriter::add_frame: the GIF was already written");
  const size_t want = static_cast<size_t>(m.width) * m.height;
  if (indices.size() != want)
    throw std::invalid_argument("GifWriter::add_frame: " + std::to_string(indices.size()) +
                                " indices for a " + std::to_string(m.width) + "x" +
                                std::to_string(m.height) + " GIF, which takes " +
                                std::to_string(want));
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
    auto* row = const_cast<GifPixelType*>(indices.data() + static_cast<size_t>(y) * m.width);
    if (EGifPutLine(m.gif, row, m.width) != GIF_OK) m.fail("image data", m.gif->Error);
  }
  ++m.frames;
}

void GifWriter::write(const std::string& path) {
  Impl& m = *impl_;
  if (m.closed) throw std::logic_error("GifWriter::write: the GIF was already written");
  if (m.frames == 0)
    throw std::logic_error("GifWriter::write: no frames (a GIF needs at least one): " + path);
  int error = 0;
  m.closed = true;
  if (EGifCloseFile(m.gif, &error) != GIF_OK) m.fail("cannot finish", error);
  write_file_atomically(path, m.bytes);
}

}  // namespace mode13::platform
