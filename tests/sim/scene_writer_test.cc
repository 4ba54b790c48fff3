#include "sim/scene_writer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <variant>

#include "parts/shapes.h"
#include "tests/test_support.h"
#include "tools/base/constants.h"

namespace asmv::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

Isometry3d At(double x, double y, double z) {
  Isometry3d X = Isometry3d::Identity();
  X.translation() = Vector3d(x, y, z);
  return X;
}

// R = Rz(yaw) Ry(pitch) Rx(roll), angles in degrees.
Eigen::Matrix3d Rpy(double roll_deg, double pitch_deg, double yaw_deg) {
  return (Eigen::AngleAxisd(yaw_deg * kRadPerDeg, Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_deg * kRadPerDeg, Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_deg * kRadPerDeg, Vector3d::UnitX()))
      .toRotationMatrix();
}

// A one-part scene in `directory`: a 20 mm cube on a 1 m x 0.5 m table.
Scene CubeScene(const std::string& directory, LengthUnit units) {
  Scene scene;
  scene.directory = directory;
  scene.units = units;
  scene.workstation.table_size_m = Vector3d(1.0, 0.5, 0.05);
  scene.workstation.X_WT = At(0, 0, -0.025);
  ScenePart& part = scene.parts.emplace_back();
  part.id = "cube";
  part.mesh_path = (fs::path(directory) / "meshes" / "cube.stl").string();
  part.X_WP_start = At(0.1, 0.2, 0);
  return scene;
}

TEST(SceneWriterTest, WritesTheDocumentedFormatAndLeavesDefaultsOut) {
  Scene scene = CubeScene("/scenes/cube", LengthUnit::kMillimetre);
  scene.parts[0].density_kg_m3 = 2700;
  scene.parts[0].X_WP_assembled = At(0, 0.5, 0.01);
  scene.parts[0].X_WP_assembled->linear() = Rpy(0, 0, 90);
  scene.parts[0].frames = {{"seat", parts::FrameRole::kAlignment, At(0, 0, 0)}};
  scene.workstation.frames = {{"cube_seat", parts::FrameRole::kReference, At(0, 0.5, 0)}};
  SceneWriteOptions options;
  options.header_comments = {"A cube.", ""};
  options.part_comments = {"the only part"};
  // Hand-written from docs/formats.md: lengths in mm, angles in degrees.
  EXPECT_EQ(FormatSceneYaml(scene, options),
            "# A cube.\n"
            "#\n"
            "version: 1\n"
            "units: mm\n"
            "workstation:\n"
            "  table:\n"
            "    size: [1000, 500, 50]\n"
            "    pose: {position: [0, 0, -25], rpy_deg: [0, 0, 0]}\n"
            "  frames:\n"
            "    - {name: cube_seat, role: reference, pose: {position: [0, 500, 0], rpy_deg: [0, "
            "0, 0]}}\n"
            "parts:\n"
            "  # the only part\n"
            "  - id: cube\n"
            "    mesh: meshes/cube.stl\n"
            "    density: 2700\n"
            "    start_pose: {position: [100, 200, 0], rpy_deg: [0, 0, 0]}\n"
            "    assembled_pose: {position: [0, 500, 10], rpy_deg: [0, 0, 90]}\n"
            "    frames:\n"
            "      - {name: seat, role: alignment, pose: {position: [0, 0, 0], rpy_deg: [0, 0, "
            "0]}}\n");
}

TEST(SceneWriterTest, MeshPathsResolvedAgainstARelativeFolderAreWrittenRelativeToTheScene) {
  // A scene loaded as "t1/scene.yaml" resolves "../../data/cube.stl" to
  // "t1/../../data/cube.stl" (relative to the working directory); written to the absolute
  // folder <cwd>/t1 it is still "../../data/cube.stl" from there.
  const fs::path cwd = fs::current_path();
  Scene scene = CubeScene((cwd / "t1").string(), LengthUnit::kMetre);
  scene.parts[0].mesh_path = "t1/../../data/cube.stl";
  EXPECT_THAT(FormatSceneYaml(scene), HasSubstr("    mesh: ../../data/cube.stl\n"));
}

TEST(SceneWriterTest, LengthsAreRoundedToTheResolutionInTheFilesUnit) {
  Scene scene = CubeScene("/s", LengthUnit::kMetre);
  scene.parts[0].X_WP_start = At(0.0123456789, -0.5, 0);
  // 1 um in metres is 6 decimals: 0.0123456789 -> 0.012346.
  EXPECT_THAT(FormatSceneYaml(scene), HasSubstr("start_pose: {position: [0.012346, -0.5, 0]"));
  scene.units = LengthUnit::kMillimetre;
  // 12.3456789 mm: 3 decimals at 1 um, 4 at 0.1 um.
  EXPECT_THAT(FormatSceneYaml(scene), HasSubstr("start_pose: {position: [12.346, -500, 0]"));
  SceneWriteOptions fine;
  fine.length_resolution_m = 1e-7;
  EXPECT_THAT(FormatSceneYaml(scene, fine), HasSubstr("start_pose: {position: [12.3457, -500, 0]"));
  scene.units = LengthUnit::kCentimetre;
  EXPECT_THAT(FormatSceneYaml(scene), HasSubstr("start_pose: {position: [1.2346, -50, 0]"));
}

