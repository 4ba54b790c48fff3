#include "robots/kinematics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "tools/base/error.h"
#include "tests/test_support.h"

namespace asmv::robots {
namespace {

using ::testing::HasSubstr;

// fk_reference.json gives poses to 6 decimals, so it matches to 5e-7; the conformance requirement is 1e-6.
constexpr double kReferencePosition = 1e-6;
constexpr double kReferenceRotation = 1e-6;
// Round trips through IK: the solver converges to 1e-9; the requirement is 1e-6 m and 1e-5 rad.
constexpr double kRoundTripPosition = 1e-6;
constexpr double kRoundTripRotation = 1e-5;
// Central differences with h = 1e-6 are accurate to about h^2 times the third derivative.
constexpr double kFiniteDifference = 1e-8;
// Joint values that should be the same solution (solver tolerance 1e-9 amplified by J^-1).
constexpr double kSameSolution = 1e-6;

std::string ShippedArm() { return testing::SourceDir() + "/robots/ur5e/ur5e.urdf"; }
std::string ShippedGripper() { return testing::SourceDir() + "/robots/ur5e/ur5e_gripper.urdf"; }

using testing::ExpectError;

double RotationError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

Eigen::VectorXd RandomWithinLimits(const KinematicChain& chain, std::mt19937_64& rng) {
  Eigen::VectorXd q(chain.num_joints());
  for (int i = 0; i < chain.num_joints(); ++i) {
    const double lo = std::isfinite(chain.lower()[i]) ? chain.lower()[i] : -M_PI;
    const double hi = std::isfinite(chain.upper()[i]) ? chain.upper()[i] : M_PI;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

// ---- Conformance with the makers' published parameters ------------------------------------

struct ReferencePose {
  Eigen::VectorXd q;
  Eigen::Isometry3d X;
};

std::vector<ReferencePose> ReadReference(const std::string& robot) {
  std::ifstream in(testing::SharedDataDir() + "/reference/fk_reference.json");
  const nlohmann::json json = nlohmann::json::parse(in);
  std::vector<ReferencePose> poses;
  for (const auto& entry : json.at(robot).at("poses")) {
    ReferencePose pose;
    const auto q = entry.at("q").get<std::vector<double>>();
    pose.q = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
    pose.X = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      pose.X.translation()[r] = entry.at("ref_pose").at("xyz")[r].get<double>();
      for (int c = 0; c < 3; ++c) pose.X.linear()(r, c) = entry.at("ref_pose").at("R")[r][c];
    }
    poses.push_back(pose);
  }
  EXPECT_EQ(poses.size(), 4u) << robot;
  return poses;
}

// Pose of `tip` relative to `base` (links anywhere in the tree) from the model's link poses.
Eigen::Isometry3d RelativePose(const RobotModel& model, const std::string& base,
                               const std::string& tip, const Eigen::VectorXd& positions) {
  const auto X_RL = model.LinkPoses(positions);
  return X_RL[model.LinkIndex(base)].inverse() * X_RL[model.LinkIndex(tip)];
}

void ExpectMatchesReference(const Eigen::Isometry3d& actual, const Eigen::Isometry3d& expected,
                            const std::string& what) {
  EXPECT_LT((actual.translation() - expected.translation()).norm(), kReferencePosition) << what;
  EXPECT_LT((actual.linear() - expected.linear()).cwiseAbs().maxCoeff(), kReferenceRotation)
      << what;
}

TEST(ConformanceTest, ShippedUr5eMatchesPublishedDhTable) {
  ASMV_REQUIRE_SHARED_DATA();
  const RobotModel model = RobotModel::LoadFile(ShippedArm());
  const KinematicChain chain(model, "base", "tool0");
  ASSERT_EQ(chain.num_joints(), 6);
  // base_link is the UR base turned by pi about z: x and y change sign.
  const KinematicChain from_base_link(model, "base_link", "tool0");
  Eigen::Isometry3d X_base_link_base = Eigen::Isometry3d::Identity();
  X_base_link_base.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (const ReferencePose& reference : ReadReference("UR5e")) {
    ExpectMatchesReference(chain.Pose(reference.q), reference.X, "base->tool0");
    ExpectMatchesReference(from_base_link.Pose(reference.q), X_base_link_base * reference.X,
                           "base_link->tool0");
  }
}

TEST(ConformanceTest, SharedUrdfsMatchPublishedParameters) {
  ASMV_REQUIRE_SHARED_DATA();
  const std::string data = testing::SharedDataDir();
  RobotLoadOptions options;
  options.package_paths = {data + "/universal_robot", data};
  struct Case {
    const char* reference;
    std::string urdf;
    const char* base;
    const char* tip;
    double tool_z;  // flange offset along the tip's z (the iiwa URDF has no flange link)
  };
  const std::vector<Case> cases = {
      {"UR5e", data + "/universal_robot/ur_description/urdf/ur5e.urdf", "base", "tool0", 0},
      {"UR5", data + "/universal_robot/ur_description/urdf/ur5.urdf", "base", "tool0", 0},
      {"Panda", data + "/example-robot-data/robots/panda_description/urdf/panda.urdf",
       "panda_link0", "panda_link8", 0},
      {"iiwa14_link7+0.045", data + "/bullet3/data/kuka_iiwa/model.urdf", "lbr_iiwa_link_0",
       "lbr_iiwa_link_7", 0.045},
  };
  for (const Case& c : cases) {
    const RobotModel model = RobotModel::LoadFile(c.urdf, options);
    Eigen::Isometry3d X_EG = Eigen::Isometry3d::Identity();
    X_EG.translation().z() = c.tool_z;
    for (const ReferencePose& reference : ReadReference(c.reference)) {
      if (std::string(c.base) == "base") {
        // UR 'base' is a child of base_link, not an ancestor of tool0: compare link poses.
        ExpectMatchesReference(
            RelativePose(model, c.base, c.tip,
                         KinematicChain(model, "base_link", c.tip).ModelPositions(reference.q)),
            reference.X, c.reference);
      } else {
        const KinematicChain chain(model, c.base, c.tip, X_EG);
        ASSERT_EQ(chain.num_joints(), reference.q.size()) << c.reference;
        ExpectMatchesReference(chain.Pose(reference.q), reference.X, c.reference);
      }
    }
  }
}

// ---- Chains, FK of every link, Jacobian ---------------------------------------------------

TEST(KinematicChainTest, LinkPosesAgreeWithChainPose) {
  const RobotModel model = RobotModel::LoadFile(ShippedGripper());
  const KinematicChain chain(model, "base_link", "tcp");
  EXPECT_EQ(chain.joint_names(),
            (std::vector<std::string>{"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
                                      "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"}));
  Eigen::VectorXd q(6);
  q << 0.3, -1.1, 1.4, -0.8, 1.2, 0.5;
  const auto X_RL = chain.LinkPoses(q);
  ASSERT_EQ(X_RL.size(), model.links().size());
  EXPECT_LT((X_RL[model.LinkIndex("tcp")].matrix() - chain.Pose(q).matrix()).norm(), 1e-12);
  EXPECT_TRUE(X_RL[model.LinkIndex("base_link")].isApprox(Eigen::Isometry3d::Identity()));
  // The tcp is 0.115 m out of the flange along the flange's z.
  const Eigen::Isometry3d X_tool0_tcp =
      X_RL[model.LinkIndex("tool0")].inverse() * X_RL[model.LinkIndex("tcp")];
  EXPECT_LT((X_tool0_tcp.translation() - Eigen::Vector3d(0, 0, 0.115)).norm(), 1e-12);
}

TEST(KinematicChainTest, ToolFrameOffsetsTheTip) {
  const RobotModel model = RobotModel::LoadFile(ShippedArm());
  Eigen::Isometry3d X_EG = Eigen::Isometry3d::Identity();
  X_EG.translation() = Eigen::Vector3d(0.01, 0.02, 0.1);
  const KinematicChain bare(model, "base_link", "tool0");
  const KinematicChain tool(model, "base_link", "tool0", X_EG);
  const Eigen::VectorXd q = (Eigen::VectorXd(6) << 0.1, -0.5, 1.0, 0.2, 0.7, -0.4).finished();
  EXPECT_LT((tool.Pose(q).matrix() - (bare.Pose(q) * X_EG).matrix()).norm(), 1e-12);
}

TEST(KinematicChainTest, JacobianMatchesFiniteDifferences) {
  const RobotModel model = RobotModel::LoadFile(ShippedGripper());
  const KinematicChain chain(model, "base_link", "tcp");
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::VectorXd q = RandomWithinLimits(chain, rng);
    Eigen::Isometry3d X;
    Jacobian J;
    chain.PoseAndJacobian(q, &X, &J);
    const double h = 1e-6;
    for (int i = 0; i < 6; ++i) {
      Eigen::VectorXd plus = q, minus = q;
      plus[i] += h;
      minus[i] -= h;
      const Eigen::Isometry3d Xp = chain.Pose(plus), Xm = chain.Pose(minus);
      const Eigen::Vector3d v = (Xp.translation() - Xm.translation()) / (2 * h);
      const Eigen::AngleAxisd turn(Xp.linear() * Xm.linear().transpose());
      const Eigen::Vector3d w = turn.axis() * turn.angle() / (2 * h);
      EXPECT_LT((J.col(i).head<3>() - v).norm(), kFiniteDifference) << i;
      EXPECT_LT((J.col(i).tail<3>() - w).norm(), kFiniteDifference) << i;
    }
  }
}

TEST(KinematicChainTest, MimicJointOnTheChainFollowsItsMaster) {
  const RobotModel model = RobotModel::FromString(R"(<robot name="r">
    <link name="a"/><link name="b"/><link name="c"/>
    <joint name="j1" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
    </joint>
    <joint name="j2" type="continuous"><parent link="b"/><child link="c"/><origin xyz="1 0 0"/>
      <axis xyz="0 0 1"/><mimic joint="j1" multiplier="-1"/></joint></robot>)",
                                                  "mimic.urdf", ".");
  const KinematicChain chain(model, "a", "c");
  ASSERT_EQ(chain.num_joints(), 1);
  const Eigen::Isometry3d X = chain.Pose(Eigen::VectorXd::Constant(1, 0.5));
  // c sits at (cos 0.5, sin 0.5, 0) and is turned back to the identity by the mimic.
  EXPECT_LT((X.translation() - Eigen::Vector3d(std::cos(0.5), std::sin(0.5), 0)).norm(), 1e-12);
  EXPECT_LT((X.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  Eigen::Isometry3d unused;
  Jacobian J;
  chain.PoseAndJacobian(Eigen::VectorXd::Constant(1, 0.5), &unused, &J);
  EXPECT_LT(J.col(0).tail<3>().norm(), 1e-12);  // the two rotations cancel
}

TEST(KinematicChainTest, ManipulabilityVanishesAtSingularities) {
  const RobotModel model = RobotModel::LoadFile(ShippedArm());
  const KinematicChain chain(model, "base_link", "tool0");
  Eigen::VectorXd q(6);
  q << 0.3, -1.1, 1.4, -0.8, 1.2, 0.5;
  EXPECT_GT(chain.Manipulability(q), 1e-3);
  Eigen::VectorXd wrist = q;
  wrist[4] = 0;  // wrist 2 at zero: wrist 1 and wrist 3 axes line up
  EXPECT_LT(chain.Manipulability(wrist), 1e-12);
  Eigen::VectorXd elbow = q;
  elbow[2] = 0;  // stretched elbow
  EXPECT_LT(chain.Manipulability(elbow), 1e-12);
}

TEST(KinematicChainTest, BadChainsAndValuesAreErrors) {
  const RobotModel model = RobotModel::LoadFile(ShippedGripper());
  ExpectError([&] { KinematicChain(model, "base_link", "flange_nowhere"); },
              {"ur5e_gripper.urdf", "no link named 'flange_nowhere'"});
  ExpectError([&] { KinematicChain(model, "tool0", "base_link"); },
              {"ur5e_gripper.urdf", "no chain from base link 'tool0' to tip link 'base_link'"});
  ExpectError([&] { KinematicChain(model, "finger_left", "tcp"); },
              {"ur5e_gripper.urdf", "'finger_left' is not an ancestor of 'tcp'"});
  const KinematicChain chain(model, "base_link", "tcp");
  ExpectError([&] { chain.Pose(Eigen::VectorXd::Zero(5)); },
              {"ur5e_gripper.urdf", "has 6 joints, got 5 joint values"});
  ExpectError([&] { chain.Pose(Eigen::VectorXd::Constant(6, NAN)); },
              {"ur5e_gripper.urdf", "finite"});
}

// ---- Inverse kinematics -------------------------------------------------------------------

void ExpectRoundTrips(const KinematicChain& chain, int trials, std::uint64_t seed,
                      const IkOptions& options = {}) {
  std::mt19937_64 rng(seed);
  int solved = 0;
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::VectorXd q = RandomWithinLimits(chain, rng);
    const Eigen::Isometry3d target = chain.Pose(q);
    const Eigen::VectorXd start = RandomWithinLimits(chain, rng);  // unrelated to q
    const IkResult result = SolveIk(chain, target, start, options);
    ASSERT_TRUE(result.solved()) << chain.model().name() << " trial " << trial << ": residual "
                                 << result.position_error_m << " m, "
                                 << result.orientation_error_rad << " rad";
    ++solved;
    const Eigen::Isometry3d reached = chain.Pose(result.q);
    EXPECT_LT((reached.translation() - target.translation()).norm(), kRoundTripPosition);
    EXPECT_LT(RotationError(reached, target), kRoundTripRotation);
    EXPECT_TRUE(chain.WithinLimits(result.q));
  }
  EXPECT_EQ(solved, trials);
}

TEST(InverseKinematicsTest, RoundTripsOnShippedArm) {
  const RobotModel model = RobotModel::LoadFile(ShippedGripper());
  const KinematicChain chain(model, "base_link", "tcp");
  ASSERT_TRUE(chain.has_closed_form());
  ExpectRoundTrips(chain, 200, 11);
  IkOptions numerical;
  numerical.use_closed_form = false;
  ExpectRoundTrips(chain, 200, 11, numerical);
}

TEST(InverseKinematicsTest, RoundTripsOnSevenAxisArms) {
  ASMV_REQUIRE_SHARED_DATA();
  const std::string data = testing::SharedDataDir();
  RobotLoadOptions options;
  options.package_paths = {data};
  const RobotModel panda = RobotModel::LoadFile(
      data + "/example-robot-data/robots/panda_description/urdf/panda.urdf", options);
  ExpectRoundTrips(KinematicChain(panda, "panda_link0", "panda_link8"), 100, 12);
  const RobotModel iiwa = RobotModel::LoadFile(data + "/bullet3/data/kuka_iiwa/model.urdf");
  ExpectRoundTrips(KinematicChain(iiwa, "lbr_iiwa_link_0", "lbr_iiwa_link_7"), 100, 13);
}

TEST(InverseKinematicsTest, TakesTheSolutionNearestTheSeed) {
  const RobotModel model = RobotModel::LoadFile(ShippedArm());
  const KinematicChain chain(model, "base_link", "tool0");
  Eigen::VectorXd q(6);
  q << 0.3, -1.1, 1.4, -0.8, 1.2, 0.5;
  IkOptions explore;
  explore.explore_all_seeds = true;
  const Eigen::Isometry3d target = chain.Pose(q);
  // A UR arm has up to 8 solutions per pose (shoulder, elbow, wrist): several are found.
  const IkResult near_q = SolveIk(chain, target, q + Eigen::VectorXd::Constant(6, 0.05), explore);
  ASSERT_TRUE(near_q.solved());
  EXPECT_GE(near_q.solutions_found, 4);
  EXPECT_LT((near_q.q - q).cwiseAbs().maxCoeff(), kSameSolution);

  // The elbow-flipped solution of the same pose (found by the search above, elbow of the
  // opposite sign) is returned when the seed lies next to it instead.
  Eigen::VectorXd flipped_seed = q;
  flipped_seed[2] = -q[2];
  const IkResult other = SolveIk(chain, target, flipped_seed, explore);
  ASSERT_TRUE(other.solved());
  EXPECT_LT(other.q[2], 0);  // elbow on the other side
  const Eigen::Isometry3d reached = chain.Pose(other.q);
  EXPECT_LT((reached.translation() - target.translation()).norm(), kRoundTripPosition);
  // It is at least as near to its seed as the first solution is.
  EXPECT_LE((other.q - flipped_seed).norm(), (q - flipped_seed).norm());
}

TEST(InverseKinematicsTest, UnreachablePoseReportsResidual) {
  const RobotModel model = RobotModel::LoadFile(ShippedArm());
  const KinematicChain chain(model, "base_link", "tool0");
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation() = Eigen::Vector3d(1.5, 0, 0.2);  // the UR5e reaches about 0.9 m
  IkOptions options;
  options.num_random_seeds = 4;
  const IkResult result = SolveIk(chain, target, Eigen::VectorXd::Zero(6), options);
  EXPECT_EQ(result.status, IkStatus::kUnreachable);
  // The arm stretches towards the target: at least 1.5 - (0.425 + 0.3922 + 0.1333 + 0.0997 +
  // 0.0996) = 0.35 m short, by the sum of every length from the shoulder.
  EXPECT_GT(result.position_error_m, 0.35);
  EXPECT_EQ(result.q.size(), 6);
  EXPECT_EQ(result.seeds_tried, 5);
}

TEST(InverseKinematicsTest, NanPoseIsAnError) {
  const RobotModel model = RobotModel::LoadFile(ShippedArm());
  const KinematicChain chain(model, "base_link", "tool0");
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.translation().x() = NAN;
  ExpectError([&] { SolveIk(chain, target, Eigen::VectorXd::Zero(6)); },
              {"ur5e.urdf", "target pose is not finite"});
  ExpectError([&] { SolveIk(chain, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(4)); },
              {"ur5e.urdf", "got 4 joint values"});
}

TEST(InverseKinematicsTest, RoundedRotationsAreAcceptedAndNonRotationsRejected) {
  const RobotModel model = RobotModel::LoadFile(ShippedArm());
  const KinematicChain chain(model, "base_link", "tool0");
  Eigen::VectorXd q(6);
  q << 0.3, -1.1, 1.4, -0.8, 1.2, 0.5;
  const Eigen::Isometry3d exact = chain.Pose(q);
  // A quaternion written with 6 decimals, as in a trace file, turned into a matrix as is.
  Eigen::Quaterniond rounded(exact.linear());
  rounded.coeffs() = (rounded.coeffs() * 1e6).array().round() / 1e6;
  Eigen::Isometry3d target = exact;
  target.linear() = rounded.toRotationMatrix();  // not normalised: slightly off a rotation
  const IkResult result = SolveIk(chain, target, q);
  ASSERT_TRUE(result.solved());
  EXPECT_LT((chain.Pose(result.q).translation() - exact.translation()).norm(), 1e-9);
  EXPECT_LT(RotationError(chain.Pose(result.q), exact), 1e-5);  // the rounding, 5e-7 each
  target.linear() *= 2;
  ExpectError([&] { SolveIk(chain, target, q); }, {"ur5e.urdf", "not orthonormal"});
}

// Top-down grasps (tcp z along -z of the base) over the working area in front of the arm,
// parts on the table the base stands on (z = 0).
TEST(InverseKinematicsTest, TopDownGraspsReachableInFrontOfTheBase) {
  const RobotModel model = RobotModel::LoadFile(ShippedGripper());
  const KinematicChain chain(model, "base_link", "tcp");
  Eigen::VectorXd seed(6);
  seed << 0, -1.5707963267948966, 1.5707963267948966, -1.5707963267948966, -1.5707963267948966, 0;
  for (double x : {0.4, 0.5, 0.6}) {
    for (double y : {-0.2, 0.0, 0.2}) {
      for (double z : {0.02, 0.15, 0.3}) {
        for (double yaw : {0.0, M_PI / 2, M_PI}) {
          Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
          target.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
          target.translation() = Eigen::Vector3d(x, y, z);
          const IkResult result = SolveIk(chain, target, seed);
          EXPECT_TRUE(result.solved()) << x << " " << y << " " << z << " yaw " << yaw;
          // Nothing of the arm below the table: every link frame stays above z = 0.
          for (const auto& X : chain.LinkPoses(result.q)) {
            EXPECT_GT(X.translation().z(), -1e-9) << x << " " << y << " " << z;
          }
        }
      }
    }
  }
}

// ---- Following a path ---------------------------------------------------------------------

// A smooth joint motion and the tool poses it produces: a reachable path on one branch.
std::vector<TimedPose> PathOf(const KinematicChain& chain, const Eigen::VectorXd& q0,
                              const Eigen::VectorXd& amplitude, int samples,
                              std::vector<Eigen::VectorXd>* joints) {
  std::vector<TimedPose> path;
  for (int i = 0; i < samples; ++i) {
    const double t = i / 90.0;  // 90 Hz, a tracker's rate
    const Eigen::VectorXd q = q0 + amplitude * std::sin(2 * M_PI * 0.5 * t);
    joints->push_back(q);
    path.push_back({t, chain.Pose(q)});
  }
  return path;
}

TEST(FollowPathTest, StaysOnTheBranchOfAContinuousPath) {
  const RobotModel model = RobotModel::LoadFile(ShippedGripper());
  const KinematicChain chain(model, "base_link", "tcp");
  Eigen::VectorXd q0(6), amplitude(6);
  q0 << 0.2, -1.2, 1.6, -1.9, -1.5, 0.3;
  amplitude << 0.4, 0.3, -0.5, 0.4, 0.3, 0.8;
  std::vector<Eigen::VectorXd> joints;
  const auto path = PathOf(chain, q0, amplitude, 180, &joints);
  const PathResult result = FollowPath(chain, path, q0);
  ASSERT_EQ(result.samples.size(), path.size());
  EXPECT_TRUE(result.all_reachable());
  EXPECT_TRUE(result.jumps.empty());
  EXPECT_TRUE(result.near_singular.empty());
  for (size_t i = 0; i < path.size(); ++i) {
    // The joint motion that made the path is the branch followed.
    EXPECT_LT((result.samples[i].q - joints[i]).cwiseAbs().maxCoeff(), kSameSolution) << i;
    EXPECT_DOUBLE_EQ(result.samples[i].t_s, path[i].t_s);
  }
  EXPECT_GT(result.min_manipulability, 0);
  EXPECT_GE(result.min_manipulability_index, 0);
}

TEST(FollowPathTest, ReportsUnreachableSamplesByIndexAndTime) {
  const RobotModel model = RobotModel::LoadFile(ShippedArm());
  const KinematicChain chain(model, "base_link", "tool0");
  Eigen::VectorXd q0(6);
  q0 << 0.2, -1.2, 1.6, -1.9, -1.5, 0.3;
  const Eigen::Isometry3d start = chain.Pose(q0);
  std::vector<TimedPose> path;
  for (int i = 0; i < 10; ++i) {
    Eigen::Isometry3d X = start;
    if (i == 4 || i == 5) X.translation() += Eigen::Vector3d(2.0, 0, 0);  // out of reach
    path.push_back({0.5 * i, X});
  }
  PathOptions options;
  options.ik.num_random_seeds = 4;
  const PathResult result = FollowPath(chain, path, q0, options);
  ASSERT_EQ(result.unreachable.size(), 2u);
  EXPECT_EQ(result.unreachable[0].index, 4);
  EXPECT_DOUBLE_EQ(result.unreachable[0].t_s, 2.0);
  EXPECT_EQ(result.unreachable[1].index, 5);
  EXPECT_DOUBLE_EQ(result.unreachable[1].t_s, 2.5);
  EXPECT_FALSE(result.samples[4].reachable);
  EXPECT_GT(result.samples[4].position_error_m, 0.5);
  EXPECT_TRUE(result.samples[6].reachable);  // back on the path from the last solution
  EXPECT_LT((result.samples[6].q - q0).cwiseAbs().maxCoeff(), kSameSolution);
  EXPECT_TRUE(result.jumps.empty());
}

// A planar arm of three revolute joints about z (links 1 m, 1 m, and a 0.5 m tool), with the
// first joint limited to [-1, 1]. Its wrist point (tool pose minus 0.5 m along the tool x)
// at distance r = 1.2 from the base has two solutions: q1 = phi -+ b, q2 = +-2b with
// b = acos(r / 2) = 0.9273 (isosceles triangle), phi the wrist point's direction.
TEST(FollowPathTest, FlagsTheJumpWhenTheBranchRunsIntoALimit) {
  const RobotModel model = RobotModel::FromString(R"(<robot name="planar">
    <link name="l0"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="tool"/>
    <joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="1 0 0"/>
      <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
    <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="1 0 0"/>
      <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
    <joint name="t" type="fixed"><parent link="l3"/><child link="tool"/><origin xyz="0.5 0 0"/>
    </joint></robot>)",
                                                  "planar.urdf", ".");
  const KinematicChain chain(model, "l0", "tool");
  const double b = std::acos(0.6);
  std::vector<TimedPose> path;
  for (int i = 0; i <= 50; ++i) {
    const double phi = 0.01 * i;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();  // tool along x: theta = 0
    X.translation() = Eigen::Vector3d(1.2 * std::cos(phi) + 0.5, 1.2 * std::sin(phi), 0);
    path.push_back({0.1 * i, X});
  }
  // Start on the branch q1 = phi + b: it leaves the limit q1 <= 1 once phi > 1 - b = 0.0727,
  // at sample 8 (phi = 0.08). There the other branch q1 = phi - b, q2 = 2b, q3 = -q1 - q2 is
  // taken: from sample 7 joint 2 moves most, from -2b to 2b (4b = 3.71 rad).
  const Eigen::VectorXd seed = (Eigen::VectorXd(3) << b, -2 * b, b).finished();
  PathOptions options;
  options.ik.num_random_seeds = 8;
  const PathResult result = FollowPath(chain, path, seed, options);
  EXPECT_TRUE(result.all_reachable());
  ASSERT_EQ(result.jumps.size(), 1u);
  EXPECT_EQ(result.jumps[0].index, 8);
  EXPECT_DOUBLE_EQ(result.jumps[0].t_s, 0.8);
  const PathSample& jump = result.samples[8];
  EXPECT_EQ(jump.max_step_joint, 1);
  EXPECT_NEAR(jump.max_step, 4 * b, kSameSolution);
  EXPECT_NEAR(jump.q[0], 0.08 - b, kSameSolution);
  EXPECT_NEAR(result.samples[7].q[0], 0.07 + b, kSameSolution);
  EXPECT_NEAR(result.samples[50].q[0], 0.5 - b, kSameSolution);  // stays on the new branch
}

TEST(FollowPathTest, ReportsSamplesNearASingularity) {
  const RobotModel model = RobotModel::LoadFile(ShippedArm());
  const KinematicChain chain(model, "base_link", "tool0");
  Eigen::VectorXd q0(6), amplitude(6);
  q0 << 0.2, -1.2, 1.6, -1.9, 0.3, 0.3;  // wrist 2 swings through 0 (wrist singularity)
  amplitude << 0, 0, 0, 0, -0.6, 0;
  std::vector<Eigen::VectorXd> joints;
  const auto path = PathOf(chain, q0, amplitude, 90, &joints);
  const PathResult result = FollowPath(chain, path, q0);
  EXPECT_TRUE(result.all_reachable());
  ASSERT_FALSE(result.near_singular.empty());
  EXPECT_LT(result.min_manipulability, 1e-3);
  EXPECT_TRUE(result.jumps.empty());
  // Wrist 2 = 0.3 - 0.6 sin(pi t) crosses zero at t = 1/6 and 5/6 s: samples 15 and 75 at
  // 90 Hz. Both are reported, and the least manipulable sample is one of them.
  auto reported = [&](int index) {
    return std::any_of(result.near_singular.begin(), result.near_singular.end(),
                       [&](const PathEvent& e) { return e.index == index; });
  };
  EXPECT_TRUE(reported(15));
  EXPECT_TRUE(reported(75));
  EXPECT_TRUE(std::abs(result.min_manipulability_index - 15) <= 1 ||
              std::abs(result.min_manipulability_index - 75) <= 1)
      << result.min_manipulability_index;
  for (const PathEvent& e : result.near_singular) {
    EXPECT_LT(std::min(std::abs(e.index - 15), std::abs(e.index - 75)), 3) << e.index;
  }
}

TEST(FollowPathTest, IsDeterministic) {
  const RobotModel model = RobotModel::LoadFile(ShippedGripper());
  const KinematicChain chain(model, "base_link", "tcp");
  Eigen::VectorXd q0(6), amplitude(6);
  q0 << 0.2, -1.2, 1.6, -1.9, -1.5, 0.3;
  amplitude << 1.4, 0.6, -1.0, 0.8, 0.9, 1.6;
  std::vector<Eigen::VectorXd> joints;
  const auto path = PathOf(chain, q0, amplitude, 90, &joints);
  const PathResult a = FollowPath(chain, path, q0);
  const PathResult b = FollowPath(chain, path, q0);
  for (size_t i = 0; i < path.size(); ++i) {
    EXPECT_EQ(a.samples[i].q, b.samples[i].q);  // bitwise
  }
}

TEST(FollowPathTest, NanSampleIsAnErrorNamingIt) {
  const RobotModel model = RobotModel::LoadFile(ShippedArm());
  const KinematicChain chain(model, "base_link", "tool0");
  std::vector<TimedPose> path(3);
  path[2].X_RG.translation().y() = NAN;
  ExpectError([&] { FollowPath(chain, path, Eigen::VectorXd::Zero(6)); },
              {"ur5e.urdf", "path sample 2", "not finite"});
}

}  // namespace
}  // namespace asmv::robots
