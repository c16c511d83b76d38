// The convex fill: winding, the top-left rule against an independent point-in-polygon test,
// watertightness (every pixel written exactly once), screen-edge clipping, interpolation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <vector>

#include "mode13/quality.hpp"
#include "mode13/raster.hpp"
#include "kernel_sets.hpp"
#include "raster/reference.hpp"

using namespace mode13;

namespace {

ScreenVertex at(double x_pixels, double y_pixels, int32_t shade = 0) {
  ScreenVertex v;
  v.x = static_cast<int32_t>(std::lround(x_pixels * kSubpixelOne));
  v.y = static_cast<int32_t>(std::lround(y_pixels * kSubpixelOne));
  v.shade = shade;
  return v;
}

// An independent coverage test for one pixel centre, from edge functions in exact integers.
// For a front face (clockwise in the y-down frame, counter-clockwise to the eye) the inside
// of each edge a->b has cross((b-a),(p-a)) < 0; a centre exactly on an edge counts when the
// edge is a top edge (horizontal with the inside below it: running towards -x) or a left
// edge (the inside to its right: running down, towards +y).
bool centre_inside(const std::vector<ScreenVertex>& v, int i, int j) {
  const int64_t px = int64_t{i} * kSubpixelOne + kSubpixelOne / 2;
  const int64_t py = int64_t{j} * kSubpixelOne + kSubpixelOne / 2;
  const size_t n = v.size();
  for (size_t k = 0; k < n; ++k) {
    const ScreenVertex& a = v[k];
    const ScreenVertex& b = v[(k + 1) % n];
    const int64_t ex = int64_t{b.x} - a.x, ey = int64_t{b.y} - a.y;
    if (ex == 0 && ey == 0) continue;  // a repeated corner is no edge
    const int64_t e = ex * (py - a.y) - ey * (px - a.x);
    if (e > 0) return false;
    if (e == 0) {
      const bool top = ey == 0 && ex < 0;
      const bool left = ey > 0;
      if (!(top || left)) return false;
    }
  }
  return true;
}

// Fills one polygon into a fresh frame and returns which pixels it wrote.
std::vector<int> coverage(const std::vector<ScreenVertex>& v) {
  auto frame = std::make_unique<Frame>();
  frame->clear(0);
  fill_convex(v.data(), static_cast<int>(v.size()), {Shading::Flat, 16, 5}, *frame, nullptr);
  std::vector<int> written(kFramePixels);
  for (int p = 0; p < kFramePixels; ++p) written[p] = frame->pixels[p] != 0;
  return written;
}

// A random convex front face: corners at random angles on an ellipse, in decreasing
// order of angle (with y down that is counter-clockwise to the eye).
std::vector<ScreenVertex> random_convex(std::mt19937& rng, double cx, double cy, double radius,
                                        int corners) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> angles(corners);
  for (double& a : angles) a = u(rng) * 6.283185307179586;
  std::sort(angles.begin(), angles.end(), std::greater<>());
  const double rx = radius * (0.3 + u(rng)), ry = radius * (0.3 + u(rng));
  std::vector<ScreenVertex> v;
  for (double a : angles) v.push_back(at(cx + rx * std::cos(a), cy + ry * std::sin(a)));
  return v;
}

// Rounding the corners to the sub-pixel grid can bend a nearly straight run of them the
// wrong way; such a polygon is no longer convex and the edge-function test no longer
// describes it, so the generators' users skip it.
bool convex_clockwise(const std::vector<ScreenVertex>& v) {
  const size_t n = v.size();
  for (size_t k = 0; k < n; ++k) {
    const ScreenVertex &a = v[k], &b = v[(k + 1) % n], &c = v[(k + 2) % n];
    const int64_t turn = (int64_t{b.x} - a.x) * (int64_t{c.y} - b.y) - (int64_t{b.y} - a.y) * (int64_t{c.x} - b.x);
    if (turn > 0) return false;
  }
  return signed_area2(v.data(), static_cast<int>(n)) > 0;
}

}  // namespace

TEST(Raster, FrontFacesHavePositiveArea) {
  // top-left, bottom-left, bottom-right, top-right: counter-clockwise to the eye
  std::vector<ScreenVertex> cw = {at(0, 0), at(0, 10), at(10, 10), at(10, 0)};
  EXPECT_GT(signed_area2(cw.data(), 4), 0);
  std::reverse(cw.begin(), cw.end());
  EXPECT_LT(signed_area2(cw.data(), 4), 0);
  std::vector<ScreenVertex> flat = {at(0, 0), at(5, 5), at(10, 10)};
  EXPECT_EQ(signed_area2(flat.data(), 3), 0);
  // twice the area, in sub-pixel units squared
  std::reverse(cw.begin(), cw.end());
  EXPECT_EQ(signed_area2(cw.data(), 4), 2 * 100 * kSubpixelOne * kSubpixelOne);
}

// The cull's form (corners through an index list; quads by their diagonals) is the same
// sum as the plain one, for any corners up to the coordinate limit.
TEST(Raster, SignedAreaThroughIndicesIsThePlainSum) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int32_t> coordinate(-(kMaxScreenCoord - 1), kMaxScreenCoord - 1);
  std::vector<ScreenVertex> pool(64);
  for (int trial = 0; trial < 20000; ++trial) {
    for (ScreenVertex& p : pool) p = {coordinate(rng), coordinate(rng), 0, 0};
    const int n = 3 + trial % 6;
    std::vector<uint32_t> index(n);
    std::vector<ScreenVertex> corners(n);
    for (int k = 0; k < n; ++k) corners[k] = pool[index[k] = static_cast<uint32_t>(rng() % pool.size())];
    ASSERT_EQ(signed_area2(pool.data(), index.data(), n), signed_area2(corners.data(), n)) << trial;
  }
}

