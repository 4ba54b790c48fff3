// asmv plan: precedence constraints, the deduction matrix and the feasible sequences of a
// scene, from its geometry and its teaching trace.

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "planner/assembly_tree.h"
#include "planner/deduction.h"
#include "tools/base/error.h"
#include "planner/precedence_file.h"
#include "planner/sequence_count.h"
#include "sim/replay.h"
#include "sim/scene.h"
#include "sim/sweep_oracle.h"
#include "sim/trace.h"
#include "tools/asmv/commands.h"
#include "tools/asmv/planner_report.h"
#include "tools/base/constants.h"
#include "tools/base/number_format.h"
#include "tools/base/atomic_file.h"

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
};

// Wall time per phase, in the order run.
class Phases {
 public:
  void Done(const std::string& name) {
    const auto now = std::chrono::steady_clock::now();
    phases_.push_back({name, std::chrono::duration<double>(now - last_).count()});
    last_ = now;
  }
  const std::vector<std::pair<std::string, double>>& list() const { return phases_; }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
  std::vector<std::pair<std::string, double>> phases_;
};

std::string ScenePath(const std::string& argument) {
  if (std::filesystem::is_directory(argument)) return (std::filesystem::path(argument) / "scene.yaml").string();
  return argument;
}

// Unreachable samples and releases that line up with nothing stop the plan: its
// constraints would rest on a motion the robot cannot make or a part left nowhere.
void RequireUsableReplay(const sim::ReplayResult& replay, const sim::Scene& scene, const std::string& trace_path) {
  for (const sim::TaskReplay& task : replay.tasks) {
    const std::string name = trace_path + ": task " + std::to_string(task.part_index) + " (" + task.part + ")";
    if (!task.unreachable.empty()) {
      std::string list;
      for (size_t k = 0; k < task.unreachable.size() && k < 5; ++k) {
        list += (k ? ", " : "") + std::to_string(task.unreachable[k].index) + " (t = " +
                Fixed(task.unreachable[k].t_s, 3) + " s)";
      }
      if (task.unreachable.size() > 5) list += ", ...";
      throw Error(name + ": " + std::to_string(task.unreachable.size()) +
                  " sample(s) unreachable by the robot: " + list);
    }
    if (task.mates.empty()) {
      const int release = task.first_sample + static_cast<int>(task.X_WP.size()) - 2;
      std::string message = name + ": the release at sample " + std::to_string(release) + " (t = " +
                            Fixed(task.time_s.back(), 3) + " s) lines up with no free reference frame within " +
                            Fixed(scene.physics.alignment_distance_m * 1000, 1) + " mm and " +
                            Fixed(scene.physics.alignment_angle_rad * 180 / kPi, 1) + " deg";
      if (task.miss && !task.miss->reference_frame.empty()) {
        message += "; nearest: " + task.part + "." + task.miss->alignment_frame + " to " +
                   task.miss->reference_owner_name + "." + task.miss->reference_frame + ", " +
                   Fixed(task.miss->distance_m * 1000, 2) + " mm and " + Fixed(task.miss->angle_rad * 180 / kPi, 2) +
                   " deg apart";
      } else {
        message += " (the part has no alignment frame, or every reference frame is taken)";
      }
      throw Error(message);
    }
  }
}

Json MatesJson(const sim::ReplayResult& replay) {
  Json mates = Json::array();
  for (const sim::TaskReplay& task : replay.tasks) {
    for (const sim::Mate& mate : task.mates) {
      Json m;
      m["part"] = task.part;
      m["alignment_frame"] = mate.alignment_frame;
      m["reference_part"] = mate.reference_owner_name;
      m["reference_frame"] = mate.reference_frame;
      m["release_distance_m"] = mate.distance_m;
      m["release_angle_rad"] = mate.angle_rad;
      mates.push_back(std::move(m));
    }
  }
  return mates;
}

