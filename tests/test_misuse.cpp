// Issue 26: every misuse of the library a demo maker met is an exception naming the problem
// (or a defined result), never a crash or a silently wrong frame: meshes drawn unchecked,
// a Workspace shared by threads, Quality fields, the presenter outliving or missing its
// context, offscreen sizes, the GIF and PNG writers' sizes, text far off the frame. Run under
// ASan and UBSan by tools/sanitize, where a crash or an over-read would fail it.
#include <gif_lib.h>
#include <gtest/gtest.h>

#include <climits>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include "mode13/mode13.hpp"
#include "support.hpp"

namespace mode13 {
namespace {

// Runs `f`, expecting an exception of type E whose message holds every one of `parts`.
template <class E, class F>
::testing::AssertionResult throws_naming(F&& f, std::initializer_list<const char*> parts) {
  try {
    f();
  } catch (const E& e) {
    const std::string what = e.what();
    for (const char* part : parts)
      if (what.find(part) == std::string::npos)
        return ::testing::AssertionFailure() << "message \"" << what << "\" lacks \"" << part << "\"";
    return ::testing::AssertionSuccess();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "another exception: " << e.what();
  }
  return ::testing::AssertionFailure() << "no exception";
}

struct Target {
  std::unique_ptr<Frame> frame = std::make_unique<Frame>();
  std::unique_ptr<DepthBuffer> depth = std::make_unique<DepthBuffer>();
  Workspace work;
  DrawStats draw(const Mesh& mesh, const DrawParams& p = {}) {
    return render_frame(mesh, p, 0, *frame, *depth, work);
  }
};

// A hand-built quad of two triangles facing the camera, side 1, never given to check_mesh.
Mesh hand_built() {
  Mesh m;
  m.positions = {{-kPosOne / 2, -kPosOne / 2, 0}, {kPosOne / 2, -kPosOne / 2, 0},
                 {kPosOne / 2, kPosOne / 2, 0}, {-kPosOne / 2, kPosOne / 2, 0}};
  m.corners = {0, 1, 2, 0, 2, 3};
  const Vec3Q12 z{Q12::from_raw(0), Q12::from_raw(0), Q12::one()};
  m.polygons = {{0, 3, z, kObjectRamp}, {3, 3, z, kObjectRamp}};
  m.radius = 46341;  // ceil(65536 / sqrt 2)
  return m;
}

DrawParams flat() {
  DrawParams p;
  p.shading = Shading::Flat;
  return p;
}

TEST(UncheckedMesh, AGoodHandBuiltMeshDrawsWithoutCheckMesh) {
  Target t;
  const Mesh m = hand_built();
  EXPECT_NE(m.checked, seal_of(m));
  EXPECT_EQ(t.draw(m, flat()).drawn, 2);
}

TEST(UncheckedMesh, ABadIndexOrCountThrowsAtTheDrawNamingThePolygon) {
  Target t;
  Mesh m = hand_built();
  m.corners[4] = 99;
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { t.draw(m, flat()); },
                                                   {"polygon 1", "position 99"}));
  m = hand_built();
  m.polygons[1].count = 70;
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { t.draw(m, flat()); }, {"polygon 1", "corners"}));
  m = hand_built();
  m.polygons[1].first = 5;  // runs past the corners
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { t.draw(m, flat()); }, {"run past"}));
  const SceneItem items[] = {{&m, flat()}};
  EXPECT_TRUE(throws_naming<std::invalid_argument>(
      [&] { render_scene(items, 0, *t.frame, *t.depth, t.work); }, {"run past"}));
}

TEST(UncheckedMesh, PositionsBeyondTheRangeOrTheRadiusThrow) {
  Target t;
  Mesh m = hand_built();
  m.positions[2] = {INT32_MAX - 5, INT32_MAX - 5, 0};  // drew a frame of solid red
  m.radius = INT32_MAX;
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { t.draw(m, flat()); },
                                                   {"position 2", "16384 units"}));
  m = hand_built();
  m.radius = kPosOne / 4;  // the corners lie at 0.71
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { t.draw(m, flat()); },
                                                   {"position 0", "radius"}));
}

