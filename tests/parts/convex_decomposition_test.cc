#include "parts/convex_decomposition.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <tuple>
#include <vector>

#include "parts/convex_hull.h"
#include "parts/mesh_import.h"
#include "parts/shapes.h"
#include "tests/test_support.h"
#include "tools/base/error.h"

namespace asmv::parts {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;
using ::testing::HasSubstr;

// Touch tolerance of the contact checks: deeper contact than this is a collision.
constexpr double kTouchTolerance = 0.02e-3;
// Sample spacing on hull faces. The radial distance from an axis is 1-Lipschitz, so no
// point of a face lies more than one spacing closer to (or farther from) the axis than
// the nearest sample; the checks below add the spacing to their margin, which makes them
// exact bounds rather than estimates.
constexpr double kSampleStep = 20e-6;
constexpr double kVolumeTarget = 0.01;  // the 1% volume-error target

// Options without a cache (the default) and with the given concavity threshold.
DecompositionOptions NoCache(double max_concavity_m = 0.05e-3) {
  DecompositionOptions options;
  options.max_concavity_m = max_concavity_m;
  return options;
}

// Calls `visit` on sample points of every face of every piece's hull, spaced at most
// kSampleStep, skipping faces that `far` says cannot come close enough to matter.
void SampleHullFaces(
    const Decomposition& d,
    const std::function<bool(const Vector3d&, const Vector3d&, const Vector3d&)>& far,
    const std::function<void(const Vector3d&)>& visit) {
  for (const ConvexPiece& piece : d.pieces) {
    const ConvexHull hull = ComputeConvexHull(piece.points_P);
    for (const Eigen::Vector3i& t : hull.triangles) {
      const Vector3d a = hull.vertices[t[0]], b = hull.vertices[t[1]], c = hull.vertices[t[2]];
      if (far(a, b, c)) continue;
      const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
      const int n = std::max(1, static_cast<int>(std::ceil(longest / kSampleStep)));
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; i + j <= n; ++j) {
          visit(a + (b - a) * (static_cast<double>(i) / n) +
                (c - a) * (static_cast<double>(j) / n));
        }
      }
    }
  }
}

double RadialDistance(const Vector3d& p, const Vector2d& axis_xy) {
  return (Vector2d(p.x(), p.y()) - axis_xy).norm();
}

// Smallest distance of any hull-face point from the vertical axis through `axis_xy`
// among faces reaching above `z_min` (exact up to kSampleStep, see above); faces whose
// corners all lie farther than `ignore_beyond` from the axis are skipped (a face's
// points are within its longest edge of a corner).
double MinRadius(const Decomposition& d, const Vector2d& axis_xy, double z_min,
                 double ignore_beyond) {
  double smallest = std::numeric_limits<double>::infinity();
  SampleHullFaces(
      d,
      [&](const Vector3d& a, const Vector3d& b, const Vector3d& c) {
        const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
        const double nearest = std::min(
            {RadialDistance(a, axis_xy), RadialDistance(b, axis_xy), RadialDistance(c, axis_xy)});
        return nearest - longest > ignore_beyond || std::max({a.z(), b.z(), c.z()}) <= z_min;
      },
      [&](const Vector3d& p) {
        if (p.z() > z_min) smallest = std::min(smallest, RadialDistance(p, axis_xy));
      });
  return smallest;
}

// Largest distance of a hull-face point above `z_min` from the axis, among points within
// `radius_of_interest` of it.
double MaxRadiusAbove(const Decomposition& d, const Vector2d& axis_xy, double z_min,
                      double radius_of_interest) {
  double largest = 0.0;
  SampleHullFaces(
      d,
      [&](const Vector3d& a, const Vector3d& b, const Vector3d& c) {
        const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
        const double nearest = std::min(
            {RadialDistance(a, axis_xy), RadialDistance(b, axis_xy), RadialDistance(c, axis_xy)});
        return nearest - longest > radius_of_interest || std::max({a.z(), b.z(), c.z()}) <= z_min;
      },
      [&](const Vector3d& p) {
        const double r = RadialDistance(p, axis_xy);
        if (p.z() > z_min && r <= radius_of_interest) largest = std::max(largest, r);
      });
  return largest;
}

void ExpectSamePieces(const Decomposition& a, const Decomposition& b) {
  ASSERT_EQ(a.pieces.size(), b.pieces.size());
  for (std::size_t i = 0; i < a.pieces.size(); ++i) {
    ASSERT_EQ(a.pieces[i].points_P.size(), b.pieces[i].points_P.size());
    for (std::size_t k = 0; k < a.pieces[i].points_P.size(); ++k) {
      EXPECT_EQ(a.pieces[i].points_P[k], b.pieces[i].points_P[k]) << "piece " << i;
    }
  }
}

