// Shards of a validation run: parsing I/N, and the share of each shard.

#include "tools/validation_run/shards.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace asmv::run {
namespace {

using planner::PartSet;
using planner::Vertex;

// Every non-empty subset of n parts.
std::vector<PartSet> AllSubsets(int n) {
  std::vector<PartSet> sets;
  for (int mask = 1; mask < (1 << n); ++mask) {
    PartSet parts(n);
    for (int k = 0; k < n; ++k) {
      if (mask & (1 << k)) parts.insert(Vertex(k));
    }
    sets.push_back(parts);
  }
  return sets;
}

TEST(ShardsTest, ParsesShardOfCount) {
  const ShardSpec shard = ParseShard("2/5");
  EXPECT_EQ(shard.index, 2);
  EXPECT_EQ(shard.count, 5);
  for (const char* bad : {"5/5", "-1/3", "1", "1/", "/3", "a/3", "1/3x", "1/0", ""}) {
    testing::ExpectError([&] { ParseShard(bad); }, {"--shard", "expected I/N"});
  }
}

// The shares of N shards partition the sets: each set in exactly one share, whatever the
// order the sets come in, and a share does not shrink the others when some are settled.
TEST(ShardsTest, SharesPartitionTheSetsWhateverTheirOrder) {
  const std::vector<PartSet> sets = AllSubsets(7);  // 127 sets
  std::vector<PartSet> reversed(sets.rbegin(), sets.rend());
  std::map<std::vector<uint64_t>, int> owners;
  for (int k = 0; k < 3; ++k) {
    const std::vector<PartSet> share = ShareOf(sets, {k, 3});
    for (const PartSet& parts : share) ++owners[parts.words()];
    std::vector<PartSet> again = ShareOf(reversed, {k, 3});
    std::reverse(again.begin(), again.end());
    EXPECT_EQ(share, again) << "shard " << k;
    // A subset of the sets (some settled already) keeps its members' owners.
    const std::vector<PartSet> half(sets.begin(), sets.begin() + 60);
    for (const PartSet& parts : ShareOf(half, {k, 3})) {
      EXPECT_NE(std::find(share.begin(), share.end(), parts), share.end());
    }
  }
  EXPECT_EQ(owners.size(), sets.size());
  for (const auto& [words, count] : owners) EXPECT_EQ(count, 1);
  // One shard takes everything.
  EXPECT_EQ(ShareOf(sets, {0, 1}), sets);
}

TEST(ShardsTest, ManifestRoundTripsAndAMissingOneIsNamed) {
  const std::string dir = testing::MakeTempDir();
  ShardManifest manifest;
  manifest.scene = "scenes/bridge";
  manifest.selection = {SequenceSelection::Kind::kSample, "", 7, 42};
  manifest.shard = {1, 4};
  manifest.settled = 9;
  WriteShardManifest(dir, manifest);
  const ShardManifest read = ReadShardManifest(dir);
  EXPECT_EQ(read.scene, "scenes/bridge");
  EXPECT_EQ(read.selection.kind, SequenceSelection::Kind::kSample);
  EXPECT_EQ(read.selection.sample, 7);
  EXPECT_EQ(read.selection.seed, 42u);
  EXPECT_EQ(read.shard.index, 1);
  EXPECT_EQ(read.shard.count, 4);
  EXPECT_EQ(read.settled, 9u);
  RemoveShardManifest(dir);
  testing::ExpectError([&] { ReadShardManifest(dir); }, {dir, "not a finished shard"});
  testing::WriteFile(dir + "/shard.json", "{\"scene\": 3}\n");
  testing::ExpectError([&] { ReadShardManifest(dir); },
                       {dir + "/shard.json", "not a shard manifest"});
}

}  // namespace
}  // namespace asmv::run
