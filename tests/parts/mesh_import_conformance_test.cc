// Every mesh under ../shared/data loads with the right size in metres, and the checks say
// what each file is. Expected sizes come from sources other than the meshes: the robot
// makers' published kinematic parameters, the Factory/IndustReal asset yaml files, the
// ASAP assembly's config.json.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>

#include "parts/mesh_check.h"
#include "parts/mesh_import.h"
#include "parts/mesh_repair.h"
#include "tests/test_support.h"

namespace asmv::parts {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;

MATCHER_P(LineWith, text, "") { return std::string(arg).find(text) != std::string::npos; }

struct Loaded {
  ImportedMesh imported;
  MeshReport report;
  Eigen::Vector3d size() const { return report.max_corner_m - report.min_corner_m; }
};

// Loads `relative` (under the shared data folder) and prints the check report.
Loaded Load(const std::string& relative, const MeshImportOptions& options = {}) {
  const std::string path = asmv::testing::SharedDataDir() + "/" + relative;
  Loaded loaded{ImportMesh(path, options), {}};
  loaded.report = CheckMesh(loaded.imported.mesh);
  std::cout << FormatMeshReport(loaded.report, relative);
  for (const std::string& warning : loaded.imported.warnings) std::cout << "  " << warning << "\n";
  return loaded;
}

// ---------------------------------------------------------------------------------------
// Universal Robots: collision STL (binary) and visual COLLADA (Z_UP, metre), ur5e and ur5.
// Published DH parameters (Universal Robots, "DH parameters for calculations of kinematics
// and dynamics"): UR5e a2 = -0.425, a3 = -0.3922; UR5 a2 = -0.425, a3 = -0.39225 (m).
// The upper arm runs along its link z between the shoulder and elbow axes, each wrapped in
// a round housing as wide as the link (x size): z size = |a2| + x size. The forearm runs
// from the elbow housing (radius: half its x size) to the wrist 1 housing (radius: half
// wrist1's x size): z size = |a3| + both radii.
constexpr double kHousingTolerance = 1e-3;  // housings are round to a fraction of a mm

struct UrCase {
  const char* folder;
  const char* extension;
  double a2, a3;
};

void PrintTo(const UrCase& c, std::ostream* out) { *out << c.folder << "*" << c.extension; }

class UrMeshesTest : public ::testing::TestWithParam<UrCase> {};

TEST_P(UrMeshesTest, LinksHaveThePublishedLengths) {
  ASMV_REQUIRE_SHARED_DATA();
  const UrCase& c = GetParam();
  const std::string dir = std::string("universal_robot/ur_description/meshes/") + c.folder;
  for (const char* link :
       {"base", "shoulder", "upperarm", "forearm", "wrist1", "wrist2", "wrist3"}) {
    const Loaded mesh = Load(dir + link + c.extension);
    EXPECT_TRUE(mesh.report.finite) << link;
    // Links of a 0.85 m reach arm: metres, not millimetres.
    EXPECT_GT(mesh.report.largest_size_m, 0.07) << link;
    EXPECT_LT(mesh.report.largest_size_m, 0.6) << link;
    EXPECT_TRUE(mesh.report.consistently_oriented) << link;
  }
  const Loaded upperarm = Load(dir + "upperarm" + c.extension);
  EXPECT_NEAR(upperarm.size().z() - upperarm.size().x(), std::abs(c.a2), kHousingTolerance);
  const Loaded forearm = Load(dir + "forearm" + c.extension);
  const Loaded wrist1 = Load(dir + "wrist1" + c.extension);
  EXPECT_NEAR(forearm.size().z(), std::abs(c.a3) + forearm.size().x() / 2 + wrist1.size().x() / 2,
              kHousingTolerance);
}

INSTANTIATE_TEST_SUITE_P(SharedData, UrMeshesTest,
                         ::testing::Values(UrCase{"ur5e/collision/", ".stl", -0.425, -0.3922},
                                           UrCase{"ur5e/visual/", ".dae", -0.425, -0.3922},
                                           UrCase{"ur5/collision/", ".stl", -0.425, -0.39225},
                                           UrCase{"ur5/visual/", ".dae", -0.425, -0.39225}),
                         [](const auto& info) {
                           std::string name = std::string(info.param.folder) + info.param.extension;
                           for (char& ch : name) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return name;
                         });

TEST(UrMeshesTest, CollisionMeshesAreClosedAndVisualMeshesOfUr5eAreOpen) {
  ASMV_REQUIRE_SHARED_DATA();
  // What the checks found in these files: every collision STL is a closed, consistently
  // oriented surface (UR5's in several shells); the UR5e visual COLLADA meshes are
  // open sheets (display meshes), which must be reported, never used for mass.
  for (const char* link :
       {"base", "shoulder", "upperarm", "forearm", "wrist1", "wrist2", "wrist3"}) {
    for (const char* robot : {"ur5e", "ur5"}) {
      const Loaded collision = Load(std::string("universal_robot/ur_description/meshes/") + robot +
                                    "/collision/" + link + ".stl");
      EXPECT_TRUE(collision.report.usable_for_dynamics()) << robot << " " << link;
      EXPECT_GT(collision.report.volume_m3, 0.0);
    }
    const Loaded visual =
        Load(std::string("universal_robot/ur_description/meshes/ur5e/visual/") + link + ".dae");
    EXPECT_FALSE(visual.report.closed) << link;
    EXPECT_THAT(visual.report.problems, Contains(LineWith("not closed")));
  }
}

TEST(UrMeshesTest, VisualAndCollisionMeshesOfALinkCoincide) {
  ASMV_REQUIRE_SHARED_DATA();
  // The COLLADA files say Z_UP; read with the wrong up axis they would be turned 90 degrees
  // against the STL of the same link. The collision STL is a simplified shell of the
  // visual mesh: their boxes agree to about half a millimetre.
  constexpr double kShellTolerance = 1e-3;
  for (const char* link :
       {"base", "shoulder", "upperarm", "forearm", "wrist1", "wrist2", "wrist3"}) {
    const std::string dir = "universal_robot/ur_description/meshes/ur5e/";
    const Loaded visual = Load(dir + "visual/" + link + ".dae");
    const Loaded collision = Load(dir + "collision/" + link + ".stl");
    EXPECT_LT((visual.report.min_corner_m - collision.report.min_corner_m).norm(), kShellTolerance)
        << link;
    EXPECT_LT((visual.report.max_corner_m - collision.report.max_corner_m).norm(), kShellTolerance)
        << link;
  }
}

// ---------------------------------------------------------------------------------------
// Franka Emika Panda: collision STL and visual COLLADA. Published modified-DH parameters
// (Franka Control Interface documentation): d1 = 0.333, d3 = 0.316, a4 = 0.0825,
// d5 = 0.384, flange d = 0.107 (m). Each link mesh is in its link frame; joint housings
// have radius r = 0.055 (half of link1's x size).
// - d1: link0's height plus link1's depth below its frame (joint 2's axis).
// - d3: link2 reaches -y to joint 3, link3 reaches -z from its frame to joint 3.
// - a4: link3 reaches +x to the joint 4 axis (at a4) plus a housing radius.
// - d5: link4 reaches +y, link5 -z, from their frames to the joint between them.
// - flange: link7's top face is the flange, 0.107 m up its z axis.
// The visual housings stop about 1 mm short of each other at a joint; the collision meshes
// are coarse shells standing up to 5.5 mm proud of the visual surface (link5, measured).
constexpr double kVisualTolerance = 2e-3;
constexpr double kCollisionTolerance = 6e-3;

class PandaMeshesTest : public ::testing::TestWithParam<const char*> {};

TEST_P(PandaMeshesTest, LinksHaveThePublishedLengths) {
  ASMV_REQUIRE_SHARED_DATA();
  const std::string kind = GetParam();
  const double tolerance = kind == "collision" ? kCollisionTolerance : kVisualTolerance;
  const std::string dir = "example-robot-data/robots/panda_description/meshes/" + kind + "/";
  const std::string ext = kind == "collision" ? ".stl" : ".dae";
  std::map<std::string, Loaded> links;
  for (const char* link :
       {"link0", "link1", "link2", "link3", "link4", "link5", "link6", "link7", "hand", "finger"}) {
    links.emplace(link, Load(dir + link + ext));
    EXPECT_TRUE(links.at(link).report.finite);
    EXPECT_GT(links.at(link).report.largest_size_m, 0.02) << link;
    EXPECT_LT(links.at(link).report.largest_size_m, 0.35) << link;
  }
  const double r = links.at("link1").size().x() / 2;
  EXPECT_NEAR(r, 0.055, tolerance);
  EXPECT_NEAR(links.at("link0").report.max_corner_m.z() - links.at("link1").report.min_corner_m.z(),
              0.333, tolerance);
  EXPECT_NEAR(
      -links.at("link2").report.min_corner_m.y() - links.at("link3").report.min_corner_m.z(), 0.316,
      tolerance);
  EXPECT_NEAR(links.at("link3").report.max_corner_m.x(), 0.0825 + r, tolerance);
  EXPECT_NEAR(links.at("link4").report.max_corner_m.y() - links.at("link5").report.min_corner_m.z(),
              0.384, tolerance);
  EXPECT_NEAR(links.at("link7").report.max_corner_m.z(), 0.107, tolerance);
}

INSTANTIATE_TEST_SUITE_P(SharedData, PandaMeshesTest, ::testing::Values("collision", "visual"),
                         [](const auto& info) { return std::string(info.param); });

TEST(PandaMeshesTest, CollisionMeshesAreClosed) {
  ASMV_REQUIRE_SHARED_DATA();
  for (const char* link :
       {"link0", "link1", "link2", "link3", "link4", "link5", "link6", "link7", "hand", "finger"}) {
    const Loaded mesh =
        Load(std::string("example-robot-data/robots/panda_description/meshes/collision/") + link +
             ".stl");
    EXPECT_TRUE(mesh.report.usable_for_dynamics()) << link;
    EXPECT_EQ(mesh.report.shell_count, 1u) << link;
  }
}

// ---------------------------------------------------------------------------------------
// KUKA LBR iiwa 14 (bullet3 data): every link as OBJ and as binary STL. The two files of a
// link are separate exports of one model: they must agree. The flange lies 0.045 m up
// link 7's z axis (SOURCES.md, from KUKA's dimensions), where its mesh ends.
TEST(KukaMeshesTest, ObjAndStlOfEachLinkAgreeAndLink7EndsAtTheFlange) {
  ASMV_REQUIRE_SHARED_DATA();
  // The OBJ files print 6 decimals (1 um); the STL holds float32.
  constexpr double kExportTolerance = 5e-6;
  for (int i = 0; i <= 7; ++i) {
    const std::string base = "bullet3/data/kuka_iiwa/meshes/link_" + std::to_string(i);
    const Loaded obj = Load(base + ".obj");
    const Loaded stl = Load(base + ".stl");
    EXPECT_EQ(obj.report.triangle_count, stl.report.triangle_count) << i;
    EXPECT_LT((obj.report.min_corner_m - stl.report.min_corner_m).norm(), kExportTolerance) << i;
    EXPECT_LT((obj.report.max_corner_m - stl.report.max_corner_m).norm(), kExportTolerance) << i;
    EXPECT_NEAR(obj.report.volume_m3, stl.report.volume_m3, 1e-3 * stl.report.volume_m3) << i;
    EXPECT_GT(obj.report.largest_size_m, 0.05) << i;
    EXPECT_LT(obj.report.largest_size_m, 0.35) << i;
    // What the checks found: these display meshes all have holes (open).
    EXPECT_FALSE(obj.report.closed) << i;
    EXPECT_FALSE(stl.report.closed) << i;
    EXPECT_TRUE(obj.report.consistently_oriented) << i;
  }
  EXPECT_NEAR(Load("bullet3/data/kuka_iiwa/meshes/link_7.stl").report.max_corner_m.z(), 0.045,
              1e-4);
}

// ---------------------------------------------------------------------------------------
// Factory (IsaacGymEnvs): OBJ in metres. Sizes from yaml/factory_asset_info_*.yaml.
std::string FactoryMesh(const std::string& name) {
  return "isaacgymenvs/assets/factory/mesh/" + name;
}
YAML::Node AssetYaml(const std::string& relative) {
  return YAML::LoadFile(asmv::testing::SharedDataDir() + "/isaacgymenvs/assets/" + relative);
}
// The OBJ files print coordinates to 1 um where the yaml has 0.1 um.
constexpr double kObjDigitsTolerance = 1.5e-6;

// Smallest distance from the z axis among the vertices of the top face: the radius of a
// through hole along the axis (the top face is an annulus around it).
double TopRimRadius(const TriangleMesh& mesh, double top_z) {
  double radius = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (std::abs(v.z() - top_z) < 1e-7) radius = std::min(radius, v.head<2>().norm());
  }
  return radius;
}
// Largest |x| and |y| among the vertices strictly between `z_lo` and `z_hi` and within
// `cut_m` of the axis in x and y: the half sizes of the hole whose wall they subdivide.
Eigen::Vector2d HoleWallHalfSize(const TriangleMesh& mesh, double z_lo, double z_hi, double cut_m) {
  Eigen::Vector2d half = Eigen::Vector2d::Zero();
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (v.z() > z_lo && v.z() < z_hi && std::abs(v.x()) < cut_m && std::abs(v.y()) < cut_m) {
      half = half.cwiseMax(v.head<2>().cwiseAbs());
    }
  }
  return half;
}

