// kill -9 at any moment of a writer leaves no half-written file that looks complete: every
// writer of the command line (scene init, trace synth, the convex decomposition cache) is
// killed at seeded pseudo-random moments, and each file it may write is then either the
// one that was there before, absent, or the new one whole. A writer's temporaries (names
// with ".tmp-" or ".old-") may be left behind; nothing reads them. Validation outputs are
// covered by validate_command_test (KilledRunResumesToTheSameFiles).

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "sim/trace.h"
#include "tests/test_support.h"

namespace asmv {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using testing::RunAsmv;
using Files = std::map<std::string, std::string>;  // file name -> bytes

// Kills per writer, and the seed of the moments they fall on (any seed must pass).
constexpr int kKillsPerWriter = 8;
constexpr std::uint32_t kKillSeed = 13;
// Kill moments are spread from the start to this multiple of an uninterrupted run's
// duration, so that some fall after the run has ended as well.
constexpr double kKillWindowFactor = 1.2;

std::string DieSet() { return testing::SourceDir() + "/scenes/die-set"; }

// The regular files directly in `dir`, by name.
Files ReadFiles(const std::string& dir) {
  Files files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file()) {
      files[entry.path().filename().string()] = testing::ReadFile(entry.path().string());
    }
  }
  return files;
}

// Replaces the contents of `dir` by `files`.
void ResetTo(const std::string& dir, const Files& files) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& [name, bytes] : files) testing::WriteFile(dir + "/" + name, bytes);
}

bool IsTemporary(const std::string& name) {
  return name.find(".tmp-") != std::string::npos || name.find(".old-") != std::string::npos;
}

// How long an uninterrupted run of `args` takes, in microseconds (only to spread the kill
// moments over; nothing is asserted about it).
double RunMicroseconds(const std::vector<std::string>& args,
                       const testing::CommandEnvironment& environment = {}) {
  const auto start = std::chrono::steady_clock::now();
  const auto run = RunAsmv(args, environment);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
      .count();
}

// The moments to kill at, microseconds after the start: kKillsPerWriter of them, spread
// uniformly over the window of a run lasting `run_us`.
std::vector<long> KillMoments(double run_us, std::uint32_t salt) {
  std::mt19937 generator(kKillSeed + salt);
  std::uniform_real_distribution<double> moment(0, kKillWindowFactor * run_us);
  std::vector<long> moments;
  for (int k = 0; k < kKillsPerWriter; ++k) moments.push_back(static_cast<long>(moment(generator)));
  return moments;
}

// Starts `args`, sends SIGKILL `moment_us` after the start unless it has ended, and reaps it.
void KillAt(const std::vector<std::string>& args, long moment_us,
            const testing::CommandEnvironment& environment = {}) {
  const int pid = testing::StartAsmv(args, environment);
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::microseconds(moment_us));
  kill(pid, SIGKILL);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
}

// Every file in `after` is a temporary, or its bytes are those of `before` or of `whole`.
void ExpectOldOrNewOrAbsent(const Files& after, const Files& before, const Files& whole) {
  for (const auto& [name, bytes] : after) {
    if (IsTemporary(name)) continue;
    const bool old = before.count(name) && before.at(name) == bytes;
    const bool fresh = whole.count(name) && whole.at(name) == bytes;
    EXPECT_TRUE(old || fresh) << name << " (" << bytes.size()
                              << " bytes) is neither the earlier file nor the new one whole";
  }
}

TEST(KillWritersTest, SceneInit) {
  const std::string dir = testing::MakeTempDir();
  const std::string out = dir + "/out";
  fs::create_directories(out);
  const std::vector<std::string> args = {"scene", "init", DieSet() + "/meshes", "-o",
                                         out + "/scene.yaml", "--units", "mm"};
  // Before: a scene of the same meshes at another density; after: the default one.
  std::vector<std::string> before_args = args;
  before_args.insert(before_args.end(), {"--density", "1000"});
  ASSERT_EQ(RunAsmv(before_args).exit_code, 0);
  const Files before = ReadFiles(out);
  const double run_us = RunMicroseconds(args);
  const Files whole = ReadFiles(out);
  ASSERT_NE(whole.at("scene.yaml"), before.at("scene.yaml"));
  for (const long moment : KillMoments(run_us, 1)) {
    SCOPED_TRACE("killed at " + std::to_string(moment) + " us");
    ResetTo(out, before);
    KillAt(args, moment);
    ExpectOldOrNewOrAbsent(ReadFiles(out), before, whole);
  }
}