TEST(ConvexDecompositionTest, ConvexMeshGivesOnePiece) {
  // A box has 8 corners; a 48-segment cylinder 2 x 48 rim vertices (its two cap centres
  // are not hull vertices).
  const std::vector<std::pair<TriangleMesh, std::size_t>> cases = {
      {MakeBox({0.1, 0.05, 0.02}), 8}, {MakeCylinder(0.01, 0.05, 48), 96}};
  for (const auto& [mesh, corners] : cases) {
    const Decomposition d = Decompose(mesh, NoCache());
    ASSERT_EQ(d.pieces.size(), 1u);
    EXPECT_EQ(d.fidelity.piece_count, 1);
    EXPECT_TRUE(d.fidelity.threshold_met);
    EXPECT_LT(std::abs(d.fidelity.volume_error), 1e-9);
    EXPECT_EQ(d.pieces[0].points_P.size(), corners);
  }
}

TEST(ConvexDecompositionTest, TubeKeepsItsBoreAndMeetsTheVolumeTarget) {
  // Tube 30 mm long, bore 20 mm, wall 5 mm, 64 segments: the bore's inscribed radius is
  // r cos(pi / 64); no piece may reach into it by more than the threshold.
  const double inner = 0.01, threshold = 0.05e-3;
  const Decomposition d = Decompose(MakeTube(inner, 0.015, 0.03, 64), NoCache(threshold));
  EXPECT_TRUE(d.fidelity.threshold_met);
  EXPECT_GT(d.pieces.size(), 1u);
  EXPECT_GE(d.fidelity.volume_error, 0.0);
  EXPECT_LT(d.fidelity.volume_error, kVolumeTarget);
  EXPECT_LE(d.fidelity.max_concavity_m, threshold + DecompositionOptions{}.concavity_resolution_m);
  const double inscribed = inner * std::cos(M_PI / 64);
  EXPECT_GE(MinRadius(d, Vector2d::Zero(), -1.0, inner), inscribed - threshold - kSampleStep);
}

TEST(ConvexDecompositionTest, PlateWithHolesKeepsEveryHoleOpen) {
  // 80 x 60 x 10 mm plate with a 10 mm and an 8 mm hole (64 and 48 segments).
  const Vector2d c1(0.02, 0.01), c2(-0.02, -0.005);
  const double r1 = 0.005, r2 = 0.004, threshold = 0.05e-3;
  const TriangleMesh plate =
      MakeExtrusion({{-0.04, -0.03}, {0.04, -0.03}, {0.04, 0.03}, {-0.04, 0.03}},
                    {MakeCirclePolygon(r1, 64, c1), MakeCirclePolygon(r2, 48, c2)}, 0.01);
  const Decomposition d = Decompose(plate, NoCache(threshold));
  EXPECT_TRUE(d.fidelity.threshold_met);
  EXPECT_GE(d.fidelity.volume_error, 0.0);
  EXPECT_LT(d.fidelity.volume_error, kVolumeTarget);
  EXPECT_GE(MinRadius(d, c1, -1.0, r1), r1 * std::cos(M_PI / 64) - threshold - kSampleStep);
  EXPECT_GE(MinRadius(d, c2, -1.0, r2), r2 * std::cos(M_PI / 48) - threshold - kSampleStep);
}

TEST(ConvexDecompositionTest, ThinSheetWithAHoleKeepsItOpen) {
  // 10 x 10 mm sheet 0.06 mm thick with a 4 mm hole (32 segments): every point of its
  // surface lies within 0.03 mm of its hull's, under the 0.05 mm threshold, so only the
  // hull-to-piece distance (2 mm over the hole) makes it split; a bound of that distance
  // from the concavity alone must not let the hull close the hole.
  const double r = 0.002, threshold = 0.05e-3;
  const TriangleMesh sheet =
      MakeExtrusion({{-0.005, -0.005}, {0.005, -0.005}, {0.005, 0.005}, {-0.005, 0.005}},
                    {MakeCirclePolygon(r, 32, Vector2d::Zero())}, 0.06e-3);
  const Decomposition d = Decompose(sheet, NoCache(threshold));
  EXPECT_GT(d.pieces.size(), 1u);
  EXPECT_LE(d.fidelity.max_excess_m, threshold);
  EXPECT_GE(MinRadius(d, Vector2d::Zero(), -1.0, r),
            r * std::cos(M_PI / 32) - threshold - kSampleStep);
}

TEST(ConvexDecompositionTest, ThickTubeUnderACoarseThresholdKeepsItsBoreOpen) {
  // A tube of radii 10 and 12 mm, 20 mm long, with a 4 mm threshold: its inner wall lies
  // within 2 mm of its hull's surface, under the threshold, while its hull's centre, 10 mm
  // from the wall, lies outside the tube. The bound of the hull-to-piece distance from the
  // concavity holds only for hulls whose inside is the piece's (checked by winding number);
  // without that check it would be about 3 mm here and accept one hull over the bore.
  const double inner = 0.010, threshold = 4e-3;
  const TriangleMesh tube = MakeTube(inner, 0.012, 0.020, 64);
  const Decomposition d = Decompose(tube, NoCache(threshold));
  EXPECT_GT(d.pieces.size(), 1u);
  EXPECT_LE(d.fidelity.max_excess_m, threshold);
  EXPECT_GE(MinRadius(d, Vector2d::Zero(), -1.0, inner),
            inner * std::cos(M_PI / 64) - threshold - kSampleStep);
}

