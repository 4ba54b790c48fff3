#pragma once
// Kinematics of a serial chain of a robot model: forward kinematics of the TCP and of every
// link, the Jacobian, inverse kinematics within joint limits, and following a path of TCP
// poses sample by sample.
//
// Frames (docs/notation.md): R is the chain's base link (the robot base), E its tip link (the
// end effector), G the TCP, fixed on the tip link at X_EG, L any link. Poses are X_RG (TCP in
// the base). Joint values q are radians (revolute, continuous)
// or metres (prismatic), one per independent movable joint between base and tip, in order
// from base to tip. Mimic joints on the chain follow their master's value.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "robots/robot_model.h"

namespace asmv::robots {

namespace internal {
struct UrWrist;
}

/// Geometric Jacobian of the TCP in R: rows are the linear velocity of G's origin and the
/// angular velocity, both expressed in R; one column per chain joint.
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

class KinematicChain {
 public:
  /// The chain from `base_link` (R) down to `tip_link` (E), with the TCP G at X_EG on the tip.
  /// Copies what it needs of `model`. Throws asmv::Error naming the model's file when a link
  /// is unknown, when base is not an ancestor of tip (the chain does not connect them), or
  /// when a mimic joint on the chain follows a joint that is not on it.
  KinematicChain(const RobotModel& model, const std::string& base_link, const std::string& tip_link,
                 const Eigen::Isometry3d& X_EG = Eigen::Isometry3d::Identity());

  const RobotModel& model() const { return model_; }
  const std::string& base_link() const { return base_link_; }
  const std::string& tip_link() const { return tip_link_; }
  const Eigen::Isometry3d& X_EG() const { return X_EG_; }

  /// Number of chain joint values.
  int num_joints() const { return static_cast<int>(joint_indices_.size()); }
  /// Model joint index (into model().joints()) of each chain joint value.
  const std::vector<int>& joint_indices() const { return joint_indices_; }
  std::vector<std::string> joint_names() const;
  /// Joint limits (radians or metres; +-inf for continuous joints).
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  /// True when every value lies within its limits (widened by `tolerance`).
  bool WithinLimits(const Eigen::VectorXd& q, double tolerance = 0.0) const;

  /// X_RG at joint values q. Throws asmv::Error when q has the wrong size or is not finite.
  Eigen::Isometry3d Pose(const Eigen::VectorXd& q) const;
  /// X_RG and the TCP Jacobian in R at q (sizes checked like Pose).
  void PoseAndJacobian(const Eigen::VectorXd& q, Eigen::Isometry3d* X_RG, Jacobian* J) const;
  /// Yoshikawa's manipulability sqrt(det(J J^T)) (sqrt(det(J^T J)) for fewer than 6
  /// joints): zero at a singularity. Mixed units (m and rad), so compare it only across
  /// configurations of one chain.
  double Manipulability(const Eigen::VectorXd& q) const;

  /// The model's positions vector (RobotModel::num_positions()) with the chain joints set to
  /// q and every other joint taken from `others` (RobotModel::DefaultPositions() when empty).
  Eigen::VectorXd ModelPositions(const Eigen::VectorXd& q,
                                 const Eigen::VectorXd& others = Eigen::VectorXd()) const;
  /// X_RL of every link L of the model (model().links() order), in the chain base frame R,
  /// with the chain at q and the other joints from `others` as in ModelPositions. Collision
  /// shape S of link L is then at X_RL * shape.X_LS.
  std::vector<Eigen::Isometry3d> LinkPoses(const Eigen::VectorXd& q,
                                           const Eigen::VectorXd& others = Eigen::VectorXd()) const;

  /// Throws asmv::Error naming the file when q has the wrong size or a non-finite value.
  void CheckJointValues(const Eigen::VectorXd& q) const;

  /// True when the chain has the geometry of Universal Robots' arms (six revolute joints:
  /// the first two axes meet at right angles, the next three are parallel, the last three
  /// meet pairwise at right angles), for which IK has a closed form with up to 8 solutions.
  bool has_closed_form() const { return ur_wrist_ != nullptr; }
  /// Internal: the fitted closed-form geometry, or nullptr.
  const internal::UrWrist* ur_wrist() const { return ur_wrist_.get(); }

 private:
  // One movable joint on the chain, with every fixed transform since the previous one.
  struct Step {
    Eigen::Isometry3d X_before = Eigen::Isometry3d::Identity();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    bool prismatic = false;
    int variable = 0;  // index into q
    double multiplier = 1.0;
    double offset = 0.0;
  };

