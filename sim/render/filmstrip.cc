#include "sim/render/filmstrip.h"

#include <algorithm>
#include <memory>
#include <string>
#include <utility>

#include "planner/part_set.h"
#include "sim/render/scene_snapshot.h"
#include "tools/base/error.h"
#include "tools/base/number_format.h"

namespace asmv::render {
namespace {

using Poses = std::vector<std::optional<Eigen::Isometry3d>>;

// Colour names for captions.
constexpr const char* kFailingName = "red";
constexpr const char* kBlockerName = "yellow";
constexpr const char* kMovedName = "magenta";

// The views side by side, left to right (all of one height), the first column of each but
// the first in `divider`.
Image SideBySide(const std::vector<Image>& views, const Rgb& divider) {
  Image image;
  image.height = views.front().height;
  for (const Image& view : views) image.width += view.width;
  image.rgb.resize(static_cast<size_t>(3) * image.width * image.height);
  int x0 = 0;
  for (const Image& view : views) {
    for (int y = 0; y < view.height; ++y) {
      std::copy_n(view.rgb.begin() + static_cast<size_t>(3) * y * view.width, 3 * view.width,
                  image.rgb.begin() + static_cast<size_t>(3) * (y * image.width + x0));
    }
    if (x0 > 0) {
      for (int y = 0; y < image.height; ++y) {
        std::uint8_t* pixel = &image.rgb[static_cast<size_t>(3) * (y * image.width + x0)];
        pixel[0] = divider.r, pixel[1] = divider.g, pixel[2] = divider.b;
      }
    }
    x0 += view.width;
  }
  return image;
}

// The failing frame's colours: every part in kContextColour, the marked objects in theirs.
void ColourMarks(RenderScene& snapshot, const std::vector<FilmstripMark>& marks) {
  for (RenderObject& object : snapshot.objects) {
    if (object.id < kWorkstationId) object.colour = kContextColour;
  }
  // Later marks win: a part that fails and moves is in kMovedColour after the settle only,
  // which the caller says by the marks it passes.
  for (const FilmstripMark& mark : marks) {
    for (RenderObject& object : snapshot.objects) {
      if (object.id == mark.object) object.colour = mark.colour;
    }
  }
}

std::string MarkText(const FilmstripMark& mark) {
  std::string text = mark.name;
  if (mark.kind == FilmstripMark::Kind::kMoved) {
    text += " (" + Fixed(mark.drift_m * kMmPerM, 1) + " mm, " + Fixed(mark.tilt_deg, 1) + " deg)";
  }
  return text;
}

// "a, b and c".
std::string Names(const std::vector<std::string>& names) {
  std::string text;
  for (size_t k = 0; k < names.size(); ++k) {
    if (k > 0) text += k + 1 == names.size() ? " and " : ", ";
    text += names[k];
  }
  return text;
}

class FilmstripMaker {
 public:
  FilmstripMaker(Renderer& renderer, const sim::Scene& scene, const sim::ReplayResult& replay,
                 std::span<const planner::Vertex> sequence, const FilmstripOptions& options)
      : renderer_(renderer),
        scene_(scene),
        replay_(replay),
        sequence_(sequence),
        options_(options),
        assembled_(scene.parts.size()) {
    const int n = static_cast<int>(replay.tasks.size());
    std::vector<bool> seen(n, false);
    bool every_task_once = static_cast<int>(sequence.size()) == n;
    for (planner::Vertex v : sequence) {
      if (v.value() < 0 || v.value() >= n || seen[v.value()]) {
        every_task_once = false;
        break;
      }
      seen[v.value()] = true;
    }
    if (!every_task_once) {
      throw Error(scene.path + ": a filmstrip needs a sequence of each of the " +
                  std::to_string(n) + " tasks once");
    }
    for (const sim::TaskReplay& task : replay.tasks) assembled_[task.scene_part] = task.X_WP_final;
    if (options.q.size() > 0 && !scene.robot) {
      throw Error(scene.path +
                  ": the filmstrip draws the robot at given joint values, but the "
                  "scene has none");
    }
    camera_ = options.camera ? *options.camera : DefaultCamera();
  }

