// asmv scene init|check, run as the built command line.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "parts/shapes.h"
#include "sim/scene.h"
#include "tests/test_support.h"

namespace asmv {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::RunAsmv;
namespace fs = std::filesystem;
using Eigen::Vector3d;

// World-frame bounding box of a part's mesh at a pose.
std::pair<Vector3d, Vector3d> WorldBox(const sim::ScenePart& part, const Eigen::Isometry3d& X_WP) {
  Vector3d lo = Vector3d::Constant(1e300), hi = Vector3d::Constant(-1e300);
  for (const Vector3d& v : part.mesh_P.vertices) {
    lo = lo.cwiseMin(X_WP * v);
    hi = hi.cwiseMax(X_WP * v);
  }
  return {lo, hi};
}

bool BoxesOverlap(const std::pair<Vector3d, Vector3d>& a, const std::pair<Vector3d, Vector3d>& b) {
  return (a.first.array() < b.second.array()).all() && (b.first.array() < a.second.array()).all();
}

// Coordinates go through float32 STL and decimal text.
constexpr double kFileRounding_m = 1e-6;

TEST(SceneInitTest, AsapBeamMeshesGiveACheckedScene) {
  ASMV_REQUIRE_SHARED_DATA();
  const std::string dir = testing::MakeTempDir();
  const std::string scene = dir + "/beam.yaml";
  const auto init = RunAsmv({"scene", "init", testing::SharedDataDir() + "/asap/assets/beam_assembly/original",
                             "--units", "cm", "--assembled", "-o", scene});
  ASSERT_EQ(init.exit_code, 0) << init.err;
  const auto check = RunAsmv({"scene", "check", scene, "--no-decompose"});
  EXPECT_EQ(check.exit_code, 0) << check.err;
  EXPECT_THAT(check.out, HasSubstr("usable: yes"));

  const sim::Scene loaded = sim::LoadScene(scene);
  ASSERT_EQ(loaded.parts.size(), 5u);
  const std::vector<std::string> ids = {"0", "1", "2", "3", "6"};  // file names, sorted
  for (size_t i = 0; i < ids.size(); ++i) {
    EXPECT_EQ(loaded.parts[i].id, ids[i]);
    EXPECT_TRUE(loaded.parts[i].X_WP_assembled.has_value());
    // The beam parts are a few cm across (units cm): 6.obj, the base beam, is 15.24 cm long.
    EXPECT_LT(loaded.parts[i].mesh_report.largest_size_m, 0.2);
  }
  EXPECT_NEAR(loaded.parts[4].mesh_report.largest_size_m, 0.1524, 1e-4);
  // Start poses: on the table top (lowest point at z = 0), footprints apart, on the table.
  for (size_t i = 0; i < loaded.parts.size(); ++i) {
    const auto box = WorldBox(loaded.parts[i], loaded.parts[i].X_WP_start);
    EXPECT_NEAR(box.first.z(), 0.0, kFileRounding_m);
    const Vector3d half_table = loaded.workstation.table_size_m / 2;
    EXPECT_TRUE((box.first.head<2>().array() >= -half_table.head<2>().array()).all());
    EXPECT_TRUE((box.second.head<2>().array() <= half_table.head<2>().array()).all());
    for (size_t j = i + 1; j < loaded.parts.size(); ++j) {
      EXPECT_FALSE(BoxesOverlap(box, WorldBox(loaded.parts[j], loaded.parts[j].X_WP_start))) << i << " " << j;
    }
  }
  // These OBJ files are each in their own frame, which init notices.
  EXPECT_THAT(init.err, HasSubstr("assembly coordinates"));
}

TEST(SceneInitTest, AssembledMeshesKeepTheirRelativePlacement) {
  // Two blocks exported in assembly coordinates (millimetres): a 20 mm cube about the origin
  // (z in [-10, 10]) and a 10 x 10 x 20 block on top of it (z in [10, 30]).
  const std::string dir = testing::MakeTempDir();
  Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
  up.translation() = Vector3d(0, 0, 20);
  parts::WriteBinaryStl(parts::MakeBox(Vector3d(20, 20, 20)), dir + "/lower.stl");
  parts::WriteBinaryStl(parts::TransformMesh(up, parts::MakeBox(Vector3d(10, 10, 20))), dir + "/upper.stl");
  const std::string scene = dir + "/scene.yaml";
  const auto init = RunAsmv({"scene", "init", dir + "/lower.stl", dir + "/upper.stl", "--units", "mm",
                             "--assembled", "--density", "2700", "-o", scene});
  ASSERT_EQ(init.exit_code, 0) << init.err;
  EXPECT_THAT(init.err, Not(HasSubstr("warning")));
  const sim::Scene loaded = sim::LoadScene(scene);
  ASSERT_EQ(loaded.parts.size(), 2u);
  EXPECT_EQ(loaded.units, sim::LengthUnit::kMillimetre);
  // Hand calculation: (0.02 m)^3 * 2700 kg/m^3 = 0.0216 kg.
  EXPECT_NEAR(loaded.parts[0].mass.mass_kg, 0.0216, 1e-9);
  // Both parts share the assembly's pose; in the world the upper cube sits on the lower one,
  // and the assembly stands on the table.
  const auto lower = WorldBox(loaded.parts[0], *loaded.parts[0].X_WP_assembled);
  const auto upper = WorldBox(loaded.parts[1], *loaded.parts[1].X_WP_assembled);
  EXPECT_NEAR(lower.first.z(), 0.0, kFileRounding_m);
  EXPECT_NEAR(upper.first.z(), lower.second.z(), kFileRounding_m);
  EXPECT_NEAR(upper.second.z(), 0.04, kFileRounding_m);  // 40 mm tall in all
  // Start poses stand clear of the assembly and of each other.
  for (const sim::ScenePart& part : loaded.parts) {
    const auto start = WorldBox(part, part.X_WP_start);
    EXPECT_FALSE(BoxesOverlap(start, lower));
    EXPECT_FALSE(BoxesOverlap(start, upper));
  }
  EXPECT_FALSE(BoxesOverlap(WorldBox(loaded.parts[0], loaded.parts[0].X_WP_start),
                            WorldBox(loaded.parts[1], loaded.parts[1].X_WP_start)));
}

TEST(SceneInitTest, BadInputFailsWithoutWritingTheScene) {
  const std::string dir = testing::MakeTempDir();
  parts::TriangleMesh open = parts::MakeBox(Vector3d(0.02, 0.02, 0.02));
  open.triangles.pop_back();
  parts::WriteBinaryStl(open, dir + "/open.stl");
  parts::WriteBinaryStl(parts::MakeBox(Vector3d(0.02, 0.02, 0.02)), dir + "/cube.stl");
  testing::WriteFile(dir + "/cube.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const std::string scene = dir + "/scene.yaml";

  auto run = RunAsmv({"scene", "init", dir + "/cube.stl", dir + "/open.stl", "--repair", "none", "-o", scene});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("open.stl"));
  EXPECT_THAT(run.err, HasSubstr("cannot be used as a part"));

  // A hole larger than the repair fills: today's message, and the hole's size and place.
  parts::TriangleMesh uncapped = parts::MakeCylinder(0.01, 0.02, 64);
  std::erase_if(uncapped.triangles, [&](const Eigen::Vector3i& t) {
    return uncapped.vertices[t[0]].z() > 0 && uncapped.vertices[t[1]].z() > 0 && uncapped.vertices[t[2]].z() > 0;
  });
  parts::WriteBinaryStl(uncapped, dir + "/uncapped.stl");
  run = RunAsmv({"scene", "init", dir + "/uncapped.stl", "--units", "m", "-o", scene});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("uncapped.stl: cannot be used as a part"));
  EXPECT_THAT(run.err, HasSubstr("did not fill a hole of 64 edges (perimeter 62.81 mm) around (0, 0, 10) mm"));