TEST(Raster, CentresOnLeftAndTopEdgesAreInsideRightAndBottomOutside) {
  // Edges exactly through pixel centres: x = 2.5 and 6.5, y = 3.5 and 7.5.
  const auto written = coverage({at(2.5, 3.5), at(2.5, 7.5), at(6.5, 7.5), at(6.5, 3.5)});
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 12; ++i) {
      const bool expected = i >= 2 && i < 6 && j >= 3 && j < 7;
      EXPECT_EQ(written[j * kFrameWidth + i], expected) << i << "," << j;
    }
}

TEST(Raster, CoverageEqualsTheEdgeFunctionTest) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> pos(-40, 360);
  std::uniform_int_distribution<int> corners(3, 9);
  int polygons = 0;
  for (int t = 0; t < 600; ++t) {
    // Mostly small polygons, some huge ones crossing every screen edge.
    const double radius = t % 10 == 0 ? 400 : 2 + 30.0 * (t % 7);
    auto v = random_convex(rng, pos(rng), pos(rng) * 0.6, radius, corners(rng));
    if (!convex_clockwise(v)) continue;
    ++polygons;
    const auto written = coverage(v);
    for (int j = 0; j < kFrameHeight; ++j)
      for (int i = 0; i < kFrameWidth; ++i)
        ASSERT_EQ(written[j * kFrameWidth + i], centre_inside(v, i, j))
            << "polygon " << t << " pixel " << i << "," << j;
  }
  EXPECT_GT(polygons, 500);
}

TEST(Raster, SnappedCornersOnCentresFollowTheRule) {
  // Corners on the pixel-centre lattice and on its half-steps make every tie happen.
  std::mt19937 rng(77);
  std::uniform_int_distribution<int> c(0, 80);
  for (int t = 0; t < 3000; ++t) {
    std::vector<ScreenVertex> v = {at(c(rng) + 0.5, c(rng) + 0.5), at(c(rng) + 0.5, c(rng) + 0.5),
                                   at(c(rng), c(rng) + 0.5)};
    if (signed_area2(v.data(), 3) <= 0) std::swap(v[1], v[2]);  // make it a front face
    if (signed_area2(v.data(), 3) <= 0) continue;
    const auto written = coverage(v);
    for (int j = 0; j < 90; ++j)
      for (int i = 0; i < 90; ++i)
        ASSERT_EQ(written[j * kFrameWidth + i], centre_inside(v, i, j)) << t << ": " << i << "," << j;
  }
}

namespace {
// Adds one polygon's writes to `count`.
void accumulate(const std::vector<ScreenVertex>& v, std::vector<int>& count) {
  const auto written = coverage(v);
  for (int p = 0; p < kFramePixels; ++p) count[p] += written[p];
}
}  // namespace

TEST(Raster, AFanSharingEdgesCoversItsOutlineExactlyOnce) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> jitter(-0.5, 0.5);
  for (int trial = 0; trial < 20; ++trial) {
    // A convex outline of 24 corners around a centre off the pixel lattice; the fan splits
    // it into 24 triangles (and, every other trial, into 8 triangles and 4 quads... the
    // pieces share the centre and the outline corners exactly).
    const double cx = 160 + 40 * jitter(rng), cy = 100 + 30 * jitter(rng);
    std::vector<ScreenVertex> outline;
    for (int k = 0; k < 24; ++k) {
      const double a = -6.283185307179586 * (k + 0.3 * jitter(rng)) / 24;  // front-facing order
      outline.push_back(at(cx + 120 * std::cos(a), cy + 80 * std::sin(a)));
    }
    const ScreenVertex centre = at(cx + jitter(rng), cy + jitter(rng));
    std::vector<int> count(kFramePixels, 0);
    const int step = trial % 2 == 0 ? 1 : 3;  // triangles, or quads (centre + 3 outline corners)
    for (int k = 0; k < 24; k += step) {
      std::vector<ScreenVertex> piece = {centre};
      for (int s = 0; s <= step; ++s) piece.push_back(outline[(k + s) % 24]);
      accumulate(piece, count);
    }
    const auto whole = coverage(outline);
    int inside = 0;
    for (int p = 0; p < kFramePixels; ++p) {
      ASSERT_EQ(count[p], whole[p]) << "trial " << trial << " pixel " << p % kFrameWidth << ","
                                    << p / kFrameWidth;
      inside += whole[p];
    }
    EXPECT_GT(inside, 20000);
  }
}

