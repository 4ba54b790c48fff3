// The `asmv robot info|fk|ik` commands, run as a user would.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "robots/kinematics.h"
#include "tests/test_support.h"

namespace asmv {
namespace {

using ::testing::HasSubstr;
using testing::RunAsmv;

// JSON numbers are printed to round-trip; IK converges to 1e-9.
constexpr double kPrinted = 1e-12;
constexpr double kIkPosition = 1e-6;

std::string Arm() { return testing::SourceDir() + "/robots/ur5e/ur5e.urdf"; }
std::string Gripper() { return testing::SourceDir() + "/robots/ur5e/ur5e_gripper.urdf"; }

void ExpectFailure(const testing::CommandResult& result, const std::vector<std::string>& parts) {
  EXPECT_NE(result.exit_code, 0);
  EXPECT_TRUE(result.out.empty()) << result.out;  // nothing that looks like a result
  for (const auto& part : parts) EXPECT_THAT(result.err, HasSubstr(part));
}

TEST(RobotCommandsTest, InfoListsChainJointsAndCollisionGeometry) {
  const auto result = RunAsmv({"robot", "info", Gripper()});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("chain base_link -> tcp: 6 joints"));
  EXPECT_THAT(result.out, HasSubstr("shoulder_pan_joint: revolute"));
  EXPECT_THAT(result.out, HasSubstr("finger_right_joint: prismatic"));
  EXPECT_THAT(result.out, HasSubstr("mimics finger_left_joint"));
  EXPECT_THAT(result.out, HasSubstr("box 0.02 0.015 0.06 m"));

