#pragma once
// Automatic teaching: the keyframes a demonstration would have given, from the assembled
// poses alone, by assembly-by-disassembly. Parts are taken off the assembly one at a time
// along collision-free straight moves (the mate axes, the contact normals, the principal
// axes; each followed by a lift clear of the assembly), and the reversed removals are the
// insertions. Keyframe format: docs/formats.md, "Keyframe file".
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
  /// Gripper opening of that robot, metres.
  double gripper_opening_m = 0.16;
  /// For parts whose collision geometry is decomposed from the mesh.
  parts::DecompositionOptions decomposition;
};

/// How one part leaves the assembly.
struct Removal {
  std::string part;
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitZ();  ///< of the straight move
  double distance_m = 0;                                   ///< of the straight move
  std::string source;  ///< where the direction came from: "mate on_x", "principal axis", ...
};

struct TeachResult {
  /// The scene as taught: parts in insertion order, with the robot (and, when the scene had
  /// none, the table, the assembly 0.5 m in front of the robot and start poses in reach),
  /// mate frames turned so that each reference frame is on the part inserted first, and a
  /// workstation seat for the first part and for every part that mates with none before it.
  Scene scene;
  KeyframeFile keyframes;         ///< one task per part, insertion order
  std::vector<Removal> removals;  ///< in removal order (the reverse of the insertions)
};

/// Teaches `scene` (every part with an assembled pose). Throws asmv::Error when a part has no
/// assembled pose, or when no part of what remains can leave it: the message names every
/// remaining part with the directions tried.
TeachResult TeachAuto(const Scene& scene, const TeachOptions& options = {});

/// The keyframe file text of `keyframes` (LoadKeyframes reads it back), with `comments`
/// at the top.
std::string FormatKeyframesYaml(const KeyframeFile& keyframes,
                                const std::vector<std::string>& comments = {});

}  // namespace asmv::sim
