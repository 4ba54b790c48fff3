// The shipped scenes (scenes/die-set, scenes/pendulum) checked on their geometry alone,
// independently of the generator and of the simulator: closed meshes in taught order, mate
// frames that coincide exactly, no overlaps, grasps within the robot's reach, and taught
// motions that sweep exactly where the design says, so that the geometry by itself gives the
// paper's Tables 1 and 2 (tests/sim/paper_tables.h).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "parts/convex_hull.h"
#include "planner/deduction.h"
#include "robots/kinematics.h"
#include "robots/robot_model.h"
#include "sim/scene.h"
#include "sim/trace_synth.h"
#include "tests/sim/paper_tables.h"
#include "tests/test_support.h"
#include "tools/base/constants.h"

namespace asmv::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

// Contacts no deeper than this are touching (the scenes' physics.touch_tolerance).
constexpr double kTouchTolerance_m = 0.5e-3;
// Surface sampling step for the overlap and sweep checks: finer than the smallest designed
// clearance to a part that must stay free (5 mm), so no overlap fits between samples.
constexpr double kSampleStep_m = 2.5e-3;
// Frames are written in mm with exact decimals: only the mm -> m rounding separates them.
constexpr double kFrameTolerance_m = 1e-12;

struct Box3 {
  Vector3d lo = Vector3d::Constant(1e300), hi = Vector3d::Constant(-1e300);
  void Add(const Vector3d& p) { lo = lo.cwiseMin(p); hi = hi.cwiseMax(p); }
  bool Contains(const Vector3d& p, double margin) const {
    return (p.array() >= lo.array() - margin).all() && (p.array() <= hi.array() + margin).all();
  }
};

// A part at a fixed pose: its mesh in the world, for inside tests.
struct Solid {
  parts::TriangleMesh mesh_P;
  Box3 box_P;
  explicit Solid(const parts::TriangleMesh& mesh) : mesh_P(mesh) {
    for (const Vector3d& v : mesh.vertices) box_P.Add(v);
  }
  // Generalized winding number of the closed mesh about p (solid angles, Van Oosterom and
  // Strackee): 1 inside, 0 outside, 1/2 on a face.
  double Winding(const Vector3d& p) const {
    double total = 0;
    for (const Eigen::Vector3i& t : mesh_P.triangles) {
      const Vector3d a = mesh_P.vertices[t[0]] - p, b = mesh_P.vertices[t[1]] - p,
                     c = mesh_P.vertices[t[2]] - p;
      const double la = a.norm(), lb = b.norm(), lc = c.norm();
      const double numerator = a.dot(b.cross(c));
      const double denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
      total += 2 * std::atan2(numerator, denominator);
    }
    return total / (4 * kPi);
  }
  bool Inside(const Vector3d& p_P) const { return box_P.Contains(p_P, 0) && Winding(p_P) > 0.75; }
  // Whether the segment a..b (part frame) meets the solid: an end inside or a face crossed.
  bool SegmentMeets(const Vector3d& a, const Vector3d& b) const {
    Box3 seg;
    seg.Add(a);
    seg.Add(b);
    if ((seg.hi.array() < box_P.lo.array()).any() || (seg.lo.array() > box_P.hi.array()).any()) return false;
    if (Inside(a) || Inside(b)) return true;
    const Vector3d d = b - a;
    for (const Eigen::Vector3i& t : mesh_P.triangles) {  // Moller-Trumbore
      const Vector3d v0 = mesh_P.vertices[t[0]], e1 = mesh_P.vertices[t[1]] - v0,
                     e2 = mesh_P.vertices[t[2]] - v0;
      const Vector3d h = d.cross(e2);
      const double det = e1.dot(h);
      if (std::abs(det) < 1e-18) continue;
      const Vector3d s = a - v0;
      const double u = s.dot(h) / det;
      if (u < 0 || u > 1) continue;
      const Vector3d q = s.cross(e1);
      const double v = d.dot(q) / det;
      if (v < 0 || u + v > 1) continue;
      const double t_hit = e2.dot(q) / det;
      if (t_hit >= 0 && t_hit <= 1) return true;
    }
    return false;
  }
};

