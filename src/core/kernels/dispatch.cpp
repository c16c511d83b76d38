// The kernel table's choice, once at start (DOOM's colfunc = R_DrawColumn): the widest set
// compiled into this build that the processor runs, found by libgcc's CPU detection (which
// also checks that the system saves the AVX registers). Until then, and in a program that
// reads kernels() from a static initialiser of its own, the portable set runs: every set
// draws the same frames.
#include <atomic>

#include "kernels/choice.hpp"
#include "kernels/kernels.hpp"

namespace mode13::kernels {

#if defined(__SSE2__)
extern const Kernels kSse2Kernels;
#endif
#if defined(MODE13_KERNELS_AVX)
extern const Kernels kAvx2Kernels;
void transform_eight_at_once(const VertexJob& job);
void shade_points_eight_at_once(const PointShadeJob& job);
#endif

namespace {

bool processor_has(KernelSet set) {
#if defined(MODE13_KERNELS_AVX)
  if (set == KernelSet::Avx2 || set == KernelSet::Avx512) {
    __builtin_cpu_init();
    if (!__builtin_cpu_supports("avx2")) return false;
    return set == KernelSet::Avx2 ||
           (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
            __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512cd") &&
            __builtin_cpu_supports("avx512bw"));
  }
#endif
  return set == KernelSet::Portable || (set == KernelSet::Sse2 && kSse2 != nullptr);
}

#if defined(MODE13_KERNELS_AVX)
const Kernels kAvx512Table = [] {
  Kernels k = kAvx2Kernels;  // (constant-initialised: ready before any dynamic initialiser)
  k.name = "avx512";
  k.transform = transform_eight_at_once;
  k.shade_points = shade_points_eight_at_once;
  return k;
}();
#endif

const Kernels* table(KernelSet set) {
  switch (set) {
    case KernelSet::Portable: return &kPortable;
    case KernelSet::Sse2: return kSse2;
    case KernelSet::Avx2: return kAvx2;
    case KernelSet::Avx512: return kAvx512;
  }
  return nullptr;
}

KernelSet widest_available() {
  for (const KernelSet set : {KernelSet::Avx512, KernelSet::Avx2, KernelSet::Sse2})
    if (processor_has(set)) return set;
  return KernelSet::Portable;
}

}  // namespace

#if defined(__SSE2__)
const Kernels* const kSse2 = &kSse2Kernels;
#else
const Kernels* const kSse2 = nullptr;
#endif
#if defined(MODE13_KERNELS_AVX)
const Kernels* const kAvx2 = &kAvx2Kernels;
const Kernels* const kAvx512 = &kAvx512Table;
#else
const Kernels* const kAvx2 = nullptr;
const Kernels* const kAvx512 = nullptr;
#endif

constinit std::atomic<const Kernels*> g_chosen{&kPortable};

namespace {
// The start-up choice (a dynamic initialiser of this file, after kAvx512Table's).
const KernelSet kWidest = [] {
  const KernelSet set = widest_available();
  g_chosen.store(table(set), std::memory_order_relaxed);
  return set;
}();
}  // namespace

bool available(KernelSet set) { return table(set) != nullptr && processor_has(set); }
KernelSet widest() { return kWidest; }

KernelSet chosen() {
  const Kernels* now = g_chosen.load(std::memory_order_relaxed);
  for (const KernelSet set : {KernelSet::Portable, KernelSet::Sse2, KernelSet::Avx2, KernelSet::Avx512})
    if (table(set) == now) return set;
  return KernelSet::Portable;
}

bool choose(KernelSet set) {
  if (!available(set)) return false;
  g_chosen.store(table(set), std::memory_order_relaxed);
  return true;
}

const char* name(KernelSet set) {
  switch (set) {
    case KernelSet::Portable: return "portable";
    case KernelSet::Sse2: return "sse2";
    case KernelSet::Avx2: return "avx2";
    case KernelSet::Avx512: return "avx512";
  }
  return "?";
}

int lanes(KernelSet set) { return set == KernelSet::Avx2 || set == KernelSet::Avx512 ? 8 : 4; }

KernelSet widest_with_lanes(int wanted) {
  for (const KernelSet set : {KernelSet::Avx512, KernelSet::Avx2, KernelSet::Sse2})
    if (lanes(set) == wanted && available(set)) return set;
  return KernelSet::Portable;
}

}  // namespace mode13::kernels
