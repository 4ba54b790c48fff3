// Files written whole or not at all, alone and in sets: a set that fails on any file leaves
// what was there before, and no temporary.

#include "tools/base/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/test_support.h"

namespace asmv {
namespace {

namespace fs = std::filesystem;

int FilesIn(const std::string& dir) {
  return static_cast<int>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

TEST(AtomicFileTest, SetReplacesEveryFile) {
  const std::string dir = testing::MakeTempDir();
  testing::WriteFile(dir + "/a.csv", "old a");
  WriteFilesAtomically({{dir + "/a.csv", "new a"}, {dir + "/b.csv", "new b"}, {dir + "/t.yaml", "t"}});
  EXPECT_EQ(testing::ReadFile(dir + "/a.csv"), "new a");
  EXPECT_EQ(testing::ReadFile(dir + "/b.csv"), "new b");
  EXPECT_EQ(testing::ReadFile(dir + "/t.yaml"), "t");
  EXPECT_EQ(FilesIn(dir), 3);  // nothing kept aside, no temporary
}

TEST(AtomicFileTest, SetFailingOnALaterFileLeavesTheOldSet) {
  // The second file cannot be written (its folder is missing: as good as a full disk): the
  // first, already written to its temporary, must not replace the old one.
  const std::string dir = testing::MakeTempDir();
  testing::WriteFile(dir + "/a.csv", "old a");
  testing::WriteFile(dir + "/t.yaml", "old t");
  testing::ExpectError(
      [&] {
        WriteFilesAtomically(
            {{dir + "/a.csv", "new a"}, {dir + "/missing/b.csv", "new b"}, {dir + "/t.yaml", "new t"}});
      },
      {"missing/b.csv", "cannot write file"});
  EXPECT_EQ(testing::ReadFile(dir + "/a.csv"), "old a");
  EXPECT_EQ(testing::ReadFile(dir + "/t.yaml"), "old t");
  EXPECT_EQ(FilesIn(dir), 2);
}

TEST(AtomicFileTest, SingleFileFailureLeavesNoTemporary) {
  const std::string dir = testing::MakeTempDir();
  fs::create_directories(dir + "/taken/inside");  // a non-empty folder where the file should go
  testing::ExpectError([&] { WriteFileAtomically(dir + "/taken", "x"); }, {"taken", "cannot write file"});
  EXPECT_EQ(FilesIn(dir), 1);
}

}  // namespace
}  // namespace asmv