TEST(Raster, AGridOfJitteredQuadsCoversItsRectangleExactlyOnce) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> jitter(-2.0, 2.0);
  constexpr int kCols = 12, kRows = 9;
  // Grid corners; the border ones stay on the rectangle (and partly off the screen).
  std::vector<ScreenVertex> corner((kCols + 1) * (kRows + 1));
  for (int r = 0; r <= kRows; ++r)
    for (int c = 0; c <= kCols; ++c) {
      double x = -17.3 + c * 29.7, y = -9.1 + r * 24.1;
      if (c > 0 && c < kCols) x += jitter(rng);
      if (r > 0 && r < kRows) y += jitter(rng);
      corner[r * (kCols + 1) + c] = at(x, y);
    }
  std::vector<int> count(kFramePixels, 0);
  for (int r = 0; r < kRows; ++r)
    for (int c = 0; c < kCols; ++c) {
      auto idx = [&](int rr, int cc) { return corner[rr * (kCols + 1) + cc]; };
      // Alternate quads and pairs of triangles (both diagonals), all front faces.
      if ((r + c) % 3 == 0) {
        accumulate({idx(r, c), idx(r + 1, c), idx(r + 1, c + 1), idx(r, c + 1)}, count);
      } else if ((r + c) % 3 == 1) {
        accumulate({idx(r, c), idx(r + 1, c + 1), idx(r, c + 1)}, count);
        accumulate({idx(r, c), idx(r + 1, c), idx(r + 1, c + 1)}, count);
      } else {
        accumulate({idx(r, c), idx(r + 1, c), idx(r, c + 1)}, count);
        accumulate({idx(r, c + 1), idx(r + 1, c), idx(r + 1, c + 1)}, count);
      }
    }
  const auto whole = coverage({corner[0], corner[kRows * (kCols + 1)],
                               corner[(kRows + 1) * (kCols + 1) - 1], corner[kCols]});
  for (int p = 0; p < kFramePixels; ++p)
    ASSERT_EQ(count[p], whole[p]) << "pixel " << p % kFrameWidth << "," << p / kFrameWidth;
}

TEST(Raster, PolygonsBeyondEveryScreenEdgeAreCutExactly) {
  // Each of these crosses one edge of the frame (or all four); coverage must equal the
  // point-in-polygon test inside the frame and nothing may be written outside it (the
  // frame has no outside: an out-of-range write would corrupt a neighbouring row instead,
  // which the exact comparison catches).
  const std::vector<std::vector<ScreenVertex>> cases = {
      {at(-50.2, 20.3), at(-10.4, 90.6), at(40.7, 30.1)},            // left
      {at(300.3, 20.1), at(290.6, 110.4), at(380.9, 60.2)},          // right
      {at(100.1, -60.2), at(120.2, 40.8), at(180.7, -5.3)},          // top
      {at(100.4, 170.2), at(80.3, 260.7), at(190.1, 230.6)},         // bottom
      {at(-500, -400), at(-600, 600), at(800, 700), at(900, -300)},  // all four
  };
  for (size_t c = 0; c < cases.size(); ++c) {
    const auto& v = cases[c];
    ASSERT_GT(signed_area2(v.data(), static_cast<int>(v.size())), 0) << c;
    const auto written = coverage(v);
    for (int j = 0; j < kFrameHeight; ++j)
      for (int i = 0; i < kFrameWidth; ++i)
        ASSERT_EQ(written[j * kFrameWidth + i], centre_inside(v, i, j)) << c << ": " << i << "," << j;
  }
}

TEST(Raster, GouraudFollowsALinearShadeAndStaysInRange) {
  // A triangle whose corner shades come from one plane s(x, y) = 1 + x/40 + y/50: every
  // drawn pixel must show round(s) at its centre, give or take the last bit.
  auto plane = [](double x, double y) { return 1.0 + x / 40.0 + y / 50.0; };
  std::vector<ScreenVertex> v = {at(10.3, 5.7), at(40.8, 190.4), at(300.2, 60.1)};
  for (auto& c : v) {
    const double x = c.x / double(kSubpixelOne), y = c.y / double(kSubpixelOne);
    c.shade = static_cast<int32_t>(std::lround(plane(x, y) * kShadeOne));
  }
  auto frame = std::make_unique<Frame>();
  frame->clear(0);
  fill_convex(v.data(), 3, {Shading::Gouraud, 32, 0}, *frame, nullptr);
  int drawn = 0, exact = 0;
  for (int j = 0; j < kFrameHeight; ++j)
    for (int i = 0; i < kFrameWidth; ++i) {
      const uint8_t p = frame->at(i, j);
      if (!centre_inside(v, i, j)) {
        ASSERT_EQ(p, 0);
        continue;
      }
      ASSERT_GE(p, 32);
      ASSERT_LT(p, 48);
      const double s = plane(i + 0.5, j + 0.5);
      const int shade = p - 32;
      ASSERT_LE(std::abs(shade - s), 0.5 + 0.01) << i << "," << j;
      ++drawn;
      exact += shade == static_cast<int>(std::floor(s + 0.5));
    }
  EXPECT_GT(drawn, 10000);
  EXPECT_GE(exact, drawn * 999 / 1000);
}

TEST(Raster, GouraudAtTheTopShadeNeverSpillsIntoTheNextRamp) {
  std::mt19937 rng(4);
  std::uniform_int_distribution<int32_t> s(0, kMaxShade * kShadeOne);
  for (int t = 0; t < 300; ++t) {
    auto v = random_convex(rng, 160, 100, t % 3 == 0 ? 1.5 : 60, 3 + t % 5);
    if (!convex_clockwise(v)) continue;
    for (auto& c : v) c.shade = t % 2 ? kMaxShade * kShadeOne : s(rng);
    auto frame = std::make_unique<Frame>();
    frame->clear(0);
    fill_convex(v.data(), static_cast<int>(v.size()), {Shading::Gouraud, 16, 0}, *frame, nullptr);
    for (uint8_t p : frame->pixels) ASSERT_TRUE(p == 0 || (p >= 16 && p < 32)) << int(p);
  }
}

