#pragma once
// A scene: the immutable description of a workstation, the parts of one product and the robot
// that assembles them, read from scene.yaml (format: docs/formats.md, "Scene file").
//
// Frames: W the world, T the table box, P a part, F a mate frame on a part or on the
// workstation, R the robot's base link. Every length here is in metres, whatever the file's
// `units`; angles in radians.

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "parts/collision_shape.h"
#include "parts/frames.h"
#include "parts/mass_properties.h"
#include "parts/mesh.h"
#include "parts/mesh_check.h"
#include "parts/mesh_repair.h"
#include "robots/robot_model.h"
#include "tools/base/constants.h"

namespace asmv::sim {

/// Unit of the lengths in a scene file and in its mesh files.
enum class LengthUnit { kMetre, kCentimetre, kMillimetre };

/// "m", "cm" or "mm".
const char* LengthUnitName(LengthUnit unit);
/// The unit named "m", "cm" or "mm", or nullopt for any other name.
std::optional<LengthUnit> ParseLengthUnit(std::string_view name);

/// Metres per unit (1, 0.01, 0.001).
double MetresPer(LengthUnit unit);

/// How a part's collision geometry is obtained.
enum class CollisionSource {
  kDecompose,   ///< convex decomposition of the mesh (parts/convex_decomposition.h)
  kPieces,      ///< explicit convex pieces given in the scene file
  kPrimitives,  ///< explicit boxes, cylinders and spheres given in the scene file
};

/// "decompose", "pieces" or "primitives".
const char* CollisionSourceName(CollisionSource source);

/// One part of the product.
struct ScenePart {
  std::string id;
  std::string mesh_path;   ///< resolved path of the mesh file
  parts::TriangleMesh mesh_P;  ///< in the part frame P, metres (empty when not loaded)
  parts::MeshReport mesh_report;             ///< CheckMesh of mesh_P
  std::vector<std::string> import_warnings;  ///< from ImportMesh
  /// What SceneLoadOptions::repair did to mesh_P (all zero without it).
  parts::MeshRepairReport repair;
  /// The file's `concavity`: the decomposition's threshold as a length, or as a fraction
  /// of the part's size (parts::DecompositionOptions::max_concavity_fraction); neither
  /// when the file gives none (the caller's default).
  std::optional<double> concavity_m;
  std::optional<double> concavity_fraction;
  CollisionSource collision_source = CollisionSource::kDecompose;
  /// The explicit shapes (kPieces, kPrimitives), in P; empty for kDecompose.
  std::vector<parts::CollisionShape> collision_shapes;
  /// Exactly one of density and mass was given in the file (density defaults to
  /// kDefaultDensity_kg_m3 when neither was).
  std::optional<double> density_kg_m3;
  std::optional<double> mass_kg;
  /// From the closed mesh and the density or mass (zero when meshes are not loaded).
  parts::MassProperties mass;
  double friction = 0.5;  ///< Coulomb coefficient
  Eigen::Isometry3d X_WP_start = Eigen::Isometry3d::Identity();
  std::optional<Eigen::Isometry3d> X_WP_assembled;  ///< from CAD, when known
  std::vector<parts::MateFrame> frames;             ///< X_PF
};

/// The fixed workstation (P0): a table box or a mesh, with its mate frames.
struct Workstation {
  /// Table box edge lengths (zero when the workstation is a mesh).
  Eigen::Vector3d table_size_m = Eigen::Vector3d::Zero();
  /// The table box centre, or the mesh's frame, in W.
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  std::string mesh_path;       ///< resolved path, "" for a table box
  parts::TriangleMesh mesh_T;  ///< in T (the box as a mesh when it is a table)
  double friction = 0.5;
  /// Frames with poses X_WF given in the world (the workstation does not move).
  std::vector<parts::MateFrame> frames;
};

/// The robot that assembles the product.
struct SceneRobot {
  std::string urdf_path;  ///< resolved path
  /// The URDF as LoadScene read it (null for a scene made in code: readers load urdf_path).
  std::shared_ptr<const robots::RobotModel> model;
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();  ///< base link in W
  std::string tcp_link = "tcp";
  double gripper_opening_m = 0.08;  ///< widest opening between the finger pads
};

/// Physics and matching settings (documented defaults).
struct PhysicsSettings {
  /// Fixed step of the dynamics world. 1 kHz keeps a resting peg in its hole within microns
  /// per second at millimetre scale, where 240 Hz drifts tens of microns
  /// (docs/physics.md has the measurements).
  double time_step_s = 1.0 / 1000.0;
  Eigen::Vector3d gravity_m_s2 = Eigen::Vector3d(0, 0, -9.81);
  /// Contacts no deeper than this count as touching, not as a collision.
  double touch_tolerance_m = 0.5e-3;
  /// An alignment frame lines up with a reference frame when their origins are within this
  /// distance and their z axes within alignment_angle_rad.
  double alignment_distance_m = 0.01;
  double alignment_angle_rad = 10.0 * kPi / 180.0;
  /// Stability: a subassembly is settled under gravity for this long (stopping early once
  /// every body is at rest) ...
  double settle_time_s = 1.0;
  /// ... and is stable when every part stays within this distance of its assembled pose ...
  double stable_drift_m = 1e-3;
  /// ... and within this rotation of it.
  double stable_tilt_rad = 1.0 * kPi / 180.0;
};

/// Steel, used when a part gives neither density nor mass. kg/m^3.
inline constexpr double kDefaultDensity_kg_m3 = 7850.0;
/// Coulomb friction coefficient when a part or the workstation gives none.
inline constexpr double kDefaultFriction = 0.5;

/// How pictures of the scene look at it (the scene's `camera`): along a direction, framing
/// what is drawn, or from an eye at a target. Frame W, metres.
struct SceneCamera {
  std::optional<Eigen::Vector3d> direction_W;  ///< set: frame what is drawn looking along it
  Eigen::Vector3d eye_W = Eigen::Vector3d::Zero();     ///< without a direction
  Eigen::Vector3d target_W = Eigen::Vector3d::Zero();  ///< without a direction
  std::optional<double> vertical_fov_rad;              ///< unset: the renderer's default
};

/// A whole scene.
struct Scene {
  std::string path;       ///< the scene.yaml it was read from
  std::string directory;  ///< the folder relative paths are resolved against
  int version = 1;
  LengthUnit units = LengthUnit::kMetre;
  Workstation workstation;
  std::vector<ScenePart> parts;  ///< in taught order (P1..Pn) when a teaching exists
  std::optional<SceneRobot> robot;
  std::string trace_path;      ///< resolved, "" when the file names none (may not exist yet)
  std::string keyframes_path;  ///< resolved, "" when the file names none
  PhysicsSettings physics;
  std::optional<SceneCamera> camera;  ///< unset: pictures frame the scene automatically

  /// Index of the part with `id`, or -1.
  int FindPart(const std::string& id) const;
};

struct SceneLoadOptions {
  /// Read every mesh, check it and compute mass properties. Without it only the file's
  /// structure and values are validated (mesh files must still exist).
  bool load_meshes = true;
  /// Repair each part mesh (parts::RepairMesh) before checking it; none when empty.
  std::optional<parts::MeshRepairOptions> repair;
};

/// `path` itself, or `path`/scene.yaml when `path` is a folder: how commands name scenes.
std::string SceneFilePath(const std::string& path);

/// Reads and validates a scene file. Throws asmv::Error "file:line:column: ..." naming the
/// element for: invalid YAML, an unknown key (with the nearest known key), a missing or
/// wrong-typed value, an unsupported version, a unit other than m, cm, mm, a duplicate part
/// id or frame name, a missing mesh or URDF file, a part mesh that cannot be used for
/// dynamics (not closed, inconsistently oriented, zero or negative volume), both density and
/// mass, a non-positive density, mass, size or tolerance, an invalid pose (a quaternion far
/// from unit length, a non-finite number), an unknown frame role.
Scene LoadScene(const std::string& path, const SceneLoadOptions& options = {});

}  // namespace asmv::sim