// Points on the surface of `mesh` no farther than about `step` apart, with their outward
// normals: the centroids of the triangles left after halving every triangle's longest edge
// until no edge is longer than `step` (thin slivers of caps stay cheap).
void Subdivide(const Vector3d& a, const Vector3d& b, const Vector3d& c, const Vector3d& normal,
               double step, std::vector<std::pair<Vector3d, Vector3d>>& out) {
  const double ab = (b - a).norm(), bc = (c - b).norm(), ca = (a - c).norm();
  const double longest = std::max({ab, bc, ca});
  if (longest <= step) {
    out.push_back({(a + b + c) / 3, normal});
  } else if (longest == ab) {
    Subdivide(a, (a + b) / 2, c, normal, step, out);
    Subdivide((a + b) / 2, b, c, normal, step, out);
  } else if (longest == bc) {
    Subdivide(a, b, (b + c) / 2, normal, step, out);
    Subdivide(a, (b + c) / 2, c, normal, step, out);
  } else {
    Subdivide(a, b, (c + a) / 2, normal, step, out);
    Subdivide((c + a) / 2, b, c, normal, step, out);
  }
}
std::vector<std::pair<Vector3d, Vector3d>> SurfaceSamples(const parts::TriangleMesh& mesh, double step) {
  std::vector<std::pair<Vector3d, Vector3d>> samples;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Vector3d a = mesh.vertices[t[0]], b = mesh.vertices[t[1]], c = mesh.vertices[t[2]];
    const Vector3d cross = (b - a).cross(c - a);
    if (cross.norm() == 0) continue;
    Subdivide(a, b, c, cross.normalized(), step, samples);
  }
  return samples;
}

// Straight-line motion of a part with a fixed orientation (the shipped scenes' keyframes).
struct Path {
  Eigen::Matrix3d R_WP;
  std::vector<Vector3d> p_WP;  // keyframe positions
};

// Whether a point q (world) of another part lies deeper than the touch tolerance in the
// volume swept by `solid` along `path`: q, and q moved by the tolerance along and against the
// other part's surface normal and two tangents, all in the swept volume.
bool DeepInSweep(const Solid& solid, const Path& path, const Vector3d& q_W, const Vector3d& n_W) {
  Vector3d t1 = n_W.unitOrthogonal(), t2 = n_W.cross(t1);
  const std::array<Vector3d, 7> offsets = {Vector3d::Zero(), n_W, -n_W, t1, -t1, t2, -t2};
  for (const Vector3d& offset : offsets) {
    const Vector3d q = q_W + kTouchTolerance_m * offset;
    bool in = false;
    for (size_t k = 0; k + 1 < path.p_WP.size() && !in; ++k) {
      // In P's frame the point runs from a to b while the part moves from k to k + 1.
      const Vector3d a = path.R_WP.transpose() * (q - path.p_WP[k]);
      const Vector3d b = path.R_WP.transpose() * (q - path.p_WP[k + 1]);
      in = solid.SegmentMeets(a, b);
    }
    if (path.p_WP.size() == 1) in = solid.Inside(path.R_WP.transpose() * (q - path.p_WP[0]));
    if (!in) return false;
  }
  return true;
}

struct ShippedScene {
  Scene scene;
  KeyframeFile keyframes;
  std::vector<Solid> solids;
  std::vector<std::vector<std::pair<Vector3d, Vector3d>>> samples_P;

  explicit ShippedScene(const std::string& name)
      : scene(LoadScene(testing::SourceDir() + "/scenes/" + name + "/scene.yaml")),
        keyframes(LoadKeyframes(scene.keyframes_path)) {
    for (const ScenePart& part : scene.parts) {
      solids.emplace_back(part.mesh_P);
      samples_P.push_back(SurfaceSamples(part.mesh_P, kSampleStep_m));
    }
  }
  int n() const { return static_cast<int>(scene.parts.size()); }
  Path Taught(int i) const {
    const KeyframeTask& task = keyframes.tasks[i];
    Path path{task.keyframes.front().X_WP.linear(), {}};
    for (const Keyframe& k : task.keyframes) path.p_WP.push_back(k.X_WP.translation());
    return path;
  }
  Path Parked(int i) const { return Path{scene.parts[i].X_WP_assembled->linear(), {scene.parts[i].X_WP_assembled->translation()}}; }
  // Whether moving part i along `path` meets part j at its assembled pose deeper than the
  // touch tolerance (part j's surface samples in i's swept volume).
  bool Meets(int i, const Path& path, int j) const { return Meets(i, path, j, *scene.parts[j].X_WP_assembled); }
  bool Meets(int i, const Path& path, int j, const Isometry3d& X_WQ) const {
    Box3 sweep;  // i's bounding box swept along the path, world frame
    for (const Vector3d& p : path.p_WP) {
      for (int corner = 0; corner < 8; ++corner) {
        const Box3& b = solids[i].box_P;
        const Vector3d c((corner & 1) ? b.hi.x() : b.lo.x(), (corner & 2) ? b.hi.y() : b.lo.y(),
                         (corner & 4) ? b.hi.z() : b.lo.z());
        sweep.Add(path.R_WP * c + p);
      }
    }
    for (const auto& [p_Q, n_Q] : samples_P[j]) {
      const Vector3d q = X_WQ * p_Q;
      if (!sweep.Contains(q, kTouchTolerance_m)) continue;
      if (DeepInSweep(solids[i], path, q, X_WQ.linear() * n_Q)) return true;
    }
    return false;
  }
};