TEST(FactoryMeshesTest, PegsHolesNutAndBoltHaveTheirAssetSizes) {
  ASMV_REQUIRE_SHARED_DATA();
  const YAML::Node insertion = AssetYaml("factory/yaml/factory_asset_info_insertion.yaml");
  for (const char* fit : {"loose", "tight"}) {
    const std::string round = std::string("round_peg_8mm_") + fit;
    const YAML::Node peg = insertion["round_peg_hole_8mm_" + std::string(fit)][round];
    const Loaded mesh = Load(FactoryMesh("factory_insertion/factory_" + round + ".obj"));
    EXPECT_NEAR(mesh.size().x(), peg["diameter"].as<double>(), kObjDigitsTolerance);
    EXPECT_NEAR(mesh.size().y(), peg["diameter"].as<double>(), kObjDigitsTolerance);
    EXPECT_NEAR(mesh.size().z(), peg["length"].as<double>(), kObjDigitsTolerance);
    EXPECT_TRUE(mesh.report.usable_for_dynamics());

    const std::string rect = std::string("rectangular_peg_8mm_") + fit;
    const YAML::Node rpeg = insertion["rectangular_peg_hole_8mm_" + std::string(fit)][rect];
    const Loaded rmesh = Load(FactoryMesh("factory_insertion/factory_" + rect + "_subdiv_3x.obj"));
    EXPECT_NEAR(rmesh.size().x(), rpeg["width"].as<double>(), kObjDigitsTolerance);
    EXPECT_NEAR(rmesh.size().y(), rpeg["depth"].as<double>(), kObjDigitsTolerance);
    EXPECT_NEAR(rmesh.size().z(), rpeg["length"].as<double>(), kObjDigitsTolerance);
    EXPECT_TRUE(rmesh.report.usable_for_dynamics());
  }

  const YAML::Node round_hole = insertion["round_peg_hole_8mm_loose"]["round_hole_8mm"];
  const Loaded hole = Load(FactoryMesh("factory_insertion/factory_round_hole_8mm_subdiv_3x.obj"));
  EXPECT_NEAR(hole.size().z(), round_hole["height"].as<double>(), kObjDigitsTolerance);
  EXPECT_NEAR(2 * TopRimRadius(hole.imported.mesh, hole.report.max_corner_m.z()),
              round_hole["diameter"].as<double>(), kObjDigitsTolerance);
  const YAML::Node rect_hole = insertion["rectangular_peg_hole_8mm_loose"]["rectangular_hole_8mm"];
  const Loaded rhole =
      Load(FactoryMesh("factory_insertion/factory_rectangular_hole_8mm_subdiv_3x.obj"));
  EXPECT_NEAR(rhole.size().z(), rect_hole["height"].as<double>(), kObjDigitsTolerance);
  const Eigen::Vector2d half =
      HoleWallHalfSize(rhole.imported.mesh, 1e-4, rhole.size().z() - 1e-4, 0.006);
  EXPECT_NEAR(2 * half.x(), rect_hole["width"].as<double>(), kObjDigitsTolerance);
  EXPECT_NEAR(2 * half.y(), rect_hole["depth"].as<double>(), kObjDigitsTolerance);

  const YAML::Node m16 =
      AssetYaml("factory/yaml/factory_asset_info_nut_bolt.yaml")["nut_bolt_m16_loose"];
  const Loaded nut = Load(FactoryMesh("factory_nut_bolt/factory_nut_m16_loose_subdiv_3x.obj"));
  EXPECT_NEAR(nut.size().x(), m16["nut_m16_loose"]["width_min"].as<double>(), kObjDigitsTolerance);
  EXPECT_NEAR(nut.size().y(), m16["nut_m16_loose"]["width_max"].as<double>(), kObjDigitsTolerance);
  EXPECT_NEAR(nut.size().z(), m16["nut_m16_loose"]["height"].as<double>(), kObjDigitsTolerance);
  const Loaded bolt = Load(FactoryMesh("factory_nut_bolt/factory_bolt_m16_loose.obj"));
  EXPECT_NEAR(bolt.size().z(),
              m16["bolt_m16_loose"]["head_height"].as<double>() +
                  m16["bolt_m16_loose"]["shank_length"].as<double>(),
              kObjDigitsTolerance);
  EXPECT_TRUE(bolt.report.usable_for_dynamics());
}

