#pragma once
// src/core/kernels/lanes.hpp — Lanes<N, Isa>: N int32 lanes of a row of pixels, and the few
// operations the fill's kernels cannot say in plain vector code.
//
// CONVENTIONS
//   I32, U32      N signed / unsigned 32-bit lanes (GCC and Clang vector extensions):
//                 arithmetic, compares (-1 where true), ?: and shifts are the language's.
//                 Sums are taken in U32 where they may wrap (modulo 2^32 on every copy).
//   load_pixels   N pixels from p on, widened to lanes (0..255).
//   store_pixels  N lanes narrowed to pixels, each kept to 0..255 first, so that every copy
//                 stores the same whatever a lane holds.
//   sign_mask     bit k set where lane k is negative.
//   Isa           Plain: vector extensions alone, which any target compiles (what runs on
//                 i686 and AArch64); Sse2 and Avx2: the same results through intrinsics.
//                 A specialisation exists only where the file including this one is compiled
//                 for its instruction set (kernels/CMakeLists.txt sets the flags).
//
// Everything here is in an unnamed namespace: each kernel file compiles its own copy with
// its own instruction set, so the linker can never hand one file's AVX2 code to another.
#include <cstdint>
#include <cstring>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace mode13::kernels {
namespace {

struct Plain {};
struct Sse2 {};
struct Avx2 {};

template <int N>
struct LaneVectors {
  typedef int32_t I32 __attribute__((vector_size(4 * N)));
  typedef uint32_t U32 __attribute__((vector_size(4 * N)));
  typedef uint8_t U8 __attribute__((vector_size(N)));
};

// The portable lanes: what the language says, lane by lane where it must.
template <int N, class Isa = Plain>
struct Lanes {
  static constexpr int kCount = N;
  using I32 = typename LaneVectors<N>::I32;
  using U32 = typename LaneVectors<N>::U32;

  static void load_pixels(const uint8_t* p, I32& out) {
    typename LaneVectors<N>::U8 bytes;
    std::memcpy(&bytes, p, sizeof bytes);
    out = __builtin_convertvector(bytes, I32);
  }
  static void store_pixels(uint8_t* p, const I32& v) {
    I32 kept = v < 0 ? 0 : v;
    kept = kept > 255 ? 255 : kept;
    const auto bytes = __builtin_convertvector(kept, typename LaneVectors<N>::U8);
    std::memcpy(p, &bytes, sizeof bytes);
  }
  static uint32_t sign_mask(const I32& v) {
    uint32_t bits = 0;
    for (int k = 0; k < N; ++k) bits |= static_cast<uint32_t>(v[k] < 0) << k;
    return bits;
  }
};

#if defined(__SSE2__)
// SSE2 unpacks and packs (signed to 16 bits, then unsigned to 8: 0..255), where a vector
// conversion would go lane by lane; movmskps for the signs.
template <>
struct Lanes<4, Sse2> {
  static constexpr int kCount = 4;
  using I32 = LaneVectors<4>::I32;
  using U32 = LaneVectors<4>::U32;

  static void load_pixels(const uint8_t* p, I32& out) {
    int32_t word;
    std::memcpy(&word, p, sizeof word);
    const __m128i zero = _mm_setzero_si128();
    out = reinterpret_cast<I32>(_mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(word), zero), zero));
  }
  static void store_pixels(uint8_t* p, const I32& v) {
    const __m128i halves = _mm_packs_epi32(reinterpret_cast<__m128i>(v), reinterpret_cast<__m128i>(v));
    const int32_t word = _mm_cvtsi128_si32(_mm_packus_epi16(halves, halves));
    std::memcpy(p, &word, sizeof word);
  }
  static uint32_t sign_mask(const I32& v) {
    return static_cast<uint32_t>(_mm_movemask_ps(reinterpret_cast<__m128>(v)));
  }
};
#endif

#if defined(__AVX2__)
// Eight lanes: one widening load; the same two packs as SSE2's.
template <>
struct Lanes<8, Avx2> {
  static constexpr int kCount = 8;
  using I32 = LaneVectors<8>::I32;
  using U32 = LaneVectors<8>::U32;

  static void load_pixels(const uint8_t* p, I32& out) {
    int64_t word;
    std::memcpy(&word, p, sizeof word);
    out = reinterpret_cast<I32>(_mm256_cvtepu8_epi32(_mm_cvtsi64_si128(word)));
  }
  static void store_pixels(uint8_t* p, const I32& v) {
    const __m256i w = reinterpret_cast<__m256i>(v);
    const __m128i halves = _mm_packs_epi32(_mm256_castsi256_si128(w), _mm256_extracti128_si256(w, 1));
    const int64_t word = _mm_cvtsi128_si64(_mm_packus_epi16(halves, halves));
    std::memcpy(p, &word, sizeof word);
  }
  static uint32_t sign_mask(const I32& v) {
    return static_cast<uint32_t>(_mm256_movemask_ps(reinterpret_cast<__m256>(v)));
  }
};
#endif

// N pixels from p on: color where draw is set, what they held elsewhere.
template <class L>
[[gnu::always_inline]] inline void blend_pixels(uint8_t* p, const typename L::I32& draw,
                                                const typename L::I32& color) {
  typename L::I32 old;
  L::load_pixels(p, old);
  L::store_pixels(p, draw ? color : old);
}

}  // namespace
}  // namespace mode13::kernels
