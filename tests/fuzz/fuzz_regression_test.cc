// Replays every regression input of tests/data/fuzz/<target>/ (inputs that once crashed,
// hung or leaked in a fuzzing run, tools/fuzz.sh) through the target's entry point: each
// must parse or be refused with asmv::Error, nothing else.

#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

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

// The files of `dir` (under the repository) whose names start with `prefix` and end with
// `suffix`, in every shipped scene when `dir` starts with "scenes/*".
std::vector<fs::path> Shipped(const std::string& dir, const std::string& prefix,
                              const std::string& suffix) {
  std::vector<fs::path> folders;
  const fs::path root = testing::SourceDir();
  if (dir.starts_with("scenes/*")) {
    for (const auto& scene : fs::directory_iterator(root / "scenes")) {
      if (scene.is_directory()) folders.push_back(scene.path() / dir.substr(8 + (dir.size() > 8)));
    }
  } else {
    folders.push_back(root / dir);
  }
  std::vector<fs::path> files;
  for (const fs::path& folder : folders) {
    for (const auto& file : fs::directory_iterator(folder)) {
      const std::string name = file.path().filename().string();
      if (name.starts_with(prefix) && name.ends_with(suffix)) files.push_back(file.path());
    }
  }
  return files;
}

// The shipped files (the seeds of the fuzzing corpora) all parse through the same entry
// points, so that a sanitizer build walks the readers' paths for good input too.
TEST(FuzzEntriesTest, ShippedFilesParse) {
  const std::vector<std::tuple<const char*, std::string, std::string, std::string>> seeds = {
      {"scene", "scenes/*", "scene", ".yaml"},
      {"keyframes", "scenes/*", "keyframes", ".yaml"},
      {"trace_yaml", "scenes/*", "trace", ".yaml"},
      {"trace_csv", "scenes/*", "trace_", ".csv"},
      {"precedence", "tests/data/precedence", "", ".yaml"},
      {"urdf", "robots/ur5e", "", ".urdf"},
      {"stl_binary", "scenes/*/meshes", "", ".stl"},
      {"stl_ascii", "tests/fuzz/seeds/stl_ascii", "", ".stl"},
      {"obj", "tests/fuzz/seeds/obj", "", ".obj"},
      {"candidates", "tests/fuzz/seeds/candidates", "", ".txt"},
  };
  for (const auto& [target, dir, prefix, suffix] : seeds) {
    const FuzzEntry* entry = FindFuzzEntry(target);
    ASSERT_NE(entry, nullptr) << target;
    const std::vector<fs::path> files = Shipped(dir, prefix, suffix);
    EXPECT_FALSE(files.empty()) << target;
    for (const fs::path& file : files) {
      SCOPED_TRACE(file.string());
      try {
        entry->run(testing::ReadFile(file.string()));
      } catch (const std::exception& e) {
        ADD_FAILURE() << target << ": " << e.what();
      }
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
