#pragma once
// src/core/raster/reference.hpp — internal (not installed): the fill through the reference's
// pixel loops, for the tests that hold every kernel set to it pixel for pixel.
#include "kernels/kernels.hpp"
#include "mode13/frame.hpp"
#include "mode13/raster.hpp"

namespace mode13::raster {

// fill_convex (raster.hpp) with the pixel loops of k: the same path choice, set-up and
// whole-frame report, whichever loops draw; `walked` takes the polygons the box paths do not
// (fill_walked_with the same k).
bool fill_convex_with(const kernels::Kernels& k, kernels::FillFunction walked, const ScreenVertex* v, int count,
                      const FillStyle& style, Frame& frame, DepthBuffer* depth);
// fill_convex's edge walker path, with k's rows: whole, or as its fan's triangles.
bool fill_walked_with(const kernels::Kernels& k, const ScreenVertex* v, int count, const FillStyle& style,
                      Frame& frame, DepthBuffer* depth);

// The reference's pixel loops (reference.cpp) in a table's fill entries: one pixel at a
// time, each pixel's coverage, shade and key worked out on its own from the set-up. Its
// other entries are the portable set's.
const kernels::Kernels& reference_kernels();

// fill_convex_with(reference_kernels(), ...).
bool fill_convex_reference(const ScreenVertex* v, int count, const FillStyle& style, Frame& frame,
                           DepthBuffer* depth);

}  // namespace mode13::raster