void RunPlan(const PlanArguments& args) {
  Phases phases;
  const sim::Scene scene = sim::LoadScene(ScenePath(args.scene));
  if (scene.trace_path.empty()) throw Error(scene.path + ": the scene names no trace (key 'trace')");
  phases.Done("scene");
  sim::TraceLoadOptions trace_options;
  for (const sim::ScenePart& part : scene.parts) trace_options.known_parts.push_back(part.id);
  const sim::Trace trace = sim::LoadTrace(scene.trace_path, trace_options);
  phases.Done("trace");
  sim::ReplayOptions replay_options;
  for (const sim::ScenePart& part : scene.parts) {
    replay_options.part_shapes.push_back(sim::PartCollisionShapes(part, replay_options.decomposition));
  }
  phases.Done("collision shapes");
  const sim::ReplayResult replay = sim::Replay(scene, trace, replay_options);
  RequireUsableReplay(replay, scene, scene.trace_path);
  phases.Done("replay");
  sim::SweepOracleOptions oracle_options;
  oracle_options.robot_sweeps = args.robot_sweeps;
  oracle_options.threads = args.threads;
  sim::SweepOracle oracle(scene, replay, oracle_options);
  phases.Done("sweeps");
  const int n = static_cast<int>(replay.tasks.size());
  planner::DeductionOptions deduction_options;
  deduction_options.check_all = args.check_all;
  const planner::DeductionResult deduction = planner::Deduce(n, oracle, deduction_options);
  phases.Done("deduction");
  const planner::PrecedenceGraph graph = deduction.Graph();
  const planner::SequenceCount count = planner::CountSequences(graph);
  std::vector<std::vector<planner::Vertex>> sequences;
  const planner::AssemblyTree tree(graph);
  auto cursor = tree.Begin();
  while (!cursor.done() && (args.limit == 0 || static_cast<int>(sequences.size()) < args.limit)) {
    sequences.emplace_back(cursor.sequence().begin(), cursor.sequence().end());
    if (!cursor.Next()) break;
  }
  phases.Done("sequences");

  std::vector<std::string> parts;
  for (const sim::TaskReplay& task : replay.tasks) parts.push_back(task.part);
  if (!args.export_precedence.empty()) {
    planner::PrecedenceSpec spec;
    spec.parts = parts;
    for (const auto& [cell, answer] : deduction.answers) {
      if (answer.holds && deduction.at(cell.first, cell.second) == planner::kDirect) {
        spec.direct.push_back({cell.first, cell.second, answer.reason, answer.detail, ""});
      }
    }
    WriteFileAtomically(args.export_precedence, planner::FormatPrecedence(spec));
  }

  if (args.json) {
    Json out = DeductionJson(deduction, parts);
    out["mates"] = MatesJson(replay);
    out["warnings"] = replay.warnings;
    AddCountJson(count, out);
    Json list = Json::array();
    for (const auto& s : sequences) list.push_back(SequenceJson(s, parts));
    out["sequences"] = std::move(list);
    out["sweeps"] = oracle.sweeps();
    out["casts"] = oracle.casts();
    if (args.timings) {
      Json t = Json::object();
      for (const auto& [name, seconds] : phases.list()) t[name] = seconds;
      out["timings_s"] = std::move(t);
    }
    std::cout << out.dump(2) << '\n';
    return;
  }
  std::cout << MatrixTable(deduction, parts) << "\nconstraints:\n" << ConstraintList(deduction, parts) << "\nmates:\n";
  for (const sim::TaskReplay& task : replay.tasks) {
    for (const sim::Mate& mate : task.mates) {
      std::cout << "  " << task.part << "." << mate.alignment_frame << " -> " << mate.reference_owner_name << "."
                << mate.reference_frame << " (released " << Fixed(mate.distance_m * 1000, 2) << " mm, "
                << Fixed(mate.angle_rad * 180 / kPi, 2) << " deg off)\n";
    }
  }
  if (!replay.warnings.empty()) {
    std::cout << "\nwarnings:\n";
    for (const std::string& w : replay.warnings) std::cout << "  " << w << '\n';
  }
  std::cout << "\nfeasible sequences: " << CountText(count) << '\n';
  for (size_t k = 0; k < sequences.size(); ++k) std::cout << k << "  " << SequenceText(sequences[k], parts) << '\n';
  if (args.timings) {
    std::cout << "\ntimings:\n";
    for (const auto& [name, seconds] : phases.list()) std::cout << "  " << name << ": " << Fixed(seconds, 3) << " s\n";
    std::cout << "  sweeps made: " << oracle.sweeps() << ", convex casts: " << oracle.casts() << '\n';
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
      ->check(CLI::NonNegativeNumber);
  plan->add_flag("--check-all", args->check_all, "Ask the geometry about every cell, even those inferable");
  plan->add_flag("--robot-sweeps", args->robot_sweeps,
                 "Also derive constraints from the arm and gripper sweeping a later part's final pose");
  plan->add_option("--export-precedence", args->export_precedence, "Write the direct constraints as a precedence file");
  plan->add_flag("--timings", args->timings, "Report the wall time of each phase");
  plan->add_option("--threads", args->threads, "Sweep worker threads (0: one per core); results do not depend on it")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  plan->callback([args] { RunPlan(*args); });
}

}  // namespace asmv::cli