TEST(UncheckedMesh, ARampOrANormalOutOfRangeThrows) {
  Target t;
  Mesh m = hand_built();
  m.polygons[0].ramp = 200;  // wrapped into another ramp's colours
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { t.draw(m, flat()); }, {"ramp 200"}));
  m = hand_built();
  m.polygons[0].normal.z = Q12::from_raw(INT32_MAX);
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { t.draw(m, flat()); }, {"polygon 0's normal"}));
}

TEST(UncheckedMesh, CheckMeshRecordsTheCheckAndAResizeUndoesIt) {
  Mesh m = hand_built();
  check_mesh(m);
  EXPECT_EQ(m.checked, seal_of(m));
  const Mesh prepared = prepare_mesh(make_cube());
  EXPECT_EQ(prepared.checked, seal_of(prepared));  // prepare_mesh checks what it makes
  // A polygon added after the check, with a bad corner, is caught at the next draw.
  m.corners.insert(m.corners.end(), {0, 1, 7});
  m.polygons.push_back({6, 3, m.polygons[0].normal, kObjectRamp});
  EXPECT_NE(m.checked, seal_of(m));
  Target t;
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { t.draw(m, flat()); }, {"polygon 2"}));
}

TEST(QualityFields, AreNamedInTheMessage) {
  const Mesh torus = prepare_mesh(make_torus());
  Target t;
  DrawParams p;
  p.quality.subpixel_bits = 30;
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { t.draw(torus, p); },
                                                   {"Quality::subpixel_bits 30", "2..8"}));
  p = {};
  p.quality.shade_bits = 2;
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { t.draw(torus, p); }, {"Quality::shade_bits 2"}));
  p = {};
  p.quality.sine_bits = 13;
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { t.draw(torus, p); }, {"Quality::sine_bits 13"}));
  p = {};
  p.quality.light_mode = static_cast<LightMode>(9);
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { t.draw(torus, p); }, {"Quality::light_mode 9"}));
  p = {};
  p.shading = static_cast<Shading>(5);
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { t.draw(torus, p); }, {"shading 5"}));
}

TEST(WorkspaceThread, ASecondThreadIsRefusedUntilTheFirstReleasesIt) {
  const Mesh torus = prepare_mesh(make_torus());
  Target t;
  t.draw(torus);
  EXPECT_TRUE(t.work.thread.owned_here());
  std::string error;
  int drawn = -1;
  auto other = [&] {
    auto frame = std::make_unique<Frame>();
    auto depth = std::make_unique<DepthBuffer>();
    try {
      drawn = render_frame(torus, DrawParams{}, 0, *frame, *depth, t.work).drawn;
    } catch (const std::logic_error& e) {
      error = e.what();
    }
  };
  std::thread(other).join();
  EXPECT_NE(error.find("belongs to another thread"), std::string::npos) << error;
  EXPECT_EQ(drawn, -1);
  const SceneItem items[] = {{&torus, DrawParams{}}};
  error.clear();
  std::thread([&] {
    try {
      render_scene(items, 0, *t.frame, *t.depth, t.work);
    } catch (const std::logic_error& e) {
      error = e.what();
    }
  }).join();
  EXPECT_NE(error.find("render_scene"), std::string::npos) << error;

  t.work.thread.release();  // handed on: the other thread may now draw with it
  error.clear();
  std::thread(other).join();
  EXPECT_EQ(error, "");
  EXPECT_GT(drawn, 100);
  EXPECT_FALSE(t.work.thread.owned_here());
  // A copy belongs to no thread yet.
  Workspace copy = t.work;
  EXPECT_FALSE(copy.thread.owned_here());
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  EXPECT_GT(render_frame(torus, DrawParams{}, 0, *frame, *depth, copy).drawn, 100);
}

TEST(PresenterContext, DrawingAfterTheTargetIsGoneThrowsAndTheDestructorIsSafe) {
  auto target = std::make_unique<platform::Offscreen>(320, 200);
  auto presenter = std::make_unique<Presenter>(target->get_proc());
  auto frame = std::make_unique<Frame>();
  presenter->draw(*frame, 320, 200, Aspect::Square);
  target.reset();  // the window (here: offscreen target) destroyed before the Presenter
  EXPECT_TRUE(throws_naming<std::logic_error>([&] { presenter->draw(*frame, 320, 200, Aspect::Square); },
                                              {"Presenter::draw", "offscreen target was destroyed"}));
  EXPECT_TRUE(throws_naming<std::logic_error>([&] { presenter->read_rgb(320, 200); }, {"destroyed"}));
  EXPECT_TRUE(throws_naming<std::logic_error>([&] { presenter->finish(); }, {"destroyed"}));
  presenter.reset();  // releases nothing of the lost context's: no crash
  SUCCEED();
}

