// asmv render: pictures of a scene's assembly, step by step (sim/render).

#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "sim/plan_pipeline.h"
#include "sim/render/filmstrip.h"
#include "sim/render/png_file.h"
#include "sim/render/render.h"
#include "sim/render/scene_snapshot.h"
#include "sim/scene.h"
#include "sim/validation.h"
#include "tools/asmv/cache_dir.h"
#include "tools/asmv/commands.h"
#include "tools/asmv/number_list.h"
#include "tools/base/atomic_file.h"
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
  double fov_deg = render::kDefaultVerticalFovRad * kDegPerRad;
  bool fov_given = false;  // --fov on the command line
  bool no_edges = false;
  bool validate = false;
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

// --camera: "auto" (the scene's camera, or framing automatically), a view direction (3
// numbers) or an eye and a target (6 numbers, metres); a direction frames `box_W`. --fov
// applies to a camera given here, and to the scene's when given.
render::Camera CameraOf(const RenderArguments& args, const sim::Scene& scene,
                        const Eigen::AlignedBox3d& box_W, const render::ImageSize& size) {
  const double fov = args.fov_deg * kRadPerDeg;
  std::optional<sim::SceneCamera> camera = scene.camera;
  if (args.camera != "auto") {
    const Eigen::VectorXd values = ParseNumberList(args.camera, "--camera");
    if (values.size() != 3 && values.size() != 6) {
      throw Error("--camera '" + args.camera +
                  "': expected auto, a view direction dx,dy,dz or an eye and a target "
                  "ex,ey,ez,tx,ty,tz (metres), got " +
                  std::to_string(values.size()) + " numbers");
    }
    camera = sim::SceneCamera{};
    if (values.size() == 3) {
      camera->direction_W = values.head<3>();
    } else {
      camera->eye_W = values.head<3>();
      camera->target_W = values.tail<3>();
    }
  }
  if (camera && (args.fov_given || args.camera != "auto")) camera->vertical_fov_rad = fov;
  return render::SceneCameraFraming(camera, box_W, size, fov);
}

std::string StepName(int step, int steps) {
  std::string number = std::to_string(step);
  const size_t width = std::max<size_t>(2, std::to_string(steps - 1).size());
  return "step_" + std::string(width - std::min(width, number.size()), '0') + number + ".png";
}

// What every rendering needs: the scene, its step order (indices into Scene::parts), the
// robot view of --q, the shading.
struct RenderSetup {
  render::ImageSize size;
  std::shared_ptr<const sim::Scene> scene;
  std::vector<int> order;
  render::SceneView view;  // the robot at --q, when given
  render::ShadeOptions shade;
};

RenderSetup SetUp(const RenderArguments& args, const render::Renderer& renderer,
                  std::shared_ptr<const sim::Scene> scene) {
  RenderSetup setup;
  setup.size = ParseSize(args.size);
  renderer.CheckSize(setup.size);
  setup.scene = std::move(scene);
  setup.order = StepOrder(*setup.scene, args.sequence);
  const int steps = static_cast<int>(setup.order.size());
  if (steps == 0) throw Error(setup.scene->path + ": the scene has no parts to render");
  if (args.step && (*args.step < 0 || *args.step >= steps)) {
    throw Error("--step " + std::to_string(*args.step) + ": the sequence has " +
                std::to_string(steps) + " steps, 0 to " + std::to_string(steps - 1));
  }
  if (!args.q.empty()) {
    if (!setup.scene->robot) {
      throw Error(setup.scene->path + ": --q places the robot, but the scene has none");
    }
    setup.view.robot = std::make_shared<const render::RobotGeometry>(
        render::MakeRobotGeometry(*setup.scene->robot));
    setup.view.q = ParseNumberList(args.q, "--q");
    setup.view.robot->chain->CheckJointValues(setup.view.q);
  }
  setup.shade.edges = !args.no_edges;
  return setup;
}

// One camera for every picture: it frames the whole assembly at `X_WP` (and the robot when
// shown).
render::Camera CommonCamera(const RenderArguments& args, const RenderSetup& setup,
                            const std::vector<Eigen::Isometry3d>& X_WP) {
  render::SceneView whole = setup.view;
  whole.workstation = false;
  whole.X_WP.assign(X_WP.begin(), X_WP.end());
  return CameraOf(args, *setup.scene,
                  render::BoundingBox(render::SceneSnapshot(*setup.scene, whole)), setup.size);
}

