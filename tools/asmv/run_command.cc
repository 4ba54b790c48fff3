// asmv run: the main job. The taught assembly replayed and planned, every sequence (or a
// seeded sample) validated by physics, and the report written. asmv report: the report of a
// run folder made again.

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "tools/asmv/cache_dir.h"
#include "tools/asmv/commands.h"
#include "tools/asmv/progress.h"
#include "tools/base/atomic_file.h"
#include "tools/base/error.h"
#include "tools/base/number_format.h"
#include "tools/report/plan_report.h"
#include "tools/run_report/run_report.h"
#include "tools/validation_run/validation_run.h"

namespace asmv::cli {
namespace {

namespace fs = std::filesystem;

struct RunArguments {
  std::string scene;
  std::string out;
  int jobs = 1;
  int sample = 0;
  long long seed = 1;
};

run_report::ReportOptions ReportOptionsForTerminal() {
  run_report::ReportOptions options;
  options.progress = [](const std::string& line) { std::cerr << "asmv: " << line << '\n'; };
  return options;
}

void PrintReportPath(const fs::path& dir) {
  std::cout << "report: " << (dir / run_report::kIndexFile).string() << '\n';
}

void RunRun(const RunArguments& args) {
  const fs::path dir(args.out);
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw Error(args.out + ": cannot create the run folder: " + error.message());
  // A folder with index.html holds a finished report: not while this run is going.
  fs::remove(dir / run_report::kIndexFile, error);

  Progress progress("settling subassemblies");
  run::ValidationRequest request;
  // Absolute, so that `asmv report` finds the scene from anywhere.
  request.scene_path = fs::absolute(args.scene).lexically_normal().string();
  request.selection.seed = static_cast<uint64_t>(args.seed);
  if (args.sample > 0) {
    request.selection.kind = run::SequenceSelection::Kind::kSample;
    request.selection.sample = args.sample;
  }
  request.sample_above = run_report::kMaxSequencesChecked;
  request.jobs = args.jobs;
  request.out_dir = (dir / run_report::kValidationDir).string();
  request.cache_dir = CacheDirectory();
  request.progress = [&progress](size_t done, size_t total) { progress(done, total); };
  std::cerr << "asmv: replaying and planning " << request.scene_path << '\n';
  run::ValidationRun validation(request);
  std::cerr << "asmv: checking " << validation.selected().size() << " sequences\n";
  validation.Settle(validation.Unsettled());
  const run::ValidationOutputs outputs = validation.Finish();
  run::WriteValidationOutputs(request.out_dir, outputs);
  const run_report::RunData data = run_report::MakeRunData(validation.plan(), outputs);
  WriteFileAtomically((dir / run_report::kPlanFile).string(), data.plan.dump(2) + "\n");

  const auto start = std::chrono::steady_clock::now();
  run_report::WriteReport(validation.plan(), data, args.out, ReportOptionsForTerminal());
  std::cerr << "asmv: report written in "
            << Trimmed(
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                   2)
            << " s\n";

  const report::Json& summary = outputs.summary;
  std::cout << "scene " << summary["scene"].get<std::string>() << ": "
            << summary["feasible_sequences"].get<std::string>() << " feasible sequences, "
            << outputs.rows.size() << " checked (" << summary["selection"].get<std::string>()
            << "):";
  for (const auto& [verdict, count] : summary["counts"].items()) {
    if (count != "0") std::cout << " " << count.get<std::string>() << " " << verdict;
  }
  std::cout << '\n';
  PrintReportPath(dir);
}

void RunReport(const std::string& run_dir, int jobs) {
  const run_report::RunData data = run_report::ReadRunData(run_dir);
  run::ValidationRequest request;
  request.scene_path = data.summary["scene"].get<std::string>();
  request.jobs = jobs;
  request.cache_dir = CacheDirectory();
  const std::string summary_path =
      (fs::path(run_dir) / run_report::kValidationDir / "summary.json").string();
  if (!fs::exists(request.scene_path)) {
    throw Error(summary_path + ": the scene of the run, " + request.scene_path + ", is not there");
  }
  std::cerr << "asmv: replaying and planning " << request.scene_path << " for the pictures\n";
  const sim::PlanResult plan = sim::RunPlanPipeline(run::ValidationPlanRequest(request));
  // The plan without the counts of the work that made it (sweeps and casts), which versions
  // may count otherwise.
  const auto without_counts = [](report::Json plan_json) {
    plan_json.erase("sweeps");
    plan_json.erase("casts");
    return plan_json.dump();
  };
  if (without_counts(report::PlanJson(plan, false)) != without_counts(data.plan)) {
    throw Error((fs::path(run_dir) / run_report::kPlanFile).string() + ": " + request.scene_path +
                " no longer gives this plan (the scene changed since the run); make the run "
                "again with asmv run");
  }
  run_report::WriteReport(plan, data, run_dir, ReportOptionsForTerminal());
  PrintReportPath(run_dir);
}

}  // namespace

void AddRunCommands(CLI::App& app) {
  auto args = std::make_shared<RunArguments>();
  CLI::App* run = app.add_subcommand(
      "run",
      "The main job: replay the teaching, extract the precedence, validate every sequence by\n"
      "physics (a seeded sample past 10000) and write the report (DIR/index.html)");
  run->add_option("SCENE", args->scene, "Scene folder or scene.yaml")
      ->required()
      ->check(CLI::ExistingPath);
  run->add_option("-o,--out", args->out, "The run folder (made if missing)")->required();
  run->add_option("--jobs", args->jobs, "Worker threads; results do not depend on it")
      ->capture_default_str()
      ->check(Positive());
  run->add_option("--sample", args->sample,
                  "Check N sequences drawn uniformly at random instead of all of them")
      ->check(Positive());
  run->add_option("--seed", args->seed, "Seed of the sample")
      ->capture_default_str()
      ->check(NonNegative());
  run->callback([args] { RunRun(*args); });

  auto run_dir = std::make_shared<std::string>();
  auto jobs = std::make_shared<int>(1);
  CLI::App* report = app.add_subcommand(
      "report", "Make the report of a run folder again (pictures, graph, index.html)");
  report->add_option("RUN_DIR", *run_dir, "A folder written by asmv run")->required();
  report->add_option("--jobs", *jobs, "Worker threads of the replay's sweeps")
      ->capture_default_str()
      ->check(Positive());
  report->callback([run_dir, jobs] { RunReport(*run_dir, *jobs); });
}

}  // namespace asmv::cli