TEST(ConvexDecompositionTest, SameInputGivesTheSameBits) {
  const TriangleMesh tube = MakeTube(0.01, 0.015, 0.03, 64);
  ExpectSamePieces(Decompose(tube, NoCache()), Decompose(tube, NoCache()));
}

TEST(ConvexDecompositionTest, SecondRunLoadsTheCacheAndACorruptFileIsIgnored) {
  DecompositionOptions options;
  options.cache_dir = testing::MakeTempDir() + "/cache";
  const TriangleMesh tube = MakeTube(0.01, 0.015, 0.03, 64);
  const Decomposition first = Decompose(tube, options);
  EXPECT_FALSE(first.loaded_from_cache);
  const Decomposition second = Decompose(tube, options);
  EXPECT_TRUE(second.loaded_from_cache);
  ExpectSamePieces(first, second);
  EXPECT_EQ(second.fidelity.volume_error, first.fidelity.volume_error);
  EXPECT_EQ(second.fidelity.max_concavity_m, first.fidelity.max_concavity_m);

  // Another threshold is another key.
  DecompositionOptions coarser = options;
  coarser.max_concavity_m = 0.2e-3;
  EXPECT_FALSE(Decompose(tube, coarser).loaded_from_cache);

  // Flip one byte of every cache file, then truncate them: each time recomputed.
  std::vector<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(options.cache_dir)) {
    files.push_back(entry.path().string());
  }
  ASSERT_EQ(files.size(), 2u);
  for (const std::string& file : files) {
    std::fstream f(file, std::ios::in | std::ios::out | std::ios::binary);
    f.seekg(100);
    char byte = 0;
    f.read(&byte, 1);
    f.seekp(100);
    byte = static_cast<char>(byte ^ 0x10);
    f.write(&byte, 1);
  }
  const Decomposition third = Decompose(tube, options);
  EXPECT_FALSE(third.loaded_from_cache);
  ExpectSamePieces(first, third);
  EXPECT_TRUE(Decompose(tube, options).loaded_from_cache);  // rewritten by the third run
  for (const std::string& file : files) std::filesystem::resize_file(file, 40);
  EXPECT_FALSE(Decompose(tube, options).loaded_from_cache);
}

TEST(ConvexDecompositionTest, BadMeshesAreClearErrors) {
  DecompositionOptions options = NoCache();
  options.mesh_name = "bracket.stl";
  TriangleMesh open = MakeBox({0.01, 0.01, 0.01});
  open.triangles.pop_back();
  EXPECT_THAT([&] { Decompose(open, options); },
              ::testing::ThrowsMessage<Error>(::testing::AllOf(
                  HasSubstr("bracket.stl"), HasSubstr("closed mesh"), HasSubstr("mm"))));
  EXPECT_THAT([&] { Decompose(TriangleMesh{}, options); },
              ::testing::ThrowsMessage<Error>(HasSubstr("no triangles")));
  TriangleMesh inward = MakeBox({0.01, 0.01, 0.01});
  for (Eigen::Vector3i& t : inward.triangles) std::swap(t[1], t[2]);
  EXPECT_THAT([&] { Decompose(inward, options); },
              ::testing::ThrowsMessage<Error>(HasSubstr("inward")));
  TriangleMesh nan = MakeBox({0.01, 0.01, 0.01});
  nan.vertices[3].y() = std::nan("");
  EXPECT_THAT([&] { Decompose(nan, options); },
              ::testing::ThrowsMessage<Error>(HasSubstr("vertex 3")));
  DecompositionOptions bad = options;
  bad.max_concavity_m = 0.0;
  EXPECT_THAT(
      [&] {
        Decompose(MakeBox({0.01, 0.01, 0.01}), bad);
      },
      ::testing::ThrowsMessage<Error>(HasSubstr("max_concavity_m")));
}