// The pictures are written all or nothing, once every one is drawn; then their paths are
// printed.
struct Output {
  std::string dir;
  std::vector<std::pair<std::string, std::string>> files;
  std::vector<std::string> lines;

  std::string Add(const std::string& name, std::string bytes, const std::string& what) {
    const std::string path = (fs::path(dir) / name).string();
    files.emplace_back(path, std::move(bytes));
    if (!what.empty()) lines.push_back(what + ": " + path);
    return path;
  }
  void Write() const {
    fs::create_directories(dir);
    WriteFilesAtomically(files);
    for (const std::string& line : lines) std::cout << line << '\n';
  }
};

void RunRender(const RenderArguments& args) {
  render::Renderer renderer;
  RenderSetup setup =
      SetUp(args, renderer,
            std::make_shared<const sim::Scene>(sim::LoadScene(sim::SceneFilePath(args.scene))));
  const sim::Scene& scene = *setup.scene;
  const int steps = static_cast<int>(setup.order.size());

  parts::DecompositionOptions decomposition;
  decomposition.cache_dir = CacheDirectory();
  const render::AssembledPoses poses = render::FindAssembledPoses(setup.scene, decomposition);
  if (poses.from_replay) {
    log::Info(scene.path + ": not every part has an assembled pose; using the replay's");
  }
  const render::Camera camera = CommonCamera(args, setup, poses.X_WP);

  Output output;
  output.dir = args.out;
  const auto draw = [&](const render::SceneView& frame, const std::string& name,
                        const std::string& what) {
    output.Add(name,
               render::EncodePng(renderer.Render(render::SceneSnapshot(scene, frame), camera,
                                                 setup.size, setup.shade)),
               what);
  };
  for (int k = args.step.value_or(0); k <= args.step.value_or(steps - 1); ++k) {
    render::SceneView frame = setup.view;
    frame.X_WP.assign(scene.parts.size(), std::nullopt);
    for (int s = 0; s <= k; ++s) frame.X_WP[setup.order[s]] = poses.X_WP[setup.order[s]];
    frame.highlight = setup.order[k];
    draw(frame, StepName(k, steps),
         "step " + std::to_string(k) + " (" + scene.parts[setup.order[k]].id + ")");
  }
  if (!args.step) {
    render::SceneView frame = setup.view;
    frame.X_WP.assign(poses.X_WP.begin(), poses.X_WP.end());
    draw(frame, "assembly.png", "assembly");
  }
  output.Write();
}

// "#rrggbb".
std::string HexColour(const render::Rgb& colour) {
  static const char* const kDigits = "0123456789abcdef";
  std::string text = "#";
  for (const std::uint8_t c : {colour.r, colour.g, colour.b}) {
    text += kDigits[c >> 4];
    text += kDigits[c & 15];
  }
  return text;
}