  run = RunAsmv({"scene", "init", dir + "/cube.stl", "--repair", "weld,glue", "-o", scene});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("--repair: unknown step 'glue'"));

  run = RunAsmv({"scene", "init", dir + "/cube.stl", dir + "/cube.obj", "-o", scene});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("duplicate part id 'cube'"));

  run = RunAsmv({"scene", "init", dir + "/cube.stl", "--units", "inch", "-o", scene});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("unknown unit 'inch'"));

  run = RunAsmv({"scene", "init", dir + "/missing.stl", "-o", scene});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("missing.stl"));

  EXPECT_FALSE(fs::exists(scene));
  EXPECT_FALSE(fs::exists(scene + ".partial"));
}

// A 20 mm cube in millimetres broken three ways: one triangle removed, two duplicated, one
// flipped. Each repair step says what it did, and the scene uses the repaired mesh.
TEST(SceneInitTest, BrokenMeshIsRepairedStepByStep) {
  const std::string dir = testing::MakeTempDir();
  parts::TriangleMesh cube = parts::MakeBox(Vector3d(20, 20, 20));
  cube.triangles.pop_back();
  cube.triangles.push_back(cube.triangles[0]);
  cube.triangles.push_back(cube.triangles[1]);
  std::swap(cube.triangles[4][1], cube.triangles[4][2]);
  parts::WriteBinaryStl(cube, dir + "/cube.stl");
  const std::string scene = dir + "/scene.yaml";
  const auto init = RunAsmv({"scene", "init", dir + "/cube.stl", "--units", "mm", "-o", scene});
  ASSERT_EQ(init.exit_code, 0) << init.err;
  const std::string file = dir + "/cube.stl";
  EXPECT_THAT(init.out, HasSubstr("repair: " + file + ": dropped 2 duplicate triangles\n"));
  EXPECT_THAT(init.out, HasSubstr("repair: " + file + ": flipped 1 triangles to orient the surface outward\n"));
  EXPECT_THAT(init.out, HasSubstr("repair: " + file + ": filled 1 holes with 1 triangles\n"));
  const sim::Scene loaded = sim::LoadScene(scene);
  ASSERT_EQ(loaded.parts.size(), 1u);
  EXPECT_EQ(loaded.parts[0].mesh_path, dir + "/repaired/cube.stl");
  // (0.02 m)^3, through float32 STL.
  EXPECT_NEAR(loaded.parts[0].mass.volume_m3, 8e-6, 1e-12);

  // scene check repairs on request and says so; without it the broken file is refused.
  const std::string broken = testing::WriteFile(
      dir + "/broken.yaml",
      "version: 1\nunits: mm\nworkstation:\n  table: {size: [1000, 1000, 50]}\nparts:\n"
      "  - id: cube\n    mesh: cube.stl\n    start_pose: {position: [0, 0, 10]}\n");
  auto check = RunAsmv({"scene", "check", broken, "--no-decompose"});
  EXPECT_EQ(check.exit_code, 1);
  EXPECT_THAT(check.err, HasSubstr("cannot be used for dynamics"));
  check = RunAsmv({"scene", "check", broken, "--no-decompose", "--repair",
                   "weld,degenerate,non-manifold,orient,t-junctions,holes"});
  EXPECT_EQ(check.exit_code, 0) << check.err;
  EXPECT_THAT(check.out, HasSubstr("filled 1 holes with 1 triangles"));
  EXPECT_THAT(check.out, HasSubstr("usable: yes"));
}