  Filmstrip Make(const sim::SequenceVerdict* verdict) {
    const bool fails = verdict && verdict->verdict != sim::Verdict::kValid;
    const int n = static_cast<int>(sequence_.size());
    if (fails && (verdict->step < 0 || verdict->step >= n ||
                  sequence_[verdict->step].value() != verdict->part)) {
      throw Error(scene_.path + ": the verdict's failing step " + std::to_string(verdict->step) +
                  " is not a step of the sequence placing task " + std::to_string(verdict->part));
    }
    Filmstrip strip;
    strip.camera = camera_;
    strip.size = options_.size;
    const int last = fails ? verdict->step : n - 1;
    for (int k = 0; k <= last; ++k) {
      FilmstripFrame frame;
      frame.step = k;
      frame.scene_part = Task(k).scene_part;
      frame.part = Task(k).part;
      if (fails && k == last) {
        frame.verdict = verdict->verdict;
        FailingFrame(*verdict, frame);
      } else {
        PlainFrame(verdict != nullptr, frame);
      }
      std::vector<Image> images;
      for (const FilmstripView& view : frame.views) {
        images.push_back(renderer_.Render(view.scene, camera_, options_.size, options_.shade));
      }
      frame.image = SideBySide(images, options_.shade.edge_colour);
      strip.frames.push_back(std::move(frame));
    }
    return strip;
  }

 private:
  // The scene's robot, made on first use.
  std::shared_ptr<const RobotGeometry> Robot() const {
    if (!robot_) robot_ = std::make_shared<const RobotGeometry>(MakeRobotGeometry(*scene_.robot));
    return robot_;
  }

  const sim::TaskReplay& Task(int step) const { return replay_.tasks[sequence_[step].value()]; }

  Camera DefaultCamera() const {
    SceneView whole = View(Poses(assembled_.begin(), assembled_.end()));
    whole.workstation = false;
    return FrameBox(BoundingBox(SceneSnapshot(scene_, whole)), kDefaultViewDirection_W,
                    options_.size, options_.vertical_fov_rad);
  }

  // The parts of steps 0..last at their assembled poses.
  Poses PlacedThrough(int last) const {
    Poses X_WP(scene_.parts.size());
    for (int s = 0; s <= last; ++s) X_WP[Task(s).scene_part] = assembled_[Task(s).scene_part];
    return X_WP;
  }

  SceneView View(Poses X_WP) const {
    SceneView view;
    view.X_WP = std::move(X_WP);
    if (options_.q.size() > 0) {
      view.robot = Robot();
      view.q = options_.q;
    }
    return view;
  }

  void PlainFrame(bool judged, FilmstripFrame& frame) const {
    SceneView view = View(PlacedThrough(frame.step));
    view.highlight = frame.scene_part;
    frame.views.push_back({"as placed", SceneSnapshot(scene_, view)});
    frame.caption = "step " + std::to_string(frame.step) + " (" + frame.part +
                    "): " + (judged ? "valid, " : "") + "the step's part in orange";
  }

  void FailingFrame(const sim::SequenceVerdict& verdict, FilmstripFrame& frame) {
    frame.caption = "step " + std::to_string(frame.step) + " (" + frame.part +
                    "): " + sim::VerdictName(verdict.verdict);
    if (verdict.check && !verdict.check->cause.empty())
      frame.caption += ", " + verdict.check->cause;
    frame.marks.push_back(
        {FilmstripMark::Kind::kFailing, frame.scene_part, frame.part, kFailingColour});
    if (verdict.verdict == sim::Verdict::kBlocked && verdict.check && verdict.check->contact) {
      BlockedFrame(*verdict.check->contact, frame);
    } else if (verdict.verdict == sim::Verdict::kUnstable) {
      UnstableFrame(frame);
    } else {
      RenderScene snapshot = SceneSnapshot(scene_, View(PlacedThrough(frame.step)));
      ColourMarks(snapshot, frame.marks);
      frame.views.push_back({"as placed", std::move(snapshot)});
      frame.caption += "; " + frame.part + " in " + kFailingName;
    }
  }