// The reference frames (workstation = index -1) that an alignment frame of part j lines up
// with at the assembled poses, within `distance`.
struct FrameMatch {
  int reference_part;  // -1 for the workstation
  std::string reference, alignment;
  double distance_m;
};
std::vector<FrameMatch> MatchesOf(const Scene& scene, int j, double distance) {
  std::vector<FrameMatch> matches;
  const ScenePart& part = scene.parts[j];
  for (const parts::MateFrame& a : part.frames) {
    if (a.role != parts::FrameRole::kAlignment) continue;
    const Isometry3d X_WA = *part.X_WP_assembled * a.X_PF;
    auto consider = [&](int i, const parts::MateFrame& r, const Isometry3d& X_WF) {
      if (r.role != parts::FrameRole::kReference) return;
      const double d = (X_WF.translation() - X_WA.translation()).norm();
      if (d <= distance) matches.push_back({i, r.name, a.name, d});
      if (d <= distance) {
        // Coincident frames must agree in orientation too.
        EXPECT_TRUE(X_WF.linear().isApprox(X_WA.linear(), 1e-12)) << part.id << "." << a.name;
      }
    };
    for (const parts::MateFrame& r : scene.workstation.frames) consider(-1, r, r.X_PF);
    for (int i = 0; i < static_cast<int>(scene.parts.size()); ++i) {
      if (i == j) continue;
      for (const parts::MateFrame& r : scene.parts[i].frames) consider(i, r, *scene.parts[i].X_WP_assembled * r.X_PF);
    }
  }
  return matches;
}

// What each shipped scene must give (the paper's Table 1 and Table 2), and how its geometry
// gives it: which direct constraints are mates, which are part sweeps, and which pairs must
// stay free of any sweep. Indices are the paper's: 0 the workstation, 1..n the parts.
struct Expected {
  std::string name;
  std::vector<std::string> ids;
  std::set<std::pair<int, int>> mates;
  std::set<std::pair<int, int>> sweeps;  // taught motion of i passes through j (deep)
  std::set<std::pair<int, int>> free;    // taught motion of i stays clear of j
  std::set<std::pair<int, int>> blocked_mates;  // mates whose taught motion also sweeps
  std::set<std::string> explicit_shapes;        // parts giving their collision shapes (README.md)
  testing::PaperTable paper;             // the matrix, checks and sequences to reproduce
};

Expected DieSet() {
  Expected e;
  e.paper = testing::PaperTable1();
  e.name = e.paper.scene;
  e.ids = {"die_holder", "guidepost_a", "guidepost_b", "punch_holder", "punch", "metal_strip"};
  e.mates = {{0, 1}, {1, 2}, {1, 3}, {2, 4}, {4, 5}, {1, 6}};
  e.sweeps = {{3, 4}};
  // The 0 cells of Table 1, and the -1 cells whose geometry is kept free too.
  e.free = {{2, 3}, {2, 6}, {3, 6}, {4, 6}, {5, 6}, {1, 4}, {1, 5}, {2, 5}, {3, 5}};
  e.explicit_shapes = {"guidepost_a", "guidepost_b", "punch"};  // prisms of their steps
  return e;
}