TEST(SceneInitTest, UnitsAreInferredFromTheVolume) {
  struct Case {
    double side;  // of a cube, in the file's numbers
    const char* unit;
  };
  // The first of mm, m, cm in which the largest part holds 1 cm^3 to 1 m^3 (docs/cli.md):
  // side^3 cubic units is side^3 mm^3, m^3 or cm^3. 0.05: 125 cm^3 in m (1.25e-4 mm^3 in
  // mm). 0.9: 0.73 m^3 in m. 3: 27 cm^3 in cm (0.027 cm^3 in mm, 27 m^3 in m). 9: 729 cm^3
  // in cm (0.73 cm^3 in mm). 20, a 20 mm cube alone: 8 cm^3 in mm. 1117: 1.39 m^3 in mm,
  // more than 1 m^3 but nearer to it than 1.39e3 m^3 in cm or 1.39e9 m^3 in m.
  for (const Case& c : {Case{0.05, "m"}, Case{0.9, "m"}, Case{3, "cm"}, Case{9, "cm"},
                        Case{20, "mm"}, Case{40, "mm"}, Case{1117, "mm"}}) {
    SCOPED_TRACE(c.side);
    const std::string dir = testing::MakeTempDir();
    parts::WriteBinaryStl(parts::MakeBox(Vector3d::Constant(c.side)), dir + "/cube.stl");
    const auto init = RunAsmv({"scene", "init", dir + "/cube.stl", "-o", dir + "/scene.yaml"});
    ASSERT_EQ(init.exit_code, 0) << init.err;
    EXPECT_THAT(init.out, HasSubstr(std::string("units: ") + c.unit +
                                    " (inferred: the largest part's convex hull holds "));
    const sim::Scene loaded = sim::LoadScene(dir + "/scene.yaml");
    EXPECT_EQ(sim::LengthUnitName(loaded.units), std::string(c.unit));
  }
}