  const auto json = RunAsmv({"robot", "info", Gripper(), "--tip", "tcp", "--json"});
  ASSERT_EQ(json.exit_code, 0) << json.err;
  const nlohmann::json info = nlohmann::json::parse(json.out);
  EXPECT_EQ(info["chain"]["tip"], "tcp");
  EXPECT_EQ(info["chain"]["joints"].size(), 6u);
  EXPECT_EQ(info["joints"][0]["name"], "base_link-base_fixed_joint");
}

TEST(RobotCommandsTest, PackagePathsResolveMeshes) {
  ASMV_REQUIRE_SHARED_DATA();
  const std::string urdf =
      testing::SharedDataDir() + "/universal_robot/ur_description/urdf/ur5e.urdf";
  const auto found = RunAsmv({"robot", "info", urdf, "--package-path",
                              testing::SharedDataDir() + "/universal_robot", "--json"});
  ASSERT_EQ(found.exit_code, 0) << found.err;
  const nlohmann::json info = nlohmann::json::parse(found.out);
  bool has_mesh = false;
  for (const auto& link : info["links"]) {
    for (const auto& shape : link["collision"]) {
      if (shape["type"] == "mesh") {
        has_mesh = true;
        EXPECT_THAT(shape["path"].get<std::string>(), HasSubstr("/meshes/ur5e/collision/"));
      }
    }
  }
  EXPECT_TRUE(has_mesh);
  ExpectFailure(RunAsmv({"robot", "info", urdf}),
                {"ur5e.urdf", "package 'ur_description' not found", "ASMV_PACKAGE_PATH"});
}

TEST(RobotCommandsTest, FkPrintsThePublishedPose) {
  // UR5e at q = 0, base -> tool0: (-0.8172, -0.2329, 0.0628) from the DH table
  // (x = a2 + a3, y = -(d4 + d6), z = d1 - d5), turned about x by pi/2 (R rows 1 0 0 /
  // 0 0 -1 / 0 1 0: quaternion w = x = sqrt(1/2)).
  const auto result = RunAsmv(
      {"robot", "fk", Arm(), "--base", "base", "--tip", "tool0", "--q", "0,0,0,0,0,0", "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json pose = nlohmann::json::parse(result.out);
  EXPECT_NEAR(pose["position_m"][0].get<double>(), -0.8172, kPrinted);
  EXPECT_NEAR(pose["position_m"][1].get<double>(), -0.2329, kPrinted);
  EXPECT_NEAR(pose["position_m"][2].get<double>(), 0.0628, kPrinted);
  EXPECT_NEAR(pose["quaternion_wxyz"][0].get<double>(), std::sqrt(0.5), kPrinted);
  EXPECT_NEAR(pose["quaternion_wxyz"][1].get<double>(), std::sqrt(0.5), kPrinted);
  EXPECT_NEAR(pose["matrix"][1][2].get<double>(), -1, kPrinted);
  EXPECT_NEAR(pose["matrix"][3][3].get<double>(), 1, kPrinted);

  const auto text =
      RunAsmv({"robot", "fk", Arm(), "--base", "base", "--tip", "tool0", "--q", "0,0,0,0,0,0"});
  ASSERT_EQ(text.exit_code, 0) << text.err;
  double x = 0, y = 0, z = 0, w = 0;
  ASSERT_EQ(std::sscanf(text.out.c_str(), "position_m: %lf %lf %lf\nquaternion_wxyz: %lf", &x, &y,
                        &z, &w),
            4)
      << text.out;
  EXPECT_NEAR(x, -0.8172, kPrinted);
  EXPECT_NEAR(y, -0.2329, kPrinted);
  EXPECT_NEAR(z, 0.0628, kPrinted);
  EXPECT_NEAR(w, std::sqrt(0.5), kPrinted);
}

TEST(RobotCommandsTest, IkFindsJointsThatReachThePose) {
  // A top-down grasp 0.5 m in front of the base, 0.1 m above the table: tcp z pointing down,
  // quaternion of a half turn about x (0, 1, 0, 0).
  const auto result =
      RunAsmv({"robot", "ik", Gripper(), "--tip", "tcp", "--pose", "0.5,0,0.1,0,1,0,0", "--seed",
               "0,-1.57,1.57,-1.57,-1.57,0", "--json"});
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const nlohmann::json ik = nlohmann::json::parse(result.out);
  ASSERT_EQ(ik["status"], "solved");
  const auto q = ik["q"].get<std::vector<double>>();
  ASSERT_EQ(q.size(), 6u);
  // Check independently with the library's forward kinematics.
  const robots::RobotModel model = robots::RobotModel::LoadFile(Gripper());
  const robots::KinematicChain chain(model, "base_link", "tcp");
  const Eigen::Isometry3d X = chain.Pose(Eigen::Map<const Eigen::VectorXd>(q.data(), 6));
  EXPECT_LT((X.translation() - Eigen::Vector3d(0.5, 0, 0.1)).norm(), kIkPosition);
  EXPECT_LT((X.linear() * Eigen::Vector3d::UnitZ() + Eigen::Vector3d::UnitZ()).norm(), 1e-6);

  const auto far = RunAsmv({"robot", "ik", Arm(), "--tip", "tool0", "--pose", "3,0,0,1,0,0,0"});
  ASSERT_EQ(far.exit_code, 0) << far.err;  // unreachable is an answer, not an error
  EXPECT_THAT(far.out, HasSubstr("status: unreachable"));
}

TEST(RobotCommandsTest, UrdfThatIsNotXml) {
  const std::string path = testing::WriteFile(testing::MakeTempDir() + "/notxml.urdf", "{]");
  ExpectFailure(RunAsmv({"robot", "info", path}), {"notxml.urdf", "not an XML document"});
}

TEST(RobotCommandsTest, UnknownTipLink) {
  ExpectFailure(RunAsmv({"robot", "fk", Arm(), "--tip", "hand", "--q", "0,0,0,0,0,0"}),
                {"ur5e.urdf", "no link named 'hand'"});
}

TEST(RobotCommandsTest, ChainThatDoesNotConnectBaseAndTip) {
  ExpectFailure(
      RunAsmv({"robot", "fk", Gripper(), "--base", "finger_left", "--tip", "tcp", "--q", "0"}),
      {"ur5e_gripper.urdf", "no chain from base link 'finger_left' to tip link 'tcp'"});
}

TEST(RobotCommandsTest, WrongNumberOfJointValues) {
  ExpectFailure(RunAsmv({"robot", "fk", Arm(), "--tip", "tool0", "--q", "0,0,0"}),
                {"ur5e.urdf", "--q has 3 values", "has 6 joints"});
  ExpectFailure(RunAsmv({"robot", "ik", Arm(), "--tip", "tool0", "--pose", "0.4,0,0.3,1,0,0,0",
                         "--seed", "1,2"}),
                {"ur5e.urdf", "--seed has 2 values"});
  ExpectFailure(RunAsmv({"robot", "fk", Arm(), "--tip", "tool0", "--q", "0,0,x,0,0,0"}),
                {"--q", "'x' is not a number"});
}

TEST(RobotCommandsTest, NanPose) {
  ExpectFailure(RunAsmv({"robot", "ik", Arm(), "--tip", "tool0", "--pose", "0.4,nan,0.3,1,0,0,0"}),
                {"ur5e.urdf", "target pose is not finite"});
  ExpectFailure(RunAsmv({"robot", "ik", Arm(), "--tip", "tool0", "--pose", "0.4,0,0.3"}),
                {"--pose", "expected 7 values"});
}

// Values that were accepted silently: a quaternion that is not of unit length (scene files
// refuse it too), a position no cell has, joint values outside the limits.
TEST(RobotCommandsTest, ValuesOutsideTheirRangeAreRefused) {
  ExpectFailure(RunAsmv({"robot", "ik", Arm(), "--tip", "tool0", "--pose", "0.4,0,0.3,1,1,0,0"}),
                {"--pose", "not of unit length (norm 1.414"});
  ExpectFailure(RunAsmv({"robot", "ik", Arm(), "--tip", "tool0", "--pose", "1e300,0,0.3,1,0,0,0"}),
                {"--pose", "is not within 1000 m of the base"});
  // The UR5e's wrist 3 turns +-2 pi: 7 rad is past it.
  ExpectFailure(RunAsmv({"robot", "fk", Arm(), "--tip", "tool0", "--q", "0,0,0,0,0,7"}),
                {"ur5e.urdf", "--q value 6 (7) is outside the limits", "'wrist_3_joint'"});
  ExpectFailure(RunAsmv({"robot", "ik", Arm(), "--tip", "tool0", "--pose", "0.4,0,0.3,1,0,0,0",
                         "--seed", "0,0,0,0,0,-7"}),
                {"--seed value 6 (-7) is outside the limits"});
}

TEST(RobotCommandsTest, MissingFile) {
  ExpectFailure(RunAsmv({"robot", "info", "/nonexistent/arm.urdf"}),
                {"/nonexistent/arm.urdf", "cannot read"});
}

}  // namespace
}  // namespace asmv