// The same for the window (run with a display by the ctest entry window_presenter_lifetime,
// under xvfb-run; skipped without one): destroying the window before the Presenter was a
// SIGSEGV through a freed GL pointer.
TEST(WindowContext, DrawingAfterTheWindowIsGoneThrowsAndTheDestructorIsSafe) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no display";
  std::string no_display;
  auto window = platform::Window::open("mode13: lifetime", 640, 480, no_display);
  ASSERT_NE(window, nullptr) << no_display;
  auto presenter = std::make_unique<Presenter>(window->get_proc());
  auto frame = std::make_unique<Frame>();
  int width = 0, height = 0;
  window->framebuffer_size(width, height);
  presenter->draw(*frame, width, height, Aspect::Display4x3);
  window.reset();
  EXPECT_TRUE(throws_naming<std::logic_error>([&] { presenter->draw(*frame, width, height, Aspect::Display4x3); },
                                              {"Presenter::draw", "window was destroyed"}));
  presenter.reset();
  SUCCEED();
}

TEST(PresenterContext, AContextNotCurrentThrowsUntilMadeCurrentAgain) {
  platform::Offscreen a(320, 200);
  Presenter presenter(a.get_proc());
  platform::Offscreen b(64, 48);  // now current on this thread
  auto frame = std::make_unique<Frame>();
  frame->clear(7);
  EXPECT_TRUE(throws_naming<std::logic_error>([&] { presenter.draw(*frame, 320, 200, Aspect::Square); },
                                              {"not current"}));
  EXPECT_TRUE(throws_naming<std::logic_error>([&] { Presenter second(a.get_proc()); }, {"not current"}));
  a.make_current();
  presenter.draw(*frame, 320, 200, Aspect::Square);
  const RgbImage image = presenter.read_rgb(320, 200);
  const Rgb c = default_palette().colors[7];
  EXPECT_EQ(image.rgb[0], c.r);
  EXPECT_EQ(image.rgb[3 * 320 * 200 - 1], c.b);
  EXPECT_TRUE(throws_naming<std::logic_error>([] { Presenter none{GlContext{}}; }, {"no GL context"}));
}

TEST(PresenterContext, SizesBeyondTheFramebufferThrow) {
  platform::Offscreen target(320, 200);
  Presenter presenter(target.get_proc());
  auto frame = std::make_unique<Frame>();
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { presenter.read_rgb(640, 480); },
                                                   {"read_rgb", "640x480", "320x200"}));
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { presenter.read_rgb(0, 10); }, {"0x10"}));
  EXPECT_TRUE(throws_naming<std::invalid_argument>(
      [&] { presenter.draw(*frame, 321, 200, Aspect::Square); }, {"draw", "321x200"}));
  EXPECT_TRUE(throws_naming<std::invalid_argument>(
      [&] { presenter.draw(*frame, -1, 200, Aspect::Square); }, {"-1x200"}));
  EXPECT_EQ(presenter.draw(*frame, 0, 0, Aspect::Square), (Rect{0, 0, 0, 0}));  // nothing to show
}

TEST(Offscreen, SizesOutsideTheRangeThrowNamingTheSide) {
  EXPECT_TRUE(throws_naming<std::invalid_argument>([] { platform::Offscreen bad(-5, 10); },
                                                   {"width -5", "1..16384"}));
  EXPECT_TRUE(throws_naming<std::invalid_argument>([] { platform::Offscreen bad(10, 0); }, {"height 0"}));
  EXPECT_TRUE(throws_naming<std::invalid_argument>([] { platform::Offscreen bad(10, 10, 33); },
                                                   {"depth_bits 33"}));
  std::string no_display;  // refused before any display is asked for
  EXPECT_TRUE(throws_naming<std::invalid_argument>(
      [&] { platform::Window::open("bad", -5, 10, no_display); }, {"Window::open", "width -5"}));
}