// The Factory round 8 mm peg (loose) through its hole, both at the identity (assembled)
// pose: factory_asset_info_insertion.yaml gives hole diameter 8.1 mm, peg diameter
// 7.986 mm, so 0.057 mm radial clearance; the peg is a cylinder about the z axis that
// travels down along it. The threshold is half the clearance.
TEST(ConvexDecompositionTest, FactoryRoundPegPassesThroughItsDecomposedHole) {
  ASMV_REQUIRE_SHARED_DATA();
  const std::string dir =
      testing::SharedDataDir() + "/isaacgymenvs/assets/factory/mesh/factory_insertion/";
  DecompositionOptions options = NoCache(0.5 * (0.0081 - 0.007986) / 2.0);
  options.mesh_name = "factory_round_hole_8mm_subdiv_3x.obj";
  const Decomposition d = Decompose(ImportMesh(dir + options.mesh_name).mesh, options);
  EXPECT_TRUE(d.fidelity.threshold_met);
  EXPECT_GT(d.fidelity.t_junctions_repaired, 0);  // the file has T-junctions on its top face
  EXPECT_LT(d.fidelity.volume_error, kVolumeTarget);
  const double peg_radius = 0.5 * 0.007986;
  // The peg's own mesh agrees with the yaml (its vertices lie on that radius).
  const TriangleMesh peg = ImportMesh(dir + "factory_round_peg_8mm_loose.obj").mesh;
  double peg_max = 0.0;
  for (const Vector3d& v : peg.vertices)
    peg_max = std::max(peg_max, RadialDistance(v, Vector2d::Zero()));
  EXPECT_NEAR(peg_max, peg_radius, 0.01e-3);
  // Over the whole travel (every height), no hull point lies inside the peg's cylinder
  // by more than the touch tolerance.
  EXPECT_GE(MinRadius(d, Vector2d::Zero(), -1.0, 2.0 * peg_radius),
            peg_radius - kTouchTolerance + kSampleStep);
}

// IndustReal gears on the gear base, all at the identity (assembled) pose; each gear
// moves down its shaft (z axis through the gear's centre). Bores are 10 mm, shafts 9 mm
// (0.5 mm radial clearance, measured from the meshes below); threshold half of that.
class IndustRealGearTest : public ::testing::TestWithParam<std::string> {};

TEST_P(IndustRealGearTest, GearSlidesDownItsShaft) {
  ASMV_REQUIRE_SHARED_DATA();
  const std::string dir =
      testing::SharedDataDir() + "/isaacgymenvs/assets/industreal/mesh/industreal_gears/";
  const TriangleMesh gear = ImportMesh(dir + GetParam() + ".obj").mesh;
  const TriangleMesh base = ImportMesh(dir + "industreal_gear_base.obj").mesh;
  Vector3d lo = gear.vertices.front(), hi = lo;
  for (const Vector3d& v : gear.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Vector2d axis(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()));
  double bore = std::numeric_limits<double>::infinity();
  for (const Vector3d& v : gear.vertices) bore = std::min(bore, RadialDistance(v, axis));
  double shaft = 0.0;  // the base's vertices above its plate near this axis
  for (const Vector3d& v : base.vertices) {
    const double r = RadialDistance(v, axis);
    if (v.z() > lo.z() + 1e-4 && r < bore) shaft = std::max(shaft, r);
  }
  ASSERT_GT(shaft, 0.004);
  ASSERT_GT(bore, shaft + 0.4e-3);
  DecompositionOptions options = NoCache(0.5 * (bore - shaft));
  options.mesh_name = GetParam() + ".obj";
  const Decomposition d = Decompose(gear, options);
  EXPECT_TRUE(d.fidelity.threshold_met);
  EXPECT_LT(d.fidelity.max_concavity_m, options.max_concavity_m + options.concavity_resolution_m);
  // Gear pieces keep out of the shaft's cylinder at every height of the travel.
  EXPECT_GE(MinRadius(d, axis, -1.0, 2.0 * shaft), shaft - kTouchTolerance + kSampleStep);
  RecordProperty("pieces", d.fidelity.piece_count);
}

INSTANTIATE_TEST_SUITE_P(Gears, IndustRealGearTest,
                         ::testing::Values("industreal_gear_small", "industreal_gear_medium",
                                           "industreal_gear_large"));

TEST(ConvexDecompositionTest, IndustRealGearBaseShaftsStayInsideTheBores) {
  ASMV_REQUIRE_SHARED_DATA();
  const std::string dir =
      testing::SharedDataDir() + "/isaacgymenvs/assets/industreal/mesh/industreal_gears/";
  const TriangleMesh base = ImportMesh(dir + "industreal_gear_base.obj").mesh;
  const double bore = 0.005 - 0.001e-3;  // smallest bore radius of the gear meshes (4.999 mm)
  const double plate_top = 0.005;        // industreal_asset_info_gears.yaml: base height
  DecompositionOptions options = NoCache(0.25e-3);
  options.mesh_name = "industreal_gear_base.obj";
  const Decomposition d = Decompose(base, options);
  EXPECT_TRUE(d.fidelity.threshold_met);
  EXPECT_LT(d.fidelity.volume_error, kVolumeTarget);
  // Gear centres (x) from the gear meshes' bounding boxes; above the plate, base pieces
  // within the gear's reach stay inside the bore.
  for (const double x : {0.05075, 0.02025, -0.03025}) {
    EXPECT_LE(MaxRadiusAbove(d, Vector2d(x, 0.0), plate_top + kTouchTolerance, 2.0 * bore),
              bore + kTouchTolerance - kSampleStep)
        << "shaft at x = " << x;
  }
}

// ---------------------------------------------------------------------------------------
// Every mesh shipped with the scenes, decomposed with the default options: no flat or
// sliver piece (the physics rejects flat hulls) and the 1% volume target. The figures
// are printed for the record (threshold_met is printed, not asserted: see README).

