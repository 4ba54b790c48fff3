#pragma once
// Robot models read from URDF: links with their visual and collision geometry, joints with
// their limits. The description is immutable once loaded; kinematics (robots/kinematics.h)
// evaluates it.
//
// Frames: every link L has its own frame (the URDF link frame). R is the model's root link.
// A joint J sits in its parent link P at X_PJ (the URDF <origin>) and moves its child link C:
// X_PC = X_PJ * motion(q), a rotation about or a translation along the joint axis (in J).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "parts/mesh.h"

namespace asmv::robots {

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };

/// "fixed", "revolute", "continuous", "prismatic".
const char* JointTypeName(JointType type);

/// A joint whose value follows another joint: q = multiplier * q_master + offset.
struct JointMimic {
  int master_joint = -1;  ///< index into RobotModel::joints()
  double multiplier = 1.0;
  double offset = 0.0;  ///< radians or metres
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;  ///< index into RobotModel::links()
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< joint frame in the parent link
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();       ///< unit axis, in the joint frame
  /// Position limits (radians or metres); -inf/+inf for continuous and fixed joints.
  double lower = 0.0;
  double upper = 0.0;
  double max_velocity = 0.0;  ///< rad/s or m/s as written in the URDF (0 when absent)
  std::optional<JointMimic> mimic;
  /// Index of this joint's value in a positions vector, or -1 for fixed and mimic joints.
  int position_index = -1;

  bool is_movable() const { return type != JointType::kFixed; }
};

/// Geometry as URDF describes it, in the shape's own frame S (centred; cylinder axis z of S).
struct BoxGeometry {
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  ///< full edge lengths along x, y, z of S
};
struct CylinderGeometry {
  double radius_m = 0.0;
  double length_m = 0.0;
};
struct SphereGeometry {
  double radius_m = 0.0;
};
struct MeshGeometry {
  std::string uri;   ///< as written in the URDF
  std::string path;  ///< the resolved file ("" for a visual mesh that was not found)
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  ///< per-axis factor on the file's coordinates
};
using Geometry = std::variant<BoxGeometry, CylinderGeometry, SphereGeometry, MeshGeometry>;

/// One <collision> or <visual> element of a link.
struct Shape {
  std::string name;  ///< the element's name attribute ("" when absent)
  Geometry geometry;
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();  ///< shape frame in the link frame
};

struct Link {
  std::string name;
  int parent_joint = -1;  ///< index into RobotModel::joints(); -1 for the root link
  std::vector<Shape> collision;
  std::vector<Shape> visual;
};

struct RobotLoadOptions {
  /// Folders searched for `package://NAME/...`: a folder D matches when D/NAME exists (a
  /// folder holding packages) or when D itself is named NAME. Searched before the folders of
  /// the environment variable ASMV_PACKAGE_PATH (colon-separated).
  std::vector<std::string> package_paths;
  bool use_environment = true;  ///< also search ASMV_PACKAGE_PATH
};

/// Bounds on a URDF robot (documented in docs/cli.md): an arm with its tool has tens of links.
inline constexpr int kMaxRobotLinks = 1000;
inline constexpr int kMaxChainJoints = 100;

/// A robot read from URDF. Links are ordered depth-first from the root (index 0), parents
/// before children, and joint i moves link i + 1, so that a single forward pass over
/// joints() evaluates the tree.
class RobotModel {
 public:
  /// Reads a URDF file. Relative mesh paths are resolved against the file's folder,
  /// `package://` through the search paths of `options`. Throws asmv::Error naming the file
  /// (and the link or joint) when it is not XML, not a valid URDF, is not a tree (a link
  /// with two parent joints, joints in a loop, links not connected to the root), has more
  /// than kMaxRobotLinks links or a chain deeper than kMaxChainJoints joints, uses a joint
  /// type other than fixed/revolute/continuous/prismatic, or names a collision mesh that
  /// is not found.
  static RobotModel LoadFile(const std::string& urdf_path, const RobotLoadOptions& options = {});

  /// Reads URDF text. `source_name` names it in messages; relative mesh paths are resolved
  /// against `base_dir`. Throws like LoadFile.
  static RobotModel FromString(const std::string& urdf_text, const std::string& source_name,
                               const std::string& base_dir, const RobotLoadOptions& options = {});

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }  ///< the file (or source name)
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  /// Notes about the file that did not stop loading (a visual mesh not found, ...).
  const std::vector<std::string>& warnings() const { return warnings_; }

  /// The link's index, or -1.
  int FindLink(const std::string& name) const;
  /// The joint's index, or -1.
  int FindJoint(const std::string& name) const;
  /// The link's index; throws asmv::Error naming the file and listing the links.
  int LinkIndex(const std::string& name) const;
  /// The joint's index; throws asmv::Error naming the file.
  int JointIndex(const std::string& name) const;

  /// Index of the named joint's value in a positions vector (e.g. the gripper opening:
  /// positions[PositionIndex("finger_left_joint")] = width / 2). Throws asmv::Error naming
  /// the file when there is no such joint or it is fixed or a mimic joint.
  int PositionIndex(const std::string& joint_name) const;

  /// Number of independent joint values (movable joints that mimic nothing).
  int num_positions() const { return num_positions_; }
  /// Every joint's value from the independent values (mimic joints evaluated; 0 for fixed).
  Eigen::VectorXd JointValues(const Eigen::VectorXd& positions) const;
  /// Zero for every independent joint, moved into its limits when zero lies outside them.
  Eigen::VectorXd DefaultPositions() const;
  /// X_RL of every link L (same order as links()) in the root link frame R. Throws
  /// asmv::Error when `positions` has the wrong size or a non-finite value.
  std::vector<Eigen::Isometry3d> LinkPoses(const Eigen::VectorXd& positions) const;

 private:
  std::string name_;
  std::string source_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<std::string> warnings_;
  int num_positions_ = 0;
};

/// Motion of a joint at value q: X_JC (rotation about, or translation along, axis_J).
Eigen::Isometry3d JointMotion(const Joint& joint, double q);

/// Loads a mesh shape's triangles in the shape frame S (the file's coordinates times
/// `scale`), through the parts importer. Throws asmv::Error naming the file when it cannot
/// be read.
parts::TriangleMesh LoadMesh(const MeshGeometry& mesh);

}  // namespace asmv::robots
