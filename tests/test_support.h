#pragma once
// Helpers shared by the tests: the repository and shared-data locations, temporary
// directories, and running the asmv command line with its cache in a temporary directory.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <utility>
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

/// The bytes of the file at `path` ("" when it cannot be read).
std::string ReadFile(const std::string& path);

struct CommandResult {
  int exit_code = -1;
  std::string out;  ///< standard output
  std::string err;  ///< standard error
};

/// Changes to the environment of one run of the command line, on top of the test's own.
struct CommandEnvironment {
  std::vector<std::pair<std::string, std::string>> set;  ///< (name, value) pairs
  std::vector<std::string> unset;                        ///< names removed
};

/// The decomposition cache directory the command line gets in this test process: a
/// temporary directory (see MakeTempDir), the same for every call.
std::string CommandCacheDir();

/// Runs the built `asmv` binary with `args` (each passed as one argument) and `environment`.
/// Unless `environment` sets or unsets ASMV_CACHE_DIR, it is set to CommandCacheDir(), so
/// the command never caches outside temporary directories.
CommandResult RunAsmv(const std::vector<std::string>& args,
                      const CommandEnvironment& environment = {});

/// Runs `program` (a path, or a name looked up on PATH) with `args` and `environment`.
CommandResult RunProgram(const std::string& program, const std::vector<std::string>& args,
                         const CommandEnvironment& environment = {});

/// The path of the built `asmv` binary.
std::string AsmvBinary();

/// Starts the built `asmv` binary with `args` and `environment` in the background, with the
/// cache of RunAsmv (unless `environment` sets or unsets ASMV_CACHE_DIR) and standard output
/// and error discarded, and returns its process id (for waitpid).
int StartAsmv(const std::vector<std::string>& args, const CommandEnvironment& environment = {});

/// True when missing shared data must fail (CI sets ASMV_REQUIRE_SHARED_DATA=1).
bool SharedDataRequired();

/// How many times the ECMAScript regular expression `pattern` matches in `text`.
int CountMatches(const std::string& text, const std::string& pattern);

/// The path of program `name` on PATH, or "" when it is not there.
std::string FindProgram(const std::string& name);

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

/// Skips the test (visibly) when `program` is not on PATH; fails it instead under
/// ASMV_REQUIRE_SHARED_DATA (CI, where tools/test.sh installs what tests need). Sets the
/// std::string `path_var` to the program's path.
#define ASMV_REQUIRE_PROGRAM(path_var, program)                                          \
  const std::string path_var = ::asmv::testing::FindProgram(program);                    \
  do {                                                                                   \
    if (path_var.empty()) {                                                              \
      if (::asmv::testing::SharedDataRequired()) {                                       \
        FAIL() << program << " is not on PATH and ASMV_REQUIRE_SHARED_DATA is set";      \
      }                                                                                  \
      GTEST_SKIP() << program << " not found on PATH (bash tools/test.sh installs it): " \
                   << "skipping";                                                        \
    }                                                                                    \
  } while (false)
