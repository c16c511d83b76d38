// libFuzzer entry point for fuzz::ramp_spec (targets.hpp). Built by MODE13_FUZZ=ON with clang;
// run by tools/fuzz.
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mode13::fuzz::ramp_spec(data, size);
  return 0;
}
