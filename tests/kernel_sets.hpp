#pragma once
// The kernel sets this build and processor run (src/core/kernels/choice.hpp), for the tests
// that hold them equal; each test leaves the widest chosen, as it found it.
#include <vector>

#include "kernels/choice.hpp"

namespace mode13::test {

inline std::vector<kernels::KernelSet> available_kernel_sets() {
  std::vector<kernels::KernelSet> sets;
  for (const auto set : {kernels::KernelSet::Portable, kernels::KernelSet::Sse2, kernels::KernelSet::Avx2,
                         kernels::KernelSet::Avx512})
    if (kernels::available(set)) sets.push_back(set);
  return sets;
}

// Chooses a set for its lifetime, then the widest again.
struct WithKernelSet {
  explicit WithKernelSet(kernels::KernelSet set) { kernels::choose(set); }
  ~WithKernelSet() { kernels::choose(kernels::widest()); }
  WithKernelSet(const WithKernelSet&) = delete;
  WithKernelSet& operator=(const WithKernelSet&) = delete;
};

}  // namespace mode13::test
