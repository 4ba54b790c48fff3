// asmv teach auto: keyframes from the assembled poses alone, by assembly-by-disassembly.

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "sim/scene.h"
#include "sim/scene_writer.h"
#include "sim/teach_auto.h"
#include "sim/trace_synth.h"
#include "tools/asmv/cache_dir.h"
#include "tools/asmv/commands.h"
#include "tools/base/atomic_file.h"
#include "tools/base/number_format.h"

namespace asmv::cli {
namespace {

namespace fs = std::filesystem;

struct TeachArguments {
  std::string scene;
  std::string robot;
  std::string output;
};

void RunTeachAuto(const TeachArguments& args) {
  const auto started = std::chrono::steady_clock::now();
  const sim::Scene scene = sim::LoadScene(sim::SceneFilePath(args.scene));
  sim::TeachOptions options;
  options.robot_urdf =
      args.robot.empty() ? std::string(ASMV_SHIPPED_ROBOT) : fs::absolute(args.robot).string();
  options.decomposition.cache_dir = CacheDirectory();
  sim::TeachResult taught = sim::TeachAuto(scene, options);
  const fs::path folder = fs::absolute(scene.path).parent_path();
  const std::string keyframes =
      args.output.empty() ? (folder / "keyframes.yaml").string() : args.output;
  taught.scene.keyframes_path = fs::absolute(keyframes).string();
  if (taught.scene.trace_path.empty())
    taught.scene.trace_path = fs::absolute(folder / "trace.yaml").string();
  taught.scene.directory = fs::absolute(folder).string();

  std::vector<std::string> comments = {
      "Taught by `asmv teach auto` from the assembled poses (assembly by disassembly).",
      "Removals, last first, reversed into these insertions:"};
  for (auto it = taught.removals.rbegin(); it != taught.removals.rend(); ++it) {
    std::string line = "  " + it->part + ": leaves";
    for (size_t m = 0; m < it->moves.size(); ++m) {
      line += std::string(m == 0 ? "" : ", then") + " along " +
              sim::FormatYamlTriple(it->moves[m].direction_W, 3) + " (" + it->moves[m].source +
              ") for " + Significant(it->moves[m].distance_m, 4) + " m";
    }
    if (it->lift_m > 0) line += ", then up " + Significant(it->lift_m, 4) + " m";
    comments.push_back(line);
  }
  comments.push_back("Grasps, in insertion order:");
  for (const sim::TaughtGrasp& grasp : taught.grasps) {
    std::string line = "  " + grasp.part + ": across " + Significant(grasp.width_m, 4) + " m";
    if (grasp.radius_m > 0)
      line += " (a cylinder of radius " + Significant(grasp.radius_m, 4) + " m)";
    line += ", closing along " + sim::FormatYamlTriple(grasp.closing_W, 3) +
            ", approaching along " + sim::FormatYamlTriple(grasp.approach_W, 3) + " (" +
            std::to_string(grasp.tried) + " candidates refused before it";
    if (grasp.clear_of_every_part) line += ", the fingers clear of every other part";
    line += ")";
    if (!grasp.modelled_fingers_meet.empty()) {
      line +=
          "; no candidate keeps the fingers as plan and validate model them (the pads on "
          "the part) clear: they meet " +
          grasp.modelled_fingers_meet;
    }
    comments.push_back(line);
  }
  sim::SceneWriteOptions write;
  write.header_comments = {
      "Scene taught by `asmv teach auto`: parts in insertion order, robot, mates",
      "turned so that each part mates onto parts inserted before it."};
  // The trace a demonstration of these keyframes would give, as `asmv trace synth` makes it
  // from the keyframe file (read back, so the numbers are the file's to the bit), so that
  // `asmv plan` and `asmv run` can follow at once. The scene file last: it points at the rest.
  const std::string keyframes_yaml = sim::FormatKeyframesYaml(taught.keyframes, comments);
  std::vector<std::pair<std::string, std::string>> files = sim::SynthesizedTraceFiles(
      sim::ParseKeyframes(keyframes_yaml, keyframes), {}, taught.scene.trace_path);
  files.insert(files.begin(), {keyframes, keyframes_yaml});
  files.emplace_back(scene.path, sim::FormatSceneYaml(taught.scene, write));
  const bool replaces_trace = fs::exists(taught.scene.trace_path);
  WriteFilesAtomically(files);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::cout << "taught " << taught.keyframes.tasks.size() << " parts in " << Fixed(seconds, 1)
            << " s:";
  for (const sim::KeyframeTask& task : taught.keyframes.tasks) std::cout << " " << task.part;
  std::cout << "\n";
  for (size_t k = 2; k < comments.size(); ++k) std::cout << comments[k] << "\n";
  std::cout << "wrote " << keyframes << ", " << taught.scene.trace_path << " (with its CSVs) and "
            << scene.path << "\n";
  if (replaces_trace) {
    std::cout << "the scene's earlier trace " << taught.scene.trace_path
              << " is replaced by the taught one\n";
  }
}

}  // namespace

void AddTeachCommand(CLI::App& app) {
  CLI::App* teach = app.add_subcommand("teach", "Teach a scene without a demonstration");
  teach->require_subcommand(1);
  auto args = std::make_shared<TeachArguments>();
  CLI::App* automatic = teach->add_subcommand(
      "auto", "Keyframes from the assembled poses by assembly-by-disassembly; updates the scene");
  automatic->add_option("SCENE", args->scene, "scene.yaml or its folder")->required();
  automatic->add_option("--robot", args->robot,
                        "URDF of the robot for a scene without one (default: the shipped UR5e "
                        "with its gripper)");
  automatic->add_option("-o,--output", args->output,
                        "Keyframe file to write (default: keyframes.yaml beside the scene)");
  automatic->callback([args] { RunTeachAuto(*args); });
}

}  // namespace asmv::cli
