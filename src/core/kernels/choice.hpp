#pragma once
// src/core/kernels/choice.hpp — internal (not installed): which kernel set runs, for the tests
// that hold the sets equal, the bench, and `mode13 render --lanes` (tools/cross). A program
// never needs it: the widest set the processor runs is chosen at start (kernels.hpp).
//
// Forcing a set switches every stage together (the fill, the vertex stage, the shades). Call
// it between frames, not while another thread draws.
namespace mode13::kernels {

enum class KernelSet {
  Portable,  // four lanes in vector extensions alone
  Sse2,      // four lanes through SSE2 (x86-64, the browser)
  Avx2,      // eight lanes (x86-64 with AVX2)
  Avx512,    // the AVX2 set with the vertex stage and a point light's shades in AVX-512
};

// Whether this build holds the set and this processor runs it.
bool available(KernelSet set);
// The widest available set: what runs unless forced.
KernelSet widest();
// The set running now.
KernelSet chosen();
// Runs `set` from now on, every stage (false, and nothing changes, when not available).
bool choose(KernelSet set);
// "portable", "sse2", "avx2", "avx512".
const char* name(KernelSet set);
// The fill's lanes in `set` (4 or 8).
int lanes(KernelSet set);
// The widest available set whose fill has `lanes` lanes (4 or 8), Portable when none has.
KernelSet widest_with_lanes(int lanes);

}  // namespace mode13::kernels