// The GIF at `path`, decoded; its frames' indices and sizes.
struct Decoded {
  int width = 0, height = 0;
  std::vector<std::vector<uint8_t>> frames;
};
Decoded decode_gif(const std::string& path) {
  Decoded d;
  int error = 0;
  GifFileType* gif = DGifOpenFileName(path.c_str(), &error);
  if (!gif) return d;
  if (DGifSlurp(gif) == GIF_OK) {
    d.width = gif->SWidth;
    d.height = gif->SHeight;
    for (int k = 0; k < gif->ImageCount; ++k) {
      const uint8_t* bits = gif->SavedImages[k].RasterBits;
      d.frames.emplace_back(bits, bits + static_cast<size_t>(d.width) * d.height);
    }
  }
  DGifCloseFile(gif, &error);
  return d;
}

std::unique_ptr<Frame> pattern_frame() {
  auto f = std::make_unique<Frame>();
  for (int y = 0; y < kFrameHeight; ++y)
    for (int x = 0; x < kFrameWidth; ++x) f->row(y)[x] = static_cast<uint8_t>(x * 7 + y * 13 + (x ^ y));
  return f;
}

TEST(GifWriter, SizesAndCountsAreCheckedAndNamed) {
  const Palette palette = default_palette();
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { platform::GifWriter g(0, 0, palette, 4); },
                                                   {"width 0"}));
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { platform::GifWriter g(64, 40, palette, -1); },
                                                   {"delay_cs -1"}));
  EXPECT_TRUE(throws_naming<std::invalid_argument>(
      [&] { platform::GifWriter g(Aspect::Display4x3, 0, palette, 4); }, {"scale 0"}));
  platform::GifWriter gif(640, 400, palette, 4);
  auto frame = pattern_frame();
  // 64000 indices for a 640x400 GIF: the heap over-read of before, refused.
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { gif.add_frame(std::span(frame->pixels)); },
                                                   {"64000 indices", "640x400", "256000"}));
  platform::GifWriter odd(100, 100, palette, 4);
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { odd.add_frame(*frame); },
                                                   {"100x100", "neither 4:3"}));
}

TEST(GifWriter, AnEmptyGifIsRefusedAndAWrittenOneIsClosed) {
  testing::TempDir dir;
  platform::GifWriter gif(Aspect::Square, 1, default_palette(), 4);
  EXPECT_TRUE(throws_naming<std::logic_error>([&] { gif.write(dir / "empty.gif"); }, {"no frames"}));
  EXPECT_FALSE(std::filesystem::exists(dir / "empty.gif"));
  gif.add_frame(*pattern_frame());
  gif.write(dir / "one.gif");
  EXPECT_TRUE(throws_naming<std::logic_error>([&] { gif.write(dir / "two.gif"); }, {"already written"}));
  EXPECT_TRUE(throws_naming<std::logic_error>([&] { gif.add_frame(*pattern_frame()); }, {"already written"}));
  EXPECT_EQ(decode_gif(dir / "one.gif").frames.size(), 1U);
}

TEST(GifWriter, AFrameIsScaledByThePresentersRuleAt4x3AndSquare) {
  testing::TempDir dir;
  const auto frame = pattern_frame();
  for (const auto& [aspect, scale, w, h] :
       {std::tuple{Aspect::Display4x3, 2, 640, 480}, std::tuple{Aspect::Square, 2, 640, 400},
        std::tuple{Aspect::Square, 1, 320, 200}}) {
    platform::GifWriter gif(aspect, scale, default_palette(), 4);
    ASSERT_EQ(gif.width(), w);
    ASSERT_EQ(gif.height(), h);
    gif.add_frame(*frame);
    gif.add_frame(*frame, fade_palette(default_palette(), {0, 0, 0}, 128));
    gif.write(dir / "t.gif");
    const Decoded d = decode_gif(dir / "t.gif");
    ASSERT_EQ(d.frames.size(), 2U);
    ASSERT_EQ(d.width, w);
    ASSERT_EQ(d.height, h);
    // The presenter, through OSMesa and the index palette, shows the same indices.
    platform::Offscreen target(w, h);
    Presenter presenter(target.get_proc());
    presenter.set_palette(index_palette());
    presenter.draw(*frame, w, h, aspect);
    const RgbImage shown = presenter.read_rgb(w, h);
    long differ = 0;
    for (size_t p = 0; p < d.frames[0].size(); ++p) differ += d.frames[0][p] != shown.rgb[3 * p];
    EXPECT_EQ(differ, 0) << w << "x" << h;
    EXPECT_EQ(d.frames[0], d.frames[1]);
  }
}

