// Golden frames: each scene of tests/golden/scenes.txt, rendered by the mode13 executable,
// must equal its committed raw index frame byte for byte.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "support.hpp"
#include "mode13/frame.hpp"

using namespace mode13;
using namespace mode13::testing;

namespace {

struct Scene {
  std::string name;
  std::vector<std::string> args;
};

std::vector<Scene> golden_scenes() {
  std::ifstream in(std::string(MODE13_SOURCE_DIR) + "/tests/golden/scenes.txt");
  std::vector<Scene> scenes;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream words(line);
    Scene s;
    if (!(words >> s.name) || s.name[0] == '#') continue;
    for (std::string w; words >> w;) s.args.push_back(w);
    scenes.push_back(s);
  }
  return scenes;
}

}  // namespace

TEST(Golden, EverySceneRendersItsCommittedFrame) {
  const auto scenes = golden_scenes();
  ASSERT_GE(scenes.size(), 5u);
  TempDir dir;
  for (const Scene& s : scenes) {
    SCOPED_TRACE(s.name);
    std::vector<std::string> args = {"render"};
    args.insert(args.end(), s.args.begin(), s.args.end());
    args.insert(args.end(), {"--indices", dir / (s.name + ".raw")});
    const RunResult r = run_mode13(args);
    ASSERT_EQ(r.status, 0) << r.err;
    const std::string actual = read_file(dir / (s.name + ".raw"));
    const std::string expected =
        read_file(std::string(MODE13_SOURCE_DIR) + "/tests/golden/" + s.name + ".raw");
    ASSERT_EQ(expected.size(), size_t(kFramePixels)) << "missing or short golden file";
    ASSERT_EQ(actual.size(), size_t(kFramePixels));
    int differ = 0, covered = 0;
    for (int i = 0; i < kFramePixels; ++i) {
      differ += actual[i] != expected[i];
      covered += expected[i] != 0;
    }
    EXPECT_EQ(differ, 0) << differ << " pixels differ";
    EXPECT_GT(covered, 2000) << "a golden frame should show the object";
  }
}