TEST(FactoryMeshesTest, HoleAndNutMeshesHaveTJunctionsThatSplittingCloses) {
  ASMV_REQUIRE_SHARED_DATA();
  // What the checks found: the "subdiv_3x" hole and nut files subdivide their side walls
  // but not the faces meeting them, so the rims have T-junctions: edges used by one
  // triangle only, though no gap is visible. The check must say so, and splitting the
  // long edges must close them without changing the volume.
  for (const char* name : {"factory_insertion/factory_round_hole_8mm_subdiv_3x.obj",
                           "factory_insertion/factory_rectangular_hole_8mm_subdiv_3x.obj",
                           "factory_nut_bolt/factory_nut_m16_loose_subdiv_3x.obj"}) {
    const Loaded mesh = Load(FactoryMesh(name));
    EXPECT_FALSE(mesh.report.closed) << name;
    EXPECT_GT(mesh.report.t_junction_edges, 0u) << name;
    EXPECT_THAT(mesh.report.warnings, Contains(LineWith("T-junctions"))) << name;
    EXPECT_FALSE(mesh.report.usable_for_dynamics()) << name;
    const MeshReport repaired = CheckMesh(SplitTJunctions(mesh.imported.mesh).mesh);
    EXPECT_TRUE(repaired.usable_for_dynamics()) << FormatMeshReport(repaired, name);
    // The vertices lie on the split edges to within the file's 1 um digits: the volume
    // moves by slivers of that width at most.
    EXPECT_NEAR(repaired.volume_m3, mesh.report.volume_m3, 1e-6 * mesh.report.volume_m3);
  }
}

