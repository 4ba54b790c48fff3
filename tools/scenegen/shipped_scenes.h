#pragma once
// The geometry of the shipped scenes (scenes/die-set, scenes/pendulum, scenes/bridge): every
// part's mesh, start and assembled pose, mate frames, grasp and taught keyframes, and the
// writer that turns a description into the scene folder (meshes/*.stl, scene.yaml,
// keyframes.yaml).
// The scenes' READMEs explain the design; change the geometry here and regenerate.
//
// Frames: W the world (table top at z = 0, robot base at the origin), A the assembly frame
// (on the table 0.5 m in front of the robot base: the first part's bottom centre at its
// assembled pose; in the bridge, midway between the two posts), P a part, F a mate frame, G
// the robot's TCP. Every pose here is in metres.

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "parts/collision_shape.h"
#include "parts/frames.h"
#include "parts/mesh.h"

namespace asmv::scenegen {

/// One keyframe of a taught task: the part frame P in the world at time t.
struct PartKeyframe {
  double t_s = 0;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
};

/// One part of a shipped scene.
struct ScenePartDesign {
  std::string id;           ///< readable id, also the mesh file name (`meshes/<id>.stl`)
  std::string paper_name;   ///< "P1".."Pn": the part's place in the taught order
  std::string description;  ///< one line for the scene file's comment
  parts::TriangleMesh mesh_P;  ///< closed, outward oriented, part frame P, metres
  /// Explicit collision shapes in P for parts that are exactly a union of them: either
  /// primitives (poses X_PS) or convex pieces, not both; empty: the part's mesh is
  /// decomposed.
  std::vector<parts::CollisionShape> collision_shapes;
  double density_kg_m3 = 7850;
  double friction = 0.5;
  Eigen::Isometry3d X_WP_start = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WP_assembled = Eigen::Isometry3d::Identity();
  std::vector<parts::MateFrame> frames;  ///< poses X_PF in the part frame
  Eigen::Isometry3d X_PG = Eigen::Isometry3d::Identity();  ///< top-down grasp (TCP in P)
  std::vector<PartKeyframe> keyframes;  ///< first = start pose, last = assembled pose
};

/// A whole shipped scene.
struct SceneDesign {
  std::string name;  ///< folder name under scenes/
  Eigen::Vector3d table_size_m = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();  ///< table box centre in W
  std::vector<parts::MateFrame> workstation_frames;        ///< poses in W
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();  ///< robot base in W
  std::vector<ScenePartDesign> parts;                       ///< in taught order P1..Pn
  /// Largest release turn of the hand (keyframe noise.release_angle_deg); the synthesizer's
  /// default when empty.
  std::optional<double> release_angle_deg;
};

/// The die-set of the paper's section 5.1 (six parts).
SceneDesign MakeDieSet();

/// The pendulum assembly of the paper's Table 2 (nine parts).
SceneDesign MakePendulum();

/// The bridge (four parts; tools/scenegen/bridge_scene.cc): a beam resting on two posts but
/// located by one, a cantilever until both stand, and a tower beside the second post that
/// the gripper placing that post would pass through.
SceneDesign MakeBridge();

/// Writes `design` into `directory` (created if needed): meshes/<id>.stl (binary STL in
/// millimetres), scene.yaml (units mm) and keyframes.yaml (metres, degrees). Existing files
/// of the same names are replaced; each file is written whole or not at all. Throws
/// asmv::Error naming the file on a write failure, or naming the part when one of its meshes
/// is not closed (the generator never writes a mesh unusable for dynamics).
void WriteSceneFolder(const SceneDesign& design, const std::string& directory);

}  // namespace asmv::scenegen
