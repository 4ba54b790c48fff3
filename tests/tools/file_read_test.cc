// Whole-file reads: every byte back, and nothing for what is not a readable file.

#include "tools/base/file_read.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/test_support.h"

namespace asmv {
namespace {

TEST(FileReadTest, GivesEveryByteBack) {
  const std::string dir = testing::MakeTempDir();
  const std::string bytes("a\0b\r\n\xff", 6);  // a NUL, a CR LF and a byte past ASCII
  testing::WriteFile(dir + "/bytes", bytes);
  EXPECT_EQ(ReadFileBytes(dir + "/bytes"), bytes);
  testing::WriteFile(dir + "/empty", "");
  EXPECT_EQ(ReadFileBytes(dir + "/empty"), "");
}

TEST(FileReadTest, NothingForAMissingFileOrADirectory) {
  const std::string dir = testing::MakeTempDir();
  EXPECT_FALSE(ReadFileBytes(dir + "/missing").has_value());
  EXPECT_FALSE(ReadFileBytes(dir).has_value());
}

}  // namespace
}  // namespace asmv