TEST(Raster, TheDepthTestKeepsTheNearerPolygonWhateverTheOrder) {
  std::vector<ScreenVertex> near = {at(50, 40), at(50, 150), at(200, 150), at(200, 40)};
  std::vector<ScreenVertex> far = {at(120, 20), at(120, 180), at(280, 180), at(280, 20)};
  for (auto& c : near) c.depth = 5000000;
  for (auto& c : far) c.depth = 1000000;
  for (int order = 0; order < 2; ++order) {
    auto frame = std::make_unique<Frame>();
    auto depth = std::make_unique<DepthBuffer>();
    frame->clear(0);
    depth->clear();
    if (order == 0) {
      fill_convex(near.data(), 4, {Shading::Flat, 16, 1}, *frame, depth.get());
      fill_convex(far.data(), 4, {Shading::Flat, 32, 1}, *frame, depth.get());
    } else {
      fill_convex(far.data(), 4, {Shading::Flat, 32, 1}, *frame, depth.get());
      fill_convex(near.data(), 4, {Shading::Flat, 16, 1}, *frame, depth.get());
    }
    EXPECT_EQ(frame->at(150, 100), 17) << order;  // both cover it: the near one shows
    EXPECT_EQ(frame->at(250, 100), 33) << order;  // only the far one
    EXPECT_EQ(frame->at(60, 100), 17) << order;   // only the near one
    EXPECT_EQ(depth->depth[100 * kFrameWidth + 150], 5000000);
  }
}

// The depth keys come from the polygon's plane through three corners; the other corners'
// keys need not lie on it (they are rounded, or, here, arbitrary), and slivers have huge
// gradients. Whatever the corners, every key written stays within their range, at every
// sub-pixel precision and out to the coordinate limit (a wrapped or extrapolated key would
// punch through nearer polygons or leave a hole).
TEST(Raster, DepthKeysStayWithinTheCornersRange) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int32_t> key(1, kDepthNear);
  std::uniform_real_distribution<double> u(0, 1);
  int checked = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int sub = kMinSubpixelBits + trial % (kMaxSubpixelBits - kMinSubpixelBits + 1);
    const double reach = trial % 3 == 0 ? kMaxScreenPixels * 0.99 : 400.0;
    const double cx = 160 + (u(rng) - 0.5) * 200, cy = 100 + (u(rng) - 0.5) * 140;
    std::vector<ScreenVertex> v;
    if (trial % 2 == 0) {
      v = random_convex(rng, cx, cy, 1 + u(rng) * 150, 3 + trial % 6);
    } else {  // a sliver: a long thin triangle or quad
      const double a = u(rng) * 6.283185307179586, len = 20 + u(rng) * reach;
      const double dx = std::cos(a) * len, dy = std::sin(a) * len, w = 0.02 + u(rng) * 0.5;
      v = {at(cx - dx, cy - dy), at(cx + dx + w, cy + dy - w), at(cx + dx, cy + dy)};
      if (signed_area2(v.data(), 3) <= 0) std::swap(v[1], v[2]);
    }
    // To `sub` sub-pixel bits, clamped inside the fill's limit.
    const int32_t limit = (kMaxScreenPixels << sub) - 1;
    for (ScreenVertex& c : v) {
      c.x = std::clamp<int32_t>(static_cast<int32_t>(std::lround(double(c.x) / kSubpixelOne * (1 << sub))), -limit, limit);
      c.y = std::clamp<int32_t>(static_cast<int32_t>(std::lround(double(c.y) / kSubpixelOne * (1 << sub))), -limit, limit);
      c.depth = key(rng);
    }
    if (signed_area2(v.data(), static_cast<int>(v.size())) <= 0) continue;
    auto frame = std::make_unique<Frame>();
    auto depth = std::make_unique<DepthBuffer>();
    depth->clear_all();
    FillStyle style{Shading::Flat, 16, 5};
    style.subpixel_bits = sub;
    fill_convex(v.data(), static_cast<int>(v.size()), style, *frame, depth.get());
    int32_t low = v[0].depth, high = v[0].depth;
    for (const ScreenVertex& c : v) low = std::min(low, c.depth), high = std::max(high, c.depth);
    for (int p = 0; p < kFramePixels; ++p) {
      if (depth->depth[p] == 0) continue;
      ++checked;
      ASSERT_GE(depth->depth[p], low) << "trial " << trial << " pixel " << p;
      ASSERT_LE(depth->depth[p], high) << "trial " << trial << " pixel " << p;
    }
  }
  EXPECT_GT(checked, 100000);
}