TEST(FactoryMeshesTest, RepairedHoleBlocksEncloseTheirAssetVolume) {
  ASMV_REQUIRE_SHARED_DATA();
  // Block volume = (outer square - hole section) x height; the hole section from the yaml.
  const YAML::Node insertion = AssetYaml("factory/yaml/factory_asset_info_insertion.yaml");
  const Loaded rect =
      Load(FactoryMesh("factory_insertion/factory_rectangular_hole_8mm_subdiv_3x.obj"));
  const YAML::Node rect_hole = insertion["rectangular_peg_hole_8mm_loose"]["rectangular_hole_8mm"];
  const double rect_section = rect_hole["width"].as<double>() * rect_hole["depth"].as<double>();
  const double rect_volume = CheckMesh(SplitTJunctions(rect.imported.mesh).mesh).volume_m3;
  // 1 um digits on 8 mm sides: relative 3e-4 on the hole section, 1e-5 on the block.
  EXPECT_NEAR(rect_volume, (rect.size().x() * rect.size().y() - rect_section) * rect.size().z(),
              1e-4 * rect_volume);
  const Loaded round = Load(FactoryMesh("factory_insertion/factory_round_hole_8mm_subdiv_3x.obj"));
  const double round_volume = CheckMesh(SplitTJunctions(round.imported.mesh).mesh).volume_m3;
  const double r =
      insertion["round_peg_hole_8mm_loose"]["round_hole_8mm"]["diameter"].as<double>() / 2;
  const double hole_section = round.size().x() * round.size().y() - round_volume / round.size().z();
  // The hole is a polygon inscribed in the yaml's circle: it loses (2 pi / N)^2 / 6 of the
  // disc, under 1% for N >= 26 sides.
  EXPECT_LT(hole_section, std::numbers::pi * r * r * (1 + 1e-4));
  EXPECT_GT(hole_section, std::numbers::pi * r * r * 0.99);
}