// --validate: the sequence judged as `asmv validate` judges it, its filmstrip with the
// failure marked, and filmstrip.json with each frame's caption and marks.
void RunValidatedRender(const RenderArguments& args) {
  using Json = nlohmann::ordered_json;
  render::Renderer renderer;
  const RenderSetup setup =
      SetUp(args, renderer,
            std::make_shared<const sim::Scene>(sim::LoadScene(sim::SceneFilePath(args.scene))));
  sim::PlanRequest request;
  request.scene = setup.scene;
  request.options.sequence_limit = 1;
  request.options.decomposition.cache_dir = CacheDirectory();
  const auto plan = std::make_shared<const sim::PlanResult>(sim::RunPlanPipeline(request));
  const sim::Scene& scene = *setup.scene;
  const int steps = static_cast<int>(setup.order.size());
  const std::shared_ptr<const sim::ReplayResult> replay(plan, &plan->replay);

  // Tasks by scene part: the sequence as the validator takes it.
  std::vector<planner::Vertex> task_of(scene.parts.size(), planner::Vertex(0));
  for (int t = 0; t < static_cast<int>(replay->tasks.size()); ++t) {
    task_of[replay->tasks[t].scene_part] = planner::Vertex(t);
  }
  std::vector<planner::Vertex> sequence;
  for (int part : setup.order) sequence.push_back(task_of[part]);
  sim::SequenceValidator validator(plan->scene, replay, plan->graph);
  const sim::SequenceVerdict verdict = validator.Judge(sequence);

  std::vector<Eigen::Isometry3d> X_WP(scene.parts.size(), Eigen::Isometry3d::Identity());
  for (const sim::TaskReplay& task : replay->tasks) X_WP[task.scene_part] = task.X_WP_final;
  render::FilmstripOptions options;
  options.size = setup.size;
  options.camera = CommonCamera(args, setup, X_WP);
  options.shade = setup.shade;
  options.q = setup.view.q;
  const render::Filmstrip strip =
      render::RenderSequenceFilmstrip(renderer, scene, *replay, sequence, &verdict, options);
  const bool fails = verdict.verdict != sim::Verdict::kValid;
  if (args.step && *args.step >= static_cast<int>(strip.frames.size())) {
    throw Error("--step " + std::to_string(*args.step) + ": the sequence fails at step " +
                std::to_string(verdict.step) + " (" + replay->tasks[verdict.part].part + ", " +
                sim::VerdictName(verdict.verdict) + "); its filmstrip ends there");
  }

  Output output;
  output.dir = args.out;
  Json frames = Json::array();
  for (const render::FilmstripFrame& frame : strip.frames) {
    if (args.step && frame.step != *args.step) continue;
    const std::string name = StepName(frame.step, steps);
    output.Add(name, render::EncodePng(frame.image),
               "step " + std::to_string(frame.step) + " (" + frame.part + ")");
    Json views = Json::array();
    for (const render::FilmstripView& view : frame.views) views.push_back(view.label);
    Json marks = Json::array();
    for (const render::FilmstripMark& mark : frame.marks) {
      Json entry = {{"kind", render::FilmstripMarkName(mark.kind)},
                    {"name", mark.name},
                    {"robot_link", mark.object >= render::kRobotLinkId},
                    {"colour", HexColour(mark.colour)}};
      if (mark.kind == render::FilmstripMark::Kind::kMoved) {
        entry["drift_m"] = mark.drift_m;
        entry["tilt_deg"] = mark.tilt_deg;
      }
      marks.push_back(std::move(entry));
    }
    frames.push_back({{"file", name},
                      {"step", frame.step},
                      {"part", frame.part},
                      {"verdict", sim::VerdictName(frame.verdict)},
                      {"caption", frame.caption},
                      {"views", std::move(views)},
                      {"marks", std::move(marks)}});
  }
  Json assembly;
  if (!fails && !args.step) {
    render::SceneView whole = setup.view;
    whole.X_WP.assign(X_WP.begin(), X_WP.end());
    output.Add("assembly.png",
               render::EncodePng(renderer.Render(render::SceneSnapshot(scene, whole), strip.camera,
                                                 setup.size, setup.shade)),
               "assembly");
    assembly = "assembly.png";
  }
  Json ids = Json::array();
  for (int part : setup.order) ids.push_back(scene.parts[part].id);
  const Json json = {{"scene", scene.path},
                     {"sequence", std::move(ids)},
                     {"verdict", sim::VerdictName(verdict.verdict)},
                     {"step", fails ? Json(verdict.step) : Json()},
                     {"part", fails ? Json(replay->tasks[verdict.part].part) : Json()},
                     {"cause", fails && verdict.check ? Json(verdict.check->cause) : Json()},
                     {"view_size", {strip.size.width, strip.size.height}},
                     {"frames", std::move(frames)},
                     {"assembly", std::move(assembly)}};
  output.Add("filmstrip.json", json.dump(2) + "\n", "");
  output.Write();
  std::cout << "verdict: " << sim::VerdictName(verdict.verdict);
  if (fails) {
    std::cout << " at step " << verdict.step << " (" << replay->tasks[verdict.part].part << ")";
    if (verdict.check) std::cout << ", " << verdict.check->cause;
  }
  std::cout << "\ncaptions: " << (fs::path(args.out) / "filmstrip.json").string() << '\n';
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
  render->add_option("--fov", args->fov_deg,
                     "Vertical field of view in degrees (default: the scene camera's, else 40)")
      ->each([args](const std::string&) { args->fov_given = true; });
  render->add_flag("--no-edges", args->no_edges,
                   "Shade only, without feature and silhouette edges");
  render->add_option("-o,--out", args->out, "Folder for the PNG files (made if missing)")
      ->required();
  render->add_flag("--validate", args->validate,
                   "Judge the sequence by physics (as asmv validate does) and mark why it fails:\n"
                   "the strip ends at the failing step, the failing part in red, its blocker in\n"
                   "yellow, parts that moved in magenta beside the step as placed; captions in\n"
                   "filmstrip.json");
  render->callback([args] { args->validate ? RunValidatedRender(*args) : RunRender(*args); });
}

}  // namespace asmv::cli