// Every kernel set's fill (src/core/kernels) draws the reference fill's pixels and leaves its
// depth keys (raster/reference.cpp: one pixel at a time), for every fill style: overlapping
// random polygons from a pixel to 60 across (the tiny, box and walker paths), some beyond
// the screen's edges, flat and Gouraud, dithered or not, with and without the depth test, at
// every sub-pixel and shade precision.
TEST(Raster, EveryKernelSetDrawsTheReferenceFill) {
  const std::vector<kernels::KernelSet> sets = test::available_kernel_sets();
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> u(0, 1);
  int drawn = 0;
  for (int trial = 0; trial < 400; ++trial) {
    FillStyle style;
    style.shading = trial % 2 == 0 ? Shading::Gouraud : Shading::Flat;
    style.dither = trial % 3 == 0;
    style.base = 32;
    style.flat_shade = static_cast<uint8_t>(trial % 16);
    style.subpixel_bits = kMinSubpixelBits + trial % (kMaxSubpixelBits - kMinSubpixelBits + 1);
    style.shade_bits = kMinShadeBits + trial % (kMaxShadeBits - kMinShadeBits + 1);
    style.flat_value = static_cast<int32_t>(u(rng) * (kMaxShade << style.shade_bits));
    const bool depth_test = trial % 4 != 1;
    std::vector<std::vector<ScreenVertex>> polygons;
    // Now and then Gouraud shades far beyond 0..15 (no valid input has them), levels
    // beyond 16 bits: the copies keep the pixel to 0..255 alike.
    const bool wild = trial % 10 == 8;
    if (wild) style.shade_bits = kMinShadeBits;
    const int32_t shade_top = wild ? int32_t{1} << 30 : kMaxShade << style.shade_bits;
    std::uniform_int_distribution<int32_t> key(1, kDepthNear), shade(wild ? -shade_top : 0, shade_top);
    for (int k = 0; k < 12; ++k) {
      std::vector<ScreenVertex> v =
          random_convex(rng, -40 + u(rng) * 400, -30 + u(rng) * 260, 1 + u(rng) * 60, 3 + k % 5);
      for (ScreenVertex& c : v) {
        c.x = static_cast<int32_t>(std::lround(double(c.x) / kSubpixelOne * (1 << style.subpixel_bits)));
        c.y = static_cast<int32_t>(std::lround(double(c.y) / kSubpixelOne * (1 << style.subpixel_bits)));
        c.shade = shade(rng);
        c.depth = key(rng);
      }
      if (signed_area2(v.data(), static_cast<int>(v.size())) > 0) polygons.push_back(v);
    }
    auto draw = [&](auto fill, Frame& frame, DepthBuffer& depth) {
      frame.clear(7);
      depth.clear_all();
      for (const auto& v : polygons)
        fill(v.data(), static_cast<int>(v.size()), style, frame, depth_test ? &depth : nullptr);
    };
    auto frame_ref = std::make_unique<Frame>(), frame = std::make_unique<Frame>();
    auto depth_ref = std::make_unique<DepthBuffer>(), depth = std::make_unique<DepthBuffer>();
    draw(raster::fill_convex_reference, *frame_ref, *depth_ref);
    for (int p = 0; p < kFramePixels; ++p) drawn += frame_ref->pixels[p] != 7;
    for (const kernels::KernelSet set : sets) {
      const test::WithKernelSet with(set);
      draw(fill_convex, *frame, *depth);
      for (int p = 0; p < kFramePixels; ++p) {
        ASSERT_EQ(frame->pixels[p], frame_ref->pixels[p]) << kernels::name(set) << ", trial " << trial << " pixel " << p;
        ASSERT_EQ(depth->depth[p], depth_ref->depth[p]) << kernels::name(set) << ", trial " << trial << " pixel " << p;
      }
    }
  }
  EXPECT_GT(drawn, 400 * 2000);
}

// fill_convex says it covered the whole frame only when it did: big polygons around the
// frame, some covering it, some missing a corner pixel by a hair, slightly non-convex ones,
// with and without the depth test (keys of 0 included). Whenever it says so, every pixel of
// a frame full of another index has been drawn.
TEST(Raster, AWholeFrameCoverIsReportedOnlyWhenEveryPixelIsDrawn) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(0, 1);
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  int covers = 0, misses = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    // Corners on an ellipse around the frame's centre, large enough to reach past its
    // corners in most trials (radius 185..215 against the corners' 188.7), some jittered
    // a hair inwards.
    const int n = 3 + trial % 6;
    std::vector<ScreenVertex> v;
    const double spin = u(rng) * 6.283185307179586;
    const double r = (trial % 3 == 0 ? 188 + u(rng) * 2 : 185 + u(rng) * 30) * (n == 3 ? 2.1 : n == 4 ? 1.45 : 1.2);
    for (int k = 0; k < n; ++k) {
      const double a = spin - 6.283185307179586 * k / n;
      v.push_back(at(160 + r * std::cos(a), 100 + r * 0.62 * std::sin(a)));
    }
    if (trial % 7 == 0) v[0].x += static_cast<int32_t>(u(rng) * 3 * kSubpixelOne);  // perhaps a dent
    if (signed_area2(v.data(), n) <= 0) continue;
    const bool depth_test = trial % 2 == 0;
    for (ScreenVertex& c : v) c.depth = trial % 5 == 0 ? static_cast<int32_t>(rng() % 3) : 1000;
    frame->clear(7);
    depth->clear_all();
    // Now and then a nearer polygon first: where the cover then fails the depth test, the
    // pixel still holds what was drawn in this frame.
    if (depth_test && trial % 3 == 1) {
      const std::vector<ScreenVertex> near = random_convex(rng, 40 + u(rng) * 240, 30 + u(rng) * 140, 5 + u(rng) * 60, 5);
      std::vector<ScreenVertex> keyed = near;
      for (ScreenVertex& c : keyed) c.depth = 5000;
      if (signed_area2(keyed.data(), 5) > 0) fill_convex(keyed.data(), 5, {Shading::Flat, 48, 5}, *frame, depth.get());
    }
    const bool said = fill_convex(v.data(), n, {Shading::Flat, 16, 5}, *frame, depth_test ? depth.get() : nullptr);
    int undrawn = 0;
    for (uint8_t p : frame->pixels) undrawn += p == 7;
    if (said) {
      ++covers;
      ASSERT_EQ(undrawn, 0) << "trial " << trial;
    } else {
      misses += undrawn > 0;
    }
  }
  EXPECT_GT(covers, 300);
  EXPECT_GT(misses, 300);
  // A rectangle on the frame's outline covers it (every centre strictly inside); one whose
  // left edge runs through column 0's centres is not reported (a centre on an edge), nor
  // one a pixel short of the right edge.
  auto rect = [](double x0, double y0, double x1, double y1) {
    return std::vector<ScreenVertex>{at(x0, y0), at(x0, y1), at(x1, y1), at(x1, y0)};  // a front face
  };
  for (const auto& [v, want] : {std::pair{rect(0, 0, 320, 200), true}, std::pair{rect(0.5, 0, 320, 200), false},
                                std::pair{rect(0, 0, 319, 200), false}, std::pair{rect(-90, -50, 500, 260), true}}) {
    frame->clear(7);
    EXPECT_EQ(fill_convex(v.data(), 4, {Shading::Flat, 16, 5}, *frame, nullptr), want);
  }
}

