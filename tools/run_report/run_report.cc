#include "tools/run_report/run_report.h"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

#include "sim/render/filmstrip.h"
#include "sim/render/png_file.h"
#include "sim/render/scene_snapshot.h"
#include "tools/base/file_read.h"
#include "tools/base/atomic_file.h"
#include "tools/base/error.h"
#include "tools/base/log.h"
#include "tools/report/plan_report.h"
#include "tools/report/validation_json.h"

extern char** environ;

namespace asmv::run_report {
namespace {

namespace fs = std::filesystem;
using report::Json;

std::string ReadText(const fs::path& path, const std::string& run_dir) {
  std::optional<std::string> text = ReadFileBytes(path.string());
  if (!text) {
    throw Error(path.string() + ": missing; " + run_dir +
                " is not the folder of a finished `asmv run`");
  }
  return std::move(*text);
}

Json ParseJson(const std::string& text, const std::string& where) {
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {
    throw Error(where + ": not valid JSON: " + e.what());
  }
}

// `json` is an object with every one of `keys`.
void RequireKeys(const Json& json, std::initializer_list<const char*> keys,
                 const std::string& where) {
  if (!json.is_object()) throw Error(where + ": expected a JSON object");
  for (const char* key : keys) {
    if (!json.contains(key)) throw Error(where + ": no \"" + key + "\"");
  }
}

// The pictures of a report: one renderer and one camera for every sequence, so that the
// steps of all filmstrips line up.
class Pictures {
 public:
  Pictures(const sim::PlanResult& plan, const render::ImageSize& size)
      : plan_(plan), scene_(*plan.scene), size_(size) {
    renderer_.CheckSize(size_);
    X_WP_.assign(scene_.parts.size(), std::nullopt);
    for (const sim::TaskReplay& task : plan_.replay.tasks) X_WP_[task.scene_part] = task.X_WP_final;
    for (size_t k = 0; k < scene_.parts.size(); ++k)
      index_[scene_.parts[k].id] = static_cast<int>(k);
    render::SceneView whole;
    whole.workstation = false;
    whole.X_WP = X_WP_;
    camera_ = Frame(whole);
  }

  /// The filmstrip of a validation row: step k shows the parts of steps 0..k at their
  /// assembled poses, step k's part highlighted; a failed sequence ends at its failing step,
  /// drawn with what fails marked (render::RenderSequenceFilmstrip). PNGs and captions.
  std::pair<std::vector<std::string>, std::vector<std::string>> SequenceFilmstrip(
      const Json& row, const std::string& where) {
    std::vector<planner::Vertex> sequence;
    for (const Json& id : row["sequence"]) sequence.push_back(Task(id));
    sim::SequenceVerdict verdict;
    sim::PlacementCheck check;
    if (row["verdict"] != "valid") {
      check = report::FailingCheckFromRow(row, where);
      verdict.verdict = check.verdict;
      verdict.step = row["step"].get<int>();
      verdict.part = Task(row["part"]).value();
      verdict.check = &check;
    }
    render::FilmstripOptions options;
    options.size = size_;
    options.camera = camera_;
    const render::Filmstrip strip =
        render::RenderSequenceFilmstrip(renderer_, scene_, plan_.replay, sequence, &verdict, options);
    std::vector<std::string> pngs;
    std::vector<std::string> captions;
    for (const render::FilmstripFrame& frame : strip.frames) {
      pngs.push_back(render::EncodePng(frame.image));
      captions.push_back(frame.caption);
    }
    return {std::move(pngs), std::move(captions)};
  }

