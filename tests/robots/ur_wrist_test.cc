#include "robots/ur_wrist.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "robots/kinematics.h"
#include "tests/test_support.h"

namespace asmv::robots {
namespace {

// Closed-form solutions are refined to 1e-9 by the solver; before that they are exact up to
// the URDF's rounding (1e-10) amplified by the arm's lengths.
constexpr double kClosedFormPose = 1e-8;
// Same solution after whole turns are removed (radians).
constexpr double kSameSolution = 1e-6;

std::string Shipped(const char* file) { return testing::SourceDir() + "/robots/ur5e/" + file; }

double TurnDistance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double worst = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    worst = std::max(worst, std::abs(std::remainder(a[i] - b[i], 2 * M_PI)));
  }
  return worst;
}

bool Contains(const std::vector<Eigen::VectorXd>& solutions, const Eigen::VectorXd& q) {
  for (const auto& s : solutions) {
    if (TurnDistance(s, q) < kSameSolution) return true;
  }
  return false;
}

TEST(UrWristTest, RecognisesUrTypeChainsOnly) {
  const RobotModel gripper = RobotModel::LoadFile(Shipped("ur5e_gripper.urdf"));
  EXPECT_TRUE(KinematicChain(gripper, "base_link", "tcp").has_closed_form());
  EXPECT_TRUE(KinematicChain(gripper, "base", "tool0").has_closed_form());
  // Five joints: no closed form.
  EXPECT_FALSE(KinematicChain(gripper, "base_link", "wrist_2_link").has_closed_form());
}

TEST(UrWristTest, SharedArmsAreRecognised) {
  ASMV_REQUIRE_SHARED_DATA();
  const std::string data = testing::SharedDataDir();
  RobotLoadOptions options;
  options.package_paths = {data + "/universal_robot", data};
  for (const char* urdf : {"/universal_robot/ur_description/urdf/ur5e.urdf",
                           "/universal_robot/ur_description/urdf/ur5.urdf"}) {
    const RobotModel model = RobotModel::LoadFile(data + urdf, options);
    EXPECT_TRUE(KinematicChain(model, "base_link", "tool0").has_closed_form()) << urdf;
  }
  const RobotModel panda = RobotModel::LoadFile(
      data + "/example-robot-data/robots/panda_description/urdf/panda.urdf", options);
  EXPECT_FALSE(KinematicChain(panda, "panda_link0", "panda_link8").has_closed_form());
}

// Every closed-form solution reaches the pose and the configuration that made the pose is one
// of them. The elbow can always flip (the same triangle mirrored), so there are at least 2;
// the other shoulder or wrist moves the elbow's target point, which may then be out of reach.
TEST(UrWristTest, SolutionsReachThePose) {
  const RobotModel model = RobotModel::LoadFile(Shipped("ur5e_gripper.urdf"));
  const KinematicChain chain(model, "base_link", "tcp");
  ASSERT_TRUE(chain.has_closed_form());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  int with_eight = 0;
  for (int trial = 0; trial < 100; ++trial) {
    Eigen::VectorXd q(6);
    for (int i = 0; i < 6; ++i) q[i] = angle(rng);
    const Eigen::Isometry3d target = chain.Pose(q);
    const auto solutions = internal::UrWristSolutions(*chain.ur_wrist(), target, q[5]);
    EXPECT_TRUE(Contains(solutions, q)) << "trial " << trial;
    for (const auto& s : solutions) {
      const Eigen::Isometry3d reached = chain.Pose(s);
      EXPECT_LT((reached.matrix() - target.matrix()).cwiseAbs().maxCoeff(), kClosedFormPose);
    }
    EXPECT_GE(solutions.size(), 2u) << "trial " << trial;
    with_eight += solutions.size() == 8 ? 1 : 0;
  }
  EXPECT_GE(with_eight, 50);  // 73 of these 100 random poses have all 8
}

// Second algorithm: every solution the numerical solver finds from many seeds is one of the
// closed form's, and the closed form finds the nearest one to the seed.
TEST(UrWristTest, AgreesWithTheNumericalSolver) {
  const RobotModel model = RobotModel::LoadFile(Shipped("ur5e.urdf"));
  const KinematicChain chain(model, "base_link", "tool0");
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd q(6), seed(6);
    for (int i = 0; i < 6; ++i) q[i] = angle(rng);
    for (int i = 0; i < 6; ++i) seed[i] = angle(rng);
    const Eigen::Isometry3d target = chain.Pose(q);
    const auto closed = internal::UrWristSolutions(*chain.ur_wrist(), target, q[5]);
    IkOptions numerical;
    numerical.use_closed_form = false;
    numerical.explore_all_seeds = true;
    numerical.num_random_seeds = 100;
    numerical.random_seed = 100 + trial;
    const IkResult by_seeds = SolveIk(chain, target, seed, numerical);
    ASSERT_TRUE(by_seeds.solved());
    EXPECT_FALSE(by_seeds.closed_form);
    EXPECT_TRUE(Contains(closed, by_seeds.q)) << "trial " << trial;
    IkOptions fast;
    fast.explore_all_seeds = true;
    const IkResult by_formula = SolveIk(chain, target, seed, fast);
    ASSERT_TRUE(by_formula.solved());
    EXPECT_TRUE(by_formula.closed_form);
    EXPECT_EQ(by_formula.seeds_tried, 0);
    // The closed form knows every branch, so its pick is at least as near as the seeds'.
    EXPECT_LE((by_formula.q - seed).norm(), (by_seeds.q - seed).norm() + kSameSolution);
  }
}

TEST(UrWristTest, WristSingularityTakesTheHint) {
  const RobotModel model = RobotModel::LoadFile(Shipped("ur5e.urdf"));
  const KinematicChain chain(model, "base_link", "tool0");
  Eigen::VectorXd q(6);
  q << 0.3, -1.1, 1.4, -0.8, 0.0, 0.5;  // wrist 2 at zero: wrist 1 and 3 in line
  const auto solutions = internal::UrWristSolutions(*chain.ur_wrist(), chain.Pose(q), 0.5);
  ASSERT_FALSE(solutions.empty());
  for (const auto& s : solutions) {
    EXPECT_LT((chain.Pose(s).matrix() - chain.Pose(q).matrix()).cwiseAbs().maxCoeff(),
              kClosedFormPose);
  }
  EXPECT_TRUE(Contains(solutions, q));
}

}  // namespace
}  // namespace asmv::robots