TEST(WritePng, ScalesToAnExact4x3Or16x10SizeAndRefusesOthers) {
  testing::TempDir dir;
  const auto frame = pattern_frame();
  write_png(dir / "wide.png", *frame, default_palette(), 640, 480);
  EXPECT_TRUE(std::filesystem::exists(dir / "wide.png"));
  EXPECT_TRUE(throws_naming<std::invalid_argument>(
      [&] { write_png(dir / "bad.png", *frame, default_palette(), 640, 481); }, {"write_png", "640x481"}));
  EXPECT_TRUE(throws_naming<std::invalid_argument>(
      [&] { write_png(dir / "bad.png", *frame, default_palette(), -640, -480); }, {"-640x-480"}));
  std::vector<uint8_t> rgb(10 * 10 * 3);
  EXPECT_TRUE(throws_naming<std::invalid_argument>(
      [&] { write_png_rgb(dir / "bad.png", std::span<const uint8_t>(rgb), 20, 10); }, {"300 bytes", "600"}));
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.png"));
  const std::vector<uint8_t> scaled = scale_frame(*frame, 640, 480);
  EXPECT_EQ(scaled[0], frame->at(0, 0));
  EXPECT_EQ(scaled[639], frame->at(319, 0));
  EXPECT_EQ(scaled[640 * 479], frame->at(0, 199));
  EXPECT_EQ(scaled[640 * 6 + 2], frame->at(1, 2));  // row 6 of 480 is frame row floor(6.5 * 200 / 480) = 2
}

TEST(DrawText, FarOffTheFrameDrawsNothingAndNeverOverflows) {
  auto frame = std::make_unique<Frame>();
  for (const auto& [x, y] : {std::pair{0, INT_MAX}, std::pair{INT_MAX, 0}, std::pair{INT_MIN, INT_MIN},
                             std::pair{INT_MAX - 3, INT_MAX - 3}, std::pair{0, INT_MIN}}) {
    platform::draw_text(*frame, x, y, "WWW\nWWW\nWWW", 15, 1);
    platform::draw_palette_chart(*frame, x, y, default_palette().ramp_names, 3, 15);
  }
  EXPECT_EQ(std::count(frame->pixels.begin(), frame->pixels.end(), 0), kFramePixels);
  EXPECT_TRUE(throws_naming<std::invalid_argument>([&] { platform::draw_text(*frame, 0, 0, "A", 1, 300); },
                                                   {"shadow 300"}));
}

TEST(FixedStep, CountsFramesAtTheRateAndDropsAStallsTime) {
  platform::FixedStep clock;  // 70 a second
  EXPECT_EQ(clock.rate(), 70);
  const double t0 = 10, dt = 1.0 / 70;
  EXPECT_EQ(clock.advance(t0), 1);
  EXPECT_EQ(clock.frame(), 0);
  EXPECT_EQ(clock.advance(t0), 0);
  EXPECT_EQ(clock.advance(t0 + dt * 0.99), 0);
  EXPECT_EQ(clock.advance(t0 + dt * 1.01), 1);
  EXPECT_EQ(clock.frame(), 1);
  EXPECT_EQ(clock.advance(t0 + dt * 5.5), 4);
  EXPECT_EQ(clock.frame(), 5);
  EXPECT_NEAR(clock.next_due(), t0 + 6 * dt, 1e-9);
  // A stall of 90 s: at most 7 frames at once, and the pace goes on from there.
  EXPECT_EQ(clock.advance(100), 7);
  EXPECT_EQ(clock.frame(), 12);
  EXPECT_EQ(clock.advance(100 + dt * 0.5), 0);
  EXPECT_EQ(clock.advance(100 + dt * 1.01), 1);
  EXPECT_TRUE(throws_naming<std::invalid_argument>([] { platform::FixedStep bad(0); }, {"rate_hz 0"}));
  EXPECT_TRUE(throws_naming<std::invalid_argument>([] { platform::FixedStep bad(70, 0); }, {"max_steps 0"}));
  EXPECT_THROW(clock.advance(NAN), std::invalid_argument);
}

}  // namespace
}  // namespace mode13