  /// The pair of a sweep constraint: the moving part (highlighted) where its task was at
  /// `sample` and, for a robot sweep, the robot there too; the other part at its final pose.
  std::string Collision(const std::string& before, const std::string& after, int sample,
                        const std::string& moving_body) {
    const sim::TaskReplay* task = nullptr;
    for (const sim::TaskReplay& t : plan_.replay.tasks) {
      if (t.part == before) task = &t;
    }
    if (!task || task->X_WP.empty()) throw Error(scene_.path + ": no task moves '" + before + "'");
    const size_t s =
        std::clamp<long>(sample - task->first_sample, 0, static_cast<long>(task->X_WP.size()) - 1);
    render::SceneView frame;
    frame.X_WP.assign(scene_.parts.size(), std::nullopt);
    frame.X_WP[task->scene_part] = task->X_WP[s];
    const int other = Index(after);
    frame.X_WP[other] = X_WP_[other];
    frame.highlight = task->scene_part;
    frame.workstation = false;
    const render::Camera camera = Frame(frame);
    if (moving_body != before && scene_.robot && s < task->q.size()) {
      if (!robot_)
        robot_ =
            std::make_shared<const render::RobotGeometry>(render::MakeRobotGeometry(*scene_.robot));
      frame.robot = robot_;
      frame.q = task->q[s];
    }
    return Draw(frame, camera);
  }

 private:
  int Index(const Json& id) const {
    const auto found = index_.find(id.get<std::string>());
    if (found == index_.end())
      throw Error(scene_.path + ": no part '" + id.get<std::string>() + "' in the scene");
    return found->second;
  }
  // The replay task (vertex) placing part `id`.
  planner::Vertex Task(const Json& id) const {
    const int part = Index(id);
    for (size_t k = 0; k < plan_.replay.tasks.size(); ++k) {
      if (plan_.replay.tasks[k].scene_part == part) return planner::Vertex(static_cast<int>(k));
    }
    throw Error(scene_.path + ": no task places '" + id.get<std::string>() + "'");
  }
  render::Camera Frame(const render::SceneView& view) const {
    return render::SceneCameraFraming(scene_.camera,
                                      render::BoundingBox(render::SceneSnapshot(scene_, view)),
                                      size_, render::kDefaultVerticalFovRad);
  }
  std::string Draw(const render::SceneView& view, const render::Camera& camera) {
    return render::EncodePng(
        renderer_.Render(render::SceneSnapshot(scene_, view), camera, size_, {}));
  }

  const sim::PlanResult& plan_;
  const sim::Scene& scene_;
  render::ImageSize size_;
  render::Renderer renderer_;
  std::vector<std::optional<Eigen::Isometry3d>> X_WP_;  // final poses, Scene::parts order
  std::map<std::string, int> index_;
  render::Camera camera_;
  std::shared_ptr<const render::RobotGeometry> robot_;
};

// Runs `dot -Tsvg` on dot_path into svg_path (through a temporary file). False when the
// program is not found; throws asmv::Error when it fails.
bool RunDot(const std::string& dot, const fs::path& dot_path, const fs::path& svg_path) {
  const std::string temporary = svg_path.string() + ".tmp";
  std::vector<std::string> args = {dot, "-Tsvg", "-o", temporary, dot_path.string()};
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, dot.c_str(), nullptr, nullptr, argv.data(), environ);
  if (spawned == ENOENT) return false;
  if (spawned != 0) throw Error("cannot run " + dot + ": " + std::strerror(spawned));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    fs::remove(temporary);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127) return false;
    throw Error(dot + " -Tsvg " + dot_path.string() + ": failed (status " + std::to_string(status) +
                ")");
  }
  fs::rename(temporary, svg_path);
  return true;
}

void Progress(const ReportOptions& options, const std::string& line) {
  if (options.progress) options.progress(line);
}

}  // namespace

RunData MakeRunData(const sim::PlanResult& plan, const run::ValidationOutputs& outputs) {
  return {report::PlanJson(plan, false), outputs.summary, outputs.rows, outputs.run};
}

RunData ReadRunData(const std::string& run_dir) {
  const fs::path dir(run_dir);
  if (!fs::is_directory(dir)) throw Error(run_dir + ": no such folder");
  const fs::path validation = dir / kValidationDir;
  RunData data;
  const fs::path plan = dir / kPlanFile;
  data.plan = ParseJson(ReadText(plan, run_dir), plan.string());
  RequireKeys(data.plan, {"parts", "matrix", "constraints", "geometric_checks", "inferred"},
              plan.string());
  const fs::path summary = validation / "summary.json";
  data.summary = ParseJson(ReadText(summary, run_dir), summary.string());
  RequireKeys(data.summary, {"scene", "selection", "counts", "taught", "feasible_sequences"},
              summary.string());
  const fs::path run = validation / "run.json";
  data.run = ParseJson(ReadText(run, run_dir), run.string());
  RequireKeys(data.run, {"timings_s", "jobs"}, run.string());
  const fs::path sequences = validation / "sequences.jsonl";
  std::istringstream lines(ReadText(sequences, run_dir));
  int line_number = 0;
  for (std::string line; std::getline(lines, line);) {
    ++line_number;
    if (line.empty()) continue;
    const std::string where = sequences.string() + ":" + std::to_string(line_number);
    data.rows.push_back(ParseJson(line, where));
    RequireKeys(data.rows.back(), {"rank", "sequence", "verdict", "step", "part", "cause"}, where);
  }
  return data;
}