TEST(SceneWriterTest, PhysicsBlockIsCompleteWhenAnySettingDiffers) {
  Scene scene = CubeScene("/s", LengthUnit::kMillimetre);
  EXPECT_THAT(FormatSceneYaml(scene), Not(HasSubstr("physics")));
  scene.physics.time_step_s = 0.002;
  EXPECT_THAT(FormatSceneYaml(scene), HasSubstr("physics:\n"
                                                "  time_step: 0.002\n"
                                                "  gravity: [0, 0, -9.81]\n"
                                                "  touch_tolerance: 0.5\n"
                                                "  alignment_distance: 10\n"
                                                "  alignment_angle_deg: 10\n"
                                                "parts:\n"));
}

TEST(SceneWriterTest, PartDefaultsAreWrittenOnRequest) {
  Scene scene = CubeScene("/s", LengthUnit::kMillimetre);
  const std::string plain = FormatSceneYaml(scene);
  EXPECT_THAT(plain, Not(HasSubstr("collision")));
  EXPECT_THAT(plain, Not(HasSubstr("friction")));
  SceneWriteOptions options;
  options.write_part_defaults = true;
  EXPECT_THAT(FormatSceneYaml(scene, options),
              HasSubstr("    collision: decompose\n    friction: 0.5\n"));
  scene.parts[0].friction = 0.8;
  scene.workstation.friction = 0.3;
  EXPECT_THAT(FormatSceneYaml(scene), HasSubstr("    friction: 0.8\n"));
  EXPECT_THAT(FormatSceneYaml(scene), HasSubstr("  friction: 0.3\n"));
}

TEST(SceneWriterTest, PathsAreRelativeToTheScenesFolder) {
  Scene scene = CubeScene("/work/scenes/cube", LengthUnit::kMetre);
  scene.parts[0].mesh_path = "/work/meshes/cube.stl";
  scene.keyframes_path = "/work/scenes/cube/keyframes.yaml";
  EXPECT_THAT(FormatSceneYaml(scene), HasSubstr("    mesh: ../../meshes/cube.stl\n"));
  EXPECT_THAT(FormatSceneYaml(scene), HasSubstr("keyframes: keyframes.yaml\n"));
  // An absolute path cannot be made relative to a relative folder: it stays as it is.
  scene.directory = "scenes/cube";
  EXPECT_THAT(FormatSceneYaml(scene), HasSubstr("    mesh: /work/meshes/cube.stl\n"));
}

TEST(SceneWriterTest, PrimitivesWriteTheirPosesOnlyAsFarAsNeeded) {
  Scene scene = CubeScene("/s", LengthUnit::kMillimetre);
  ScenePart& part = scene.parts[0];
  part.collision_source = CollisionSource::kPrimitives;
  Isometry3d X_PS = At(0, -0.03, 0.11);
  X_PS.linear() = Rpy(90, 0, 0);
  part.collision_shapes = {parts::BoxShape{Vector3d(0.015, 0.01, 0.065), At(0, 0, 0.065)},
                           parts::CylinderShape{0.005, 0.04, X_PS},
                           parts::SphereShape{0.004, Isometry3d::Identity()}};
  EXPECT_THAT(FormatSceneYaml(scene),
              HasSubstr("    collision:\n"
                        "      primitives:\n"
                        "        - box: {size: [30, 20, 130], pose: {position: [0, 0, 65]}}\n"
                        "        - cylinder: {radius: 5, length: 40, pose: {position: [0, -30, "
                        "110], rpy_deg: [90, 0, 0]}}\n"
                        "        - sphere: {radius: 4}\n"));
  part.collision_source = CollisionSource::kPieces;
  testing::ExpectError([&] { FormatSceneYaml(scene); }, {"part 'cube'", "pieces", "primitive"});
  part.collision_shapes = {parts::ConvexPiece{
      {Vector3d(0, 0, 0), Vector3d(0.01, 0, 0), Vector3d(0, 0.01, 0), Vector3d(0, 0, 0.01)}}};
  EXPECT_THAT(FormatSceneYaml(scene),
              HasSubstr("      pieces:\n"
                        "        - [[0, 0, 0], [10, 0, 0], [0, 10, 0], [0, 0, 10]]\n"));
}