// ---------------------------------------------------------------------------------------
// IndustReal: gear set and 8 mm pegs, OBJ in metres. Sizes from
// yaml/industreal_asset_info_*.yaml: the base plate is `base.height` thick with shafts
// `shafts.height` tall; gears sit on the plate and reach `gears.height` above the floor.
TEST(IndustRealMeshesTest, GearsAndPegsHaveTheirAssetSizes) {
  ASMV_REQUIRE_SHARED_DATA();
  const YAML::Node gears_yaml = AssetYaml("industreal/yaml/industreal_asset_info_gears.yaml");
  const double base_height = gears_yaml["base"]["height"].as<double>();
  const double shaft_height = gears_yaml["shafts"]["height"].as<double>();
  const double gear_top = gears_yaml["gears"]["height"].as<double>();
  const std::string dir = "isaacgymenvs/assets/industreal/mesh/";
  const Loaded base = Load(dir + "industreal_gears/industreal_gear_base.obj");
  EXPECT_NEAR(base.report.min_corner_m.z(), 0.0, kObjDigitsTolerance);
  EXPECT_NEAR(base.report.max_corner_m.z(), base_height + shaft_height, kObjDigitsTolerance);
  EXPECT_TRUE(base.report.usable_for_dynamics());
  for (const char* gear : {"small", "medium", "large"}) {
    const Loaded mesh = Load(dir + "industreal_gears/industreal_gear_" + gear + ".obj");
    EXPECT_NEAR(mesh.report.min_corner_m.z(), base_height, kObjDigitsTolerance) << gear;
    EXPECT_NEAR(mesh.report.max_corner_m.z(), gear_top, kObjDigitsTolerance) << gear;
    EXPECT_TRUE(mesh.report.usable_for_dynamics()) << gear;
  }

  const YAML::Node pegs = AssetYaml("industreal/yaml/industreal_asset_info_pegs.yaml");
  const Loaded round = Load(dir + "industreal_pegs/industreal_round_peg_8mm.obj");
  EXPECT_NEAR(round.size().x(),
              pegs["round_peg_hole_8mm"]["round_peg_8mm"]["diameter"].as<double>(),
              kObjDigitsTolerance);
  EXPECT_NEAR(round.size().z(), pegs["round_peg_hole_8mm"]["round_peg_8mm"]["length"].as<double>(),
              kObjDigitsTolerance);
  const YAML::Node rect = pegs["rectangular_peg_hole_8mm"]["rectangular_peg_8mm"];
  const Loaded rmesh = Load(dir + "industreal_pegs/industreal_rectangular_peg_8mm.obj");
  EXPECT_NEAR(rmesh.size().x(), rect["width"].as<double>(), kObjDigitsTolerance);
  EXPECT_NEAR(rmesh.size().y(), rect["depth"].as<double>(), kObjDigitsTolerance);
  EXPECT_NEAR(rmesh.size().z(), rect["length"].as<double>(), kObjDigitsTolerance);
  const YAML::Node hole = pegs["round_peg_hole_8mm"]["round_hole_8mm"];
  const Loaded socket = Load(dir + "industreal_pegs/industreal_tray_insert_round_peg_8mm.obj");
  EXPECT_NEAR(socket.size().z(), hole["height"].as<double>(), kObjDigitsTolerance);
  // Measured, not in the yaml: the tray insert's hole is 9.0 mm wide (the yaml's 8.1 mm
  // "diameter" describes the simulated fit, not this mesh), 25 mm deep above a floor at
  // z = 3 mm, chamfered at the top.
  const Eigen::Vector2d socket_half = HoleWallHalfSize(socket.imported.mesh, 0.004, 0.027, 0.006);
  EXPECT_NEAR(2 * socket_half.x(), 0.009, 1e-5);
  EXPECT_GT(2 * socket_half.x(), hole["diameter"].as<double>());  // the peg fits
  const Loaded rsocket =
      Load(dir + "industreal_pegs/industreal_tray_insert_rectangular_peg_8mm.obj");
  EXPECT_NEAR(rsocket.size().z(),
              pegs["rectangular_peg_hole_8mm"]["rectangular_hole_8mm"]["height"].as<double>(),
              kObjDigitsTolerance);
  const Eigen::Vector2d rsocket_half = HoleWallHalfSize(rsocket.imported.mesh, 0.004, 0.027, 0.006);
  EXPECT_GT(2 * rsocket_half.x(), rect["width"].as<double>());  // the peg fits
  EXPECT_GT(2 * rsocket_half.y(), rect["depth"].as<double>());
  for (const Loaded* mesh : {&round, &rmesh, &socket, &rsocket}) {
    EXPECT_TRUE(mesh->report.usable_for_dynamics());
  }
}

