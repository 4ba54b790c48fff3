// mpirun -n N asmv validate: the same result files as one process with --jobs 1, whatever
// the number of ranks, and a job that loses a rank resumes to the same files.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace asmv {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

// Every result file but run.json, which holds timings.
const char* const kComparedFiles[] = {"sequences.jsonl", "summary.json", "lattice.jsonl"};

#ifdef ASMV_MPIEXEC
constexpr bool kBuiltWithMpi = true;
const char* const kMpiexec = ASMV_MPIEXEC;
#else
constexpr bool kBuiltWithMpi = false;
const char* const kMpiexec = "";
#endif

// Skips (visibly) when asmv was built without MPI; fails instead where MPI is required (CI).
#define ASMV_REQUIRE_MPI()                                                                     \
  do {                                                                                         \
    if (!kBuiltWithMpi) {                                                                      \
      if (::asmv::testing::SharedDataRequired()) {                                             \
        FAIL() << "asmv was built without MPI (ASMV_WITH_MPI) and ASMV_REQUIRE_SHARED_DATA "   \
                  "is set";                                                                    \
      }                                                                                        \
      GTEST_SKIP() << "asmv built without MPI (install libopenmpi-dev openmpi-bin): skipping"; \
    }                                                                                          \
  } while (false)

// Open MPI refuses to start as root unless told; oversubscribing lets 3 ranks share 2 cores.
// The ranks share RunAsmv's decomposition cache.
testing::CommandEnvironment MpiEnvironment(
    std::vector<std::pair<std::string, std::string>> extra = {}) {
  testing::CommandEnvironment environment;
  environment.set = {{"OMPI_ALLOW_RUN_AS_ROOT", "1"},
                     {"OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1"},
                     {"ASMV_CACHE_DIR", testing::CommandCacheDir()}};
  for (auto& entry : extra) environment.set.push_back(std::move(entry));
  return environment;
}

testing::CommandResult RunRanks(int ranks, const std::vector<std::string>& args,
                                const testing::CommandEnvironment& environment = MpiEnvironment()) {
  std::vector<std::string> argv = {"-n", std::to_string(ranks), "--oversubscribe",
                                   testing::AsmvBinary()};
  argv.insert(argv.end(), args.begin(), args.end());
  return testing::RunProgram(kMpiexec, argv, environment);
}