TEST(SceneInitTest, TheLargestPartDecidesTheUnit) {
  // A 20 mm cube beside a 5 mm one, in mm: the larger holds 8 cm^3 in mm; alone, the small
  // one (125 cubic units) would read as cm.
  const std::string dir = testing::MakeTempDir();
  parts::WriteBinaryStl(parts::MakeBox(Vector3d::Constant(20)), dir + "/large.stl");
  parts::WriteBinaryStl(parts::MakeBox(Vector3d::Constant(5)), dir + "/small.stl");
  const auto both = RunAsmv({"scene", "init", dir, "-o", dir + "/both.yaml"});
  ASSERT_EQ(both.exit_code, 0) << both.err;
  EXPECT_THAT(both.out, HasSubstr("units: mm (inferred"));
  const auto alone = RunAsmv({"scene", "init", dir + "/small.stl", "-o", dir + "/alone.yaml"});
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  EXPECT_THAT(alone.out, HasSubstr("units: cm (inferred"));
}

// Every mesh file under ../shared/data that is a part, one scene each, with the unit that
// SOURCES.md and reference/assembly_ground_truth.json give its folder: the Factory and
// IndustReal assets in metres (their URDFs and asset yaml), the ASAP beam in centimetres.
// The robot folders (SOURCES.md, "Robot arms") hold link meshes, not parts; a mesh in
// neither kind of folder fails the test, so a new folder is not left out unnoticed.
TEST(SceneInitTest, EverySharedPartMeshLoadsAloneWithItsUnit) {
  ASMV_REQUIRE_SHARED_DATA();
  const std::string data = testing::SharedDataDir();
  const std::vector<std::pair<std::string, const char*>> part_folders = {
      {"isaacgymenvs/assets/factory", "m"},
      {"isaacgymenvs/assets/industreal", "m"},
      {"asap/assets/beam_assembly/original", "cm"},
  };
  const std::vector<std::string> robot_folders = {"universal_robot", "example-robot-data",
                                                  "bullet3/data/kuka_iiwa"};
  auto under = [](const std::string& relative, const std::string& folder) {
    return relative.compare(0, folder.size() + 1, folder + "/") == 0;
  };
  int parts_found = 0;
  for (const auto& entry : fs::recursive_directory_iterator(data)) {
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (!entry.is_regular_file() ||
        (ext != ".stl" && ext != ".obj" && ext != ".ply" && ext != ".dae")) {
      continue;
    }
    const std::string relative = fs::relative(entry.path(), data).string();
    SCOPED_TRACE(relative);
    const auto part = std::find_if(part_folders.begin(), part_folders.end(),
                                   [&](const auto& f) { return under(relative, f.first); });
    if (part == part_folders.end()) {
      EXPECT_TRUE(std::any_of(robot_folders.begin(), robot_folders.end(),
                              [&](const std::string& f) { return under(relative, f); }))
          << "a mesh in a folder SOURCES.md does not describe";
      continue;
    }
    ++parts_found;
    const std::string dir = testing::MakeTempDir();
    const auto init = RunAsmv({"scene", "init", entry.path().string(), "-o", dir + "/scene.yaml"});
    ASSERT_EQ(init.exit_code, 0) << init.err;
    EXPECT_THAT(init.out, HasSubstr(std::string("units: ") + part->second + " (inferred"));
    const sim::Scene loaded = sim::LoadScene(dir + "/scene.yaml");
    ASSERT_EQ(loaded.parts.size(), 1u);
    EXPECT_TRUE(loaded.parts[0].mesh_report.usable_for_dynamics());
  }
  // SOURCES.md: Factory 8 mesh files (4 pegs, 2 holes, nut, bolt), IndustReal 8 (4 gear-set
  // parts, 2 pegs, 2 tray inserts), ASAP 5.
  EXPECT_EQ(parts_found, 21);
}

