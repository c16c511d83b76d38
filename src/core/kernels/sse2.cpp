// The SSE2 kernels: the portable sources at four lanes through SSE2 (pixels packed and
// unpacked, sign masks by movmskps); the vertex stage and shades as the portable copy.
// Compiled wherever the compiler targets SSE2 (x86-64; the browser build, where SSE2 is
// WebAssembly SIMD); elsewhere this file is empty and dispatch.cpp knows no such set.
#if defined(__SSE2__)
#include "kernels/table.hpp"
#include "kernels/vertices.hpp"

namespace mode13::kernels {
namespace {

void shade_normals_sse2(const Vec3Q12* normals, size_t count, Vec3Q12 l, const detail::ShadeRule& rule,
                        int32_t* out) {
  shade_normals_from(0, normals, count, l, rule, out);
}

constexpr Kernels make_sse2() {
  Kernels k = fill_kernels<Lanes<4, Sse2>>("sse2");
  k.transform = transform_plain;
  k.shade_normals = shade_normals_sse2;
  k.shade_points = nullptr;
  return k;
}

}  // namespace

extern constinit const Kernels kSse2Kernels = make_sse2();

}  // namespace mode13::kernels
#endif