TEST(KillWritersTest, TraceSynth) {
  const std::string dir = testing::MakeTempDir();
  const std::string out = dir + "/out";
  fs::create_directories(out);
  // A dense trace (2 kHz: megabytes of CSV), so that the writes take a good part of the run.
  const std::vector<std::string> args = {"trace", "synth", DieSet() + "/keyframes.yaml", "-o",
                                         out + "/trace.yaml", "--rate", "2000", "--seed", "2"};
  std::vector<std::string> before_args = args;
  before_args.back() = "1";
  ASSERT_EQ(RunAsmv(before_args).exit_code, 0);
  const Files before = ReadFiles(out);
  const double run_us = RunMicroseconds(args);
  const Files whole = ReadFiles(out);
  ASSERT_EQ(whole.size(), 7u);  // the YAML and one CSV per die-set part
  int loaded = 0;
  for (const long moment : KillMoments(run_us, 2)) {
    SCOPED_TRACE("killed at " + std::to_string(moment) + " us");
    ResetTo(out, before);
    KillAt(args, moment);
    const Files after = ReadFiles(out);
    ExpectOldOrNewOrAbsent(after, before, whole);
    if (!after.count("trace.yaml")) continue;
    // The set: a trace that loads is one run's whole, YAML and CSVs alike; a mixed set is
    // refused by the CSV records.
    try {
      const sim::Trace trace = sim::LoadTrace(out + "/trace.yaml");
      const Files& run = after.at("trace.yaml") == before.at("trace.yaml") ? before : whole;
      for (const sim::TraceTask& task : trace.tasks) {
        EXPECT_EQ(after.at(task.samples_file), run.at(task.samples_file)) << task.samples_file;
      }
      ++loaded;
    } catch (const Error& e) {
      EXPECT_THAT(e.what(), HasSubstr("it is not the CSV this trace was written with"));
    }
  }
  EXPECT_GT(loaded, 0);  // kills before the first rename leave the earlier trace, whole
}

// A scene of three die-set meshes, each decomposed (scene init's default), at `path`.
void MakeDecomposedScene(const std::string& path) {
  fs::create_directories(fs::path(path).parent_path());
  std::vector<std::string> args = {"scene", "init"};
  for (const char* mesh : {"guidepost_a", "punch", "metal_strip"}) {
    args.push_back(DieSet() + "/meshes/" + mesh + ".stl");
  }
  args.insert(args.end(), {"-o", path, "--units", "mm"});
  const auto run = RunAsmv(args);
  ASSERT_EQ(run.exit_code, 0) << run.err;
}

TEST(KillWritersTest, DecompositionCache) {
  // A scene whose parts are decomposed, checked with a fresh cache each time: the cache files it leaves are whole or absent, and the next
  // run with that cache answers as an uninterrupted one does.
  const std::string dir = testing::MakeTempDir();
  const std::string scene = dir + "/scene/scene.yaml";
  MakeDecomposedScene(scene);
  const std::vector<std::string> args = {"scene", "check", scene};
  const auto with_cache = [](const std::string& cache) {
    return testing::CommandEnvironment{{{"ASMV_CACHE_DIR", cache}}, {}};
  };
  const std::string reference = dir + "/reference";
  const double run_us = RunMicroseconds(args, with_cache(reference));
  const Files whole = ReadFiles(reference);
  ASSERT_FALSE(whole.empty());
  const std::string answer = RunAsmv(args, with_cache(reference)).out;
  int k = 0;
  for (const long moment : KillMoments(run_us, 3)) {
    SCOPED_TRACE("killed at " + std::to_string(moment) + " us");
    const std::string cache = dir + "/cache" + std::to_string(k++);
    KillAt(args, moment, with_cache(cache));
    if (!fs::exists(cache)) continue;
    ExpectOldOrNewOrAbsent(ReadFiles(cache), {}, whole);
    const auto next = RunAsmv(args, with_cache(cache));
    EXPECT_EQ(next.exit_code, 0) << next.err;
    EXPECT_EQ(next.out, answer);
  }
}

TEST(KillWritersTest, TruncatedCacheEntryIsRecomputed) {
  // What a write cut short without the rename would leave, were the file written in place:
  // half of each entry. Each is ignored with a line on stderr and written again whole.
  const std::string dir = testing::MakeTempDir();
  const std::string scene = dir + "/scene/scene.yaml";
  MakeDecomposedScene(scene);
  const testing::CommandEnvironment environment{{{"ASMV_CACHE_DIR", dir + "/cache"}}, {}};
  const auto first = RunAsmv({"scene", "check", scene}, environment);
  ASSERT_EQ(first.exit_code, 0) << first.err;
  const Files whole = ReadFiles(dir + "/cache");
  for (const auto& [name, bytes] : whole) {
    testing::WriteFile(dir + "/cache/" + name, bytes.substr(0, bytes.size() / 2));
  }
  const auto again = RunAsmv({"scene", "check", scene}, environment);
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, first.out);
  EXPECT_THAT(again.err, HasSubstr("ignoring an invalid convex decomposition cache file"));
  EXPECT_EQ(ReadFiles(dir + "/cache"), whole);
}

}  // namespace
}  // namespace asmv
