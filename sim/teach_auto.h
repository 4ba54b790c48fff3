#pragma once
// Automatic teaching: the keyframes a demonstration would have given, from the assembled
// poses alone, by assembly-by-disassembly. Parts are taken off the assembly one at a time
// along collision-free straight moves (up, the mate axes, the principal axes; one move, or two
// where one is not enough; then a lift clear of the assembly), and the reversed removals are
// the insertions. Each part is then grasped on a pair of parallel faces or across a cylinder
// (parts/round_features.h) along a diameter, those candidates in that order, checked for
// finger clearance and for reach by the robot's IK along its whole path; the first whose
// fingers are also clear as plan and validate model them (the pads on the faces) is taken,
// those whose modelled fingers are clear of every other part at the assembled pose tried
// first (any order may place another part before this one).
// Each task's keyframes carry the grasp's finger opening. Keyframe format: docs/formats.md,
// "Keyframe file".
//
// Frames: W world, T table, R robot base, P part, G TCP, F mate frame. Metres, radians.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "parts/convex_decomposition.h"
#include "sim/scene.h"
#include "sim/trace_synth.h"

namespace asmv::sim {

struct TeachOptions {
  /// The robot for a scene that has none (the shipped UR5e with its gripper, by the caller).
  std::string robot_urdf;
  /// Gripper opening of that robot, metres, at most what its finger joints allow (twice the
  /// least upper limit: the shipped gripper's 0.08 m each).
  double gripper_opening_m = 0.16;
  /// For parts whose collision geometry is decomposed from the mesh.
  parts::DecompositionOptions decomposition;
};

/// One straight move of a removal.
struct RemovalMove {
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitZ();  ///< unit, world
  double distance_m = 0;
  std::string source;  ///< where the direction came from: "up", "mate on_x", "principal axis", ...
};

/// How one part leaves the assembly: one straight move, or two where no single one is free
/// (e.g. out along a mate axis, then up), then a lift above what remains.
struct Removal {
  std::string part;
  std::vector<RemovalMove> moves;  ///< in order, one or two
  double lift_m = 0;               ///< then straight up by this much, metres (0: none)
};

/// The grasp taught for a part: the gripper closing on a pair of parallel faces, or across a
/// round feature along a diameter.
struct TaughtGrasp {
  std::string part;
  Eigen::Isometry3d X_PG = Eigen::Isometry3d::Identity();  ///< TCP frame G in the part frame
  double width_m = 0;                                      ///< between the two faces
  Eigen::Vector3d closing_W = Eigen::Vector3d::UnitY();    ///< TCP y at the assembled pose
  Eigen::Vector3d approach_W = -Eigen::Vector3d::UnitZ();  ///< TCP z at the assembled pose
  /// Candidates refused before it, in the order tried (docs/cli.md): those whose modelled
  /// fingers are clear of every other part at its assembled pose first, then the rest.
  int tried = 0;
  /// Across a round feature (an outward cylinder) of this radius, metres; 0: on a pair of
  /// parallel planar faces.
  double radius_m = 0;
  /// Empty, or the obstacle that the fingers as plan and validate model them (open to
  /// `width_m`, the pads on the part; KeyframeTask::finger_opening_m) meet along the path:
  /// taken when no candidate clear of that passed.
  std::string modelled_fingers_meet;
  /// Whether the fingers as plan and validate model them, at the assembled pose, are clear of
  /// every other part at its assembled pose (so that no order placing another part first
  /// meets them there), not only of the parts inserted before it.
  bool clear_of_every_part = false;
};

struct TeachResult {
  /// The scene as taught: parts in insertion order, with the robot (and, when the scene had
  /// none, the table, the assembly 0.5 m in front of the robot and start poses in reach),
  /// mate frames turned so that each reference frame is on the part inserted first, and a
  /// workstation seat for the first part and for every part that mates with none before it.
  Scene scene;
  KeyframeFile keyframes;           ///< one task per part, insertion order
  std::vector<Removal> removals;    ///< in removal order (the reverse of the insertions)
  std::vector<TaughtGrasp> grasps;  ///< insertion order
};

/// Teaches `scene` (every part with an assembled pose). Grasps are tried in the order of
/// docs/cli.md ("asmv teach auto"), those whose fingers as plan and validate model them are
/// clear of every other part at its assembled pose (TaughtGrasp::clear_of_every_part) first,
/// and the first whose fingers are clear of the table, of the
/// part and of the parts inserted before it along the whole path, and whose path the arm
/// follows by nearest-solution IK (robots::FollowPath over the keyframe motion sampled at the
/// keyframe rate, without hand noise), is taken; the first of those whose fingers as plan and
/// validate model them (open to the grasp's width) are clear too, when there is one (else
/// TaughtGrasp::modelled_fingers_meet says what they meet). The fingers are the robot's
/// finger links (FingerShapesInTcpFrame), 2 mm off each face for the clearance
/// checks; each task's finger opening is its grasp's width. Throws asmv::Error when a part has no
/// assembled pose; when no part of what remains can leave it (the message names every
/// remaining part with the directions tried); when a part has no grasp that passes (the
/// message names it and says what each candidate met); when the robot's URDF cannot be read.
TeachResult TeachAuto(const Scene& scene, const TeachOptions& options = {});

/// The keyframe file text of `keyframes` (LoadKeyframes reads it back), with `comments`
/// at the top.
std::string FormatKeyframesYaml(const KeyframeFile& keyframes,
                                const std::vector<std::string>& comments = {});

}  // namespace asmv::sim
