// The committed shipped scenes are exactly what the generator writes today.

#include "tools/scenegen/shipped_scenes.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/test_support.h"

namespace asmv::scenegen {
namespace {

namespace fs = std::filesystem;

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void ExpectSameFolder(const SceneDesign& design) {
  const fs::path generated = fs::path(testing::MakeTempDir()) / design.name;
  WriteSceneFolder(design, generated.string());
  const fs::path committed = fs::path(testing::SourceDir()) / "scenes" / design.name;
  std::vector<fs::path> files = {"scene.yaml", "keyframes.yaml"};
  for (const ScenePartDesign& part : design.parts) files.push_back(fs::path("meshes") / (part.id + ".stl"));
  for (const fs::path& file : files) {
    ASSERT_TRUE(fs::exists(committed / file)) << file;
    EXPECT_EQ(ReadBytes(generated / file), ReadBytes(committed / file))
        << (committed / file) << " is out of date: run `scenegen scenes` and commit the result";
  }
}

TEST(ShippedScenesTest, CommittedDieSetIsUpToDate) { ExpectSameFolder(MakeDieSet()); }
TEST(ShippedScenesTest, CommittedPendulumIsUpToDate) { ExpectSameFolder(MakePendulum()); }
TEST(ShippedScenesTest, CommittedBridgeIsUpToDate) { ExpectSameFolder(MakeBridge()); }

TEST(ShippedScenesTest, PartsAreInTheTaughtOrderWithMotionsEndingAtTheGoal) {
  for (const SceneDesign& design : {MakeDieSet(), MakePendulum(), MakeBridge()}) {
    for (size_t i = 0; i < design.parts.size(); ++i) {
      const ScenePartDesign& part = design.parts[i];
      EXPECT_EQ(part.paper_name, "P" + std::to_string(i + 1));
      ASSERT_GE(part.keyframes.size(), 2u);
      EXPECT_TRUE(part.keyframes.front().X_WP.isApprox(part.X_WP_start, 0));
      EXPECT_TRUE(part.keyframes.back().X_WP.isApprox(part.X_WP_assembled, 1e-15));
      for (size_t k = 1; k < part.keyframes.size(); ++k) {
        EXPECT_GT(part.keyframes[k].t_s, part.keyframes[k - 1].t_s) << part.id;
      }
    }
  }
}

}  // namespace
}  // namespace asmv::scenegen
