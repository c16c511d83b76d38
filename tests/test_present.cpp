// The presenter through the OSMesa target: exact palette lookup, nearest scaling by the rule
// of present.hpp, the letterbox; the overlay font; the GIF writer through giflib's decoder.
#include <gif_lib.h>
#include <gtest/gtest.h>

#include <memory>

#include "../src/platform/font8x8.hpp"
#include "mode13/platform/gif.hpp"
#include "mode13/platform/offscreen.hpp"
#include "mode13/platform/overlay.hpp"
#include "support.hpp"
#include "mode13/present.hpp"

namespace mode13 {
namespace {

// Every index appears, in a pattern that changes at every pixel (a scaling slip shows).
std::unique_ptr<Frame> pattern_frame() {
  auto f = std::make_unique<Frame>();
  for (int y = 0; y < kFrameHeight; ++y)
    for (int x = 0; x < kFrameWidth; ++x) f->row(y)[x] = static_cast<uint8_t>(x * 7 + y * 13 + (x ^ y));
  return f;
}

// A palette whose colours differ in every channel, so that no lookup hides another.
Palette test_palette() {
  Palette p;
  for (int i = 0; i < 256; ++i)
    p.colors[i] = {static_cast<uint8_t>(i), static_cast<uint8_t>(255 - i), static_cast<uint8_t>(i * 37)};
  return p;
}

// What present.hpp promises for a target of width x height.
RgbImage expected_image(const Frame& frame, const Palette& palette, int width, int height, Aspect aspect) {
  const Rect r = letterbox(width, height, aspect);
  RgbImage image{width, height, std::vector<uint8_t>(static_cast<size_t>(width) * height * 3, 0)};
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) {
      // floor((x - R.x + 1/2) * 320 / R.width), in integers.
      const int fx = ((x - r.x) * 2 + 1) * kFrameWidth / (2 * r.width);
      const int fy = ((y - r.y) * 2 + 1) * kFrameHeight / (2 * r.height);
      const Rgb c = palette.colors[frame.at(fx, fy)];
      uint8_t* p = &image.rgb[(static_cast<size_t>(y) * width + x) * 3];
      p[0] = c.r;
      p[1] = c.g;
      p[2] = c.b;
    }
  return image;
}

// The number of pixels that differ, and the first of them in the message.
::testing::AssertionResult same_image(const RgbImage& want, const RgbImage& got) {
  if (want.width != got.width || want.height != got.height) return ::testing::AssertionFailure() << "size";
  long bad = 0;
  std::string first;
  for (int y = 0; y < want.height; ++y)
    for (int x = 0; x < want.width; ++x) {
      const size_t i = (static_cast<size_t>(y) * want.width + x) * 3;
      if (std::equal(&want.rgb[i], &want.rgb[i] + 3, &got.rgb[i])) continue;
      if (bad++ == 0) first = " first at (" + std::to_string(x) + ", " + std::to_string(y) + ")";
    }
  if (bad == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << bad << " pixels differ;" << first;
}

RgbImage present(int width, int height, Aspect aspect, const Frame& frame, const Palette& palette) {
  platform::Offscreen target(width, height);
  Presenter presenter(target.get_proc());
  presenter.set_palette(palette);
  const Rect r = presenter.draw(frame, width, height, aspect);
  EXPECT_EQ(r, letterbox(width, height, aspect));
  return presenter.read_rgb(width, height);
}

TEST(Letterbox, KeepsTheAspectExactlyAndCentres) {
  EXPECT_EQ(letterbox(640, 480, Aspect::Display4x3), (Rect{0, 0, 640, 480}));
  EXPECT_EQ(letterbox(800, 480, Aspect::Display4x3), (Rect{80, 0, 640, 480}));
  EXPECT_EQ(letterbox(640, 600, Aspect::Display4x3), (Rect{0, 60, 640, 480}));
  EXPECT_EQ(letterbox(1920, 1080, Aspect::Display4x3), (Rect{240, 0, 1440, 1080}));
  EXPECT_EQ(letterbox(320, 200, Aspect::Square), (Rect{0, 0, 320, 200}));
  EXPECT_EQ(letterbox(320, 200, Aspect::Display4x3), (Rect{28, 1, 264, 198}));
  EXPECT_EQ(letterbox(3, 2, Aspect::Display4x3).width, 0);
  for (int w = 1; w < 300; w += 7)
    for (int h = 1; h < 300; h += 5) {
      const Rect r = letterbox(w, h, Aspect::Display4x3);
      EXPECT_EQ(r.width * 3, r.height * 4);
      EXPECT_TRUE(r.width + 4 > w || r.height + 3 > h) << w << "x" << h << " leaves room";
      EXPECT_LE(r.x + r.width, w);
      EXPECT_LE(r.y + r.height, h);
      EXPECT_LE(std::abs((w - r.width - r.x) - r.x), 1);
    }
}

TEST(Presenter, SquareAtNativeSizeIsThePaletteLookupOfEveryPixel) {
  const auto frame = pattern_frame();
  const Palette palette = test_palette();
  EXPECT_TRUE(same_image(expected_image(*frame, palette, 320, 200, Aspect::Square),
                         present(320, 200, Aspect::Square, *frame, palette)));
}

TEST(Presenter, ScalesByNearestNeighbourAtWholeAndOddSizes) {
  const auto frame = pattern_frame();
  const Palette palette = test_palette();
  for (const auto& [w, h, aspect] : {std::tuple{640, 480, Aspect::Display4x3},
                                     std::tuple{1280, 960, Aspect::Display4x3},
                                     std::tuple{800, 480, Aspect::Display4x3},
                                     std::tuple{701, 999, Aspect::Display4x3},
                                     std::tuple{333, 217, Aspect::Square},
                                     std::tuple{100, 75, Aspect::Display4x3}}) {
    SCOPED_TRACE(std::to_string(w) + "x" + std::to_string(h));
    EXPECT_TRUE(same_image(expected_image(*frame, palette, w, h, aspect), present(w, h, aspect, *frame, palette)));
  }
}

TEST(Presenter, TheIndexPaletteReadsTheIndicesBack) {
  const auto frame = pattern_frame();
  const RgbImage image = present(320, 200, Aspect::Square, *frame, index_palette());
  for (int p = 0; p < kFramePixels; ++p) ASSERT_EQ(image.rgb[3 * p], frame->pixels[p]) << p;
}

TEST(Presenter, PaletteChangesTakeEffect) {
  auto frame = std::make_unique<Frame>();
  frame->clear(5);
  platform::Offscreen target(16, 10);
  Presenter presenter(target.get_proc());
  Palette p = test_palette();
  presenter.set_palette(p);
  presenter.draw(*frame, 16, 10, Aspect::Square);
  EXPECT_EQ(presenter.read_rgb(16, 10).rgb[1], 250);
  p.colors[5] = {1, 2, 3};
  presenter.set_palette(p);
  presenter.draw(*frame, 16, 10, Aspect::Square);
  EXPECT_EQ(presenter.read_rgb(16, 10).rgb[1], 2);
}

// The presenter keeps the last frame it uploaded and skips an equal one: a frame that
// differs in one pixel only must still show that pixel, and drawing the same frame again
// must show it unchanged.
TEST(Presenter, AFrameThatChangedInOnePixelIsShownAnew) {
  auto frame = pattern_frame();
  const Palette palette = test_palette();
  platform::Offscreen target(320, 200);
  Presenter presenter(target.get_proc());
  presenter.set_palette(palette);
  presenter.draw(*frame, 320, 200, Aspect::Square);
  EXPECT_TRUE(same_image(expected_image(*frame, palette, 320, 200, Aspect::Square), presenter.read_rgb(320, 200)));
  const int x = 123, y = 77;
  frame->pixels[y * kFrameWidth + x] = static_cast<uint8_t>(frame->at(x, y) + 1);
  presenter.draw(*frame, 320, 200, Aspect::Square);
  EXPECT_TRUE(same_image(expected_image(*frame, palette, 320, 200, Aspect::Square), presenter.read_rgb(320, 200)));
  presenter.draw(*frame, 320, 200, Aspect::Square);  // unchanged: not uploaded, still shown
  EXPECT_TRUE(same_image(expected_image(*frame, palette, 320, 200, Aspect::Square), presenter.read_rgb(320, 200)));
}

TEST(Overlay, EveryPrintableGlyphHasInkButSpace) {
  for (int c = platform::kFontFirst; c <= platform::kFontLast; ++c) {
    int ink = 0;
    for (uint8_t row : platform::kFont8x8[c - platform::kFontFirst]) ink += __builtin_popcount(row);
    if (c == ' ')
      EXPECT_EQ(ink, 0);
    else
      EXPECT_GT(ink, 2) << static_cast<char>(c);
  }
}

TEST(Overlay, DrawsGlyphsWithShadowAndClipsAtTheEdges) {
  auto frame = std::make_unique<Frame>();
  platform::draw_text(*frame, 0, 0, "I", 15, 1);
  // 'I' row 0 is .####... : ink at x 1..4, the shadow one pixel right and down.
  EXPECT_EQ(frame->at(0, 0), 0);
  EXPECT_EQ(frame->at(1, 0), 15);
  EXPECT_EQ(frame->at(4, 0), 15);
  EXPECT_EQ(frame->at(5, 1), 1);
  auto clipped = std::make_unique<Frame>();
  platform::draw_text(*clipped, 316, 196, "WW\nW", 15, 1);  // runs off two edges
  platform::draw_text(*clipped, -4, -4, "W", 15);
  EXPECT_EQ(clipped->at(316, 196), 15);  // 'W' row 0 is ##...##.
  EXPECT_EQ(clipped->at(0, 0), 15);      // glyph column 4, row 4 (#######.)
}

TEST(Gif, WritesFramesThatGiflibDecodesIndexForIndex) {
  testing::TempDir dir;
  const Palette palette = test_palette();
  std::vector<uint8_t> a(40 * 30), b(40 * 30);
  for (size_t i = 0; i < a.size(); ++i) {
    a[i] = static_cast<uint8_t>(i);
    b[i] = static_cast<uint8_t>(255 - i % 256);
  }
  {
    platform::GifWriter gif(40, 30, palette, 2);
    gif.add_frame(a);
    gif.add_frame(b);
    gif.write(dir / "t.gif");
  }
  int error = 0;
  GifFileType* gif = DGifOpenFileName((dir / "t.gif").c_str(), &error);
  ASSERT_NE(gif, nullptr);
  ASSERT_EQ(DGifSlurp(gif), GIF_OK);
  ASSERT_EQ(gif->ImageCount, 2);
  EXPECT_EQ(gif->SWidth, 40);
  ASSERT_NE(gif->SColorMap, nullptr);
  ASSERT_EQ(gif->SColorMap->ColorCount, 256);
  for (int i = 0; i < 256; ++i) {
    EXPECT_EQ(gif->SColorMap->Colors[i].Red, palette.colors[i].r);
    EXPECT_EQ(gif->SColorMap->Colors[i].Blue, palette.colors[i].b);
  }
  EXPECT_TRUE(std::equal(a.begin(), a.end(), gif->SavedImages[0].RasterBits));
  EXPECT_TRUE(std::equal(b.begin(), b.end(), gif->SavedImages[1].RasterBits));
  GraphicsControlBlock control{};
  ASSERT_EQ(DGifSavedExtensionToGCB(gif, 1, &control), GIF_OK);
  EXPECT_EQ(control.DelayTime, 2);
  DGifCloseFile(gif, &error);
}

TEST(Gif, AFrameMayCarryItsOwnPalette) {
  testing::TempDir dir;
  const Palette palette = test_palette();
  Palette other = palette;
  for (Rgb& c : other.colors) c = {static_cast<uint8_t>(255 - c.r), c.b, c.g};
  std::vector<uint8_t> a(16 * 8);
  for (size_t i = 0; i < a.size(); ++i) a[i] = static_cast<uint8_t>(i * 2);
  {
    platform::GifWriter gif(16, 8, palette, 4);
    gif.add_frame(a);
    gif.add_frame(a, other);
    gif.write(dir / "t.gif");
  }
  int error = 0;
  GifFileType* gif = DGifOpenFileName((dir / "t.gif").c_str(), &error);
  ASSERT_NE(gif, nullptr);
  ASSERT_EQ(DGifSlurp(gif), GIF_OK);
  ASSERT_EQ(gif->ImageCount, 2);
  EXPECT_EQ(gif->SavedImages[0].ImageDesc.ColorMap, nullptr);  // the global table
  const ColorMapObject* local = gif->SavedImages[1].ImageDesc.ColorMap;
  ASSERT_NE(local, nullptr);
  ASSERT_EQ(local->ColorCount, 256);
  for (int i = 0; i < 256; ++i) {
    EXPECT_EQ(local->Colors[i].Red, other.colors[i].r);
    EXPECT_EQ(local->Colors[i].Green, other.colors[i].g);
    EXPECT_EQ(local->Colors[i].Blue, other.colors[i].b);
  }
  EXPECT_TRUE(std::equal(a.begin(), a.end(), gif->SavedImages[1].RasterBits));
  DGifCloseFile(gif, &error);
}

}  // namespace
}  // namespace mode13