// Every part mesh of ../shared/data, folder by folder, with the unit inferred: IndustReal
// and Factory assets are in metres (their URDFs and asset yaml say so), the ASAP beam in
// centimetres (SOURCES.md). Expected largest sides from the asset files: IndustReal gear
// base 150 mm, Factory M16 nut 27.7 mm across corners, ASAP base beam 15.24 cm.
TEST(SceneInitTest, SharedDataPartsLoadWithTheirUnitInferred) {
  ASMV_REQUIRE_SHARED_DATA();
  struct Case {
    const char* folder;
    const char* unit;
    size_t parts;
    double largest_m;
  };
  const std::string assets = testing::SharedDataDir() + "/isaacgymenvs/assets/";
  const std::vector<Case> cases = {
      {"industreal/mesh/industreal_gears", "m", 4, 0.15},
      {"industreal/mesh/industreal_pegs", "m", 4, 0.05},
      {"factory/mesh/factory_insertion", "m", 6, 0.05},
      {"factory/mesh/factory_nut_bolt", "m", 2, 0.041},
      {"../../asap/assets/beam_assembly/original", "cm", 5, 0.1524},
  };
  constexpr double kSizeTolerance_m = 1e-4;  // the assets' sizes are given to 0.1 mm
  for (const Case& c : cases) {
    SCOPED_TRACE(c.folder);
    const std::string dir = testing::MakeTempDir();
    const auto init = RunAsmv({"scene", "init", assets + c.folder, "-o", dir + "/scene.yaml"});
    ASSERT_EQ(init.exit_code, 0) << init.err;
    std::cout << init.out;
    EXPECT_THAT(init.out, HasSubstr(std::string("units: ") + c.unit + " (inferred"));
    const sim::Scene loaded = sim::LoadScene(dir + "/scene.yaml");
    ASSERT_EQ(loaded.parts.size(), c.parts);
    double largest = 0;
    for (const sim::ScenePart& part : loaded.parts) largest = std::max(largest, part.mesh_report.largest_size_m);
    EXPECT_NEAR(largest, c.largest_m, kSizeTolerance_m);
  }
}

TEST(SceneCheckTest, ShippedScenesAreUsable) {
  for (const std::string name : {"die-set", "pendulum"}) {
    const auto run = RunAsmv({"scene", "check", testing::SourceDir() + "/scenes/" + name + "/scene.yaml",
                              "--no-decompose"});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_THAT(run.out, HasSubstr("usable: yes"));
  }
  const auto run = RunAsmv({"scene", "check", testing::SourceDir() + "/scenes/die-set/scene.yaml", "--no-decompose"});
  for (const char* id : {"die_holder", "guidepost_a", "guidepost_b", "punch_holder", "punch", "metal_strip"}) {
    EXPECT_THAT(run.out, HasSubstr(id));
  }
}

