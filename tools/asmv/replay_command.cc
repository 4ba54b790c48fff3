// asmv replay: one sequence replayed with dynamics on (sim/dynamic_replay.h): the robot driven
// along each task's joint path, the part held, released, snapped and the world settled, task
// after task; the timeline of events, and the joints and poses over time as CSV.

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sim/dynamic_replay.h"
#include "sim/plan_pipeline.h"
#include "tools/asmv/cache_dir.h"
#include "tools/asmv/commands.h"
#include "tools/base/atomic_file.h"
#include "tools/base/error.h"
#include "tools/report/dynamic_replay_report.h"
#include "tools/report/sequence_file.h"

namespace asmv::cli {
namespace {

namespace fs = std::filesystem;

struct ReplayArguments {
  std::string scene;
  std::string sequence;
  std::string out;
  double rate_hz = 0;
  bool rate_given = false;
  bool json = false;
};

void RunReplay(const ReplayArguments& args) {
  sim::PlanRequest request;
  request.scene_path = args.scene;
  request.options.sequence_limit = 1;
  request.options.decomposition.cache_dir = CacheDirectory();
  const sim::PlanResult plan = sim::RunPlanPipeline(request);
  const std::vector<std::string>& part_ids = plan.parts;
  const int n = static_cast<int>(part_ids.size());

  std::vector<planner::Vertex> sequence;
  if (args.sequence.empty()) {
    for (int k = 0; k < n; ++k) sequence.push_back(planner::Vertex(k));
  } else {
    const auto candidates = report::ParseCandidateSequences(args.sequence, "--sequence", part_ids);
    if (candidates.size() != 1) {
      throw Error("--sequence: expected one sequence, got " + std::to_string(candidates.size()));
    }
    for (int k : candidates.front().parts) sequence.push_back(planner::Vertex(k));
  }
  report::TimelineContext context;
  context.scene = plan.scene->path;
  context.part_ids = part_ids;
  context.taught_order = true;
  std::vector<int> position(n);
  for (int k = 0; k < n; ++k) {
    position[sequence[k].value()] = k;
    context.taught_order = context.taught_order && sequence[k].value() == k;
  }
  for (const planner::Edge& e : plan.graph.edges()) {
    if (position[e.first.value()] > position[e.second.value()]) {
      context.violates.push_back(part_ids[e.first.value()] + " before " +
                                 part_ids[e.second.value()]);
    }
  }
  sim::DynamicReplayOptions options;
  if (args.rate_given) options.record_rate_hz = context.record_rate_hz = args.rate_hz;

  const sim::DynamicReplayResult result =
      sim::ReplayWithDynamics(*plan.scene, plan.replay, sequence, options);
  const std::string timeline = report::TimelineJson(result, context).dump(2) + "\n";

  // Written once the run is done.
  if (!args.out.empty()) {
    std::error_code error;
    fs::create_directories(args.out, error);
    if (error) throw Error(args.out + ": cannot create the output folder: " + error.message());
    const fs::path out(args.out);
    // All or nothing, timeline.json last: a folder with a timeline holds the whole run.
    std::vector<std::pair<std::string, std::string>> files;
    if (result.robot) {
      files.emplace_back((out / "joints.csv").string(), report::JointsCsv(result));
    } else {
      fs::remove(out / "joints.csv", error);  // an earlier run's, not this one's
    }
    files.emplace_back((out / "poses.csv").string(), report::PosesCsv(result));
    files.emplace_back((out / "timeline.json").string(), timeline);
    WriteFilesAtomically(files);
  }
  if (args.json) {
    std::cout << timeline;
    return;
  }
  std::cout << report::TimelineText(result, context);
  if (!args.out.empty()) {
    std::cout << "\nresults in " << args.out << "/ (timeline.json, "
              << (result.robot ? "joints.csv, " : "") << "poses.csv)\n";
  }
}

}  // namespace

void AddReplayCommand(CLI::App& app) {
  auto args = std::make_shared<ReplayArguments>();
  CLI::App* replay = app.add_subcommand(
      "replay",
      "Replay one sequence with dynamics on: the robot along each task's joint path, the part\n"
      "held, released, snapped onto its assembled pose and the world settled, task after task;\n"
      "a timeline of events, and the joints and part poses over time as CSV");
  replay->add_option("SCENE", args->scene, "Scene folder or scene.yaml")
      ->required()
      ->check(CLI::ExistingPath);
  replay->add_option("--sequence", args->sequence,
                     "The sequence: part ids separated by spaces (default: the taught order)");
  replay->add_option("--out", args->out, "Write timeline.json, joints.csv and poses.csv here");
  CLI::Option* rate =
      replay->add_option("--rate", args->rate_hz,
                         "Records per second of simulated time (default: at the trace's samples)");
  rate->check(Positive());
  replay->add_flag("--json", args->json, "Print timeline.json");
  replay->callback([args, rate] {
    args->rate_given = rate->count() > 0;
    RunReplay(*args);
  });
}

}  // namespace asmv::cli
