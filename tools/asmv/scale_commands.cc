// asmv merge: the shards of a validation run (validate --shard I/N) joined into the files of
// one run. asmv batch: many scenes validated in one run, one folder and one summary row each.

#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tools/asmv/cache_dir.h"
#include "tools/asmv/commands.h"
#include "tools/asmv/validation_print.h"
#include "tools/base/atomic_file.h"
#include "tools/base/error.h"
#include "tools/validation_run/shards.h"
#include "tools/validation_run/validation_run.h"

namespace asmv::cli {
namespace {

namespace fs = std::filesystem;
using run::Json;

struct MergeArguments {
  std::vector<std::string> shards;
  std::string out;
  int jobs = 1;
  bool json = false;
  int show = 20;
  uint64_t list_limit = run::kDefaultListLimit;
};

void RunMerge(const MergeArguments& args) {
  run::ValidationRequest request;
  request.out_dir = args.out;
  request.jobs = args.jobs;
  request.cache_dir = CacheDirectory();
  request.list_limit = args.list_limit;
  const run::ValidationOutputs outputs = run::MergeShards(args.shards, request);
  run::WriteValidationOutputs(args.out, outputs);
  PrintValidation(outputs, {args.json, args.show, args.out});
}

struct BatchArguments {
  std::vector<std::string> scenes;
  std::string out;
  int jobs = 1;
  uint64_t list_limit = run::kDefaultListLimit;
};

// The folder of `scene` in the batch's output: the scene folder's name (the folder of a
// scene.yaml given as a file), made unique with -2, -3... in the order given.
std::string FolderName(const std::string& scene, std::map<std::string, int>& used) {
  fs::path path = fs::weakly_canonical(fs::absolute(scene));
  if (!fs::is_directory(path)) path = path.parent_path();
  std::string name = path.filename().string();
  if (name.empty()) name = "scene";
  const int seen = ++used[name];
  return seen == 1 ? name : name + "-" + std::to_string(seen);
}

// One scene of a batch, validated (every feasible sequence) into `dir`: its summary row.
Json ValidateOne(const std::string& scene, const std::string& folder, const std::string& dir,
                 int jobs, uint64_t list_limit) {
  Json row;
  row["scene"] = scene;
  row["folder"] = folder;
  try {
    run::RemoveValidationOutputs(dir);
    run::ValidationRequest request;
    request.scene_path = scene;
    request.jobs = jobs;
    request.out_dir = dir;
    request.cache_dir = CacheDirectory();
    request.list_limit = list_limit;
    run::ValidationRun validation(request);
    validation.Settle(validation.Unsettled());
    const run::ValidationOutputs outputs = validation.Finish();
    run::WriteValidationOutputs(dir, outputs);
    const Json& summary = outputs.summary;
    row["status"] = "ok";
    row["feasible_sequences"] = summary["feasible_sequences"];
    row["all_feasible_counts"] = summary["all_feasible_counts"];
    row["sequences_listed"] = !summary.contains("not_listed");
    row["subassemblies_settled"] = summary["subassemblies_settled"];
    row["taught"] = summary["taught"]["verdict"];
    row["error"] = nullptr;
  } catch (const std::exception& e) {
    // asmv::Error for bad input; anything else is reported the same way, and the batch
    // goes on with the next scene.
    row["status"] = "failed";
    row["error"] = e.what();
  }
  return row;
}

void PrintBatchTable(const Json& rows) {
  std::cout << "scene                feasible   taught     all feasible sequences\n";
  for (const Json& row : rows) {
    std::string folder = row["folder"].get<std::string>();
    folder.resize(std::max<size_t>(folder.size(), 20), ' ');
    if (row["status"] == "failed") {
      std::cout << folder << " failed: " << row["error"].get<std::string>() << '\n';
      continue;
    }
    std::string feasible = row["feasible_sequences"].get<std::string>();
    feasible.resize(std::max<size_t>(feasible.size(), 10), ' ');
    std::string taught = row["taught"].get<std::string>();
    taught.resize(std::max<size_t>(taught.size(), 10), ' ');
    std::string counts;
    for (const auto& [verdict, count] : row["all_feasible_counts"].items()) {
      counts += (counts.empty() ? "" : ", ") + count.get<std::string>() + " " + verdict;
    }
    std::cout << folder << " " << feasible << " " << taught << " " << counts << '\n';
  }
}

void RunBatch(const BatchArguments& args) {
  std::error_code error;
  fs::create_directories(args.out, error);
  if (error) throw Error(args.out + ": cannot create the output folder: " + error.message());
  const std::string summary_path = (fs::path(args.out) / "summary.json").string();
  fs::remove(summary_path, error);
  std::map<std::string, int> used;
  Json rows = Json::array();
  int failed = 0;
  for (size_t k = 0; k < args.scenes.size(); ++k) {
    const std::string& scene = args.scenes[k];
    const std::string folder = FolderName(scene, used);
    std::cerr << "asmv: batch " << k + 1 << "/" << args.scenes.size() << ": " << scene << '\n';
    rows.push_back(ValidateOne(scene, folder, (fs::path(args.out) / folder).string(), args.jobs,
                               args.list_limit));
    if (rows.back()["status"] == "failed") ++failed;
  }
  Json summary;
  summary["scenes"] = rows;
  summary["scenes_ok"] = rows.size() - failed;
  summary["scenes_failed"] = failed;
  WriteFileAtomically(summary_path, summary.dump(2) + "\n");
  PrintBatchTable(rows);
  std::cout << "\nresults in " << args.out << "/ (summary.json, a folder per scene)\n";
  if (failed > 0) {
    throw Error(std::to_string(failed) + " of " + std::to_string(rows.size()) +
                " scenes failed (their errors are in " + summary_path + ")");
  }
}

}  // namespace

void AddScaleCommands(CLI::App& app) {
  auto merge_args = std::make_shared<MergeArguments>();
  CLI::App* merge = app.add_subcommand(
      "merge",
      "Join the shards of a validation run (asmv validate --shard I/N --out DIR) into the\n"
      "files of one run");
  merge->add_option("DIR", merge_args->shards, "The shard folders, every shard of the run once")
      ->required()
      ->check(CLI::ExistingDirectory);
  merge
      ->add_option("--out", merge_args->out,
                   "Write sequences.jsonl, summary.json, lattice.jsonl and run.json here")
      ->required();
  merge->add_option("--jobs", merge_args->jobs, "Worker threads; results do not depend on it")
      ->capture_default_str()
      ->check(Positive());
  AddListLimitOption(merge, merge_args->list_limit,
                     "With --all: list sequences in sequences.jsonl up to this many; past it "
                     "none (the counts stay exact)");
  merge->add_flag("--json", merge_args->json, "Print the summary and every row as JSON");
  merge->add_option("--show", merge_args->show, "Rows of the terminal table (0: all)")
      ->capture_default_str()
      ->check(NonNegative());
  merge->callback([merge_args] { RunMerge(*merge_args); });

  auto batch_args = std::make_shared<BatchArguments>();
  CLI::App* batch = app.add_subcommand(
      "batch",
      "Validate every feasible sequence of many scenes: a folder and a summary row per scene;\n"
      "a scene that fails is reported and the others still run");
  batch->add_option("SCENE", batch_args->scenes, "Scene folders or scene.yaml files")->required();
  batch->add_option("--out", batch_args->out, "A folder per scene and summary.json go here")
      ->required();
  batch
      ->add_option("--jobs", batch_args->jobs,
                   "Worker threads per scene; results do not depend on it")
      ->capture_default_str()
      ->check(Positive());
  AddListLimitOption(batch, batch_args->list_limit,
                     "List each scene's sequences up to this many; past it none (the counts "
                     "stay exact)");
  batch->callback([batch_args] { RunBatch(*batch_args); });
}

}  // namespace asmv::cli