void WriteReport(const sim::PlanResult& plan, const RunData& data, const std::string& run_dir,
                 const ReportOptions& options) {
  const fs::path dir(run_dir);
  fs::remove(dir / kIndexFile);
  fs::remove_all(dir / kImagesDir);
  fs::remove(dir / kPrecedenceSvg);
  fs::create_directories(dir / kImagesDir);

  report::HtmlReportInput input{data.plan, data.summary, data.rows, data.run, {}, {}, {}, {}};
  std::vector<std::pair<std::string, std::string>> files;
  const auto add = [&files, &dir](const std::string& name, std::string bytes) {
    files.emplace_back((dir / name).string(), std::move(bytes));
    return name;
  };
  Pictures pictures(plan, options.frame_size);

  Progress(options, "drawing the constraints found by sweeps");
  const Json& constraints = data.plan["constraints"];
  input.constraint_images.resize(constraints.size());
  for (size_t k = 0; k < constraints.size(); ++k) {
    const Json& c = constraints[k];
    if (c["kind"] != "direct" || !c["evidence"].contains("moving_body")) continue;
    const Json& evidence = c["evidence"];
    input.constraint_images[k] =
        add(std::string(kImagesDir) + "/constraint_" + std::to_string(k) + ".png",
            pictures.Collision(c["before"].get<std::string>(), c["after"].get<std::string>(),
                               evidence["sample"].get<int>(),
                               evidence["moving_body"].get<std::string>()));
  }

  // Filmstrips of the first failed sequences and of the first valid ones, in row order.
  int failed = 0;
  int valid = 0;
  for (size_t row = 0; row < data.rows.size(); ++row) {
    const bool is_valid = data.rows[row]["verdict"] == "valid";
    int& drawn = is_valid ? valid : failed;
    if (drawn >= (is_valid ? options.valid_filmstrips : options.failed_filmstrips)) continue;
    ++drawn;
    Progress(options, "drawing sequence #" + std::to_string(row));
    report::HtmlFilmstrip strip{row, {}, {}};
    const std::string where = (dir / kValidationDir / "sequences.jsonl").string() + ":" +
                              std::to_string(row + 1);
    auto [pngs, captions] = pictures.SequenceFilmstrip(data.rows[row], where);
    strip.captions = std::move(captions);
    for (size_t s = 0; s < pngs.size(); ++s) {
      strip.images.push_back(add(std::string(kImagesDir) + "/sequence_" + std::to_string(row) +
                                     "_step_" + std::to_string(s) + ".png",
                                 pngs[s]));
    }
    input.filmstrips.push_back(std::move(strip));
  }
  add(kPrecedenceDot, report::PrecedenceDot(data.plan));
  WriteFilesAtomically(files);

  Progress(options, "drawing the precedence graph");
  if (RunDot(options.dot, dir / kPrecedenceDot, dir / kPrecedenceSvg)) {
    input.precedence_svg = kPrecedenceSvg;
  } else {
    log::Warning("Graphviz '" + options.dot +
                 "' not found: the report has no precedence graph "
                 "(install the Debian package graphviz); " +
                 (dir / kPrecedenceDot).string() + " holds it in DOT");
  }
  input.data_files = {kPlanFile,
                      "validation/summary.json",
                      "validation/sequences.jsonl",
                      "validation/lattice.jsonl",
                      "validation/run.json",
                      kPrecedenceDot};
  WriteFileAtomically((dir / kIndexFile).string(), report::HtmlReport(input));
}

}  // namespace asmv::run_report
