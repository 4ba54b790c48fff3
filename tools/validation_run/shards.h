#pragma once
// A validation run split into shards that run anywhere, one after another or at once (job
// arrays, a loop over machines), and joined afterwards: `asmv validate --shard I/N` settles
// a fixed share of the subassemblies into its own folder, `asmv merge` adopts every shard's
// settles and makes the same result files as one run. The formats are in docs/formats.md
// ("Shard folders").

#include <string>
#include <vector>

#include "planner/part_set.h"
#include "tools/validation_run/validation_run.h"

namespace asmv::run {

/// The manifest a finished shard leaves in its folder (written last).
inline constexpr const char* kShardManifestName = "shard.json";

/// Shard `index` of `count` (0 <= index < count).
struct ShardSpec {
  int index = 0;
  int count = 1;
};

/// Parses "I/N" (0 <= I < N). Throws asmv::Error naming --shard otherwise.
ShardSpec ParseShard(const std::string& text);

/// The subassemblies of `sets` that shard `shard` settles: those whose parts' bits hash
/// (64-bit FNV-1a over the words) to `shard.index` modulo `shard.count`. The share does not
/// depend on the order of `sets` nor on what is settled already, so a resumed shard keeps it.
std::vector<planner::PartSet> ShareOf(const std::vector<planner::PartSet>& sets, ShardSpec shard);

/// What a finished shard records about its run, so that merge can make the same run.
struct ShardManifest {
  std::string scene;  ///< the scene as the shard was given it
  SequenceSelection selection;
  ShardSpec shard;
  size_t settled = 0;  ///< settles in the shard's journal
};

/// Writes `manifest` into `dir` (atomically). Throws asmv::Error naming the file.
void WriteShardManifest(const std::string& dir, const ShardManifest& manifest);
/// Removes the manifest from `dir`, if any (a shard that runs is not finished).
void RemoveShardManifest(const std::string& dir);
/// Reads the manifest of `dir`. Throws asmv::Error naming the folder when it holds no
/// finished shard, or the file when it is not a manifest.
ShardManifest ReadShardManifest(const std::string& dir);

/// Joins the finished shards in `shard_dirs` (every one of the same run, each index once):
/// plans the run they share (`request` gives out_dir, jobs and cache_dir; its scene and
/// selection come from the manifests), adopts every shard's settles, settles whatever no
/// shard holds and judges. The outputs equal those of the run made in one piece except
/// run.json, which also says "merged_shards". Throws asmv::Error for a folder that is not a
/// finished shard, shards of different runs, a shard missing or given twice, an output
/// folder that is one of the shards, and as ValidationRun does.
ValidationOutputs MergeShards(const std::vector<std::string>& shard_dirs,
                              ValidationRequest request);

}  // namespace asmv::run