// The scale of a scene's meshes from the `units:` line of its scene.yaml.
double SceneMeshScale(const std::string& scene_dir) {
  std::ifstream in(scene_dir + "/scene.yaml");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("units:", 0) != 0) continue;
    std::string unit = line.substr(6);
    unit.erase(0, unit.find_first_not_of(' '));
    unit = unit.substr(0, unit.find_first_of(" #"));
    if (unit == "mm") return 0.001;
    if (unit == "m") return 1.0;
    ADD_FAILURE() << scene_dir << "/scene.yaml: unknown units " << unit;
    return 1.0;
  }
  ADD_FAILURE() << scene_dir << "/scene.yaml: no units line";
  return 1.0;
}

// Smallest extent of a convex hull along one of its face normals (max - min of n . v
// over its vertices). The polytope's minimum width is at most this, so a piece passing
// "width > resolution" here may in principle be thinner along an edge-edge direction;
// slivers cut by planes are thin across a face, which this sees.
double FaceWidth(const ConvexHull& hull) {
  double width = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3i& t : hull.triangles) {
    Vector3d n = (hull.vertices[t[1]] - hull.vertices[t[0]])
                     .cross(hull.vertices[t[2]] - hull.vertices[t[0]]);
    if (n.norm() == 0.0) continue;
    n.normalize();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Vector3d& v : hull.vertices)
      lo = std::min(lo, n.dot(v)), hi = std::max(hi, n.dot(v));
    width = std::min(width, hi - lo);
  }
  return width;
}

// Largest distance of a point above the plane of one of the hull's faces (0 for a
// valid hull: every face a supporting plane).
double LargestHeightAboveAFace(const ConvexHull& hull, const std::vector<Vector3d>& points) {
  double largest = 0.0;
  for (const Eigen::Vector3i& t : hull.triangles) {
    const Vector3d a = hull.vertices[t[0]];
    const Vector3d n = (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a);
    if (n.norm() == 0.0) continue;
    for (const Vector3d& p : points) largest = std::max(largest, n.normalized().dot(p - a));
  }
  return largest;
}

// An inverted hull face (a face coplanar with a later point, joined the wrong way) put
// piece points as far above it as the piece is wide (20 mm on the guideposts); faces of
// near-degenerate hull triangles still tilt by up to 0.07 mm, which this allows.
constexpr double kHullFaceSlack = 0.1e-3;

TEST(ConvexDecompositionTest, ShippedSceneMeshesHaveNoFlatPiecesAndMeetTheVolumeTarget) {
  const std::string cache = testing::MakeTempDir() + "/cache";
  for (const std::string scene : {"die-set", "pendulum"}) {
    const std::string scene_dir = testing::SourceDir() + "/scenes/" + scene;
    MeshImportOptions import;
    import.scale = SceneMeshScale(scene_dir);
    std::vector<std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(scene_dir + "/meshes")) {
      if (entry.path().extension() == ".stl") files.push_back(entry.path().string());
    }
    std::sort(files.begin(), files.end());
    ASSERT_FALSE(files.empty()) << scene_dir;
    for (const std::string& file : files) {
      DecompositionOptions options;
      options.cache_dir = cache;
      options.mesh_name = file;
      const auto start = std::chrono::steady_clock::now();
      const Decomposition d = Decompose(ImportMesh(file, import).mesh, options);
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const DecompositionFidelity& f = d.fidelity;
      std::printf(
          "%-14s %-14s pieces %4d  volume error %8.5f %%  slivers dropped %3d "
          "(%.3g mm^3)  max concavity %.4f mm  threshold %s  %.2f s\n",
          scene.c_str(), std::filesystem::path(file).filename().c_str(), f.piece_count,
          100.0 * f.volume_error, f.slivers_dropped, 1e9 * f.sliver_volume_m3,
          1e3 * f.max_concavity_m, f.threshold_met ? "met" : "NOT met", seconds);
      EXPECT_LT(std::abs(f.volume_error), kVolumeTarget) << file;
      EXPECT_EQ(f.piece_count, static_cast<int>(d.pieces.size())) << file;
      for (std::size_t i = 0; i < d.pieces.size(); ++i) {
        const ConvexHull hull = ComputeConvexHull(d.pieces[i].points_P);
        ASSERT_FALSE(hull.triangles.empty()) << file << " piece " << i << " is flat";
        EXPECT_GT(ConvexHullVolume(hull), 0.0) << file << " piece " << i;
        EXPECT_GT(FaceWidth(hull), options.concavity_resolution_m) << file << " piece " << i;
        EXPECT_LE(LargestHeightAboveAFace(hull, d.pieces[i].points_P), kHullFaceSlack)
            << file << " piece " << i;
      }
    }
  }
}