Expected Pendulum() {
  Expected e;
  e.paper = testing::PaperTable2();
  e.name = e.paper.scene;
  e.ids = {"base_plate", "pillar_left", "pillar_right", "post_left", "post_right",
           "pivot_post", "crossbar", "pendulum", "cover"};
  e.mates = {{0, 1}, {1, 2}, {1, 3}, {1, 4}, {1, 5}, {1, 6}, {2, 7}, {6, 8}, {4, 9}, {5, 9}, {7, 9}};
  // The two sweeps of Table 2, and three implied (-1) cells that are direct as well: the
  // cover lies over the back pillars and the pivot post (README.md).
  e.sweeps = {{3, 7}, {8, 9}, {2, 9}, {3, 9}, {6, 9}};
  e.free = {{2, 3}, {2, 4}, {2, 5}, {2, 6}, {2, 8}, {3, 4}, {3, 5}, {3, 6}, {3, 8},
            {4, 5}, {4, 6}, {4, 7}, {4, 8}, {5, 6}, {5, 7}, {5, 8}, {6, 7}, {7, 8},
            {1, 7}, {1, 8}, {1, 9}};
  // The cover's three mates are sweeps as well (its top plate lies over the posts and the
  // bar), so the matrix holds even if a replay records one mate per release.
  e.blocked_mates = {{4, 9}, {5, 9}, {7, 9}};
  // Prisms of their steps; the pivot post's foot, column and pin.
  e.explicit_shapes = {"pillar_left", "pillar_right", "post_left", "post_right", "pivot_post"};
  return e;
}

void PrintTo(const Expected& e, std::ostream* os) { *os << e.name; }

class ShippedSceneGeometryTest : public ::testing::TestWithParam<Expected> {
 protected:
  static const ShippedScene& Scene(const std::string& name) {
    static std::map<std::string, std::unique_ptr<ShippedScene>> cache;
    auto& slot = cache[name];
    if (!slot) slot = std::make_unique<ShippedScene>(name);
    return *slot;
  }
};

TEST_P(ShippedSceneGeometryTest, PartsInTaughtOrderWithClosedMeshesAndKeyframes) {
  const Expected& e = GetParam();
  const ShippedScene& s = Scene(e.name);
  ASSERT_EQ(s.n(), static_cast<int>(e.ids.size()));
  ASSERT_EQ(s.keyframes.tasks.size(), e.ids.size());
  for (int i = 0; i < s.n(); ++i) {
    const ScenePart& part = s.scene.parts[i];
    SCOPED_TRACE(part.id);
    EXPECT_EQ(part.id, e.ids[i]);
    EXPECT_TRUE(part.mesh_report.closed && part.mesh_report.consistently_oriented);
    EXPECT_GT(part.mass.mass_kg, 0);
    ASSERT_TRUE(part.X_WP_assembled.has_value());
    const KeyframeTask& task = s.keyframes.tasks[i];
    EXPECT_EQ(task.part, part.id);
    // Keyframes are written with micrometre decimals.
    constexpr double kKeyframeRounding_m = 1e-9;
    EXPECT_TRUE(task.keyframes.front().X_WP.isApprox(part.X_WP_start, kKeyframeRounding_m));
    EXPECT_LT((task.keyframes.back().X_WP.translation() - part.X_WP_assembled->translation()).norm(),
              kKeyframeRounding_m);
    for (const Keyframe& k : task.keyframes) {
      EXPECT_TRUE(k.X_WP.linear().isApprox(part.X_WP_assembled->linear(), 1e-12));
    }
  }
}

TEST_P(ShippedSceneGeometryTest, EveryMateFrameCoincidesExactlyAndNoOtherLinesUp) {
  const Expected& e = GetParam();
  const ShippedScene& s = Scene(e.name);
  std::set<std::pair<int, int>> mates;
  for (int j = 0; j < s.n(); ++j) {
    // Everything within the alignment distance must be an exact match: no second reference
    // frame near enough to be taken instead.
    for (const FrameMatch& m : MatchesOf(s.scene, j, s.scene.physics.alignment_distance_m)) {
      SCOPED_TRACE(s.scene.parts[j].id + "." + m.alignment + " -> " + m.reference);
      EXPECT_LE(m.distance_m, kFrameTolerance_m);
      EXPECT_LT(m.reference_part, j) << "a mate onto a part placed later";
      mates.insert({m.reference_part + 1, j + 1});
    }
  }
  EXPECT_EQ(mates, e.mates);
}

