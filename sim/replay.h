#pragma once
// Replaying a teaching trace in a collision world built from the scene: each task in taught
// order, the arm following the hand by inverse kinematics, the part carried rigidly from its
// grasp, collisions along the way recorded, and the alignment completed at release (the part
// snapped onto the reference frame it lines up with, sim/alignment.h). The result keeps each
// part's swept path and final pose for the precedence oracle (sim/sweep_oracle.h), and what
// the replay met on the way as data (collisions, snaps off the assembled pose) for reports
// to word.
//
// Frames: W world, P part, G TCP, R robot base, L a robot link, F a mate frame.

#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "parts/collision_shape.h"
#include "parts/convex_decomposition.h"
#include "robots/kinematics.h"
#include "sim/alignment.h"
#include "sim/bullet/collision_world.h"
#include "sim/scene.h"
#include "sim/trace.h"

namespace asmv::sim {

struct ReplayOptions {
  /// Follow the trace with the scene's robot (IK per sample, arm and gripper collisions).
  /// Without it, or when the scene has no robot, only the parts move.
  bool use_robot = true;
  /// For parts whose collision geometry is decomposed from the mesh.
  parts::DecompositionOptions decomposition;
  /// Collision shapes per scene part (Scene::parts order), when already made; empty: made
  /// with PartCollisionShapes.
  std::vector<std::vector<parts::CollisionShape>> part_shapes;
  /// Threads for what each task checks in the world as it stood for it (the arm's start
  /// candidates, the swept paths; 0: one per core); the result does not depend on it.
  int threads = 0;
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

/// A part that snapped onto a reference frame away from the assembled pose the scene gives
/// for it (farther than rounding).
struct SnapOffAssembled {
  std::string reference_owner_name;  ///< of the frame it snapped onto (the task's first mate)
  std::string reference_frame;
  double distance_m = 0;  ///< between the snapped and the assembled pose's origins
  double angle_rad = 0;   ///< rotation between them
};

/// Something met while replaying a task that does not stop the replay, for reports to word.
struct ReplayFinding {
  int part_index = 0;  ///< k of the task's part Pk
  std::string part;    ///< its id
  std::variant<SnapOffAssembled, ReplayCollision> what;
};

/// One replayed task.
struct TaskReplay {
  std::string part;
  int part_index = 0;  ///< k of Pk: 1 for the first taught task
  int scene_part = 0;  ///< index into Scene::parts
  /// Trace sample index of path[0] (the grasp); path[s] is sample first_sample + s.
  int first_sample = 0;
  /// The grasp: the part in the TCP frame G, fixed from the grasp sample to the release
  /// (X_WP = X_WG * X_GP on the way; the TCP in the part frame is X_PG = X_GP^-1).
  Eigen::Isometry3d X_GP = Eigen::Isometry3d::Identity();
  std::vector<double> time_s;  ///< per path pose
  /// The part's swept path: X_WP at every sample from grasp to release, then the final
  /// (snapped) pose, at the release time.
  std::vector<Eigen::Isometry3d> X_WP;
  Eigen::Isometry3d X_WP_final = Eigen::Isometry3d::Identity();
  /// The mates made at release, empty when the release lined up with no frame. The first
  /// is the frame pair the part was snapped by; the others are further alignment frames of
  /// the part that, once snapped, coincide with free reference frames (a cover resting on
  /// three posts mates with all three).
  std::vector<Mate> mates;
  std::optional<AlignmentMiss> miss;  ///< the nearest frames when there is no mate
  /// Robot joint values per path pose (empty without robot); the last repeats the release.
  std::vector<Eigen::VectorXd> q;
  /// Distance between the finger pads from grasp to release, metres (the trace's
  /// TraceTask::finger_opening_m); absent: the fingers closed.
  std::optional<double> finger_opening_m;
  std::vector<robots::PathEvent> unreachable;  ///< trace sample index and time
  std::vector<robots::PathEvent> joint_jumps;
  std::vector<ReplayCollision> collisions;  ///< sorted by sample, then moving, then obstacle
  /// Set when the part snapped away from its assembled pose.
  std::optional<SnapOffAssembled> snap_off_assembled;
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
  /// The finger joints: the independent prismatic joints that are not on the chain, as
  /// indices into the model's positions vector (RobotModel::PositionIndex). Each finger moves
  /// along its joint's axis by half the opening (the shipped gripper: finger_left_joint, the
  /// right finger mimicking it), so the pads stand `opening` apart. Empty for a robot with
  /// rigid fingers: an opening then moves no link.
  std::vector<int> finger_positions;
  /// Indices into `links` of the links that a finger joint (or a joint mimicking one) moves.
  std::vector<int> finger_links;
  /// The least upper limit of the finger joints (m): the widest opening the fingers make is
  /// twice it. Infinite without finger joints.
  double finger_travel_m = std::numeric_limits<double>::infinity();
};

struct ReplayResult {
  std::vector<TaskReplay> tasks;  ///< taught order
  /// Collision shapes of each scene part (Scene::parts order), in its frame P.
  std::vector<std::vector<parts::CollisionShape>> part_shapes;
  std::optional<ReplayRobot> robot;
};

/// What the replay met that did not stop it, per task in taught order: its snap off the
/// assembled pose, then its collisions (TaskReplay::snap_off_assembled and collisions in one
/// list). Reports word them (tools/report).
std::vector<ReplayFinding> ReplayFindings(const ReplayResult& replay);

/// The collision shapes physics uses for `part`: the explicit ones, or its mesh decomposed.
std::vector<parts::CollisionShape> PartCollisionShapes(const ScenePart& part,
                                                       const parts::DecompositionOptions& options);

/// `options` with the part's own `concavity` (ScenePart::concavity_m or
/// concavity_fraction) when it gives one, and the part's mesh as the mesh name.
parts::DecompositionOptions PartDecompositionOptions(const ScenePart& part,
                                                     const parts::DecompositionOptions& options);

/// The decompositions of the scene's parts whose collision source is kDecompose (empty
/// entries for the others), on `jobs` threads (0: one per hardware thread); the same
/// whatever `jobs` (parts::DecomposeEach).
std::vector<parts::Decomposition> DecomposeParts(const Scene& scene,
                                                 const parts::DecompositionOptions& options,
                                                 int jobs);

/// PartCollisionShapes of every part, the decompositions made on `jobs` threads.
std::vector<std::vector<parts::CollisionShape>> SceneCollisionShapes(
    const Scene& scene, const parts::DecompositionOptions& options, int jobs);

/// The trace sample index (of the task's CSV) of the task's path pose `path_sample`; the
/// last path pose, the snap into the final pose, counts as the release sample.
int TraceSample(const TaskReplay& task, int path_sample);

/// The robot of `scene_robot` as a replay moves it: the chain from the model's root link to
/// the TCP link, and every link that moves with a joint and has collision geometry (a mesh
/// as the convex hull of its vertices). Uses scene_robot.model, or reads the URDF when the
/// scene holds none. Throws asmv::Error naming the URDF when it or a mesh cannot be read.
ReplayRobot MakeReplayRobot(const SceneRobot& scene_robot);

/// X_WL of every link of `robot.links` (same order) with the chain at joint values `q` and
/// the finger pads `finger_opening_m` apart (metres; absent: closed, every finger joint at
/// its value nearest 0 within its limits).
std::vector<Eigen::Isometry3d> RobotLinkPoses(const ReplayRobot& robot, const Eigen::VectorXd& q,
                                              std::optional<double> finger_opening_m);

/// The collision shapes of the robot's finger links (ReplayRobot::finger_links) with the pads
/// `finger_opening_m` apart (metres), in the TCP frame G: the fingers as the replay, plan and
/// validate move them. Empty for a robot without finger joints.
std::vector<parts::CollisionShape> FingerShapesInTcpFrame(const ReplayRobot& robot,
                                                          double finger_opening_m);

/// The paths of the robot's moving links during `task`: one request per link of
/// `robot.links` (for body `link_bodies[l]`, ignoring `ignore`), with the link frame's pose
/// X_WL at every joint sample of the task from grasp to release, the fingers at the task's
/// finger_opening_m (RobotLinkPoses). The last entry of
/// task.q, the snap into the final pose, moves the part and not the arm, and is left out.
/// task.q and task.time_s must have the same length (one per path pose).
std::vector<SweepRequest> RobotLinkSweeps(const ReplayRobot& robot, const TaskReplay& task,
                                          const std::vector<BodyId>& link_bodies,
                                          const std::set<ObstacleId>& ignore);

/// Replays `trace` in `scene`. Throws asmv::Error (naming the trace) when the trace does not
/// teach every part of the scene exactly once, a grasp or release index is out of range, or
/// a task's finger opening is negative, not finite or wider than the scene robot's
/// gripper_opening_m.
/// Unreachable samples, collisions and releases far from any reference frame are results.
ReplayResult Replay(const Scene& scene, const Trace& trace, const ReplayOptions& options = {});

}  // namespace asmv::sim
