// The scene loader (sim/scene.h) on small scenes written by the tests: units, poses,
// collision geometry, defaults, and errors that name the file and the element.
// tests/sim/shipped_scene_geometry_test.cc checks the shipped scenes themselves.

#include "sim/scene.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "parts/shapes.h"
#include "tests/test_support.h"
#include "tools/base/constants.h"
#include "tools/base/error.h"

namespace asmv::sim {
namespace {

using ::testing::HasSubstr;
using Eigen::Vector3d;
namespace fs = std::filesystem;

// A closed unit box written as binary STL, for scenes in the tests.
std::string BoxStl(const std::string& dir, const std::string& name, double size = 1.0) {
  const std::string path = (fs::path(dir) / name).string();
  parts::WriteBinaryStl(parts::MakeBox(Vector3d(size, size, size)), path);
  return path;
}

std::string MinimalScene(const std::string& parts_yaml, const std::string& extra = "") {
  return "version: 1\n"
         "workstation:\n"
         "  table: {size: [1, 1, 0.05], pose: {position: [0, 0, -0.025], rpy_deg: [0, 0, 0]}}\n" +
         extra + "parts:\n" + parts_yaml;
}

std::string WriteScene(const std::string& dir, const std::string& text) {
  return testing::WriteFile((fs::path(dir) / "scene.yaml").string(), text);
}

std::string LoadError(const std::string& path) {
  try {
    LoadScene(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(SceneLoaderTest, ReadsMillimetresAndDefaults) {
  const std::string dir = testing::MakeTempDir();
  BoxStl(dir, "cube.stl", 20.0);  // 20 mm cube, written in millimetres
  const std::string path = WriteScene(dir, MinimalScene(
      "  - id: cube\n"
      "    mesh: cube.stl\n"
      "    start_pose: {position: [100, 200, 10], quaternion: [0.7071067811865476, 0, 0, 0.7071067811865476]}\n"
      "    frames:\n"
      "      - {name: top, role: reference, pose: {position: [0, 0, 10], rpy_deg: [0, 0, 90]}}\n",
      "units: mm\n"));
  const Scene scene = LoadScene(path);
  EXPECT_EQ(scene.units, LengthUnit::kMillimetre);
  ASSERT_EQ(scene.parts.size(), 1u);
  const ScenePart& cube = scene.parts[0];
  // Rounding of the mm -> m conversion.
  constexpr double kConversionTolerance = 1e-12;
  EXPECT_NEAR(cube.X_WP_start.translation().x(), 0.1, kConversionTolerance);
  EXPECT_NEAR(cube.X_WP_start.translation().y(), 0.2, kConversionTolerance);
  // The quaternion is a quarter turn about z: x goes to y.
  EXPECT_TRUE((cube.X_WP_start.linear() * Vector3d::UnitX()).isApprox(Vector3d::UnitY(), 1e-12));
  // The table was given in metres-valued numbers but the file says mm: 1 mm table.
  EXPECT_NEAR(scene.workstation.table_size_m.x(), 0.001, kConversionTolerance);
  // Defaults: steel density, friction 0.5, physics settings.
  EXPECT_FALSE(cube.density_kg_m3.has_value());
  // Hand calculation: 0.02^3 m^3 * 7850 kg/m^3 = 0.0628 kg.
  EXPECT_NEAR(cube.mass.volume_m3, 8e-6, 1e-15);
  EXPECT_NEAR(cube.mass.mass_kg, 0.0628, 1e-12);
  EXPECT_EQ(cube.friction, kDefaultFriction);
  EXPECT_EQ(scene.physics.touch_tolerance_m, 0.5e-3);
  ASSERT_EQ(cube.frames.size(), 1u);
  EXPECT_EQ(cube.frames[0].role, parts::FrameRole::kReference);
  EXPECT_NEAR(cube.frames[0].X_PF.translation().z(), 0.01, kConversionTolerance);
  EXPECT_TRUE((cube.frames[0].X_PF.linear() * Vector3d::UnitX()).isApprox(Vector3d::UnitY(), 1e-12));
  EXPECT_FALSE(cube.X_WP_assembled.has_value());
  EXPECT_EQ(cube.collision_source, CollisionSource::kDecompose);
}

TEST(SceneLoaderTest, CameraInTheScenesUnits) {
  const std::string dir = testing::MakeTempDir();
  BoxStl(dir, "cube.stl", 20.0);
  const std::string cube = "  - id: cube\n    mesh: cube.stl\n    start_pose: {position: [0, 0, 0]}\n";
  const Scene eye = LoadScene(WriteScene(
      dir, MinimalScene(cube, "units: mm\ncamera: {eye: [500, -800, 600], target: [0, 0, 50], fov_deg: 30}\n")));
  ASSERT_TRUE(eye.camera.has_value());
  EXPECT_FALSE(eye.camera->direction_W.has_value());
  constexpr double kConversionTolerance = 1e-12;  // rounding of mm -> m
  EXPECT_TRUE(eye.camera->eye_W.isApprox(Vector3d(0.5, -0.8, 0.6), kConversionTolerance));
  EXPECT_TRUE(eye.camera->target_W.isApprox(Vector3d(0, 0, 0.05), kConversionTolerance));
  ASSERT_TRUE(eye.camera->vertical_fov_rad.has_value());
  EXPECT_NEAR(*eye.camera->vertical_fov_rad, kPi / 6, kConversionTolerance);  // 30 degrees
  // A direction has no length: it is kept as a unit vector, (0, -3, -4) / 5.
  const Scene along = LoadScene(WriteScene(dir, MinimalScene(cube, "units: mm\ncamera: {direction: [0, -3, -4]}\n")));
  ASSERT_TRUE(along.camera && along.camera->direction_W);
  EXPECT_TRUE(along.camera->direction_W->isApprox(Vector3d(0, -0.6, -0.8), kConversionTolerance));
  EXPECT_FALSE(along.camera->vertical_fov_rad.has_value());
  EXPECT_FALSE(LoadScene(WriteScene(dir, MinimalScene(cube))).camera.has_value());
}

TEST(SceneLoaderTest, RpyIsFixedAxesRollPitchYaw) {
  const std::string dir = testing::MakeTempDir();
  BoxStl(dir, "cube.stl", 0.02);
  const std::string path = WriteScene(dir, MinimalScene(
      "  - id: cube\n    mesh: cube.stl\n    mass: 2\n"
      "    start_pose: {position: [0, 0, 0], rpy_deg: [90, 0, 90]}\n"));
  const Scene scene = LoadScene(path);
  // R = Rz(90) Rx(90): Rx(90) takes z to -y, Rz(90) takes -y to x.
  EXPECT_TRUE((scene.parts[0].X_WP_start.linear() * Vector3d::UnitZ()).isApprox(Vector3d::UnitX(), 1e-12));
  EXPECT_NEAR(scene.parts[0].mass.mass_kg, 2.0, 1e-12);
}

TEST(SceneLoaderTest, ExplicitPrimitivesAndPieces) {
  const std::string dir = testing::MakeTempDir();
  BoxStl(dir, "cube.stl", 0.02);
  const std::string path = WriteScene(dir, MinimalScene(
      "  - id: a\n    mesh: cube.stl\n    start_pose: {position: [0, 0, 0]}\n"
      "    collision:\n      primitives:\n"
      "        - box: {size: [0.02, 0.02, 0.02]}\n"
      "        - cylinder: {radius: 0.01, length: 0.03, pose: {position: [0, 0, 0.01]}}\n"
      "        - sphere: {radius: 0.005}\n"
      "  - id: b\n    mesh: cube.stl\n    start_pose: {position: [0.1, 0, 0]}\n"
      "    collision:\n      pieces:\n"
      "        - [[0, 0, 0], [0.01, 0, 0], [0, 0.01, 0], [0, 0, 0.01]]\n"));
  const Scene scene = LoadScene(path);
  EXPECT_EQ(scene.parts[0].collision_source, CollisionSource::kPrimitives);
  ASSERT_EQ(scene.parts[0].collision_shapes.size(), 3u);
  const auto& box = std::get<parts::BoxShape>(scene.parts[0].collision_shapes[0]);
  EXPECT_EQ(box.half_extents_m, Vector3d(0.01, 0.01, 0.01));
  EXPECT_EQ(std::get<parts::CylinderShape>(scene.parts[0].collision_shapes[1]).length_m, 0.03);
  EXPECT_EQ(scene.parts[1].collision_source, CollisionSource::kPieces);
  EXPECT_EQ(std::get<parts::ConvexPiece>(scene.parts[1].collision_shapes[0]).points_P.size(), 4u);
}

struct BadScene {
  const char* name;
  std::string parts_yaml;
  std::string extra;
  std::vector<std::string> expected;  // substrings of the message
};

void PrintTo(const BadScene& bad, std::ostream* os) { *os << bad.name; }

class SceneLoaderErrorTest : public ::testing::TestWithParam<BadScene> {};

TEST_P(SceneLoaderErrorTest, NamesFileAndElement) {
  const std::string dir = testing::MakeTempDir();
  BoxStl(dir, "cube.stl", 0.02);
  BoxStl(dir, "huge.stl", 300);  // a 300 mm cube read as metres
  {
    // An open box: the cube without its last triangle.
    parts::TriangleMesh open = parts::MakeBox(Vector3d(0.02, 0.02, 0.02));
    open.triangles.pop_back();
    parts::WriteBinaryStl(open, (fs::path(dir) / "open.stl").string());
    // Zero volume: one triangle and the same triangle turned over (closed, no volume).
    parts::TriangleMesh flat;
    flat.vertices = {Vector3d(0, 0, 0), Vector3d(0.01, 0, 0), Vector3d(0, 0.01, 0)};
    flat.triangles = {Eigen::Vector3i(0, 1, 2), Eigen::Vector3i(0, 2, 1)};
    parts::WriteBinaryStl(flat, (fs::path(dir) / "flat.stl").string());
  }
  const std::string path = WriteScene(dir, MinimalScene(GetParam().parts_yaml, GetParam().extra));
  const std::string message = LoadError(path);
  EXPECT_THAT(message, HasSubstr(path + ":"));
  for (const std::string& part : GetParam().expected) EXPECT_THAT(message, HasSubstr(part));
}

const char kCube[] = "    mesh: cube.stl\n    start_pose: {position: [0, 0, 0]}\n";

INSTANTIATE_TEST_SUITE_P(
    Cases, SceneLoaderErrorTest,
    ::testing::Values(
        BadScene{"DuplicatePartId", std::string("  - id: a\n") + kCube + "  - id: a\n" + kCube, "",
                 {"scene.yaml:8:9: duplicate part id 'a'", "first at", "scene.yaml:5:5"}},
        BadScene{"MissingMesh", "  - id: a\n    mesh: nowhere.stl\n    start_pose: {position: [0, 0, 0]}\n", "",
                 {"mesh file not found", "nowhere.stl"}},
        BadScene{"OpenMesh", "  - id: lid\n    mesh: open.stl\n    start_pose: {position: [0, 0, 0]}\n", "",
                 {"part 'lid'", "open.stl", "cannot be used for dynamics"}},
        BadScene{"ZeroVolume", "  - id: sheet\n    mesh: flat.stl\n    start_pose: {position: [0, 0, 0]}\n", "",
                 {"part 'sheet'", "flat.stl", "volume"}},
        BadScene{"UnknownKey", std::string("  - id: a\n") + kCube + "    desnity: 7000\n", "",
                 {"unknown key 'desnity'", "did you mean 'density'"}},
        BadScene{"UnknownTopKey", std::string("  - id: a\n") + kCube, "phisics: {}\n",
                 {"unknown key 'phisics'", "did you mean 'physics'"}},
        BadScene{"WrongUnit", std::string("  - id: a\n") + kCube, "units: inch\n",
                 {"unknown unit 'inch'", "expected m, cm or mm"}},
        BadScene{"DensityAndMass", std::string("  - id: a\n") + kCube + "    density: 1\n    mass: 1\n", "",
                 {"part 'a'", "either density or mass"}},
        BadScene{"NegativeDensity", std::string("  - id: a\n") + kCube + "    density: -5\n", "",
                 {"density", "positive"}},
        BadScene{"BadQuaternion",
                 "  - id: a\n    mesh: cube.stl\n    start_pose: {position: [0, 0, 0], quaternion: [1, 1, 0, 0]}\n",
                 "", {"quaternion is not of unit length"}},
        BadScene{"BadRole",
                 std::string("  - id: a\n") + kCube + "    frames: [{name: f, role: mate, pose: {position: [0, 0, 0]}}]\n",
                 "", {"unknown frame role"}},
        BadScene{"DuplicateFrame",
                 std::string("  - id: a\n") + kCube +
                     "    frames: [{name: f, role: reference, pose: {position: [0, 0, 0]}},"
                     " {name: f, role: alignment, pose: {position: [0, 0, 0]}}]\n",
                 "", {"duplicate frame name 'f'"}},
        BadScene{"MissingStartPose", "  - id: a\n    mesh: cube.stl\n", "", {"missing key 'start_pose'"}},
        BadScene{"PositionNotTriple", "  - id: a\n    mesh: cube.stl\n    start_pose: {position: [0, 0]}\n", "",
                 {"list of 3 numbers"}},
        BadScene{"MeshInTheWrongUnit", "  - id: a\n    mesh: huge.stl\n    start_pose: {position: [0, 0, 0]}\n", "",
                 {"huge.stl reaches 150 m from the part's origin, more than any robot cell (100 m)",
                  "in mm it would reach 0.15 m"}},
        BadScene{"MissingUrdf", std::string("  - id: a\n") + kCube, "robot: {urdf: none.urdf}\n",
                 {"URDF file not found", "none.urdf"}},
        BadScene{"CameraDirectionAndEye", std::string("  - id: a\n") + kCube,
                 "camera: {direction: [0, -1, -1], eye: [1, 1, 1], target: [0, 0, 0]}\n",
                 {"scene.yaml:4:9: a camera has a direction or an eye and a target, not both"}},
        BadScene{"CameraZeroDirection", std::string("  - id: a\n") + kCube,
                 "camera: {direction: [0, 0, 0]}\n", {"a view direction cannot be zero"}},
        BadScene{"CameraEyeAtTarget", std::string("  - id: a\n") + kCube,
                 "camera: {eye: [1, 1, 1], target: [1, 1, 1]}\n",
                 {"the camera's eye and target are the same point"}},
        BadScene{"CameraFovOutOfRange", std::string("  - id: a\n") + kCube,
                 "camera: {direction: [0, -1, -1], fov_deg: 180}\n",
                 {"field of view between 0 and 180 degrees"}}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(SceneLoaderTest, UnsupportedVersionAndMissingFile) {
  const std::string dir = testing::MakeTempDir();
  const std::string path = testing::WriteFile(dir + "/scene.yaml", "version: 2\nworkstation: {}\nparts: []\n");
  EXPECT_THAT(LoadError(path), HasSubstr("unsupported scene version"));
  EXPECT_THAT(LoadError(dir + "/absent.yaml"), HasSubstr("absent.yaml"));
}

}  // namespace
}  // namespace asmv::sim
