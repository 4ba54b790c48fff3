// asmv render: pictures of a scene's assembly, step by step (sim/render).

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "sim/render/png_file.h"
#include "sim/render/render.h"
#include "sim/render/scene_snapshot.h"
#include "sim/scene.h"
#include "tools/asmv/cache_dir.h"
#include "tools/asmv/commands.h"
#include "tools/base/atomic_file.h"
#include "tools/asmv/number_list.h"
#include "tools/base/error.h"
#include "tools/base/log.h"
#include "tools/base/number_format.h"
#include "tools/report/sequence_file.h"

namespace asmv::cli {
namespace {

namespace fs = std::filesystem;

struct RenderArguments {
  std::string scene;
  std::string sequence;
  std::optional<int> step;
  std::string q;
  std::string size = "640x480";
  std::string camera = "auto";
  double fov_deg = 40;
  bool no_edges = false;
  std::string out;
};

render::ImageSize ParseSize(const std::string& text) {
  static const std::regex pattern("([0-9]{1,6})x([0-9]{1,6})");
  std::smatch match;
  if (!std::regex_match(text, match, pattern)) {
    throw Error("--size '" + text + "': expected WIDTHxHEIGHT in pixels, e.g. 640x480");
  }
  return {std::stoi(match[1]), std::stoi(match[2])};
}

// The taught order, or the order of --sequence: indices into Scene::parts.
std::vector<int> StepOrder(const sim::Scene& scene, const std::string& sequence) {
  std::vector<int> order;
  if (sequence.empty()) {
    for (int k = 0; k < static_cast<int>(scene.parts.size()); ++k) order.push_back(k);
    return order;
  }
  std::vector<std::string> ids;
  for (const sim::ScenePart& part : scene.parts) ids.push_back(part.id);
  const auto candidates = report::ParseCandidateSequences(sequence, "--sequence", ids);
  if (candidates.size() != 1) throw Error("--sequence: expected one sequence");
  return candidates[0].parts;
}

// --camera: "auto", a view direction (3 numbers) or an eye and a target (6 numbers, metres);
// a direction frames `box_W`.
render::Camera CameraOf(const RenderArguments& args, const Eigen::AlignedBox3d& box_W,
                        const render::ImageSize& size) {
  const double fov = args.fov_deg * kRadPerDeg;
  if (args.camera == "auto")
    return render::FrameBox(box_W, render::kDefaultViewDirection_W, size, fov);
  const Eigen::VectorXd values = ParseNumberList(args.camera, "--camera");
  if (values.size() == 3) return render::FrameBox(box_W, values, size, fov);
  if (values.size() == 6) {
    render::Camera camera;
    camera.eye_W = values.head<3>();
    camera.target_W = values.tail<3>();
    camera.vertical_fov_rad = fov;
    return camera;
  }
  throw Error("--camera '" + args.camera +
              "': expected auto, a view direction dx,dy,dz or an eye and a target "
              "ex,ey,ez,tx,ty,tz (metres), got " +
              std::to_string(values.size()) + " numbers");
}

std::string StepName(int step, int steps) {
  std::string number = std::to_string(step);
  const size_t width = std::max<size_t>(2, std::to_string(steps - 1).size());
  return "step_" + std::string(width - std::min(width, number.size()), '0') + number + ".png";
}

void RunRender(const RenderArguments& args) {
  const render::ImageSize size = ParseSize(args.size);
  render::Renderer renderer;
  renderer.CheckSize(size);
  const auto scene =
      std::make_shared<const sim::Scene>(sim::LoadScene(sim::SceneFilePath(args.scene)));
  const std::vector<int> order = StepOrder(*scene, args.sequence);
  const int steps = static_cast<int>(order.size());
  if (steps == 0) throw Error(scene->path + ": the scene has no parts to render");
  if (args.step && (*args.step < 0 || *args.step >= steps)) {
    throw Error("--step " + std::to_string(*args.step) + ": the sequence has " +
                std::to_string(steps) + " steps, 0 to " + std::to_string(steps - 1));
  }

  render::SceneView view;
  if (!args.q.empty()) {
    if (!scene->robot) throw Error(scene->path + ": --q places the robot, but the scene has none");
    view.robot =
        std::make_shared<const render::RobotGeometry>(render::MakeRobotGeometry(*scene->robot));
    view.q = ParseNumberList(args.q, "--q");
    view.robot->chain->CheckJointValues(view.q);
  }

  parts::DecompositionOptions decomposition;
  decomposition.cache_dir = CacheDirectory();
  const render::AssembledPoses poses = render::FindAssembledPoses(scene, decomposition);
  if (poses.from_replay) {
    log::Info(scene->path + ": not every part has an assembled pose; using the replay's");
  }

  // One camera for every picture: it frames the whole assembly (and the robot when shown).
  render::SceneView whole = view;
  whole.workstation = false;
  whole.X_WP.assign(poses.X_WP.begin(), poses.X_WP.end());
  const render::Camera camera =
      CameraOf(args, render::BoundingBox(render::SceneSnapshot(*scene, whole)), size);
  render::ShadeOptions shade;
  shade.edges = !args.no_edges;

  fs::create_directories(args.out);
  // The filmstrip is written all or nothing, once every picture is drawn.
  std::vector<std::pair<std::string, std::string>> files;
  std::vector<std::string> lines;
  const auto draw = [&](const render::SceneView& frame, const std::string& name,
                        const std::string& what) {
    const std::string path = (fs::path(args.out) / name).string();
    files.emplace_back(path, render::EncodePng(renderer.Render(render::SceneSnapshot(*scene, frame),
                                                              camera, size, shade)));
    lines.push_back(what + ": " + path);
  };
  for (int k = args.step.value_or(0); k <= args.step.value_or(steps - 1); ++k) {
    render::SceneView frame = view;
    frame.X_WP.assign(scene->parts.size(), std::nullopt);
    for (int s = 0; s <= k; ++s) frame.X_WP[order[s]] = poses.X_WP[order[s]];
    frame.highlight = order[k];
    draw(frame, StepName(k, steps),
         "step " + std::to_string(k) + " (" + scene->parts[order[k]].id + ")");
  }
  if (!args.step) {
    render::SceneView frame = view;
    frame.X_WP = whole.X_WP;
    draw(frame, "assembly.png", "assembly");
  }
  WriteFilesAtomically(files);
  for (const std::string& line : lines) std::cout << line << '\n';
}

}  // namespace

void AddRenderCommand(CLI::App& app) {
  auto args = std::make_shared<RenderArguments>();
  CLI::App* render = app.add_subcommand(
      "render",
      "Draw a scene's assembly as PNG pictures: each step of a sequence with the parts placed\n"
      "so far at their assembled poses and the step's part highlighted, then the whole assembly");
  render->add_option("SCENE", args->scene, "Scene folder or scene.yaml")
      ->required()
      ->check(CLI::ExistingPath);
  render->add_option(
      "--sequence", args->sequence,
      "The order of the steps: part ids separated by spaces (default: the taught order)");
  render->add_option("--step", args->step,
                     "Only step K (0-based): the parts of steps 0..K, K highlighted");
  render->add_option("--q", args->q,
                     "Draw the robot at these joint values, base to TCP (rad, m), comma-separated");
  render->add_option("--size", args->size, "Image size WIDTHxHEIGHT in pixels")
      ->capture_default_str();
  render
      ->add_option(
          "--camera", args->camera,
          "auto (looking along -0.6,-1,-0.8), a view direction dx,dy,dz framing the assembly, "
          "or an eye and a target ex,ey,ez,tx,ty,tz in metres")
      ->capture_default_str();
  render->add_option("--fov", args->fov_deg, "Vertical field of view in degrees")
      ->capture_default_str();
  render->add_flag("--no-edges", args->no_edges,
                   "Shade only, without feature and silhouette edges");
  render->add_option("-o,--out", args->out, "Folder for the PNG files (made if missing)")
      ->required();
  render->callback([args] { RunRender(*args); });
}

}  // namespace asmv::cli
