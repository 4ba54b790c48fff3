#pragma once
// Writing scene files: the scene.yaml text of a scene description (format: docs/formats.md,
// "Scene file"), which LoadScene reads back to the same scene to the written precision.
// `asmv scene init` and the shipped scenes' generator (tools/scenegen) write with it.
//
// Frames as in scene.h: W the world, T the table box, P a part, F a mate frame, R the
// robot's base link, S a collision primitive's frame. Lengths in metres in, in the scene's
// `units` out.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "sim/scene.h"

namespace asmv::sim {

/// What a scene file says beyond the scene, and how it rounds.
struct SceneWriteOptions {
  /// Comment lines at the top of the file, each written after "# ".
  std::vector<std::string> header_comments;
  /// One comment line above each part, by part index; an empty or missing entry writes none.
  std::vector<std::string> part_comments;
  /// Lengths are written to this resolution (metres), in the scene's unit, without trailing
  /// zeros: the default writes micrometres (3 decimals in mm, 6 in m).
  double length_resolution_m = 1e-6;
  /// Also write each part's collision and friction when they are the defaults (`decompose`,
  /// kDefaultFriction), so that a reader of the file sees every part's values.
  bool write_part_defaults = false;
};

/// The scene.yaml text of `scene`, lengths in `scene.units`, in the order of
/// docs/formats.md: version and units; the workstation (table size and pose, or mesh and
/// pose; friction when not kDefaultFriction; frames X_WF); the robot (urdf, base pose X_WR,
/// tcp link, gripper opening) when there is one; the keyframe and trace files when named;
/// the physics block with every setting when any differs from `PhysicsSettings{}`; the
/// parts (id, mesh, collision, density or mass when given, friction, X_WP_start,
/// X_WP_assembled when known, frames X_PF). Paths are written relative to
/// `scene.directory` (`std::filesystem::path::lexically_relative`), as they are when that
/// is impossible (an absolute path and a relative directory). Poses are written as
/// FormatYamlPose does; a collision primitive's pose leaves out `rpy_deg` when it has no
/// rotation, and is left out at the identity. Densities, masses, friction, the time step and
/// gravity are written in the shortest form that reads back the same value. Throws
/// asmv::Error naming the part when a collision shape does not fit the part's collision
/// source (a convex piece among primitives, a primitive among pieces).
std::string FormatSceneYaml(const Scene& scene, const SceneWriteOptions& options = {});

/// Roll, pitch and yaw (radians) of the rotation R = Rz(yaw) Ry(pitch) Rx(roll) (URDF's
/// convention, which scene and keyframe files use for `rpy_deg`); pitch in [-pi/2, pi/2].
Eigen::Vector3d RollPitchYawOf(const Eigen::Matrix3d& R);

/// "[x, y, z]", each to `decimals` digits after the point without trailing zeros.
std::string FormatYamlTriple(const Eigen::Vector3d& v, int decimals);

/// "{position: [x, y, z], rpy_deg: [roll, pitch, yaw]}" of the pose X: the position in
/// units of `metres_per_unit` metres to `decimals` digits after the point, the angles
/// (RollPitchYawOf) in degrees to 6, without trailing zeros.
std::string FormatYamlPose(const Eigen::Isometry3d& X, double metres_per_unit, int decimals);

}  // namespace asmv::sim