// Whether p (part frame) lies in the primitive, within `slack`.
bool InShape(const parts::CollisionShape& shape, const Vector3d& p_P, double slack) {
  if (const auto* box = std::get_if<parts::BoxShape>(&shape)) {
    const Vector3d p = box->X_PS.inverse() * p_P;
    return (p.cwiseAbs().array() <= box->half_extents_m.array() + slack).all();
  }
  if (const auto* cylinder = std::get_if<parts::CylinderShape>(&shape)) {
    const Vector3d p = cylinder->X_PS.inverse() * p_P;
    return p.head<2>().norm() <= cylinder->radius_m + slack && std::abs(p.z()) <= cylinder->length_m / 2 + slack;
  }
  if (const auto* sphere = std::get_if<parts::SphereShape>(&shape)) {
    return (sphere->X_PS.inverse() * p_P).norm() <= sphere->radius_m + slack;
  }
  return false;
}

double ShapeVolume(const parts::CollisionShape& shape) {
  if (const auto* box = std::get_if<parts::BoxShape>(&shape)) return 8 * box->half_extents_m.prod();
  if (const auto* c = std::get_if<parts::CylinderShape>(&shape)) return kPi * c->radius_m * c->radius_m * c->length_m;
  if (const auto* sphere = std::get_if<parts::SphereShape>(&shape)) return 4 * kPi * std::pow(sphere->radius_m, 3) / 3;
  return 0;
}

// Whether p lies in `hull` (outward triangles), within `slack`.
bool InHull(const parts::ConvexHull& hull, const Vector3d& p, double slack) {
  for (const Eigen::Vector3i& t : hull.triangles) {
    const Vector3d& a = hull.vertices[t[0]];
    const Vector3d n = (hull.vertices[t[1]] - a).cross(hull.vertices[t[2]] - a).normalized();
    if ((p - a).dot(n) > slack) return false;
  }
  return true;
}

TEST_P(ShippedSceneGeometryTest, ExplicitCollisionShapesMatchTheirMesh) {
  const Expected& e = GetParam();
  const ShippedScene& s = Scene(e.name);
  std::set<std::string> checked;
  for (const ScenePart& part : s.scene.parts) {
    if (part.collision_source == CollisionSource::kDecompose) continue;
    checked.insert(part.id);
    // Every mesh vertex on or in the shapes (float32 STL rounding), and the shapes' volume
    // (disjoint, touching) that of the mesh: convex pieces are the mesh's own polygons
    // (written to 0.1 um); primitives within 0.5%, since a 48-gon has 0.29% less area than
    // its circle and a 32-gon 0.64%.
    constexpr double kStlRounding_m = 1e-6;
    constexpr double kPieceVolumeTolerance = 1e-4;
    constexpr double kPrimitiveVolumeTolerance = 0.005;
    std::vector<parts::ConvexHull> hulls;
    double volume = 0;
    for (const parts::CollisionShape& shape : part.collision_shapes) {
      if (const auto* piece = std::get_if<parts::ConvexPiece>(&shape)) {
        hulls.push_back(parts::ComputeConvexHull(piece->points_P));
        volume += parts::ConvexHullVolume(hulls.back());
      } else {
        volume += ShapeVolume(shape);
      }
    }
    for (const Vector3d& v : part.mesh_P.vertices) {
      bool inside = false;
      for (const parts::CollisionShape& shape : part.collision_shapes) inside |= InShape(shape, v, kStlRounding_m);
      for (const parts::ConvexHull& hull : hulls) inside |= InHull(hull, v, kStlRounding_m);
      EXPECT_TRUE(inside) << part.id << " vertex " << v.transpose();
    }
    const bool pieces = part.collision_source == CollisionSource::kPieces;
    EXPECT_NEAR(volume / part.mass.volume_m3, 1.0,
                pieces ? kPieceVolumeTolerance : kPrimitiveVolumeTolerance)
        << part.id;
  }
  EXPECT_EQ(checked, e.explicit_shapes);
}

TEST_P(ShippedSceneGeometryTest, AssembledPosesDoNotOverlap) {
  const ShippedScene& s = Scene(GetParam().name);
  for (int i = 0; i < s.n(); ++i) {
    for (int j = 0; j < s.n(); ++j) {
      if (i == j) continue;
      EXPECT_FALSE(s.Meets(i, s.Parked(i), j)) << s.scene.parts[i].id << " overlaps " << s.scene.parts[j].id;
    }
  }
}

