// asmv plan: precedence constraints, the deduction matrix and the feasible sequences of a
// scene, from its geometry and its teaching trace.

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "planner/precedence_file.h"
#include "sim/plan_pipeline.h"
#include "tools/asmv/cache_dir.h"
#include "tools/asmv/commands.h"
#include "tools/base/atomic_file.h"
#include "tools/report/plan_report.h"

namespace asmv::cli {
namespace {

struct PlanArguments {
  std::string scene;
  bool json = false;
  int limit = 10;
  bool check_all = false;
  bool robot_sweeps = false;
  std::string export_precedence;
  bool timings = false;
  int threads = 0;
  int jobs = 1;
};

void RunPlan(const PlanArguments& args) {
  sim::PlanRequest request;
  request.scene_path = args.scene;
  request.options.check_all = args.check_all;
  request.options.robot_sweeps = args.robot_sweeps;
  request.options.threads = args.threads;
  request.options.sequence_limit = args.limit;
  request.options.decomposition.cache_dir = CacheDirectory();
  request.options.decomposition_jobs = args.jobs;
  const sim::PlanResult plan = sim::RunPlanPipeline(request);
  if (!args.export_precedence.empty()) {
    WriteFileAtomically(args.export_precedence,
                        planner::FormatPrecedence(report::DirectConstraints(plan)));
  }
  if (args.json) {
    std::cout << report::PlanJson(plan, args.timings).dump(2) << '\n';
  } else {
    std::cout << report::PlanText(plan, args.timings);
  }
}

}  // namespace

void AddPlanCommand(CLI::App& app) {
  auto args = std::make_shared<PlanArguments>();
  CLI::App* plan = app.add_subcommand(
      "plan",
      "Replay a scene's teaching trace, derive the precedence constraints from mates and swept\n"
      "volumes, and print the deduction matrix, the constraints with their evidence and the\n"
      "feasible sequences");
  plan->add_option("SCENE", args->scene, "Scene folder or scene.yaml")->required()->check(CLI::ExistingPath);
  plan->add_flag("--json", args->json, "Print JSON (the planner's keys plus mates, warnings, evidence)");
  plan->add_option("--limit", args->limit, "Print at most this many sequences (0: all)")
      ->capture_default_str()
      ->check(NonNegative());
  plan->add_flag("--check-all", args->check_all, "Ask the geometry about every cell, even those inferable");
  plan->add_flag("--robot-sweeps", args->robot_sweeps,
                 "Also derive constraints from the arm and gripper sweeping a later part's final pose");
  plan->add_option("--export-precedence", args->export_precedence, "Write the direct constraints as a precedence file");
  plan->add_flag("--timings", args->timings, "Report the wall time of each phase");
  plan->add_option("--threads", args->threads,
                   "Threads checking collisions in the replay and the sweeps (0: one per core); "
                   "results do not depend on it")
      ->capture_default_str()
      ->check(NonNegative());
  plan->add_option("--jobs", args->jobs,
                   "Threads decomposing the parts' meshes (0: one per core); results do not depend on it")
      ->capture_default_str()
      ->check(NonNegative());
  plan->callback([args] { RunPlan(*args); });
}

}  // namespace asmv::cli