int Lines(const std::string& path) {
  const std::string text = testing::ReadFile(path);
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

void ExpectSameResults(const std::string& expected_dir, const std::string& dir) {
  for (const char* file : kComparedFiles) {
    const std::string expected = testing::ReadFile(expected_dir + "/" + file);
    // sequences.jsonl is empty only past the list limit (the summary says so); the file is
    // there all the same.
    ASSERT_TRUE(fs::exists(expected_dir + "/" + file)) << expected_dir << "/" << file;
    const bool not_listed =
        testing::ReadFile(expected_dir + "/summary.json").find("\"not_listed\"") !=
        std::string::npos;
    ASSERT_TRUE((std::string(file) == "sequences.jsonl" && not_listed) || !expected.empty())
        << file;
    EXPECT_EQ(expected, testing::ReadFile(dir + "/" + file)) << dir << "/" << file;
  }
}

class MpiValidateTest : public ::testing::TestWithParam<std::string> {};

// The die-set (12 settles) and the bridge: 2 and 3 ranks make the bytes of one process, and
// only rank 0 writes (one set of files, no journal left) and prints (one report).
TEST_P(MpiValidateTest, RanksMakeTheFilesOfOneProcess) {
  ASMV_REQUIRE_MPI();
  const std::string scene = testing::SourceDir() + "/scenes/" + GetParam();
  const std::string dir = testing::MakeTempDir();
  const auto one = testing::RunAsmv({"validate", scene, "--jobs", "1", "--out", dir + "/one"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  for (int ranks : {2, 3}) {
    const std::string out = dir + "/ranks" + std::to_string(ranks);
    const auto r = RunRanks(ranks, {"validate", scene, "--out", out});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    ExpectSameResults(dir + "/one", out);
    EXPECT_FALSE(fs::exists(out + "/settled.journal.jsonl"));
    // One report: the table's header once, from rank 0 alone.
    const std::string header = "rank      verdict";
    EXPECT_EQ(r.out.find(header), r.out.rfind(header)) << r.out;
    EXPECT_THAT(r.out, HasSubstr("feasible sequences"));
    const nlohmann::json run = nlohmann::json::parse(testing::ReadFile(out + "/run.json"));
    const nlohmann::json& by_rank = run["distribution"]["settled_by_rank"];
    ASSERT_EQ(by_rank.size(), static_cast<size_t>(ranks));
    size_t settled = 0;
    for (const auto& count : by_rank) settled += count.get<size_t>();
    const nlohmann::json summary = nlohmann::json::parse(testing::ReadFile(out + "/summary.json"));
    EXPECT_EQ(settled, summary["subassemblies_settled"].get<size_t>());
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, MpiValidateTest, ::testing::Values("die-set", "bridge"));

// Five ranks, where rank 0 only hands out and gathers (ChunkOptions::root_settles_up_to is
// 4): the four others settle every subassembly and judge every placement into the ones they
// settle, rank 0 judges none itself, and the files are the bytes of one process with
// --jobs 1; also past a list limit (3 of the die-set's 10 sequences), and for candidates.
TEST(MpiValidateTest, FiveRanksSpreadSettlesAndPlacements) {
  ASMV_REQUIRE_MPI();
  const std::string scene = testing::SourceDir() + "/scenes/die-set";
  const std::string dir = testing::MakeTempDir();
  testing::WriteFile(dir + "/candidates.txt",
                     "die_holder guidepost_b guidepost_a punch_holder punch metal_strip\n"
                     "metal_strip punch die_holder guidepost_a punch_holder guidepost_b\n");
  const std::vector<std::vector<std::string>> selections = {
      {}, {"--list-limit", "3"}, {"--sequences", dir + "/candidates.txt"}};
  for (size_t k = 0; k < selections.size(); ++k) {
    const std::string one = dir + "/one" + std::to_string(k);
    const std::string out = dir + "/ranks" + std::to_string(k);
    std::vector<std::string> args = {"validate", scene};
    args.insert(args.end(), selections[k].begin(), selections[k].end());
    std::vector<std::string> alone = args;
    alone.insert(alone.end(), {"--jobs", "1", "--out", one});
    const auto r1 = testing::RunAsmv(alone);
    ASSERT_EQ(r1.exit_code, 0) << r1.err;
    args.insert(args.end(), {"--out", out});
    const auto r5 = RunRanks(5, args);
    ASSERT_EQ(r5.exit_code, 0) << r5.err;
    ExpectSameResults(one, out);
    const nlohmann::json run = nlohmann::json::parse(testing::ReadFile(out + "/run.json"));
    const nlohmann::json& distribution = run["distribution"];
    ASSERT_EQ(distribution["settled_by_rank"].size(), 5u);
    EXPECT_EQ(distribution["settled_by_rank"][0], 0);
    EXPECT_EQ(distribution["judged_by_rank"][0], 0);
    EXPECT_EQ(run["settled_this_run"], 0);
    EXPECT_EQ(run["placements_judged"], 0) << "rank 0 judged placements itself";
    size_t judged = 0;
    for (const auto& count : distribution["judged_by_rank"]) judged += count.get<size_t>();
    // Over the lattice every placement is judged once; along candidates the ranks judge every
    // step, one process only up to each candidate's first failure.
    const nlohmann::json alone_run = nlohmann::json::parse(testing::ReadFile(one + "/run.json"));
    if (selections[k].empty() || selections[k][0] != "--sequences") {
      EXPECT_EQ(judged, alone_run["placements_judged"].get<size_t>());
    } else {
      EXPECT_GE(judged, alone_run["placements_judged"].get<size_t>());
    }
  }
}

// Rank 1 is killed (SIGKILL) on receiving its second chunk, holding chunks it has not
// settled; mpirun ends the job. Nothing looks finished, rank 0's journal keeps every settle
// it adopted, and --resume (on 2 ranks) makes the files of a run never interrupted,
// recomputing none of the journalled settles.
TEST(MpiValidateKillTest, LostRankResumesToTheSameFiles) {
  ASMV_REQUIRE_MPI();
  const std::string scene = testing::SourceDir() + "/scenes/die-set";
  const std::string dir = testing::MakeTempDir();
  ASSERT_EQ(testing::RunAsmv({"validate", scene, "--out", dir + "/whole"}).exit_code, 0);
  const std::string cut = dir + "/cut";
  const auto killed = RunRanks(3, {"validate", scene, "--out", cut},
                               MpiEnvironment({{"ASMV_MPI_TEST_KILL", "1:1"}}));
  ASSERT_NE(killed.exit_code, 0) << "the job should have lost rank 1";
  EXPECT_FALSE(fs::exists(cut + "/summary.json"));
  const int journalled = Lines(cut + "/settled.journal.jsonl");
  const auto resumed = RunRanks(2, {"validate", scene, "--out", cut, "--resume"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  ExpectSameResults(dir + "/whole", cut);
  const nlohmann::json run = nlohmann::json::parse(testing::ReadFile(cut + "/run.json"));
  const nlohmann::json whole =
      nlohmann::json::parse(testing::ReadFile(dir + "/whole/summary.json"));
  EXPECT_EQ(run["resumed_subassemblies"].get<int>(), journalled);
  size_t settled = 0;
  for (const auto& count : run["distribution"]["settled_by_rank"]) settled += count.get<size_t>();
  EXPECT_EQ(settled + journalled, whole["subassemblies_settled"].get<size_t>());
}

// A bad scene is reported once, by rank 0, and every rank stops.
TEST(MpiValidateErrorTest, BadInputIsReportedOnce) {
  ASMV_REQUIRE_MPI();
  const auto r =
      RunRanks(2, {"validate", testing::SourceDir() + "/scenes/bridge", "--range", "10:13"});
  EXPECT_NE(r.exit_code, 0);
  const std::string message = "goes past the 12 feasible sequences";
  EXPECT_THAT(r.err, HasSubstr(message));
  EXPECT_EQ(r.err.find(message), r.err.rfind(message)) << r.err;
}

}  // namespace
}  // namespace asmv