// A U-shaped bracket (an extrusion along z of a U outline, 40 x 30 mm with a 20 x 20 mm
// slot, 10 mm thick): not convex, with three different principal spreads.
TriangleMesh Bracket() {
  const Polygon2d u = {{0, 0},       {0.04, 0},    {0.04, 0.03}, {0.03, 0.03},
                       {0.03, 0.01}, {0.01, 0.01}, {0.01, 0.03}, {0, 0.03}};
  return MakeExtrusion(u, {}, 0.01);
}

std::vector<Eigen::Isometry3d> Placements() {
  std::vector<Eigen::Isometry3d> poses;
  for (const auto& [angle, axis, position] : std::vector<std::tuple<double, Vector3d, Vector3d>>{
           {0.0, Vector3d::UnitZ(), Vector3d::Zero()},
           {0.7, Vector3d(1, 2, 3), Vector3d(0.3, -0.2, 0.5)},
           {M_PI / 2, Vector3d::UnitX(), Vector3d(-1, 0, 0.01)},
           {2.5, Vector3d(-1, 0.5, 0.2), Vector3d(2, 3, -1)}}) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
    X.translation() = position;
    poses.push_back(X);
  }
  return poses;
}

// Rounding of coordinates moved by a pose and back, for parts of a few cm at a few m.
constexpr double kPlacementTolerance_m = 1e-9;

TEST(ConvexDecompositionTest, CanonicalFrameMovesWithTheMesh) {
  const TriangleMesh bracket = Bracket();
  const Eigen::Isometry3d X_PC = CanonicalFrameOf(bracket);
  for (const Eigen::Isometry3d& X_QP : Placements()) {
    const Eigen::Isometry3d X_QC = CanonicalFrameOf(TransformMesh(X_QP, bracket));
    EXPECT_TRUE((X_QC.matrix() - (X_QP * X_PC).matrix()).cwiseAbs().maxCoeff() <
                kPlacementTolerance_m)
        << X_QC.matrix() << "\nvs\n"
        << (X_QP * X_PC).matrix();
  }
  // A box (the three spreads differ): axes along its sides, the least spread first.
  const Eigen::Isometry3d X_PB = CanonicalFrameOf(MakeBox(Vector3d(0.3, 0.1, 0.2)));
  EXPECT_NEAR(X_PB.translation().norm(), 0.0, kPlacementTolerance_m);
  EXPECT_NEAR(std::abs(X_PB.linear()(1, 0)), 1.0, kPlacementTolerance_m);  // x along P's y
  EXPECT_NEAR(std::abs(X_PB.linear()(0, 2)), 1.0, kPlacementTolerance_m);  // z along P's x
}

// The bracket is mirror-symmetric, so cuts tied up to rounding may be taken on either side:
// the count and the hull volume are what must not change.
TEST(ConvexDecompositionTest, SameMeshAnywhereGivesTheSamePieceCount) {
  const TriangleMesh bracket = Bracket();
  DecompositionOptions canonical = NoCache();
  canonical.canonical_frame = true;
  const Decomposition at_origin = Decompose(bracket, canonical);
  ASSERT_GT(at_origin.pieces.size(), 1u);
  constexpr double kVolumeRounding = 1e-9;  // relative: rounding of moved coordinates
  for (const Eigen::Isometry3d& X_QP : Placements()) {
    const Decomposition placed = Decompose(TransformMesh(X_QP, bracket), canonical);
    EXPECT_EQ(placed.fidelity.piece_count, at_origin.fidelity.piece_count);
    EXPECT_NEAR(placed.fidelity.hull_volume_m3, at_origin.fidelity.hull_volume_m3,
                kVolumeRounding * at_origin.fidelity.hull_volume_m3);
  }
  // Without the canonical frame the pieces follow the part frame's axes (no check of the
  // count: it may or may not change), and the option is honoured.
  EXPECT_GE(Decompose(TransformMesh(Placements()[1], bracket), NoCache()).fidelity.piece_count, 1);
}

// The IndustReal gear base (real CAD, two shafts on a plate) placed four ways.
TEST(ConvexDecompositionTest, RealPartAnywhereGivesTheSamePieceCount) {
  ASMV_REQUIRE_SHARED_DATA();
  const TriangleMesh base =
      ImportMesh(testing::SharedDataDir() +
                 "/isaacgymenvs/assets/industreal/mesh/industreal_gears/industreal_gear_base.obj")
          .mesh;
  DecompositionOptions canonical = NoCache(0.25e-3);
  canonical.canonical_frame = true;
  std::vector<int> counts;
  for (const Eigen::Isometry3d& X : Placements()) {
    const Decomposition d = Decompose(TransformMesh(X, base), canonical);
    EXPECT_TRUE(d.fidelity.threshold_met);
    counts.push_back(d.fidelity.piece_count);
  }
  std::printf("gear base pieces at four placements: %d %d %d %d\n", counts[0], counts[1], counts[2],
              counts[3]);
  EXPECT_THAT(counts, ::testing::Each(counts[0]));
}