TEST_P(ShippedSceneGeometryTest, StartPosesDoNotOverlapAndGraspsAreWithinReach) {
  const ShippedScene& s = Scene(GetParam().name);
  for (int i = 0; i < s.n(); ++i) {
    const Path parked{s.scene.parts[i].X_WP_start.linear(), {s.scene.parts[i].X_WP_start.translation()}};
    for (int j = 0; j < s.n(); ++j) {
      if (i == j) continue;
      EXPECT_FALSE(s.Meets(i, parked, j, s.scene.parts[j].X_WP_start))
          << s.scene.parts[i].id << " overlaps " << s.scene.parts[j].id << " at the start";
    }
  }
  // Top-down grasps of the UR5e are comfortable between 0.3 and 0.65 m from the base axis
  // and below 0.4 m above the table.
  ASSERT_TRUE(s.scene.robot.has_value());
  const Isometry3d X_RW = s.scene.robot->X_WR.inverse();
  for (const KeyframeTask& task : s.keyframes.tasks) {
    for (const Keyframe& k : task.keyframes) {
      const Vector3d p_RG = X_RW * (k.X_WP * task.X_PG).translation();
      EXPECT_GE(p_RG.head<2>().norm(), 0.3) << task.part << " at t = " << k.t_s;
      EXPECT_LE(p_RG.head<2>().norm(), 0.65) << task.part << " at t = " << k.t_s;
      EXPECT_LE(p_RG.z(), 0.4) << task.part << " at t = " << k.t_s;
      // Top-down: the TCP's approach axis points down.
      EXPECT_LT(((k.X_WP * task.X_PG).linear() * Vector3d::UnitZ()).z(), -0.999) << task.part;
    }
  }
}

TEST_P(ShippedSceneGeometryTest, RobotReachesEveryTaughtPoseWithoutJumps) {
  const ShippedScene& s = Scene(GetParam().name);
  ASSERT_TRUE(s.scene.robot.has_value());
  const robots::RobotModel model = robots::RobotModel::LoadFile(s.scene.robot->urdf_path);
  const robots::KinematicChain chain(model, "base_link", s.scene.robot->tcp_link);
  const Isometry3d X_RW = s.scene.robot->X_WR.inverse();
  Eigen::VectorXd q = model.DefaultPositions().head(chain.num_joints());
  q << 0, -1.57, 1.57, -1.57, -1.57, 0;  // elbow up, tool down
  for (const KeyframeTask& task : s.keyframes.tasks) {
    // The straight segments between keyframes, 10 mm apart (the synthesized trace moves along
    // the same segments).
    std::vector<robots::TimedPose> path;
    for (size_t k = 0; k + 1 < task.keyframes.size(); ++k) {
      const Keyframe& a = task.keyframes[k];
      const Keyframe& b = task.keyframes[k + 1];
      const double length = (b.X_WP.translation() - a.X_WP.translation()).norm();
      const int steps = std::max(1, static_cast<int>(std::ceil(length / 0.01)));
      for (int m = 0; m < steps; ++m) {
        Isometry3d X_WP = a.X_WP;
        X_WP.translation() += (b.X_WP.translation() - a.X_WP.translation()) * (double(m) / steps);
        path.push_back({a.t_s + (b.t_s - a.t_s) * m / steps, X_RW * X_WP * task.X_PG});
      }
    }
    path.push_back({task.keyframes.back().t_s, X_RW * task.keyframes.back().X_WP * task.X_PG});
    const robots::PathResult result = robots::FollowPath(chain, path, q);
    ASSERT_EQ(result.samples.size(), path.size());
    EXPECT_GT(path.size(), 20u);
    EXPECT_TRUE(result.all_reachable()) << task.part << ": " << result.unreachable.size() << " unreachable";
    EXPECT_TRUE(result.jumps.empty()) << task.part << ": a joint jump at t = " << result.jumps.front().t_s;
    q = result.samples.back().q;
  }
  // The check can fail: the same grasp 1.2 m from the base is out of the UR5e's reach.
  Isometry3d far = X_RW * s.keyframes.tasks[0].keyframes[0].X_WP * s.keyframes.tasks[0].X_PG;
  far.translation() = Vector3d(1.2, 0, 0.1);
  EXPECT_FALSE(robots::FollowPath(chain, {{0.0, far}}, q).all_reachable());
}

