// asmv validate --shard I/N and asmv merge: shards joined make the files of one run; asmv
// batch: many scenes, a folder and a summary row each, a broken scene reported without
// stopping the others.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace asmv {
namespace {

using ::testing::HasSubstr;
using testing::RunAsmv;
namespace fs = std::filesystem;

const char* const kComparedFiles[] = {"sequences.jsonl", "summary.json", "lattice.jsonl"};

std::string Scene(const std::string& name) { return testing::SourceDir() + "/scenes/" + name; }

nlohmann::json ReadJson(const std::string& path) {
  return nlohmann::json::parse(testing::ReadFile(path));
}

// The bridge in 3 shards, merged: the bytes of one run (run.json aside). Each shard settles
// only its own share: together they settle every subassembly once.
TEST(ShardMergeTest, ThreeShardsMergedEqualOneRun) {
  const std::string dir = testing::MakeTempDir();
  const auto one = RunAsmv({"validate", Scene("bridge"), "--out", dir + "/one"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  std::vector<std::string> shards;
  size_t settled = 0;
  for (int k = 0; k < 3; ++k) {
    const std::string shard = dir + "/shard" + std::to_string(k);
    const auto r =
        RunAsmv({"validate", Scene("bridge"), "--shard", std::to_string(k) + "/3", "--out", shard});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_FALSE(fs::exists(shard + "/summary.json"));  // a shard is no finished run
    const nlohmann::json manifest = ReadJson(shard + "/shard.json");
    EXPECT_EQ(manifest["shard"], k);
    EXPECT_EQ(manifest["shards"], 3);
    settled += manifest["settled"].get<size_t>();
    shards.push_back(shard);
  }
  EXPECT_EQ(settled, ReadJson(dir + "/one/summary.json")["subassemblies_settled"].get<size_t>());
  std::vector<std::string> args = {"merge"};
  // Any order of the folders.
  args.insert(args.end(), shards.rbegin(), shards.rend());
  args.insert(args.end(), {"--out", dir + "/merged"});
  const auto merged = RunAsmv(args);
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  for (const char* file : kComparedFiles) {
    EXPECT_EQ(testing::ReadFile(dir + "/one/" + file), testing::ReadFile(dir + "/merged/" + file))
        << file;
  }
  const nlohmann::json run = ReadJson(dir + "/merged/run.json");
  EXPECT_EQ(run["merged_shards"], 3);
  EXPECT_EQ(run["settled_this_run"], 0);  // every settle came from a shard
  // The same report, but for the folder named at its end.
  EXPECT_EQ(merged.out.substr(0, merged.out.find("\nresults in")),
            one.out.substr(0, one.out.find("\nresults in")));
}

// Past the list limit (5 of the bridge's 12 sequences): two shards merged with the same
// limit give the files of one unlisted run (no rows, the exact counts of
// scenes/bridge/README.md), and a batch with it reports the scene ok and not listed.
TEST(ShardMergeTest, PastTheListLimitMergeAndBatchCountWithoutRows) {
  const std::string dir = testing::MakeTempDir();
  const auto one =
      RunAsmv({"validate", Scene("bridge"), "--list-limit", "5", "--out", dir + "/one"});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  std::vector<std::string> args = {"merge"};
  for (int k = 0; k < 2; ++k) {
    const std::string shard = dir + "/shard" + std::to_string(k);
    const auto r =
        RunAsmv({"validate", Scene("bridge"), "--shard", std::to_string(k) + "/2", "--out", shard});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    args.push_back(shard);
  }
  args.insert(args.end(), {"--list-limit", "5", "--out", dir + "/merged"});
  const auto merged = RunAsmv(args);
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  for (const char* file : kComparedFiles) {
    EXPECT_EQ(testing::ReadFile(dir + "/one/" + file), testing::ReadFile(dir + "/merged/" + file))
        << file;
  }
  EXPECT_EQ(testing::ReadFile(dir + "/merged/sequences.jsonl"), "");
  const nlohmann::json summary = ReadJson(dir + "/merged/summary.json");
  EXPECT_EQ(summary["all_feasible_counts"]["valid"], "5");
  EXPECT_EQ(summary["all_feasible_counts"]["unstable"], "4");
  EXPECT_EQ(summary["all_feasible_counts"]["blocked"], "3");
  EXPECT_THAT(summary["not_listed"].get<std::string>(), HasSubstr("12 feasible sequences"));
  EXPECT_THAT(merged.out, HasSubstr("not listed: "));

  const auto batch =
      RunAsmv({"batch", Scene("bridge"), "--list-limit", "5", "--out", dir + "/batch"});
  ASSERT_EQ(batch.exit_code, 0) << batch.err;
  const nlohmann::json row = ReadJson(dir + "/batch/summary.json")["scenes"][0];
  EXPECT_EQ(row["status"], "ok");
  EXPECT_EQ(row["sequences_listed"], false);
  EXPECT_EQ(row["all_feasible_counts"], summary["all_feasible_counts"]);
  EXPECT_EQ(testing::ReadFile(dir + "/batch/bridge/summary.json"),
            testing::ReadFile(dir + "/one/summary.json"));
}

TEST(ShardMergeTest, IncompleteOrMixedShardsAreRefused) {
  const std::string dir = testing::MakeTempDir();
  for (int k = 0; k < 2; ++k) {
    const std::string shard = dir + "/s" + std::to_string(k);
    ASSERT_EQ(
        RunAsmv({"validate", Scene("die-set"), "--shard", std::to_string(k) + "/2", "--out", shard})
            .exit_code,
        0);
  }
  ASSERT_EQ(
      RunAsmv({"validate", Scene("bridge"), "--shard", "1/2", "--out", dir + "/b1"}).exit_code, 0);
  fs::create_directories(dir + "/empty");
  const auto expect_error = [](const std::vector<std::string>& args, const std::string& text) {
    const auto r = RunAsmv(args);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_THAT(r.err, HasSubstr(text));
  };
  expect_error({"merge", dir + "/s0", "--out", dir + "/m"}, "shard 1/2 is missing");
  expect_error({"merge", dir + "/s0", dir + "/s0", "--out", dir + "/m"}, "shard 0 is given twice");
  expect_error({"merge", dir + "/s0", dir + "/b1", "--out", dir + "/m"}, "a shard of another run");
  expect_error({"merge", dir + "/s0", dir + "/empty", "--out", dir + "/m"},
               "empty: not a finished shard");
  expect_error({"merge", dir + "/s0", dir + "/s1", "--out", dir + "/s1"}, "is one of the shards");
  expect_error({"validate", Scene("bridge"), "--shard", "3/3", "--out", dir + "/x"},
               "--shard: expected I/N with 0 <= I < N");
  // A usage error: exit 2.
  const auto r = RunAsmv({"validate", Scene("bridge"), "--shard", "1/2"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("--shard needs --out"));
}

// Two good scenes and a broken one (its scene.yaml is not YAML): both good scenes get the
// folder a lone validate makes, the broken one a row with its error, and the batch fails.
TEST(BatchCommandTest, GoodScenesRunAndABrokenOneIsReported) {
  const std::string dir = testing::MakeTempDir();
  const std::string broken = testing::WriteFile(dir + "/broken/scene.yaml", "parts: [unclosed\n");
  const auto alone = RunAsmv({"validate", Scene("die-set"), "--out", dir + "/alone"});
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  const auto r = RunAsmv({"batch", Scene("die-set"), dir + "/broken", Scene("bridge"), "--out",
                          dir + "/batch", "--jobs", "2"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("1 of 3 scenes failed"));
  const nlohmann::json summary = ReadJson(dir + "/batch/summary.json");
  ASSERT_EQ(summary["scenes"].size(), 3u);
  EXPECT_EQ(summary["scenes_ok"], 2);
  EXPECT_EQ(summary["scenes_failed"], 1);
  const nlohmann::json& die_set = summary["scenes"][0];
  EXPECT_EQ(die_set["folder"], "die-set");
  EXPECT_EQ(die_set["status"], "ok");
  // The paper's Table 1: 10 sequences, all of which stand.
  EXPECT_EQ(die_set["feasible_sequences"], "10");
  EXPECT_EQ(die_set["all_feasible_counts"]["valid"], "10");
  EXPECT_EQ(die_set["taught"], "valid");
  const nlohmann::json& failed = summary["scenes"][1];
  EXPECT_EQ(failed["folder"], "broken");
  EXPECT_EQ(failed["status"], "failed");
  EXPECT_THAT(failed["error"].get<std::string>(), HasSubstr("scene.yaml"));
  EXPECT_FALSE(fs::exists(dir + "/batch/broken/summary.json"));
  // scenes/bridge/README.md: 5 valid, 4 unstable, 3 blocked of 12.
  const nlohmann::json& bridge = summary["scenes"][2];
  EXPECT_EQ(bridge["status"], "ok");
  EXPECT_EQ(bridge["all_feasible_counts"]["valid"], "5");
  EXPECT_EQ(bridge["all_feasible_counts"]["unstable"], "4");
  EXPECT_EQ(bridge["all_feasible_counts"]["blocked"], "3");
  for (const char* file : kComparedFiles) {
    EXPECT_EQ(testing::ReadFile(dir + "/alone/" + file),
              testing::ReadFile(dir + "/batch/die-set/" + file))
        << file;
  }
  EXPECT_THAT(r.out, HasSubstr("broken"));
  EXPECT_THAT(r.out, HasSubstr("failed: "));
  // Two scenes of the same name get folders of their own.
  const auto twice = RunAsmv(
      {"batch", Scene("die-set"), Scene("die-set") + "/scene.yaml", "--out", dir + "/twice"});
  ASSERT_EQ(twice.exit_code, 0) << twice.err;
  EXPECT_EQ(ReadJson(dir + "/twice/summary.json")["scenes"][1]["folder"], "die-set-2");
  EXPECT_TRUE(fs::exists(dir + "/twice/die-set-2/summary.json"));
}

}  // namespace
}  // namespace asmv
