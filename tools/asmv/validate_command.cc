// asmv validate: every feasible sequence of a scene (or the given candidates) checked by
// physics: clear paths, a robot that can make each task, every intermediate subassembly
// stable under gravity.

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tools/asmv/cache_dir.h"
#include "tools/asmv/commands.h"
#include "tools/asmv/validation_print.h"
#include "tools/base/error.h"
#include "tools/base/log.h"
#include "tools/validation_run/shards.h"
#include "tools/validation_run/validation_run.h"
#ifdef ASMV_WITH_MPI
#include "tools/mpi_run/mpi_run.h"
#endif

namespace asmv::cli {
namespace {

namespace fs = std::filesystem;
using run::Json;

struct ValidateArguments {
  std::string scene;
  bool all = false;
  std::string sequence;
  std::string sequences_file;
  std::string range;
  int sample = 0;
  long long seed = 1;
  int jobs = 1;
  std::string out;
  bool resume = false;
  bool json = false;
  int show = 20;
  std::string shard;
  uint64_t list_limit = run::kDefaultListLimit;
};

run::SequenceSelection SelectionOf(const ValidateArguments& args) {
  using Kind = run::SequenceSelection::Kind;
  const int modes = args.all + !args.sequence.empty() + !args.sequences_file.empty() +
                    !args.range.empty() + (args.sample > 0);
  // Usage errors (exit 2), as CLI11's own.
  if (modes > 1) throw CLI::ValidationError("choose one of --all, --sequence, --sequences, --range, --sample");
  if (args.resume && args.out.empty()) {
    throw CLI::ValidationError("--resume needs --out DIR (where the interrupted run wrote)");
  }
  run::SequenceSelection selection;
  if (!args.sequence.empty()) {
    selection = {Kind::kSequence, args.sequence};
  } else if (!args.sequences_file.empty()) {
    selection = {Kind::kSequences, args.sequences_file};
  } else if (!args.range.empty()) {
    selection = {Kind::kRange, args.range};
  } else if (args.sample > 0) {
    selection = {Kind::kSample, "", args.sample, static_cast<uint64_t>(args.seed)};
  }
  return selection;
}

run::ValidationRequest RequestOf(const ValidateArguments& args) {
  run::ValidationRequest request;
  request.scene_path = args.scene;
  request.selection = SelectionOf(args);
  request.jobs = args.jobs;
  request.out_dir = args.out;
  request.resume = args.resume;
  request.cache_dir = CacheDirectory();
  request.list_limit = args.list_limit;
  return request;
}

// --shard I/N: this shard's share of the settles, journalled in --out, then its manifest.
void RunShard(const ValidateArguments& args) {
  if (args.out.empty())
    throw CLI::ValidationError("--shard needs --out DIR (the shard's own folder)");
  const run::ShardSpec shard = run::ParseShard(args.shard);
  Progress progress("settling subassemblies");
  run::ValidationRequest request = RequestOf(args);
  request.progress = [&progress](size_t done, size_t total) { progress(done, total); };
  run::ValidationRun validation(request);
  run::RemoveShardManifest(args.out);
  const std::vector<planner::PartSet> unsettled = validation.Unsettled();
  const std::vector<planner::PartSet> share = run::ShareOf(unsettled, shard);
  validation.Settle(share);
  run::WriteShardManifest(
      args.out, {args.scene, request.selection, shard, validation.resumed() + share.size()});
  std::cout << "shard " << args.shard << ": settled " << share.size() << " subassemblies"
            << (validation.resumed() ? " (" + std::to_string(validation.resumed()) + " from before)"
                                     : "")
            << " in " << args.out << "/\njoin the shards with: asmv merge DIR... --out DIR\n";
}

#ifdef ASMV_WITH_MPI
// Under mpirun: every rank plans; rank 0 hands out the settles, adopts the results, judges,
// prints and writes; the other ranks write and print nothing.
void RunValidateRanks(const ValidateArguments& args) {
  if (!args.shard.empty())
    throw CLI::ValidationError("--shard runs without mpirun (one process per shard)");
  mpi::Session session;
  const bool root = session.rank() == 0;
  run::ValidationRequest request = RequestOf(args);
  if (!root) {
    request.out_dir.clear();
    request.resume = false;
    log::SetSink([](log::Level, std::string_view) {}, log::Level::kWarning);  // rank 0 reports
  }
  std::optional<run::ValidationRun> validation;
  std::string error;
  try {
    validation.emplace(request);
  } catch (const Error& e) {
    error = e.what();
  }
  if (!session.AllTrue(error.empty())) {
    if (root) throw Error(error.empty() ? "another rank could not plan " + args.scene : error);
    // Rank 0 reports, and its exit status is the job's. A rank that ended with a failure
    // first would have mpiexec kill the job, rank 0 perhaps before it has said why.
    session.Finalize();
    std::exit(0);
  }
  if (!root) {
    mpi::ServeSettles(session, *validation);
    return;
  }
  Progress progress("settling subassemblies on " + std::to_string(session.size()) + " ranks");
  run::ValidationOutputs outputs;
  try {
    const mpi::DistributionStats stats =
        mpi::SettleAcrossRanks(session, *validation, validation->Unsettled(), {},
                               [&progress](size_t done, size_t total) { progress(done, total); });
    outputs = validation->Finish();
    outputs.run["distribution"] = mpi::DistributionJson(stats);
  } catch (const std::exception& e) {
    // The other ranks wait for chunks: end the job rather than leave them waiting.
    const bool input = dynamic_cast<const Error*>(&e) != nullptr;
    std::cerr << (input ? "asmv: error: " : "asmv: internal error: ") << e.what() << '\n';
    session.Abort(input ? 1 : 3);
  }
  if (!args.out.empty()) run::WriteValidationOutputs(args.out, outputs);
  PrintValidation(outputs, {args.json, args.show, args.out});
}
#endif

void RunValidate(const ValidateArguments& args) {
#ifdef ASMV_WITH_MPI
  if (mpi::LaunchedAsRanks()) return RunValidateRanks(args);
#endif
  if (!args.shard.empty()) return RunShard(args);
  Progress progress("settling subassemblies");
  run::ValidationRequest request = RequestOf(args);
  request.progress = [&progress](size_t done, size_t total) { progress(done, total); };
  run::ValidationRun validation(request);
  validation.Settle(validation.Unsettled());
  const run::ValidationOutputs outputs = validation.Finish();
  if (!args.out.empty()) run::WriteValidationOutputs(args.out, outputs);
  PrintValidation(outputs, {args.json, args.show, args.out});
}

}  // namespace

void PrintValidation(const run::ValidationOutputs& outputs, const PrintOptions& options) {
  const std::vector<Json>& rows = outputs.rows;
  const Json& summary = outputs.summary;

  if (options.json) {
    Json out = summary;
    out["sequences"] = rows;
    std::cout << out.dump(2) << '\n';
    return;
  }
  // For people: the taught sequence first, then the counts, then a table.
  const Json& taught = summary["taught"];
  if (taught["verdict"] != "valid") {
    std::cout << "finding: the taught sequence fails at step " << taught["step"].get<int>() << " ("
              << taught["part"].get<std::string>() << "): " << taught["verdict"].get<std::string>()
              << ", " << taught["cause"].get<std::string>() << "\n\n";
  } else {
    std::cout << "taught sequence: valid\n\n";
  }
  std::cout << "scene " << summary["scene"].get<std::string>() << ": "
            << summary["feasible_sequences"].get<std::string>() << " feasible sequences\n";
  if (summary.contains("all_feasible_counts")) {
    std::string counts;
    for (const auto& [verdict, count] : summary["all_feasible_counts"].items()) {
      counts += (counts.empty() ? "" : ", ") + count.get<std::string>() + " " + verdict;
    }
    std::cout << "all feasible sequences: " << counts << "  ("
              << summary["lattice_subassemblies"].get<size_t>() << " subassemblies, "
              << summary["lattice_transitions"].get<size_t>() << " placements)\n";
  }
  if (summary.contains("not_listed")) {
    // Every sequence judged through the lattice, none listed: no table.
    std::cout << "not listed: " << summary["not_listed"].get<std::string>() << '\n';
    if (!options.out_dir.empty())
      std::cout << "\nresults in " << options.out_dir
                << "/ (summary.json, lattice.jsonl, run.json; sequences.jsonl has no rows)\n";
    return;
  }
  std::cout << "checked " << rows.size() << ":";
  for (const auto& [verdict, count] : summary["counts"].items()) {
    if (count != "0") std::cout << " " << count.get<std::string>() << " " << verdict;
  }
  std::cout << "\n\n";
  std::cout << "rank      verdict      step part              cause\n";
  const size_t shown =
      options.show == 0 ? rows.size() : std::min<size_t>(rows.size(), options.show);
  for (size_t k = 0; k < shown; ++k) {
    const Json& row = rows[k];
    std::string rank = row["rank"].is_null() ? "-" : row["rank"].get<std::string>();
    std::string step = row["step"].is_null() ? "-" : std::to_string(row["step"].get<int>());
    std::string part = row["part"].is_null() ? "-" : row["part"].get<std::string>();
    std::string cause = row["cause"].is_null() ? "" : row["cause"].get<std::string>();
    rank.resize(std::max<size_t>(rank.size(), 9), ' ');
    std::string verdict = row["verdict"].get<std::string>();
    verdict.resize(12, ' ');
    step.resize(std::max<size_t>(step.size(), 4), ' ');
    part.resize(std::max<size_t>(part.size(), 17), ' ');
    std::cout << rank << " " << verdict << " " << step << " " << part << " " << cause << '\n';
  }
  if (shown < rows.size()) {
    std::cout << "... " << rows.size() - shown << " more"
              << (options.out_dir.empty()
                      ? " (--show 0 lists all)"
                      : " in " + (fs::path(options.out_dir) / "sequences.jsonl").string())
              << '\n';
  }
  if (!options.out_dir.empty())
    std::cout << "\nresults in " << options.out_dir
              << "/ (sequences.jsonl, summary.json, lattice.jsonl, run.json)\n";
}

void AddListLimitOption(CLI::App* command, uint64_t& list_limit, const std::string& help) {
  command->add_option("--list-limit", list_limit, help)
      ->capture_default_str()
      ->check(NonNegative());
}

void AddValidateCommand(CLI::App& app) {
  auto args = std::make_shared<ValidateArguments>();
  CLI::App* validate = app.add_subcommand(
      "validate",
      "Check sequences by physics: each part's path clear, the robot able to make each task,\n"
      "every intermediate subassembly stable under gravity; verdict and evidence per sequence");
  validate->add_option("SCENE", args->scene, "Scene folder or scene.yaml")->required()->check(CLI::ExistingPath);
  validate->add_flag("--all", args->all, "Every feasible sequence, in tree order (the default), with exact counts");
  validate->add_option("--sequence", args->sequence, "One sequence: part ids separated by spaces");
  validate->add_option("--sequences", args->sequences_file,
                       "Candidate sequences, one per line (part ids) or JSON Lines with a \"sequence\" array")
      ->check(CLI::ExistingFile);
  validate->add_option("--range", args->range, "Ranks K to M-1 in tree order (K:M, any number of digits)");
  validate->add_option("--sample", args->sample, "N sequences drawn uniformly at random")->check(Positive());
  validate->add_option("--seed", args->seed, "Seed of --sample")->capture_default_str()->check(NonNegative());
  validate->add_option("--jobs", args->jobs, "Worker threads; results do not depend on it")
      ->capture_default_str()
      ->check(Positive());
  validate->add_option("--out", args->out, "Write sequences.jsonl, summary.json, lattice.jsonl and run.json here");
  validate->add_flag("--resume", args->resume, "Carry on an interrupted run in --out, reusing every finished settle");
  validate->add_option("--shard", args->shard,
                       "Settle only shard I of N (I/N) into --out; asmv merge joins the shards");
  AddListLimitOption(validate, args->list_limit,
                     "With --all: list sequences in sequences.jsonl up to this many; past it "
                     "none (the counts stay exact)");
  validate->add_flag("--json", args->json, "Print the summary and every row as JSON");
  validate->add_option("--show", args->show, "Rows of the terminal table (0: all)")
      ->capture_default_str()
      ->check(NonNegative());
  validate->callback([args] { RunValidate(*args); });
}

}  // namespace asmv::cli