TEST(IndustRealMeshesTest, GearMaterialLibrariesThatDoNotExistAreWarnings) {
  ASMV_REQUIRE_SHARED_DATA();
  // The gear OBJs name gear_small.mtl etc., which are not in the folder (the shipped files
  // are industreal_gear_small.mtl, ...); the pegs name none.
  const std::string dir = "isaacgymenvs/assets/industreal/mesh/";
  const Loaded gear = Load(dir + "industreal_gears/industreal_gear_small.obj");
  ASSERT_EQ(gear.imported.warnings.size(), 1u);
  EXPECT_THAT(gear.imported.warnings[0], HasSubstr("industreal_gear_small.obj:2"));
  EXPECT_THAT(gear.imported.warnings[0], HasSubstr("'gear_small.mtl' not found"));
  EXPECT_TRUE(Load(dir + "industreal_pegs/industreal_round_peg_8mm.obj").imported.warnings.empty());
}

// ---------------------------------------------------------------------------------------
// ASAP beam assembly: OBJ without a unit. Its sizes are whole tenths of an inch when read
// as centimetres (76.2 mm = 3 in, 12.7 mm = 1/2 in), which is how the parts were drawn:
// centimetres, so scale 0.01. config.json's assembled poses, in the same units, stand the
// base and both posts on the ground and put the posts' tops inside the top beams.
constexpr double kCentimetre = 0.01;