  RobotModel model_;
  std::string base_link_;
  std::string tip_link_;
  Eigen::Isometry3d X_EG_;
  std::vector<int> joint_indices_;
  std::vector<Step> steps_;
  Eigen::Isometry3d X_last_G_ = Eigen::Isometry3d::Identity();  // after the last step
  Eigen::VectorXd lower_;
  Eigen::VectorXd upper_;
  int base_index_ = 0;
  std::shared_ptr<const internal::UrWrist> ur_wrist_;
};

enum class IkStatus {
  kSolved,       ///< within the tolerances and the joint limits
  kUnreachable,  ///< no seed converged; the result holds the closest attempt and its residual
};

struct IkOptions {
  double position_tolerance_m = 1e-9;       ///< solved when |p error| is below this
  double orientation_tolerance_rad = 1e-9;  ///< and the rotation error angle below this
  int max_iterations = 100;                 ///< per seed
  /// Seeds tried after the given one: uniform random values within the limits ([-pi, pi]
  /// for continuous joints) from a generator seeded with `random_seed`.
  int num_random_seeds = 50;
  std::uint64_t random_seed = 1;
  /// Run every seed and keep the solution nearest to the given seed (else stop at the first
  /// solution). Nearest: smallest Euclidean distance in joint space, after moving each
  /// revolute joint by whole turns towards the given seed where its limits allow.
  bool explore_all_seeds = false;
  /// For chains with a closed form (KinematicChain::has_closed_form), take every closed-form
  /// solution within the limits (refined by the numerical solver) instead of the seeds; the
  /// seeds are still tried when the closed form finds none.
  bool use_closed_form = true;
};

struct IkResult {
  IkStatus status = IkStatus::kUnreachable;
  Eigen::VectorXd q;                   ///< the solution, or the closest attempt when unreachable
  double position_error_m = 0.0;       ///< |p_RG(q) - p_target|
  double orientation_error_rad = 0.0;  ///< angle of R_RG(q)^T R_target
  int seeds_tried = 0;                 ///< numerical seeds tried (0 when the closed form answered)
  int solutions_found = 0;             ///< distinct solutions found
  bool closed_form = false;            ///< the solutions came from the closed form
  bool solved() const { return status == IkStatus::kSolved; }
};

/// Inverse kinematics of the TCP pose X_RG_target within joint limits: the closed form when
/// the chain has one, else (or when it finds nothing) damped least squares
/// (Levenberg-Marquardt with the damping tied to the residual, joint limits kept by the step)
/// from `seed` and then from random seeds. Of several solutions the one nearest to `seed`. Throws
/// asmv::Error when the pose or the seed is not finite or the seed has the wrong size. An
/// unreachable pose is a result, not an error.
IkResult SolveIk(const KinematicChain& chain, const Eigen::Isometry3d& X_RG_target,
                 const Eigen::VectorXd& seed, const IkOptions& options = {});

/// A TCP pose at a time.
struct TimedPose {
  double t_s = 0.0;
  Eigen::Isometry3d X_RG = Eigen::Isometry3d::Identity();
};

struct PathOptions {
  /// For the exploration when the warm-started solve fails or jumps (explore_all_seeds is
  /// forced on there).
  IkOptions ik;
  /// A step larger than this in any revolute joint (rad) or prismatic joint (m) between
  /// consecutive reachable samples is a jump: a branch change the robot could not follow.
  double jump_threshold_rad = 0.5;
  double jump_threshold_m = 0.05;
  /// Samples whose manipulability is below this are reported as near a singularity.
  double singular_manipulability = 1e-3;
};

struct PathSample {
  double t_s = 0.0;
  bool reachable = false;
  Eigen::VectorXd q;  ///< the joint values (the closest attempt when unreachable)
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
  /// Largest joint change from the previous reachable sample (rad or m; the seed for the
  /// first sample), and the chain joint where it happens.
  double max_step = 0.0;
  int max_step_joint = -1;
  bool jump = false;
  double manipulability = 0.0;
};

/// A sample named by its index in the path and its time.
struct PathEvent {
  int index = 0;
  double t_s = 0.0;
};

struct PathResult {
  std::vector<PathSample> samples;  ///< one per input pose
  std::vector<PathEvent> unreachable;
  std::vector<PathEvent> jumps;
  std::vector<PathEvent> near_singular;
  double min_manipulability = 0.0;  ///< over reachable samples
  int min_manipulability_index = -1;
  bool all_reachable() const { return unreachable.empty(); }
};

/// Follows TCP poses sample by sample from the joint values `seed` (the robot's
/// configuration before the path). Each sample is solved warm-started from the previous
/// reachable solution; when that fails, or lands farther than the jump threshold, every seed
/// of options.ik is explored and the solution nearest to the previous one is taken (the
/// first sample always explores, taking the solution nearest to `seed`). Unreachable
/// samples keep the previous solution as the reference for the next. Throws asmv::Error
/// for a non-finite pose (naming its index) or a bad seed.
PathResult FollowPath(const KinematicChain& chain, const std::vector<TimedPose>& path,
                      const Eigen::VectorXd& seed, const PathOptions& options = {});

}  // namespace asmv::robots
