// libFuzzer entry point for fuzz::scene (targets.hpp). Built by MODE13_FUZZ=ON with clang;
// run by tools/fuzz.
#include "targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mode13::fuzz::scene(data, size);
  return 0;
}