Eigen::Isometry3d AsapPose(const nlohmann::json& state, double scale) {
  // [x, y, z, rx, ry, rz], extrinsic xyz Euler angles: R = Rz Ry Rx.
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(state[5].get<double>(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(state[4].get<double>(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(state[3].get<double>(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = scale * Eigen::Vector3d(state[0].get<double>(), state[1].get<double>(),
                                            state[2].get<double>());
  return X;
}

TEST(AsapMeshesTest, BeamPartsAreInchSizedInCentimetresAndAssembleOnTheGround) {
  ASMV_REQUIRE_SHARED_DATA();
  const std::string dir = "asap/assets/beam_assembly/original/";
  std::ifstream config_file(asmv::testing::SharedDataDir() + "/" + dir + "config.json");
  const nlohmann::json config = nlohmann::json::parse(config_file);
  constexpr double kInch = 0.0254;
  // Exported coordinates carry 5 significant digits: 0.05 mm.
  constexpr double kExportTolerance = 5e-5;
  std::map<std::string, std::pair<double, double>> z_range;  // assembled, metres
  for (const char* id : {"0", "1", "2", "3", "6"}) {
    const Loaded raw = Load(dir + id + ".obj");
    EXPECT_THAT(raw.report.warnings, Contains(LineWith("over 5 m")));  // unit-less, read as m
    const Loaded mesh = Load(dir + id + ".obj", MeshImportOptions{.scale = kCentimetre});
    EXPECT_TRUE(mesh.report.warnings.empty()) << id;
    EXPECT_TRUE(mesh.report.usable_for_dynamics()) << id;
    for (int axis = 0; axis < 3; ++axis) {
      const double tenths = mesh.size()[axis] / (0.1 * kInch);
      EXPECT_NEAR(tenths, std::round(tenths), kExportTolerance / (0.1 * kInch))
          << id << " " << axis;
    }
    const Eigen::Isometry3d X_WP = AsapPose(config[id]["final_state"], kCentimetre);
    double lo = 1e9, hi = -1e9;
    for (const Eigen::Vector3d& v : mesh.imported.mesh.vertices) {
      lo = std::min(lo, (X_WP * v).z());
      hi = std::max(hi, (X_WP * v).z());
    }
    z_range[id] = {lo, hi};
  }
  EXPECT_NEAR(Load(dir + "0.obj", {.scale = kCentimetre}).size().maxCoeff(), 3 * kInch,
              kExportTolerance);
  for (const char* on_ground : {"6", "2", "3"}) {
    EXPECT_NEAR(z_range[on_ground].first, 0.0, kExportTolerance) << on_ground;
  }
  for (const char* post : {"2", "3"}) {
    for (const char* top : {"0", "1"}) {
      EXPECT_GT(z_range[post].second, z_range[top].first) << post << " under " << top;
      EXPECT_LT(z_range[post].second, z_range[top].second + kExportTolerance);
    }
  }
}

}  // namespace
}  // namespace asmv::parts
