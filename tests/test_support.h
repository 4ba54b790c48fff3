#pragma once
// Helpers shared by the tests: the repository and shared-data locations, and running the
// asmv command line.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "tools/base/error.h"

namespace asmv::testing {

/// The repository root (where CMakeLists.txt is).
std::string SourceDir();

/// `../shared/data` next to the repository, or "" when it is absent. Tests that need it
/// use ASMV_REQUIRE_SHARED_DATA() below.
std::string SharedDataDir();

/// A fresh empty directory under the system temp dir, removed at process exit.
std::string MakeTempDir();

/// Writes `text` to `path` (creating parent directories) and returns `path`.
std::string WriteFile(const std::string& path, const std::string& text);

struct CommandResult {
  int exit_code = -1;
  std::string out;  ///< standard output
  std::string err;  ///< standard error
};

/// Runs the built `asmv` binary with `args` (each passed as one argument).
CommandResult RunAsmv(const std::vector<std::string>& args);

/// True when missing shared data must fail (CI sets ASMV_REQUIRE_SHARED_DATA=1).
bool SharedDataRequired();

/// Expects `body` to throw asmv::Error whose message contains every one of `parts`.
template <typename Body>
void ExpectError(Body body, const std::vector<std::string>& parts) {
  try {
    body();
    ADD_FAILURE() << "expected asmv::Error";
  } catch (const Error& e) {
    for (const auto& part : parts) EXPECT_THAT(e.what(), ::testing::HasSubstr(part));
  }
}

}  // namespace asmv::testing

/// Skips the test (visibly) when ../shared/data is absent; fails it instead when the
/// environment says the data is required (CI).
#define ASMV_REQUIRE_SHARED_DATA()                                                 \
  do {                                                                             \
    if (::asmv::testing::SharedDataDir().empty()) {                                \
      if (::asmv::testing::SharedDataRequired()) {                                 \
        FAIL() << "../shared/data is missing and ASMV_REQUIRE_SHARED_DATA is set"; \
      }                                                                            \
      GTEST_SKIP() << "../shared/data not found next to the repository: skipping"; \
    }                                                                              \
  } while (false)