  void BlockedFrame(const sim::BlockingContact& contact, FilmstripFrame& frame) {
    const sim::TaskReplay& task = Task(frame.step);
    const int path =
        std::clamp(contact.sample - task.first_sample, 0, static_cast<int>(task.X_WP.size()) - 1);
    Poses X_WP = PlacedThrough(frame.step);
    X_WP[frame.scene_part] = task.X_WP[path];
    SceneView view = View(std::move(X_WP));
    if (options_.robot_at_contact && scene_.robot && path < static_cast<int>(task.q.size())) {
      view.robot = Robot();
      view.q = task.q[path];
    }
    RenderScene snapshot = SceneSnapshot(scene_, view);
    std::vector<std::string> failing = {frame.part};
    if (contact.robot) {
      for (const RenderObject& object : snapshot.objects) {
        if (object.id >= kRobotLinkId && object.name == contact.moving) {
          frame.marks.push_back(
              {FilmstripMark::Kind::kFailing, object.id, object.name, kFailingColour});
          failing.push_back("the robot's " + object.name);
        }
      }
    }
    for (int k = 0; k < static_cast<int>(scene_.parts.size()); ++k) {
      if (scene_.parts[k].id == contact.obstacle) {
        frame.marks.push_back({FilmstripMark::Kind::kBlocker, k, contact.obstacle, kBlockerColour});
      }
    }
    ColourMarks(snapshot, frame.marks);
    frame.views.push_back({"at the contact", std::move(snapshot)});
    frame.caption += "; at the contact (trace sample " + std::to_string(contact.sample) +
                     "): " + Names(failing) + " in " + kFailingName + ", " + contact.obstacle +
                     " in " + kBlockerName;
  }

  void UnstableFrame(FilmstripFrame& frame) {
    planner::PartSet parts(static_cast<int>(replay_.tasks.size()));
    for (int s = 0; s <= frame.step; ++s) parts.insert(sequence_[s]);
    const sim::StabilityOptions stability =
        options_.stability ? *options_.stability : sim::StabilityOptionsFor(scene_);
    const sim::SettledSubassembly settled =
        sim::SettleSubassembly(scene_, replay_, parts, stability);
    Poses X_WP_settled = PlacedThrough(frame.step);
    std::vector<FilmstripMark> moved;
    for (size_t b = 0; b < settled.parts.size(); ++b) {
      const sim::BodyDrift& drift = settled.result.bodies[b];
      if (!drift.moved) continue;
      const sim::TaskReplay& task = replay_.tasks[settled.parts[b].value()];
      X_WP_settled[task.scene_part] = settled.X_WP_end[b];
      FilmstripMark mark{FilmstripMark::Kind::kMoved, task.scene_part, task.part, kMovedColour};
      mark.drift_m = drift.drift_m;
      mark.tilt_deg = drift.tilt_deg;
      moved.push_back(std::move(mark));
    }
    // As placed: the failing part over any moved mark; after settling, the moved marks over it.
    std::vector<FilmstripMark> before = moved;
    before.push_back(frame.marks.front());
    RenderScene placed = SceneSnapshot(scene_, View(PlacedThrough(frame.step)));
    ColourMarks(placed, before);
    std::vector<FilmstripMark> after = frame.marks;
    after.insert(after.end(), moved.begin(), moved.end());
    RenderScene settled_scene = SceneSnapshot(scene_, View(std::move(X_WP_settled)));
    ColourMarks(settled_scene, after);
    frame.views.push_back({"as placed", std::move(placed)});
    frame.views.push_back({"after settling", std::move(settled_scene)});
    std::vector<std::string> moved_text;
    for (const FilmstripMark& mark : moved) moved_text.push_back(MarkText(mark));
    frame.caption += "; left as placed, " + frame.part + " in " + kFailingName +
                     "; right after settling " + Shortest(settled.result.simulated_time_s) +
                     " s, moved in " + kMovedName + ": " +
                     (moved_text.empty() ? std::string("none") : Names(moved_text));
    frame.marks.insert(frame.marks.end(), moved.begin(), moved.end());
  }

  Renderer& renderer_;
  const sim::Scene& scene_;
  const sim::ReplayResult& replay_;
  std::span<const planner::Vertex> sequence_;
  const FilmstripOptions& options_;
  std::vector<Eigen::Isometry3d> assembled_;  // by scene part
  mutable std::shared_ptr<const RobotGeometry> robot_;
  Camera camera_;
};

}  // namespace

const char* FilmstripMarkName(FilmstripMark::Kind kind) {
  switch (kind) {
    case FilmstripMark::Kind::kFailing:
      return "failing";
    case FilmstripMark::Kind::kBlocker:
      return "blocker";
    case FilmstripMark::Kind::kMoved:
      return "moved";
  }
  return "?";
}

Filmstrip RenderSequenceFilmstrip(Renderer& renderer, const sim::Scene& scene,
                                  const sim::ReplayResult& replay,
                                  std::span<const planner::Vertex> sequence,
                                  const sim::SequenceVerdict* verdict,
                                  const FilmstripOptions& options) {
  return FilmstripMaker(renderer, scene, replay, sequence, options).Make(verdict);
}

}  // namespace asmv::render
