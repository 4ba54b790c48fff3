#pragma once
// Filmstrips of validated sequences: one frame per assembly step, and on a sequence that
// fails, the failing step drawn so that it shows why: the failing part in kFailingColour,
// the blocker of a blocked step in kBlockerColour (with the robot where it stood when it
// ran in), the parts that moved on an unstable step in kMovedColour, beside the same step
// as it would have stood. The other parts of a failing frame are drawn in kContextColour,
// so that the marks are the only colours in it.
//
// Frames: W world, P part. Lengths in metres, angles in radians.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "planner/precedence_graph.h"
#include "sim/render/render.h"
#include "sim/replay.h"
#include "sim/scene.h"
#include "sim/stability.h"
#include "sim/validation.h"

namespace asmv::render {

/// Colours of a failing frame, none of them in the part palette (PartColour) nor a shade of
/// one: the part placed at the failing step; what it (or the robot placing it) ran into;
/// the parts the settle moved past the stability thresholds; every other part.
inline constexpr Rgb kFailingColour{220, 0, 0};
inline constexpr Rgb kBlockerColour{255, 200, 0};
inline constexpr Rgb kMovedColour{200, 0, 200};
inline constexpr Rgb kContextColour{176, 186, 204};

/// How a filmstrip is drawn.
struct FilmstripOptions {
  /// Size of one view; a frame with two views is twice as wide.
  ImageSize size;
  /// Unset: FrameBox of every part at its assembled pose (the workstation left out), looking
  /// along kDefaultViewDirection_W with `vertical_fov_rad`. One camera for every frame, so
  /// that steps line up.
  std::optional<Camera> camera;
  double vertical_fov_rad = kDefaultVerticalFovRad;
  ShadeOptions shade;
  /// The settle that re-creates an unstable step's end state: the validation's own.
  /// Unset: sim::StabilityOptionsFor(scene), as SequenceValidator's default.
  std::optional<sim::StabilityOptions> stability;
  /// Chain joint values (base to TCP, rad or m) to draw the scene's robot at in every frame;
  /// empty: no robot, except on a blocked step.
  Eigen::VectorXd q;
  /// On a blocked step, draw the scene's robot where it stood at the contact (its joint
  /// values at that sample of the replay), when the scene has a robot.
  bool robot_at_contact = true;
};

/// One picture of a frame.
struct FilmstripView {
  std::string label;  ///< "as placed", "after settling", "at the contact"
  RenderScene scene;  ///< what is drawn, with each object's colour as drawn
};

/// What a failing frame marks.
struct FilmstripMark {
  enum class Kind { kFailing, kBlocker, kMoved };
  Kind kind = Kind::kFailing;
  int object = 0;    ///< RenderObject::id: a part's index in Scene::parts, or kRobotLinkId + link
  std::string name;  ///< the part's id or the link's name
  Rgb colour;
  /// kMoved: how far the part's centre of mass drifted and how far it turned by the end of
  /// the settle, m and deg (sim::BodyDrift).
  double drift_m = 0;
  double tilt_deg = 0;
};

/// "failing", "blocker", "moved".
const char* FilmstripMarkName(FilmstripMark::Kind kind);

/// One frame: one step of the sequence.
struct FilmstripFrame {
  int step = 0;        ///< 0-based position in the sequence
  int scene_part = 0;  ///< index into Scene::parts of the step's part
  std::string part;    ///< its id
  /// The step's verdict: kValid for every step before the failing one.
  sim::Verdict verdict = sim::Verdict::kValid;
  /// One sentence: the step, its part, the verdict with its cause, and what is marked.
  std::string caption;
  /// One view; two for an unstable step (as placed, then after settling).
  std::vector<FilmstripView> views;
  std::vector<FilmstripMark> marks;  ///< empty but on the failing step
  /// The views side by side, left to right, each `Filmstrip::size`; the first pixel column of
  /// each view after the first is a divider in ShadeOptions::edge_colour.
  Image image;
};

/// A sequence's filmstrip.
struct Filmstrip {
  Camera camera;   ///< of every view
  ImageSize size;  ///< of one view
  std::vector<FilmstripFrame> frames;
};

/// The filmstrip of `sequence` (replay tasks, every task once, as SequenceValidator::Judge
/// takes them) in `scene` replayed as `replay`. Frame k shows the parts of steps 0..k at
/// their assembled (final, snapped) poses on the workstation, the part of step k in
/// kHighlightColour and the others in their palette colours.
///
/// With a failing `verdict` (SequenceValidator::Judge of the same sequence; null or valid:
/// no failure) the strip ends at the failing step, whose frame marks the failure with the
/// other parts in kContextColour:
/// - blocked: the step's part where it stood at the contact's trace sample, in
///   kFailingColour; the part it ran into in kBlockerColour; the robot at that sample
///   (FilmstripOptions::robot_at_contact), the link that ran in in kFailingColour when the
///   robot did. Needs `verdict->check->contact`; without it only the part is marked.
/// - unstable: two views. Left, as placed: the step's part in kFailingColour, the other
///   parts the settle moves in kMovedColour. Right, after settling: the subassembly settled
///   again (sim::SettleSubassembly, one settle), every part that moved past the stability
///   thresholds where the settle left it, in kMovedColour; the others stay where they were
///   placed (their drift is below the thresholds, a pixel at most).
/// - unreachable, diverged: the step's part in kFailingColour at its assembled pose.
///
/// Throws asmv::Error as Renderer::Render, SceneSnapshot and sim::SettleSubassembly do, and
/// naming the scene when the sequence is not every task once or the verdict's step is past
/// its end.
Filmstrip RenderSequenceFilmstrip(Renderer& renderer, const sim::Scene& scene,
                                  const sim::ReplayResult& replay,
                                  std::span<const planner::Vertex> sequence,
                                  const sim::SequenceVerdict* verdict,
                                  const FilmstripOptions& options = {});

}  // namespace asmv::render