// Writes `dir`/scene.yaml with one part, a 20 mm cube decomposed from `dir`/cube.stl, whose
// entry ends with `part_extra` (YAML lines indented by 4), and returns its path.
std::string CubeScene(const std::string& dir, const std::string& part_extra = "") {
  parts::WriteBinaryStl(parts::MakeBox(Vector3d(0.02, 0.02, 0.02)), dir + "/cube.stl");
  const std::string text =
      "version: 1\nworkstation:\n  table: {size: [1, 1, 0.05]}\nparts:\n"
      "  - id: cube\n    mesh: cube.stl\n    start_pose: {position: [0, 0, 0]}\n";
  return testing::WriteFile(dir + "/scene.yaml", text + part_extra);
}

TEST(SceneCheckTest, UnusableSceneExitsNonZeroNamingThePlace) {
  const std::string dir = testing::MakeTempDir();
  const std::string scene = CubeScene(dir, "    frictoin: 0.3\n");
  auto run = RunAsmv({"scene", "check", scene});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr(scene + ":8:5: unknown key 'frictoin' (did you mean 'friction'?)"));

  run = RunAsmv({"scene", "check", dir + "/absent.yaml"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_THAT(run.err, HasSubstr("absent.yaml"));
}

// A one-joint arm whose moving link collides as the mesh `mesh` (beside the URDF).
std::string OneJointUrdf(const std::string& dir, const std::string& mesh) {
  return testing::WriteFile(dir + "/arm.urdf", R"(<robot name="arm">
  <link name="base"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <link name="upper">
    <collision><geometry><mesh filename=")" + mesh + R"("/></geometry></collision>
  </link>
  <joint name="flange" type="fixed"><parent link="upper"/><child link="tcp"/></joint>
  <link name="tcp"/>
</robot>
)");
}

// scene check reads what plan reads, so a scene it calls usable is not then refused by plan
// (docs/cli.md): both stop at the same problem with the same file and place.
void ExpectCheckAndPlanRefuse(const std::string& scene, const std::vector<std::string>& parts) {
  const auto check = RunAsmv({"scene", "check", scene});
  EXPECT_EQ(check.exit_code, 1) << check.out;
  EXPECT_THAT(check.out, HasSubstr("usable: no"));
  const auto plan = RunAsmv({"plan", scene});
  EXPECT_EQ(plan.exit_code, 1) << plan.out;
  for (const std::string& part : parts) {
    EXPECT_THAT(check.err, HasSubstr(part));
    EXPECT_THAT(plan.err, HasSubstr(part));
  }
}

// A taught trace of the cube alone: two samples, grasped at the first, released at the last.
void WriteCubeTrace(const std::string& dir) {
  testing::WriteFile(dir + "/trace.yaml",
                     "version: 1\ntasks:\n  - part: cube\n    samples: cube.csv\n"
                     "    grasp_sample: 0\n    release_sample: 1\n");
  testing::WriteFile(dir + "/cube.csv",
                     "t,x,y,z,qw,qx,qy,qz\n0,0.4,0,0.3,0,1,0,0\n1,0.4,0,0.2,0,1,0,0\n");
}

// A scene of the cube, taught, and the one-joint arm whose moving link is `mesh_text` as STL:
// scene check and plan both refuse it naming the URDF, the link, the mesh and `problem`.
void ExpectRobotMeshRefused(const std::string& mesh_text, const std::string& problem) {
  const std::string dir = testing::MakeTempDir();
  testing::WriteFile(dir + "/upper.stl", mesh_text);
  const std::string urdf = OneJointUrdf(dir, "upper.stl");
  WriteCubeTrace(dir);
  const std::string scene = CubeScene(dir, "robot:\n  urdf: arm.urdf\ntrace: trace.yaml\n");
  ExpectCheckAndPlanRefuse(scene, {urdf + ": link 'upper': collision mesh 'upper.stl'", problem});
}

TEST(SceneCheckTest, GarbageRobotCollisionMeshIsNotUsable) {
  ExpectRobotMeshRefused("solid nothing\nthis is not an STL file\n", "upper.stl");
}

TEST(SceneCheckTest, FlatRobotCollisionMeshIsNotUsable) {
  // A single triangle: readable, but its hull spans no volume.
  ExpectRobotMeshRefused(
      "solid flat\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 0.1 0 0\n"
      "vertex 0 0.1 0\nendloop\nendfacet\nendsolid flat\n",
      "convex hull is flat");
}

TEST(SceneCheckTest, FlatConvexPieceIsNotUsable) {
  // Four points in the plane z = 0 (mm would not matter: they span no volume in any unit).
  const std::string dir = testing::MakeTempDir();
  WriteCubeTrace(dir);
  const std::string scene = CubeScene(
      dir, "    collision:\n      pieces:\n        - [[0, 0, 0], [0.02, 0, 0], [0, 0.02, 0], [0.02, 0.02, 0]]\n"
           "trace: trace.yaml\n");
  // Line 10 is the piece, column 11 where its list starts (the part's keys are at column 5).
  ExpectCheckAndPlanRefuse(scene, {scene + ":10:11: convex piece is flat"});
}

// The number of decomposition cache files anywhere under `root` (0 when it is absent).
int CacheFilesUnder(const fs::path& root) {
  int count = 0;
  if (!fs::exists(root)) return 0;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    count += entry.path().extension() == ".asmvcd";
  }
  return count;
}

