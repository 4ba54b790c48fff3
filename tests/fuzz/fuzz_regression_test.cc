// Replays every regression input of tests/data/fuzz/<target>/ (inputs that once crashed,
// hung or leaked in a fuzzing run, tools/fuzz.sh) through the target's entry point: each
// must parse or be refused with asmv::Error, nothing else.

#include <filesystem>
#include <string>

#include "tests/fuzz/fuzz_entries.h"
#include "tests/test_support.h"

namespace asmv::fuzz {
namespace {
namespace fs = std::filesystem;

fs::path RegressionDir() { return fs::path(testing::SourceDir()) / "tests" / "data" / "fuzz"; }

class FuzzRegressionTest : public ::testing::TestWithParam<FuzzEntry> {};

TEST_P(FuzzRegressionTest, EveryInputParsesOrIsRefused) {
  const FuzzEntry& entry = GetParam();
  const fs::path dir = RegressionDir() / entry.name;
  if (!fs::is_directory(dir)) GTEST_SKIP() << "no regression inputs for " << entry.name;
  for (const auto& file : fs::directory_iterator(dir)) {
    if (!file.is_regular_file() || file.path().filename() == "README.md") continue;
    SCOPED_TRACE(file.path().string());
    const std::string bytes = testing::ReadFile(file.path().string());
    try {
      entry.run(bytes);
    } catch (const Error&) {
      // A refusal with a message is a normal answer.
    } catch (const std::exception& e) {
      ADD_FAILURE() << "unexpected exception: " << e.what();
    }
  }
}

// Every folder under tests/data/fuzz is a target's, so no regression input is left unread.
TEST(FuzzRegressionFolders, EachNamesATarget) {
  for (const auto& dir : fs::directory_iterator(RegressionDir())) {
    if (!dir.is_directory()) continue;
    EXPECT_NE(FindFuzzEntry(dir.path().filename().string()), nullptr) << dir.path();
  }
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzRegressionTest, ::testing::ValuesIn(FuzzEntries()),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace asmv::fuzz
