#pragma once
// Replaying a teaching trace in a collision world built from the scene: each task in taught
// order, the arm following the hand by inverse kinematics, the part carried rigidly from its
// grasp, collisions along the way recorded, and the alignment completed at release (the part
// snapped onto the reference frame it lines up with). The result keeps each part's swept
// path and final pose for the precedence oracle (sim/sweep_oracle.h).
//
// Frames: W world, P part, G TCP, R robot base, L a robot link, F a mate frame.

#include <Eigen/Geometry>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "parts/collision_shape.h"
#include "parts/convex_decomposition.h"
#include "robots/kinematics.h"
#include "sim/scene.h"
#include "sim/trace.h"

namespace asmv::sim {

/// Name of the workstation (P0) in reports.
inline constexpr const char* kWorkstationName = "workstation";

struct ReplayOptions {
  /// Follow the trace with the scene's robot (IK per sample, arm and gripper collisions).
  /// Without it, or when the scene has no robot, only the parts move.
  bool use_robot = true;
  /// For parts whose collision geometry is decomposed from the mesh.
  parts::DecompositionOptions decomposition;
  /// Collision shapes per scene part (Scene::parts order), when already made; empty: made
  /// with PartCollisionShapes.
  std::vector<std::vector<parts::CollisionShape>> part_shapes;
};

/// A contact deeper than the touch tolerance met while replaying a task.
struct ReplayCollision {
  std::string moving;    ///< the carried part's id, or a robot link name
  std::string obstacle;  ///< kWorkstationName or a part id
  int sample = 0;        ///< trace sample index (of the task's CSV) where it starts
  double time_s = 0;
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();  ///< metres
  double depth_m = 0;
};

/// A reference frame a released part was mated to.
struct Mate {
  int reference_owner = 0;           ///< 0 for the workstation, else the part's taught index k (Pk)
  std::string reference_owner_name;  ///< kWorkstationName or the part id
  std::string reference_frame;
  std::string alignment_frame;  ///< the released part's frame
  double distance_m = 0;        ///< between the two frames' origins at release
  double angle_rad = 0;         ///< between their z axes at release
};

/// Why no mate was found: the nearest pair of frames and how far apart they were.
struct AlignmentMiss {
  std::string reference_owner_name;
  std::string reference_frame;
  std::string alignment_frame;
  double distance_m = 0;
  double angle_rad = 0;
};

/// One replayed task.
struct TaskReplay {
  std::string part;
  int part_index = 0;  ///< k of Pk: 1 for the first taught task
  int scene_part = 0;  ///< index into Scene::parts
  /// Trace sample index of path[0] (the grasp); path[s] is sample first_sample + s.
  int first_sample = 0;
  std::vector<double> time_s;            ///< per path pose
  /// The part's swept path: X_WP at every sample from grasp to release, then the final
  /// (snapped) pose, at the release time.
  std::vector<Eigen::Isometry3d> X_WP;
  Eigen::Isometry3d X_WP_final = Eigen::Isometry3d::Identity();
  /// The mates made at release, empty when the release lined up with no frame. The first
  /// is the frame pair the part was snapped by; the others are further alignment frames of
  /// the part that, once snapped, coincide with free reference frames (a cover resting on
  /// three posts mates with all three).
  std::vector<Mate> mates;
  std::optional<AlignmentMiss> miss;   ///< the nearest frames when there is no mate
  /// Robot joint values per path pose (empty without robot); the last repeats the release.
  std::vector<Eigen::VectorXd> q;
  std::vector<robots::PathEvent> unreachable;  ///< trace sample index and time
  std::vector<robots::PathEvent> joint_jumps;
  std::vector<ReplayCollision> collisions;  ///< sorted by sample, then moving, then obstacle
};

/// The robot as the replay moved it.
struct ReplayRobot {
  std::shared_ptr<const robots::KinematicChain> chain;  ///< base link to TCP link
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();
  /// Links that move with the arm and have collision geometry: model link index, name and
  /// shapes in the link frame L.
  struct MovingLink {
    int link = 0;
    std::string name;
    std::vector<parts::CollisionShape> shapes_L;
  };
  std::vector<MovingLink> links;
};

struct ReplayResult {
  std::vector<TaskReplay> tasks;  ///< taught order
  /// Collision shapes of each scene part (Scene::parts order), in its frame P.
  std::vector<std::vector<parts::CollisionShape>> part_shapes;
  std::optional<ReplayRobot> robot;
  std::vector<std::string> warnings;  ///< readable lines (collisions, snaps off the CAD pose)
};

/// The collision shapes physics uses for `part`: the explicit ones, or its mesh decomposed.
std::vector<parts::CollisionShape> PartCollisionShapes(const ScenePart& part,
                                                       const parts::DecompositionOptions& options);

/// Replays `trace` in `scene`. Throws asmv::Error (naming the trace) when the trace does not
/// teach every part of the scene exactly once, or a grasp or release index is out of range.
/// Unreachable samples, collisions and releases far from any reference frame are results.
ReplayResult Replay(const Scene& scene, const Trace& trace, const ReplayOptions& options = {});

}  // namespace asmv::sim