TEST_P(ShippedSceneGeometryTest, TaughtMotionsSweepExactlyWhereDesigned) {
  const Expected& e = GetParam();
  const ShippedScene& s = Scene(e.name);
  for (const auto& [i, j] : e.sweeps) {
    EXPECT_TRUE(s.Meets(i - 1, s.Taught(i - 1), j - 1)) << "P" << i << " must sweep through P" << j;
  }
  for (const auto& [i, j] : e.blocked_mates) {
    EXPECT_TRUE(s.Meets(i - 1, s.Taught(i - 1), j - 1)) << "P" << i << " must sweep through P" << j;
  }
  for (const auto& [i, j] : e.free) {
    EXPECT_FALSE(s.Meets(i - 1, s.Taught(i - 1), j - 1)) << "P" << i << " must stay clear of P" << j;
  }
}

TEST(ShippedSceneOverlapCheck, FindsAPlantedOverlap) {
  // The check above must be able to fail: a guidepost moved 2 mm sideways cuts 1.75 mm into
  // the wall of its guide hole (0.25 mm radial clearance).
  const ShippedScene s("die-set");
  Isometry3d X = *s.scene.parts[1].X_WP_assembled;
  X.translation().x() += 2e-3;
  EXPECT_TRUE(s.Meets(1, Path{X.linear(), {X.translation()}}, 0));
  X.translation().x() -= 1.8e-3;  // 0.2 mm: inside the clearance, no contact
  EXPECT_FALSE(s.Meets(1, Path{X.linear(), {X.translation()}}, 0));
}

// An oracle made from the geometry alone: a mate when an alignment frame of Pj coincides with
// a reference frame of Pi, else a part sweep when Pi's taught motion passes through Pj.
class GeometryOracle : public planner::GeometricOracle {
 public:
  explicit GeometryOracle(const ShippedScene& s) : s_(s) {
    for (int j = 0; j < s.n(); ++j) {
      for (const FrameMatch& m : MatchesOf(s.scene, j, kFrameTolerance_m)) mates_.insert({m.reference_part + 1, j + 1});
    }
  }
  planner::DirectAnswer Check(planner::PartIndex part_i, planner::PartIndex part_j) override {
    const int i = part_i.value(), j = part_j.value();
    planner::DirectAnswer answer;
    if (mates_.count({i, j})) {
      answer.holds = true;
      answer.reason = planner::Reason::kMate;
    } else if (i > 0 && s_.Meets(i - 1, s_.Taught(i - 1), j - 1)) {
      answer.holds = true;
      answer.reason = planner::Reason::kPartSweep;
    }
    return answer;
  }

 private:
  const ShippedScene& s_;
  std::set<std::pair<int, int>> mates_;
};

// Linear extensions by brute force over all permutations (9! = 362880 for the pendulum).
long CountSequences(int n, const std::vector<std::vector<int>>& table) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 1);
  long count = 0;
  do {
    std::vector<int> position(n + 1);
    for (int k = 0; k < n; ++k) position[order[k]] = k;
    bool feasible = true;
    for (int i = 1; i < n && feasible; ++i) {
      for (int j = i + 1; j <= n; ++j) {
        if (table[i][j - 1] == 1 && position[i] > position[j]) feasible = false;
      }
    }
    count += feasible;
  } while (std::next_permutation(order.begin(), order.end()));
  return count;
}

TEST_P(ShippedSceneGeometryTest, GeometryGivesThePapersMatrixChecksAndSequences) {
  const Expected& e = GetParam();
  const ShippedScene& s = Scene(e.name);
  GeometryOracle oracle(s);
  const planner::DeductionResult result = planner::Deduce(s.n(), oracle);
  EXPECT_EQ(result.cells, e.paper.cells);
  EXPECT_EQ(result.geometric_checks, e.paper.geometric_checks);
  EXPECT_EQ(CountSequences(s.n(), result.cells), e.paper.sequences);
  if (e.name == "die-set") {
    // The paper: P3 cannot be inserted once P4 is in place.
    ASSERT_TRUE(result.answers.count({planner::PartIndex(3), planner::PartIndex(4)}));
    EXPECT_EQ(result.answers.at({planner::PartIndex(3), planner::PartIndex(4)}).reason, planner::Reason::kPartSweep);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, ShippedSceneGeometryTest, ::testing::Values(DieSet(), Pendulum()),
                         [](const auto& info) {
                           std::string name = info.param.name;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

}  // namespace
}  // namespace asmv::sim
