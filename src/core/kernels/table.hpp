#pragma once
// src/core/kernels/table.hpp — a kernel table's fill entries for one lane type: the same
// sources (fill.hpp) instantiated for every shading, depth test and dither, one function each
// so that each holds one pixel loop and its registers.
//
// Internal linkage (an unnamed namespace): see lanes.hpp.
#include <cstring>

#include "kernels/fill.hpp"
#include "kernels/kernels.hpp"

namespace mode13::kernels {
namespace {

template <class L, Shading kShading, bool kDepthTest, bool kDither>
bool walk_kernel(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame, DepthBuffer* depth,
                 int top, int bottom, int row_begin, int row_end) {
  return walk<L, kShading, kDepthTest, kDither>(v, count, style, frame, depth, top, bottom, row_begin, row_end);
}

template <class L, Shading kShading, bool kDepthTest>
[[gnu::flatten]] bool box_kernel(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame,
                                 DepthBuffer* depth, FillFunction otherwise) {
  if (fill_box_or_tiny<L, kShading, kDepthTest>(v, count, style, frame, depth)) return false;
  return otherwise(v, count, style, frame, depth);
}

void corners_box_kernel(const ScreenVertex* v, size_t count, int32_t low[4], int32_t high[4]) {
  Corner least, most;
  corners_box(v, count, least, most);
  std::memcpy(low, &least, sizeof least);
  std::memcpy(high, &most, sizeof most);
}

// The fill's entries of a table at lane type L; the caller sets the others.
template <class L>
constexpr Kernels fill_kernels(const char* name) {
  constexpr Shading kFlat = Shading::Flat, kGouraud = Shading::Gouraud;
  Kernels k{};
  k.name = name;
  k.lanes = L::kCount;
  k.walk[0][0][0] = walk_kernel<L, kFlat, false, false>;
  k.walk[0][0][1] = walk_kernel<L, kFlat, false, true>;
  k.walk[0][1][0] = walk_kernel<L, kFlat, true, false>;
  k.walk[0][1][1] = walk_kernel<L, kFlat, true, true>;
  k.walk[1][0][0] = walk_kernel<L, kGouraud, false, false>;
  k.walk[1][0][1] = walk_kernel<L, kGouraud, false, true>;
  k.walk[1][1][0] = walk_kernel<L, kGouraud, true, false>;
  k.walk[1][1][1] = walk_kernel<L, kGouraud, true, true>;
  k.box[0][0] = box_kernel<L, kFlat, false>;
  k.box[0][1] = box_kernel<L, kFlat, true>;
  k.box[1][0] = box_kernel<L, kGouraud, false>;
  k.box[1][1] = box_kernel<L, kGouraud, true>;
  k.corners_box = corners_box_kernel;
  return k;
}

}  // namespace
}  // namespace mode13::kernels