// Four placements: as given, turned 15 degrees about z, half a turn about x,
// and moved (turned about a skew axis and translated by a few metres).
std::vector<Eigen::Isometry3d> FourPlacements() {
  std::vector<Eigen::Isometry3d> poses(4, Eigen::Isometry3d::Identity());
  poses[1].linear() = Eigen::AngleAxisd(15.0 * M_PI / 180.0, Vector3d::UnitZ()).toRotationMatrix();
  poses[2].linear() = Eigen::AngleAxisd(M_PI, Vector3d::UnitX()).toRotationMatrix();
  poses[3] = Placements()[3];
  return poses;
}

// The same piece count and hull volume at every placement, and the threshold met.
void ExpectPlacementIndependent(const TriangleMesh& mesh, const std::string& name) {
  constexpr double kVolumeRounding = 1e-9;  // relative: rounding of moved coordinates
  DecompositionOptions options = NoCache();
  options.mesh_name = name;
  std::vector<Decomposition> results;
  for (const Eigen::Isometry3d& X_QP : FourPlacements()) {
    results.push_back(Decompose(TransformMesh(X_QP, mesh), options));
  }
  std::printf("%s pieces at four placements:", name.c_str());
  for (const Decomposition& d : results) std::printf(" %d", d.fidelity.piece_count);
  std::printf("\n");
  for (std::size_t i = 0; i < results.size(); ++i) {
    EXPECT_TRUE(results[i].fidelity.threshold_met) << name << " placement " << i;
    EXPECT_LT(std::abs(results[i].fidelity.volume_error), kVolumeTarget) << name;
    EXPECT_EQ(results[i].fidelity.piece_count, results[0].fidelity.piece_count)
        << name << " placement " << i;
    EXPECT_NEAR(results[i].fidelity.hull_volume_m3, results[0].fidelity.hull_volume_m3,
                kVolumeRounding * results[0].fidelity.hull_volume_m3)
        << name << " placement " << i;
  }
}

// The die-set punch (a 48-gon shaft under a 48-gon head): with cuts whose sides were left
// open it gave 27, 88 (15 degrees about z) or 17 pieces (canonical frame), the last two
// missing the threshold.
TEST(ConvexDecompositionTest, PunchAnywhereGivesTheSamePiecesAndMeetsTheThreshold) {
  MeshImportOptions import;
  import.scale = 1e-3;
  ExpectPlacementIndependent(
      ImportMesh(testing::SourceDir() + "/scenes/die-set/meshes/punch.stl", import).mesh,
      "punch.stl");
}

// A round part of 1,176 triangles like exported CAD round parts: a flanged bushing (bore
// 10 mm, sleeve 16 mm, flange 30 mm x 3 mm, 12 mm long), 6 profile edges of 98 segments,
// each a band of 2 x 98 triangles.
TEST(ConvexDecompositionTest, RoundPartAnywhereGivesTheSamePiecesAndMeetsTheThreshold) {
  const TriangleMesh bushing = MakeRevolvedProfile(
      {{0.005, 0}, {0.015, 0}, {0.015, 0.003}, {0.008, 0.003}, {0.008, 0.012}, {0.005, 0.012}}, 98);
  ASSERT_EQ(bushing.triangles.size(), 1176u);
  ExpectPlacementIndependent(bushing, "bushing");
}

// The ASAP beam's base (24,606 triangles of CAD faces flat to 10-100 nm). In its canonical
// frame the first cut's cap, triangulated by an ear clipper stuck on a near-degenerate loop,
// folded over itself (20 edges whose two triangles lie back to back in the plane): a side
// closed by its edges but not a solid, looking concave however it was cut, and the
// decomposition ran to the piece limit (2048 pieces, 2.9% volume error) where its part
// frame met the threshold. A folded cap leaves its side open, and the cut is not taken.
TEST(ConvexDecompositionTest, AsapBaseAnywhereGivesTheSamePiecesAndMeetsTheThreshold) {
  ASMV_REQUIRE_SHARED_DATA();
  MeshImportOptions import;
  import.scale = 0.01;  // centimetres
  ExpectPlacementIndependent(
      ImportMesh(testing::SharedDataDir() + "/asap/assets/beam_assembly/original/6.obj", import)
          .mesh,
      "asap base 6.obj");
}

TEST(ConvexDecompositionTest, OneOrTwoJobsGiveTheSameBits) {
  const TriangleMesh bracket = Bracket(), tube = MakeTube(0.01, 0.015, 0.03, 64);
  const TriangleMesh box = MakeBox(Vector3d(0.01, 0.02, 0.03));
  const std::vector<const TriangleMesh*> meshes = {&bracket, &tube, &box};
  const std::vector<Decomposition> one = DecomposeEach(meshes, {NoCache()}, 1);
  const std::vector<Decomposition> two = DecomposeEach(meshes, {NoCache()}, 2);
  ASSERT_EQ(one.size(), 3u);
  ASSERT_EQ(two.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    ExpectSamePieces(one[i], two[i]);
    ExpectSamePieces(one[i], Decompose(*meshes[i], NoCache()));
  }
  // The first failing mesh's error, whatever the thread.
  const TriangleMesh empty;
  DecompositionOptions named = NoCache();
  named.mesh_name = "empty.stl";
  EXPECT_THROW(DecomposeEach({&bracket, &empty}, {named}, 2), Error);
}