namespace {
// Which pixels one polygon writes, through the fill as styled, into a fresh frame.
std::vector<int> coverage_with(const std::vector<ScreenVertex>& v, FillStyle style, bool depth_test) {
  auto frame = std::make_unique<Frame>();
  auto depth = std::make_unique<DepthBuffer>();
  frame->clear(0);
  depth->clear_all();
  fill_convex(v.data(), static_cast<int>(v.size()), style, *frame, depth_test ? depth.get() : nullptr);
  std::vector<int> written(kFramePixels);
  for (int p = 0; p < kFramePixels; ++p) written[p] = frame->pixels[p] != 0;
  return written;
}
}  // namespace

// The box paths (edge functions over the bounding box: box and tiny) draw exactly the pixels the
// edge walker draws: random small triangles and quads of every size up to the path's limit
// and beyond, at every sub-pixel precision, on and off the screen's edges, with corners
// snapped to the pixel-centre lattice (every tie) now and then, slightly non-convex and
// degenerate ones (a repeated corner, three in a line) included, flat and Gouraud, with and
// without the depth test.
TEST(Raster, TheBoxPathsCoverExactlyWhatTheWalkerCovers) {
  std::mt19937 rng(1414);
  std::uniform_real_distribution<double> u(0, 1);
  int compared = 0, drawn = 0;
  for (int t = 0; t < 6000; ++t) {
    FillStyle style;
    style.shading = t % 2 == 0 ? Shading::Gouraud : Shading::Flat;
    style.base = 16;
    style.flat_shade = 5;
    style.subpixel_bits = kMinSubpixelBits + t % (kMaxSubpixelBits - kMinSubpixelBits + 1);
    const double one = 1 << style.subpixel_bits;
    const double radius = t % 5 == 0 ? 0.5 + 40 * u(rng) : 0.3 + 4 * u(rng);
    const double cx = t % 7 == 0 ? (u(rng) < 0.5 ? -2 : 322) + 4 * u(rng) - 2 : -10 + 340 * u(rng);
    const double cy = t % 11 == 0 ? (u(rng) < 0.5 ? -2 : 202) + 4 * u(rng) - 2 : -10 + 220 * u(rng);
    std::vector<ScreenVertex> v = random_convex(rng, cx, cy, radius, 3 + t % 2);
    for (ScreenVertex& c : v) {
      double x = double(c.x) / kSubpixelOne, y = double(c.y) / kSubpixelOne;
      if (t % 13 == 0) x = std::floor(x) + 0.5 * std::round(2 * (x - std::floor(x)));
      if (t % 13 == 0) y = std::floor(y) + 0.5 * std::round(2 * (y - std::floor(y)));
      c.x = static_cast<int32_t>(std::lround(x * one));
      c.y = static_cast<int32_t>(std::lround(y * one));
      c.shade = static_cast<int32_t>(u(rng) * (kMaxShade << style.shade_bits));
      c.depth = 1 + static_cast<int32_t>(u(rng) * (kDepthNear - 1));
    }
    if (t % 17 == 0 && v.size() == 4) v[3] = v[2];                        // a repeated corner
    if (t % 19 == 0) v[1] = {(v[0].x + v[2].x) / 2, (v[0].y + v[2].y) / 2, v[1].shade, v[1].depth};  // on a line
    if (signed_area2(v.data(), static_cast<int>(v.size())) <= 0) continue;
    const bool depth_test = t % 3 != 0;
    FillStyle walker = style;
    walker.box_paths = false;
    walker.gouraud_rule = GouraudRule::EdgeAndSpan;
    const auto small = coverage_with(v, style, depth_test);
    const auto walked = coverage_with(v, walker, depth_test);
    ++compared;
    for (int p = 0; p < kFramePixels; ++p) {
      drawn += small[p];
      ASSERT_EQ(small[p], walked[p]) << "polygon " << t << " pixel " << p % kFrameWidth << ","
                                     << p / kFrameWidth;
    }
  }
  EXPECT_GT(compared, 5000);
  EXPECT_GT(drawn, 50000);
}

// Gouraud under the fan rule (small polygons by the small path, larger ones cut into their
// fan's triangles) draws exactly the pixels the seed's edge-and-span rule draws, and its
// shades follow the same linear shade to within a level.
TEST(Raster, TheFanRuleCoversWhatEdgeAndSpanCovers) {
  std::mt19937 rng(2718);
  std::uniform_real_distribution<double> u(0, 1);
  for (int t = 0; t < 400; ++t) {
    const double radius = 2 + 150 * u(rng) * u(rng);
    std::vector<ScreenVertex> v = random_convex(rng, -20 + 360 * u(rng), -20 + 240 * u(rng), radius, 3 + t % 6);
    if (!convex_clockwise(v)) continue;
    for (ScreenVertex& c : v) {
      // One linear shade (never clamped: 1.4..12.6 over every corner), so the two rules differ
      // by rounding only.
      const double x = c.x / double(kSubpixelOne) - 160, y = c.y / double(kSubpixelOne) - 100;
      c.shade = static_cast<int32_t>(kShadeOne * (7 + 0.008 * x + 0.008 * y));
    }
    FillStyle fan{Shading::Gouraud, 16, 0};
    FillStyle edge_span = fan;
    edge_span.gouraud_rule = GouraudRule::EdgeAndSpan;
    auto a = std::make_unique<Frame>(), b = std::make_unique<Frame>();
    a->clear(0);
    b->clear(0);
    fill_convex(v.data(), static_cast<int>(v.size()), fan, *a, nullptr);
    fill_convex(v.data(), static_cast<int>(v.size()), edge_span, *b, nullptr);
    for (int p = 0; p < kFramePixels; ++p) {
      ASSERT_EQ(a->pixels[p] != 0, b->pixels[p] != 0) << "polygon " << t << " pixel " << p;
      ASSERT_LE(std::abs(a->pixels[p] - b->pixels[p]), 1) << "polygon " << t << " pixel " << p;
    }
  }
}

