// The AVX2 kernels (compiled -mavx2): the fill's sources at eight lanes, and the vertex
// stage's rotation and projection and the one-vector shades in AVX2 lanes, each with the
// portable copy's sums, so that every value is the same.
//
// Why the vertex stage and the dot products have copies here beside the scalar rules
// (vertices.hpp's PlainRotation and project, dot_q24): in place of them the plain loops cost,
// by callgrind on this set, the vertex stage +1.4 % (torus), +2.7 % (heavy torus, sun) and
// +1.9 % (point light) of a frame's instructions, the shades +2.0 % and +4.0 % (sun). The
// shade's rule itself is the scalar one over lanes (gouraud_lanes, stages.hpp).
#include "kernels/table.hpp"
#include "kernels/vertices.hpp"
#include "kernels/x86.hpp"

#if !defined(__AVX2__)
#error "avx2.cpp is compiled with -mavx2 (src/core/CMakeLists.txt)"
#endif

namespace mode13::kernels {
namespace {

// The same sums, the three rows at once in the 64-bit lanes of an AVX2 register (x, y, z,
// and z again, which the projection below takes as a fourth row): one signed 32 x 32 -> 64
// product per column. The shift is logical (AVX2 has no 64-bit arithmetic one), which
// leaves the low 32 bits of each lane as the arithmetic shift's: the rotated components fit
// int32 (pipeline.cpp's ranges).
struct Avx2Rotation {
  // (No lambdas: they would not be compiled for AVX2.)
  Avx2Rotation(const Mat3& r, Vec3Pos origin) {
    c0 = _mm256_setr_epi64x(r.m[0][0].raw(), r.m[1][0].raw(), r.m[2][0].raw(), r.m[2][0].raw());
    c1 = _mm256_setr_epi64x(r.m[0][1].raw(), r.m[1][1].raw(), r.m[2][1].raw(), r.m[2][1].raw());
    c2 = _mm256_setr_epi64x(r.m[0][2].raw(), r.m[1][2].raw(), r.m[2][2].raw(), r.m[2][2].raw());
    const int64_t bias_z = rotation_bias(origin.z);
    bias = _mm256_setr_epi64x(rotation_bias(origin.x), rotation_bias(origin.y), bias_z, bias_z);
  }
  // R p + origin in the lanes (x, y, z, z), each lane's low 32 bits the component.
  __m256i lanes(const Vec3Pos& p) const {
    const __m256i sum = _mm256_add_epi64(
        _mm256_add_epi64(_mm256_mul_epi32(c0, _mm256_set1_epi32(p.x)),
                         _mm256_mul_epi32(c1, _mm256_set1_epi32(p.y))),
        _mm256_add_epi64(_mm256_mul_epi32(c2, _mm256_set1_epi32(p.z)), bias));
    return _mm256_srli_epi64(sum, kQ12Bits);
  }
  void operator()(const Vec3Pos& p, int64_t& x, int64_t& y,
                                                  int64_t& z) const {
    const __m256i shifted = lanes(p);
    const __m128i low = _mm256_castsi256_si128(shifted);
    x = static_cast<int32_t>(_mm_cvtsi128_si32(low));
    y = static_cast<int32_t>(_mm_extract_epi32(low, 2));
    z = static_cast<int32_t>(_mm_cvtsi128_si32(_mm256_extracti128_si256(shifted, 1)));
  }
  __m256i c0, c1, c2, bias;
};

// transform_loop for an object inside every plane, in AVX2 with the projection's products
// in the lanes too. The rotation's lanes are x, y, z, z (Avx2Rotation); one more signed
// product per lane makes focal x, focal y and lift (project, stages.hpp: lift is depth times
// a constant below 2^31, -z times its negative), lift is added to the first two. project
// divides by per_subpixel = depth 2^(kFocalBits - sub): here the numerators (positive) are
// shifted right by kFocalBits - sub, a floor, and divided by depth, the same quotient; the
// key is kDepthNear near_z / depth. The three quotients share one Reciprocal.
template <bool kView, bool kShades, int kSub>
[[gnu::flatten]] void transform_inside_avx2(
    const Vec3Pos* in, size_t count, const Mat3& r, Vec3Pos origin, Camera camera,
    const int32_t* shades, Vec3Pos* view, ScreenVertex* screen) {
  using detail::kGuardScale;
  if constexpr (kSub != 0) camera.subpixel_bits = kSub;
  const int sub = camera.subpixel_bits;
  const Avx2Rotation rotate(r, origin);
  const InsideProjection projection(camera);
  static_assert(2 * kGuardScale + (int64_t{1} << (kFocalBits - 1)) < (int64_t{1} << 31) &&
                kFocalX < (int64_t{1} << 31) && kFocalY < (int64_t{1} << 31));
  const __m256i scale =
      _mm256_setr_epi64x(kFocalX, kFocalY, -projection.lift_per_depth, 0);
  const int64_t x0 = projection.x0, y0 = projection.y0;
  const uint64_t key_numerator = projection.key_numerator;
  for (size_t i = 0; i < count; ++i) {
    const Vec3Pos& p = in[i];
    const __m256i rotated = rotate.lanes(p);
    if constexpr (kView) {
      const __m128i low = _mm256_castsi256_si128(rotated);
      view[i].x = _mm_cvtsi128_si32(low);
      view[i].y = _mm_extract_epi32(low, 2);
      view[i].z = _mm_cvtsi128_si32(_mm256_extracti128_si256(rotated, 1));
    }
    const __m256i scaled = _mm256_mul_epi32(rotated, scale);
    const __m256i numerators = _mm256_srli_epi64(
        _mm256_add_epi64(scaled, _mm256_permute4x64_epi64(scaled, 0xaa)), kFocalBits - sub);
    const __m128i low = _mm256_castsi256_si128(numerators);
    const uint32_t depth = static_cast<uint32_t>(-_mm_cvtsi128_si32(_mm256_extracti128_si256(rotated, 1)));
    const Reciprocal divide(depth);
    ScreenVertex& to = screen[i];
    to.x = static_cast<int32_t>(x0 + divide(static_cast<uint64_t>(_mm_cvtsi128_si64(low))));
    to.y = static_cast<int32_t>(y0 - divide(static_cast<uint64_t>(_mm_extract_epi64(low, 1))));
    to.shade = kShades ? shades[i] : 0;
    to.depth = static_cast<int32_t>(divide(key_numerator));
    assert(projects_as_plain(p, r, origin, camera, to));
  }
}


// The vertex stage: the rotation in AVX2 lanes; for an object inside every plane, the
// projection too (transform_inside_avx2).
[[gnu::flatten]] void transform_avx2(const VertexJob& job) {
  for_vertex_job(job, [&]<bool kAllInside, bool kView, bool kShades, int kSub>() {
    if constexpr (kAllInside) {
      transform_inside_avx2<kView, kShades, kSub>(job.in, job.count, job.r, job.origin, job.camera, job.shades,
                                                  job.view, job.screen);
    } else {
      const Avx2Rotation rotate(job.r, job.origin);
      transform_loop<kAllInside, kView, kShades, kSub>(job.in, job.count, rotate, job.camera, job.shades, job.view,
                                                       job.screen, job.outside);
    }
  });
}

// out[i] = gouraud_shade(rule, normals[i] . l) for every position, eight
// at a time in AVX2: three loads of eight components each, sorted into x, y and z lanes
// (two blends and a permutation each), the products in 64 bits (vpmuldq: the even
// positions, then the odd ones shifted down), the sums and gouraud_shade exact as the scalar
// loop's; the last count % 8 by it.
void shade_normals_avx2(const Vec3Q12* normals, size_t count,
                                                          Vec3Q12 l,
                                                          const detail::ShadeRule& gouraud,
                                                          int32_t* out) {
  const __m256i lx = _mm256_set1_epi64x(l.x.raw()), ly = _mm256_set1_epi64x(l.y.raw()),
                lz = _mm256_set1_epi64x(l.z.raw());
  const size_t whole = count - count % 8;
  for (size_t i = 0; i < whole; i += 8) {
    __m256i x, y, z;
    load_triples(normals + i, x, y, z);
    const __m256i even =
        _mm256_add_epi64(_mm256_add_epi64(_mm256_mul_epi32(x, lx), _mm256_mul_epi32(y, ly)),
                         _mm256_mul_epi32(z, lz));
    const __m256i odd = _mm256_add_epi64(
        _mm256_add_epi64(_mm256_mul_epi32(_mm256_srli_epi64(x, 32), lx),
                         _mm256_mul_epi32(_mm256_srli_epi64(y, 32), ly)),
        _mm256_mul_epi32(_mm256_srli_epi64(z, 32), lz));
    // Each shade fits 32 bits (at most top): the odd ones into the even ones' high halves.
    const __m256i even_shades = detail::gouraud_lanes<__m256i, __v4du>(gouraud, even);
    const __m256i odd_shades = detail::gouraud_lanes<__m256i, __v4du>(gouraud, odd);
    const __m256i shades = _mm256_blend_epi32(even_shades, _mm256_slli_epi64(odd_shades, 32), 0xaa);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + i), shades);
  }
  shade_normals_from(whole, normals, count, l, gouraud, out);
}

constexpr Kernels make_avx2() {
  Kernels k = fill_kernels<Lanes<8, Avx2>>("avx2");
  k.transform = transform_avx2;
  k.shade_normals = shade_normals_avx2;
  k.shade_points = nullptr;
  return k;
}

}  // namespace

extern constinit const Kernels kAvx2Kernels = make_avx2();

}  // namespace mode13::kernels