// Ten times the bracket's size: a 1% threshold scales with it, so the pieces are the same
// (scaled); an absolute one does not.
TEST(ConvexDecompositionTest, RelativeThresholdFollowsThePartsSize) {
  DecompositionOptions relative = NoCache();
  relative.max_concavity_fraction = 0.01;
  Eigen::Isometry3d scale = Eigen::Isometry3d::Identity();
  scale.linear() *= 10.0;
  const Decomposition small = Decompose(Bracket(), relative);
  const Decomposition large = Decompose(TransformMesh(scale, Bracket()), relative);
  EXPECT_EQ(small.fidelity.piece_count, large.fidelity.piece_count);
  // 1% of the largest side (40 mm, 400 mm) measured in the canonical frame, whose axes and
  // grid round the coordinates by about 1e-9 of the size; resolution a tenth of it (the
  // default ratio).
  constexpr double kCanonicalRounding = 1e-9;  // relative
  EXPECT_NEAR(small.fidelity.threshold_m, 0.4e-3, kCanonicalRounding * 0.4e-3);
  EXPECT_NEAR(large.fidelity.threshold_m, 4e-3, kCanonicalRounding * 4e-3);
  EXPECT_NEAR(small.fidelity.resolution_m, 0.04e-3, kCanonicalRounding * 0.04e-3);
  DecompositionOptions bad = NoCache();
  bad.max_concavity_fraction = 1.5;
  EXPECT_THROW(Decompose(Bracket(), bad), Error);
}

// A mesh far too large for its threshold (a plate with holes in mm read as m, and the same
// near 1e30) stops at a budget smaller than it needs (at 1000 times its size it needs
// about 35,000 steps), with pieces covering it and the threshold not met.
TEST(ConvexDecompositionTest, WorkBudgetStopsAMeshFarTooLargeForItsThreshold) {
  const Polygon2d outline = MakeCirclePolygon(0.05, 48);
  const std::vector<Polygon2d> holes = {MakeCirclePolygon(0.008, 24, Vector2d(0.02, 0)),
                                        MakeCirclePolygon(0.008, 24, Vector2d(-0.02, 0))};
  const TriangleMesh plate = MakeExtrusion(outline, holes, 0.01);
  for (const double factor : {1000.0, 1e30}) {
    Eigen::Isometry3d scale = Eigen::Isometry3d::Identity();
    scale.linear() *= factor;
    DecompositionOptions options = NoCache();
    options.max_work = 5'000;
    const Decomposition d = Decompose(TransformMesh(scale, plate), options);
    EXPECT_TRUE(d.fidelity.work_budget_exhausted) << factor;
    EXPECT_FALSE(d.fidelity.threshold_met) << factor;
    EXPECT_EQ(d.fidelity.work, options.max_work) << factor;
    EXPECT_GE(d.fidelity.piece_count, 1) << factor;
    // The hulls cover the pieces cut from the mesh: never less volume than the mesh.
    EXPECT_GE(d.fidelity.volume_error, -1e-9) << factor;
  }
  // At its own size the plate is decomposed within the default budget.
  const Decomposition normal = Decompose(plate, NoCache());
  EXPECT_FALSE(normal.fidelity.work_budget_exhausted);
  EXPECT_LT(normal.fidelity.work, 5'000'000);  // a tenth of the smallest automatic budget
}

TEST(ConvexDecompositionTest, CacheKeyHasEveryOptionThatChangesTheResult) {
  DecompositionOptions options;
  options.cache_dir = testing::MakeTempDir() + "/cache";
  const TriangleMesh bracket = Bracket();
  EXPECT_FALSE(Decompose(bracket, options).loaded_from_cache);
  EXPECT_TRUE(Decompose(bracket, options).loaded_from_cache);
  for (const std::function<void(DecompositionOptions&)>& change :
       std::vector<std::function<void(DecompositionOptions&)>>{
           [](DecompositionOptions& o) { o.max_concavity_fraction = 0.01; },
           [](DecompositionOptions& o) { o.canonical_frame = false; },
           [](DecompositionOptions& o) { o.max_work = 1000; },
           [](DecompositionOptions& o) { o.max_pieces = 3; },
           [](DecompositionOptions& o) { o.reflex_edge_candidates = 2; },
           [](DecompositionOptions& o) { o.concavity_resolution_m = 0.01e-3; }}) {
    DecompositionOptions changed = options;
    change(changed);
    EXPECT_FALSE(Decompose(bracket, changed).loaded_from_cache);
  }
  // Not part of the key: the name.
  DecompositionOptions renamed = options;
  renamed.mesh_name = "other.stl";
  EXPECT_TRUE(Decompose(bracket, renamed).loaded_from_cache);
}

}  // namespace
}  // namespace asmv::parts
