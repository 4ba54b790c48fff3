#include "tools/validation_run/shards.h"

#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>
#include <utility>

#include "tools/base/atomic_file.h"
#include "tools/base/error.h"
#include "tools/base/fnv1a.h"

namespace asmv::run {
namespace {

namespace fs = std::filesystem;
using planner::PartSet;

uint64_t Fnv1aOfWords(const std::vector<uint64_t>& words) {
  Fnv1a hash;
  for (uint64_t word : words) hash.AddLittleEndian(word);
  return hash.value();
}

SequenceSelection::Kind KindOfName(const std::string& name, const std::string& where) {
  using Kind = SequenceSelection::Kind;
  for (Kind kind : {Kind::kAll, Kind::kSequence, Kind::kSequences, Kind::kRange, Kind::kSample}) {
    if (name == SelectionName(kind)) return kind;
  }
  throw Error(where + ": unknown selection '" + name + "'");
}

std::string ManifestPath(const std::string& dir) {
  return (fs::path(dir) / kShardManifestName).string();
}

}  // namespace

ShardSpec ParseShard(const std::string& text) {
  ShardSpec shard;
  size_t used_index = 0, used_count = 0;
  const size_t slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    shard.index = std::stoi(text.substr(0, slash), &used_index);
    shard.count = std::stoi(text.substr(slash + 1), &used_count);
  } catch (const std::logic_error&) {
    used_index = 0;
  }
  if (used_index == 0 || used_index != slash || used_count != text.size() - slash - 1 ||
      shard.index < 0 || shard.count <= shard.index) {
    throw Error("--shard: expected I/N with 0 <= I < N (shard I of N), got '" + text + "'");
  }
  return shard;
}

std::vector<PartSet> ShareOf(const std::vector<PartSet>& sets, ShardSpec shard) {
  std::vector<PartSet> share;
  for (const PartSet& parts : sets) {
    if (Fnv1aOfWords(parts.words()) % static_cast<uint64_t>(shard.count) ==
        static_cast<uint64_t>(shard.index)) {
      share.push_back(parts);
    }
  }
  return share;
}

void WriteShardManifest(const std::string& dir, const ShardManifest& manifest) {
  Json json;
  json["scene"] = manifest.scene;
  json["selection"] = {{"kind", SelectionName(manifest.selection.kind)},
                       {"text", manifest.selection.text},
                       {"sample", manifest.selection.sample},
                       {"seed", manifest.selection.seed}};
  json["shard"] = manifest.shard.index;
  json["shards"] = manifest.shard.count;
  json["settled"] = manifest.settled;
  json["journal"] = kSettleJournalName;
  WriteFileAtomically(ManifestPath(dir), json.dump(2) + "\n");
}

void RemoveShardManifest(const std::string& dir) {
  std::error_code ignored;
  fs::remove(ManifestPath(dir), ignored);
}

ShardManifest ReadShardManifest(const std::string& dir) {
  const std::string path = ManifestPath(dir);
  if (!fs::exists(path)) {
    throw Error(dir + ": not a finished shard (no " + kShardManifestName +
                "; run asmv validate --shard I/N --out " + dir + " --resume to finish it)");
  }
  ShardManifest manifest;
  try {
    const Json json = Json::parse(std::ifstream(path));
    manifest.scene = json.at("scene").get<std::string>();
    const Json& selection = json.at("selection");
    manifest.selection.kind = KindOfName(selection.at("kind").get<std::string>(), path);
    manifest.selection.text = selection.at("text").get<std::string>();
    manifest.selection.sample = selection.at("sample").get<int>();
    manifest.selection.seed = selection.at("seed").get<uint64_t>();
    manifest.shard.index = json.at("shard").get<int>();
    manifest.shard.count = json.at("shards").get<int>();
    manifest.settled = json.at("settled").get<size_t>();
  } catch (const nlohmann::json::exception& e) {
    throw Error(path + ": not a shard manifest (" + e.what() + ")");
  }
  if (manifest.shard.index < 0 || manifest.shard.count <= manifest.shard.index) {
    throw Error(path + ": shard " + std::to_string(manifest.shard.index) + " of " +
                std::to_string(manifest.shard.count) + " is not a shard");
  }
  return manifest;
}

ValidationOutputs MergeShards(const std::vector<std::string>& shard_dirs,
                              ValidationRequest request) {
  if (shard_dirs.empty()) throw Error("merge: no shard folders given");
  std::vector<ShardManifest> manifests;
  for (const std::string& dir : shard_dirs) manifests.push_back(ReadShardManifest(dir));
  const ShardManifest& first = manifests.front();
  std::set<int> seen;
  const auto out = fs::weakly_canonical(request.out_dir);
  for (size_t k = 0; k < manifests.size(); ++k) {
    const ShardManifest& m = manifests[k];
    const SequenceSelection& a = m.selection;
    const SequenceSelection& b = first.selection;
    if (m.scene != first.scene || a.kind != b.kind || a.text != b.text || a.sample != b.sample ||
        a.seed != b.seed || m.shard.count != first.shard.count) {
      throw Error(shard_dirs[k] + ": a shard of another run than " + shard_dirs[0] + " (scene " +
                  m.scene + ", " + SelectionName(a.kind) + ", " + std::to_string(m.shard.count) +
                  " shards against " + first.scene + ", " + SelectionName(b.kind) + ", " +
                  std::to_string(first.shard.count) + ")");
    }
    if (!seen.insert(m.shard.index).second) {
      throw Error(shard_dirs[k] + ": shard " + std::to_string(m.shard.index) + " is given twice");
    }
    if (fs::weakly_canonical(shard_dirs[k]) == out) {
      throw Error("merge: --out " + request.out_dir +
                  " is one of the shards; choose another folder");
    }
  }
  for (int index = 0; index < first.shard.count; ++index) {
    if (!seen.count(index)) {
      throw Error("merge: shard " + std::to_string(index) + "/" +
                  std::to_string(first.shard.count) + " is missing");
    }
  }
  request.scene_path = first.scene;
  request.selection = first.selection;
  request.resume = false;
  ValidationRun run(request);
  for (const std::string& dir : shard_dirs) {
    for (auto& [parts, result] :
         ReadSettles((fs::path(dir) / kSettleJournalName).string(), run.plan().parts)) {
      run.Adopt(parts, std::move(result));
    }
  }
  run.Settle(run.Unsettled());
  ValidationOutputs outputs = run.Finish();
  outputs.run["merged_shards"] = first.shard.count;
  return outputs;
}

}  // namespace asmv::run