// Tiny polygons (a few pixel centres) take each drawn pixel's shade from its exact
// barycentric weights in its fan triangle: the level is the exact plane's at the centre,
// rounded, but where the plane lies within the one truncation of a level's boundary.
TEST(Raster, TinyPolygonsShadeAndKeyEachPixelByTheExactPlane) {
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> u(0, 1);
  int checked = 0;
  for (int t = 0; t < 5000; ++t) {
    std::vector<ScreenVertex> v = random_convex(rng, 4 + 312 * u(rng), 4 + 192 * u(rng), 0.4 + 1.6 * u(rng), 3 + t % 2);
    if (!convex_clockwise(v)) continue;
    for (ScreenVertex& c : v) c.shade = static_cast<int32_t>(u(rng) * (kMaxShade + 0.4) * kShadeOne);
    for (ScreenVertex& c : v) c.depth = static_cast<int32_t>(1 + u(rng) * (kDepthNear - 1));
    FillStyle style{Shading::Gouraud, 16, 0};
    auto frame = std::make_unique<Frame>();
    auto depth = std::make_unique<DepthBuffer>();
    frame->clear(0);
    // (Keys are exact on the tiny path only, a box of at most 16 pixel centres; the small
    // path steps its planes.)
    auto first_centre = [](int32_t c) { return static_cast<int>(std::ceil((double(c) - kSubpixelOne / 2) / kSubpixelOne)); };
    int32_t x_low = v[0].x, x_high = v[0].x, y_low = v[0].y, y_high = v[0].y;
    for (const ScreenVertex& c : v)
      x_low = std::min(x_low, c.x), x_high = std::max(x_high, c.x), y_low = std::min(y_low, c.y), y_high = std::max(y_high, c.y);
    const bool tiny = (first_centre(x_high) - first_centre(x_low)) * (first_centre(y_high) - first_centre(y_low)) <= 16;
    const bool depth_test = t % 3 != 0;
    fill_convex(v.data(), static_cast<int>(v.size()), style, *frame, depth_test ? depth.get() : nullptr);
    int32_t low = v[0].depth, high = v[0].depth;
    for (const ScreenVertex& c : v) low = std::min(low, c.depth), high = std::max(high, c.depth);
    // The fan triangle (0, i, i + 1) holding a centre, and the plane's value there.
    auto area = [](const ScreenVertex& a, const ScreenVertex& b, double px, double py) {
      return (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
    };
    for (int p = 0; p < kFramePixels; ++p) {
      if (frame->pixels[p] == 0) continue;
      const double px = (p % kFrameWidth + 0.5) * kSubpixelOne, py = (p / kFrameWidth + 0.5) * kSubpixelOne;
      const int i = v.size() == 4 && area(v[2], v[0], px, py) > 0 ? 2 : 1;  // E_20 < 0: (0, 2, 3)
      const ScreenVertex &a = v[0], &b = v[i], &c = v[i + 1];
      const double whole = area(a, b, c.x, c.y);
      const double wb = area(c, a, px, py) / whole, wc = area(a, b, px, py) / whole;
      const double shade = (a.shade + (b.shade - a.shade) * wb + (c.shade - a.shade) * wc) / kShadeOne;
      if (depth_test && tiny) {  // the key: corner 0's plus the plane's rise, truncated, kept to the corners'
        const double rise = (double(b.depth) - a.depth) * wb + (double(c.depth) - a.depth) * wc;
        if (std::abs(rise - std::round(rise)) > 1e-6) {  // (else on an integer: either side)
          const int64_t want = std::clamp<int64_t>(a.depth + static_cast<int64_t>(std::trunc(rise)), low, high);
          ASSERT_EQ(depth->depth[p], want) << "polygon " << t << " pixel " << p % kFrameWidth << "," << p / kFrameWidth;
        }
      }
      if (std::abs(shade - std::floor(shade) - 0.5) < 1e-3) continue;  // on a boundary
      const int want = 16 + std::clamp(static_cast<int>(std::floor(shade + 0.5)), 0, kMaxShade);
      ASSERT_EQ(frame->pixels[p], want) << "polygon " << t << " pixel " << p % kFrameWidth << "," << p / kFrameWidth;
      ++checked;
    }
  }
  EXPECT_GT(checked, 3000);
}

// A tiny quad one of whose fan triangles has no area (a corner on the diagonal's line) is
// the other triangle: it draws the same pixels, shades and keys as that triangle alone, in
// every copy (the tiny path takes every centre's values from the triangle with area).
TEST(Raster, ATinyQuadWithAFanTriangleWithoutAreaDrawsAsItsOtherTriangle) {
  std::mt19937 rng(5150);
  std::uniform_int_distribution<int32_t> at(0, 318 * kSubpixelOne), step(-kSubpixelOne, kSubpixelOne);
  std::uniform_int_distribution<int32_t> shade(0, kMaxShade << kShadeBits), key(1, kDepthNear);
  int compared = 0, drawn = 0;
  auto frame_q = std::make_unique<Frame>(), frame_t = std::make_unique<Frame>();
  auto depth_q = std::make_unique<DepthBuffer>(), depth_t = std::make_unique<DepthBuffer>();
  depth_q->clear_all(), depth_t->clear_all();
  for (int t = 0; t < 1000; ++t) {
    // A triangle (a, b, c), clockwise, b - a even, and m halfway from a to b.
    // Every other one on the lattice of pixel centres and corners, where centres fall on
    // the diagonal (and so on the edges along it).
    const int32_t snap = t % 4 < 2 ? kSubpixelOne / 2 : 1;
    const int32_t ax = at(rng) / snap * snap, ay = at(rng) % (198 * kSubpixelOne) / snap * snap;
    const int32_t dx = step(rng) / snap * snap, dy = step(rng) / snap * snap;
    ScreenVertex a{ax, ay, shade(rng), key(rng)}, b{ax + 2 * dx, ay + 2 * dy, shade(rng), key(rng)};
    ScreenVertex c{ax + 2 * (step(rng) / snap * snap), ay + 2 * (step(rng) / snap * snap), shade(rng), key(rng)};
    ScreenVertex m{ax + dx, ay + dy, shade(rng), key(rng)};
    std::vector<ScreenVertex> triangle{a, b, c};
    if (signed_area2(triangle.data(), 3) <= 0) continue;
    // (a, m, b, c): (0, 1, 2) has no area; (a, b, c, m'), m' halfway from c to a: (0, 2, 3).
    const ScreenVertex m2{(a.x + c.x) / 2, (a.y + c.y) / 2, shade(rng), key(rng)};
    const bool second = t % 2 == 1 && (a.x + c.x) % 2 == 0 && (a.y + c.y) % 2 == 0;
    std::vector<ScreenVertex> quad = second ? std::vector<ScreenVertex>{a, b, c, m2} : std::vector<ScreenVertex>{a, m, b, c};
    for (const kernels::KernelSet set : test::available_kernel_sets()) {
      const test::WithKernelSet with(set);
      const char* copy = kernels::name(set);
      FillStyle style{t % 3 == 0 ? Shading::Flat : Shading::Gouraud, 16, 3};
      frame_q->clear(0), frame_t->clear(0);
      depth_q->clear(), depth_t->clear();  // (the rectangles the last fills marked)
      fill_convex(quad.data(), 4, style, *frame_q, depth_q.get());
      fill_convex(triangle.data(), 3, style, *frame_t, depth_t.get());
      for (int p = 0; p < kFramePixels; ++p) {
        drawn += frame_t->pixels[p] != 0;
        ASSERT_EQ(frame_q->pixels[p], frame_t->pixels[p]) << "polygon " << t << " copy " << copy << " pixel " << p;
        ASSERT_EQ(depth_q->depth[p], depth_t->depth[p]) << "polygon " << t << " copy " << copy << " pixel " << p;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_GT(drawn, 500);
}

// A caller that marked the rectangle itself (FillStyle::depth_marked) gets the same pixels
// and keys, and its rectangle is left as it was.
TEST(Raster, ADepthMarkedStyleDrawsTheSameAndLeavesTheMarks) {
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> u(0, 1);
  for (int t = 0; t < 300; ++t) {
    std::vector<ScreenVertex> v = random_convex(rng, 20 + 280 * u(rng), 20 + 160 * u(rng), 0.5 + 40 * u(rng), 3 + t % 4);
    if (signed_area2(v.data(), static_cast<int>(v.size())) <= 0) continue;
    for (ScreenVertex& c : v) c.depth = static_cast<int32_t>(1 + u(rng) * (kDepthNear - 1));
    FillStyle style{t % 2 ? Shading::Gouraud : Shading::Flat, 32, 5};
    auto frame = std::make_unique<Frame>(), marked_frame = std::make_unique<Frame>();
    auto depth = std::make_unique<DepthBuffer>(), marked_depth = std::make_unique<DepthBuffer>();
    frame->clear(0);
    marked_frame->clear(0);
    fill_convex(v.data(), static_cast<int>(v.size()), style, *frame, depth.get());
    marked_depth->mark(0, kFrameWidth, 0, kFrameHeight);
    style.depth_marked = true;
    fill_convex(v.data(), static_cast<int>(v.size()), style, *marked_frame, marked_depth.get());
    ASSERT_EQ(frame->pixels, marked_frame->pixels) << "polygon " << t;
    ASSERT_EQ(depth->depth, marked_depth->depth) << "polygon " << t;
    EXPECT_EQ(marked_depth->x_begin, 0);
    EXPECT_EQ(marked_depth->x_end, kFrameWidth);
    EXPECT_EQ(marked_depth->y_begin, 0);
    EXPECT_EQ(marked_depth->y_end, kFrameHeight);
    // mark_depth_box over the corners marks at least what the fill marked for itself.
    auto boxed = std::make_unique<DepthBuffer>();
    mark_depth_box(v.data(), v.size(), style.subpixel_bits, *boxed);
    if (depth->x_begin < depth->x_end) {
      EXPECT_LE(boxed->x_begin, depth->x_begin);
      EXPECT_GE(boxed->x_end, depth->x_end);
      EXPECT_LE(boxed->y_begin, depth->y_begin);
      EXPECT_GE(boxed->y_end, depth->y_end);
    }
    // Without the flag the fill marks its own box, which holds every key it wrote.
    for (int p = 0; p < kFramePixels; ++p) {
      if (depth->depth[p] == 0) continue;
      const int x = p % kFrameWidth, y = p / kFrameWidth;
      ASSERT_TRUE(x >= depth->x_begin && x < depth->x_end && y >= depth->y_begin && y < depth->y_end);
    }
  }
}