// The loader is the writer's independent check: what it reads back is the scene written, to
// the file's resolution.
TEST(SceneWriterTest, LoadSceneReadsBackWhatWasWritten) {
  const std::string dir = testing::MakeTempDir();
  fs::create_directories(fs::path(dir) / "meshes");
  parts::WriteBinaryStl(parts::MakeBox(Vector3d(20, 20, 20)), dir + "/meshes/cube.stl");  // mm
  testing::WriteFile(dir + "/keyframes.yaml", "");
  Scene scene = CubeScene(dir, LengthUnit::kMillimetre);
  scene.physics.time_step_s = 1.0 / 500.0;
  scene.physics.gravity_m_s2 = Vector3d(0, -1.5, -9.7);
  scene.physics.alignment_angle_rad = 5 * kRadPerDeg;
  scene.physics.settle_time_s = 2.5;
  scene.physics.stable_drift_m = 0.5e-3;
  scene.physics.stable_tilt_rad = 2 * kRadPerDeg;
  SceneRobot& robot = scene.robot.emplace();
  robot.urdf_path = testing::SourceDir() + "/robots/ur5e/ur5e_gripper.urdf";
  robot.X_WR = At(0, -0.1, 0);
  robot.X_WR.linear() = Rpy(0, 0, 90);
  robot.gripper_opening_m = 0.12;
  scene.keyframes_path = dir + "/keyframes.yaml";
  scene.trace_path = dir + "/trace.yaml";
  ScenePart& part = scene.parts[0];
  part.mass_kg = 0.0625;
  part.friction = 0.35;
  part.X_WP_start.linear() = Rpy(10, -20, 30);
  part.collision_source = CollisionSource::kPrimitives;
  part.collision_shapes = {parts::BoxShape{Vector3d(0.01, 0.01, 0.01), At(0, 0, 0.01)}};
  part.frames = {{"top", parts::FrameRole::kReference, At(0, 0, 0.02)}};
  const std::string path = testing::WriteFile(dir + "/scene.yaml", FormatSceneYaml(scene));

  const Scene loaded = LoadScene(path);
  // Positions to 1 um (the default resolution); angles to 1e-6 degree, about 2e-8 rad.
  constexpr double kLengthTolerance_m = 0.5e-6;
  constexpr double kRotationTolerance = 1e-7;
  EXPECT_EQ(loaded.units, LengthUnit::kMillimetre);
  EXPECT_TRUE(loaded.workstation.table_size_m.isApprox(scene.workstation.table_size_m));
  EXPECT_EQ(loaded.physics.time_step_s, scene.physics.time_step_s);  // shortest round trip
  EXPECT_EQ(loaded.physics.gravity_m_s2, scene.physics.gravity_m_s2);
  EXPECT_NEAR(loaded.physics.alignment_angle_rad, scene.physics.alignment_angle_rad, 1e-12);
  EXPECT_EQ(loaded.physics.settle_time_s, scene.physics.settle_time_s);
  EXPECT_NEAR(loaded.physics.stable_drift_m, scene.physics.stable_drift_m, 1e-12);
  EXPECT_NEAR(loaded.physics.stable_tilt_rad, scene.physics.stable_tilt_rad, 1e-12);
  ASSERT_TRUE(loaded.robot.has_value());
  EXPECT_EQ(fs::path(loaded.robot->urdf_path), fs::path(robot.urdf_path).lexically_normal());
  EXPECT_TRUE(loaded.robot->X_WR.isApprox(robot.X_WR, kRotationTolerance));
  EXPECT_NEAR(loaded.robot->gripper_opening_m, 0.12, kLengthTolerance_m);
  EXPECT_EQ(loaded.keyframes_path, scene.keyframes_path);
  EXPECT_EQ(loaded.trace_path, scene.trace_path);
  ASSERT_EQ(loaded.parts.size(), 1u);
  const ScenePart& back = loaded.parts[0];
  EXPECT_EQ(back.mesh_path, part.mesh_path);
  EXPECT_FALSE(back.density_kg_m3.has_value());
  EXPECT_EQ(back.mass_kg, part.mass_kg);
  EXPECT_EQ(back.friction, part.friction);
  EXPECT_LT((back.X_WP_start.translation() - part.X_WP_start.translation()).norm(),
            kLengthTolerance_m);
  EXPECT_TRUE(back.X_WP_start.linear().isApprox(part.X_WP_start.linear(), kRotationTolerance));
  EXPECT_FALSE(back.X_WP_assembled.has_value());
  ASSERT_EQ(back.collision_source, CollisionSource::kPrimitives);
  ASSERT_EQ(back.collision_shapes.size(), 1u);
  const auto* box = std::get_if<parts::BoxShape>(&back.collision_shapes[0]);
  ASSERT_NE(box, nullptr);
  EXPECT_TRUE(box->half_extents_m.isApprox(Vector3d(0.01, 0.01, 0.01)));
  ASSERT_EQ(back.frames.size(), 1u);
  EXPECT_EQ(back.frames[0].name, "top");
  EXPECT_EQ(back.frames[0].role, parts::FrameRole::kReference);
}

TEST(SceneWriterTest, RollPitchYawOfInvertsTheFilesConvention) {
  const Vector3d rpy = RollPitchYawOf(Rpy(10, -20, 30)) * kDegPerRad;
  EXPECT_TRUE(rpy.isApprox(Vector3d(10, -20, 30), 1e-12)) << rpy.transpose();
  EXPECT_EQ(FormatYamlPose(At(0.25, 0, -1), 0.001, 3),
            "{position: [250, 0, -1000], rpy_deg: [0, 0, 0]}");
  EXPECT_EQ(FormatYamlTriple(Vector3d(1.23456, -0.0000001, 2), 3), "[1.235, 0, 2]");
}

}  // namespace
}  // namespace asmv::sim
