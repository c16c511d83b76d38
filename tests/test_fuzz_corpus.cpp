// The fuzz targets' seed corpora and crash regressions (tests/fuzz_corpus/<target>/), replayed
// through the targets' bodies (fuzz/targets.hpp) in every build, sanitized or not: an input
// that once crashed a fuzzer stays a test. The fuzzers themselves run in tools/fuzz.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "targets.hpp"

namespace {

using Body = void (*)(const uint8_t*, size_t);

int replay(const std::string& target, Body body) {
  const std::filesystem::path dir = std::filesystem::path(MODE13_SOURCE_DIR) / "tests/fuzz_corpus" / target;
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    SCOPED_TRACE(entry.path().string());
    body(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    ++count;
  }
  return count;
}

}  // namespace

TEST(FuzzCorpus, Obj) { EXPECT_GT(replay("obj", mode13::fuzz::obj), 10); }
TEST(FuzzCorpus, Mtl) { EXPECT_GT(replay("mtl", mode13::fuzz::mtl), 5); }
TEST(FuzzCorpus, Palette) { EXPECT_GT(replay("palette", mode13::fuzz::palette), 5); }
TEST(FuzzCorpus, Vec3) { EXPECT_GT(replay("vec3", mode13::fuzz::vec3), 5); }
TEST(FuzzCorpus, Scene) { EXPECT_GT(replay("scene", mode13::fuzz::scene), 5); }
TEST(FuzzCorpus, RampSpec) { EXPECT_GT(replay("ramp_spec", mode13::fuzz::ramp_spec), 5); }