TEST(SceneCheckTest, DecompositionCacheGoesWhereTheEnvironmentSays) {
  // docs/formats.md: $ASMV_CACHE_DIR, else $XDG_CACHE_HOME/asmv, else $HOME/.cache/asmv, an
  // empty variable counting as unset; none of them: no cache. One decomposed cube, one file.
  const std::string scene = CubeScene(testing::MakeTempDir());
  struct Case {
    const char* name;
    std::vector<std::string> set;    // of ASMV_CACHE_DIR, XDG_CACHE_HOME, HOME: set under root
    std::vector<std::string> empty;  // set to ""
    std::string expected;            // cache directory under root; "" for none
  };
  const std::vector<Case> cases = {
      {"all set", {"ASMV_CACHE_DIR", "XDG_CACHE_HOME", "HOME"}, {}, "ASMV_CACHE_DIR"},
      {"ASMV_CACHE_DIR empty", {"XDG_CACHE_HOME", "HOME"}, {"ASMV_CACHE_DIR"}, "XDG_CACHE_HOME/asmv"},
      {"HOME only", {"HOME"}, {"XDG_CACHE_HOME"}, "HOME/.cache/asmv"},
      {"none", {}, {"HOME"}, ""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path root = testing::MakeTempDir();
    testing::CommandEnvironment environment;
    for (const char* name : {"ASMV_CACHE_DIR", "XDG_CACHE_HOME", "HOME"}) {
      if (std::count(c.set.begin(), c.set.end(), name)) {
        environment.set.push_back({name, (root / name).string()});
      } else if (std::count(c.empty.begin(), c.empty.end(), name)) {
        environment.set.push_back({name, ""});
      } else {
        environment.unset.push_back(name);
      }
    }
    const auto run = RunAsmv({"scene", "check", scene}, environment);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    EXPECT_THAT(run.out, HasSubstr("usable: yes"));
    EXPECT_EQ(CacheFilesUnder(root), c.expected.empty() ? 0 : 1);
    if (c.expected.empty()) continue;
    ASSERT_EQ(CacheFilesUnder(root / c.expected), 1);
    // The next run reads the file: an invalid one is reported and rewritten.
    for (const auto& entry : fs::directory_iterator(root / c.expected)) {
      testing::WriteFile(entry.path().string(), "not a decomposition");
    }
    const auto again = RunAsmv({"scene", "check", scene}, environment);
    EXPECT_EQ(again.exit_code, 0) << again.err;
    EXPECT_THAT(again.err, HasSubstr("ignoring an invalid convex decomposition cache file"));
    EXPECT_EQ(again.out, run.out);
  }
}

TEST(SceneCheckTest, ImplausibleSizeIsAWarningWithTheLikelyUnit) {
  const std::string dir = testing::MakeTempDir();
  // A 30 mm cube written in millimetres, in a scene that says metres: 30 m across.
  parts::WriteBinaryStl(parts::MakeBox(Vector3d(30, 30, 30)), dir + "/cube.stl");
  const std::string scene = testing::WriteFile(
      dir + "/scene.yaml",
      "version: 1\nworkstation:\n  table: {size: [1, 1, 0.05]}\nparts:\n"
      "  - id: cube\n    mesh: cube.stl\n    start_pose: {position: [0, 0, 0]}\n");
  const auto run = RunAsmv({"scene", "check", scene, "--no-decompose"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("warning: cube: the part is 30 m across, more than 20 m: its mesh is probably in "
                                 "mm (0.03 m across), not m (set the scene's units)"));
}

// Two parts that need cutting, decomposed without a cache on one and two threads.
TEST(SceneCheckTest, OneOrTwoJobsPrintTheSame) {
  const std::string dir = testing::MakeTempDir();
  parts::WriteBinaryStl(parts::MakeTube(0.01, 0.015, 0.03, 48), dir + "/tube.stl");
  const parts::Polygon2d u = {{0, 0}, {0.04, 0}, {0.04, 0.03}, {0.03, 0.03}, {0.03, 0.01},
                              {0.01, 0.01}, {0.01, 0.03}, {0, 0.03}};
  parts::WriteBinaryStl(parts::MakeExtrusion(u, {}, 0.01), dir + "/bracket.stl");
  ASSERT_EQ(RunAsmv({"scene", "init", dir, "-o", dir + "/scene.yaml"}).exit_code, 0);
  testing::CommandEnvironment no_cache;
  no_cache.set = {{"ASMV_CACHE_DIR", ""}, {"XDG_CACHE_HOME", ""}, {"HOME", ""}};
  const auto one = RunAsmv({"scene", "check", dir + "/scene.yaml", "--jobs", "1"}, no_cache);
  const auto two = RunAsmv({"scene", "check", dir + "/scene.yaml", "--jobs", "2"}, no_cache);
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(one.out, two.out);
  EXPECT_THAT(one.out, HasSubstr("usable: yes"));
}

// `concavity` of a part: a length in the scene's unit or a percentage of its size.
TEST(SceneCheckTest, ConcavityIsALengthOrAPercentage) {
  const std::string dir = testing::MakeTempDir();
  for (const std::string value : {"0.2", "1%"}) {
    const std::string scene = CubeScene(dir, "    concavity: " + value + "\n");
    const sim::Scene loaded = sim::LoadScene(scene);
    if (value == "1%") {
      EXPECT_EQ(loaded.parts[0].concavity_fraction, 0.01);
    } else {
      EXPECT_EQ(loaded.parts[0].concavity_m, 0.2);
    }
    EXPECT_EQ(RunAsmv({"scene", "check", scene}).exit_code, 0);
  }
  for (const std::string value : {"0%", "150%", "-1", "abc%"}) {
    const auto run = RunAsmv({"scene", "check", CubeScene(dir, "    concavity: " + value + "\n")});
    EXPECT_EQ(run.exit_code, 1) << value;
    EXPECT_THAT(run.err, HasSubstr(":8:")) << value;
  }
}

}  // namespace
}  // namespace asmv
