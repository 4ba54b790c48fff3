#include "sim/teach_auto.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <unordered_map>

#include "parts/round_features.h"
#include "parts/shapes.h"
#include "robots/kinematics.h"
#include "sim/bullet/collision_world.h"
#include "sim/replay.h"
#include "sim/scene_writer.h"
#include "tools/base/constants.h"
#include "tools/base/error.h"
#include "tools/base/log.h"
#include "tools/base/number_format.h"

namespace asmv::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// The workstation given to a scene without a robot: the shipped scenes' (scenegen): a
// 1200 x 900 x 50 mm table with its top at z = 0, the robot base at the origin facing +y,
// the assembly 0.5 m in front of it, the parts' start poses in a row 0.3 m in front.
const Vector3d kTableSize_m(1.2, 0.9, 0.05);
const Vector3d kTableCentre_m(0, 0.3, -0.025);
constexpr double kAssemblyY_m = 0.5;
constexpr double kStartY_m = 0.3;
constexpr double kStartFirstX_m = 0.15;  // nearest start spot beside the robot's front
constexpr double kStartGap_m = 0.03;
// Moves clear the rest of the assembly by this much, and travel this high above it.
constexpr double kClearance_m = 0.02;
constexpr double kTravelMargin_m = 0.05;
// Directions within this angle of one already tried are the same direction.
constexpr double kSameDirectionCos = 0.9998;  // 1.1 degrees
// Demonstrating hand: transfer and insertion speeds, the shortest move (as scenegen).
constexpr double kTransferSpeed_m_s = 0.25;
constexpr double kInsertSpeed_m_s = 0.05;
constexpr double kMinSegment_s = 0.5;
// Grasps: the TCP this far past the near edge of the faces along the approach (fingertips
// 15 mm past the TCP), at most this share of the faces' extent along it; the pads need this
// margin inside the opening, and a pair of faces at least this width.
constexpr double kGraspDepth_m = 0.01;
constexpr double kGraspDepthShare = 0.4;
constexpr double kOpeningMargin_m = 0.01;
constexpr double kMinGraspWidth_m = 0.002;
// Pads stand this far off their faces when their clearance is checked, and fingertips this
// far short of the part's far side. The pads (robots/ur5e/ur5e_gripper.urdf) reach from 45 mm
// behind the TCP to 15 mm past it along its z.
constexpr double kFingerLift_m = 0.002;
constexpr double kFingerTip_m = 0.015;
constexpr double kPadBehind_m = 0.045;
// Grasp points tried across the approach, as shares of the face's half extent from its middle.
constexpr double kGraspOffsets[] = {0, 0.4, -0.4, 0.7, -0.7};
// A planar face: triangle normals within 1 degree of each other, planes within 0.5 mm (a
// CAD export's flat face is one plane to far better than that). Faces smaller than a 5 x 5 mm
// square give a pad no hold. Faces of a pair are parallel within 2 degrees; a pair is square
// to an approach when its normal is within 5 degrees of perpendicular to it. A grasp point
// on a face's edge counts as on it (0.1 mm).
constexpr double kFaceCos = 0.99985;
constexpr double kFacePlane_m = 0.5e-3;
constexpr double kNormalCell = 0.05;  // cells of the normal lookup, wider than kFaceCos
constexpr double kMinFaceArea_m2 = 25e-6;
constexpr double kParallelCos = 0.99939;
constexpr double kSquareSin = 0.0872;
constexpr double kOnFace_m = 1e-4;
// Grasp candidates tried per part at most, of each kind (planar, round; each is swept and
// followed by IK).
constexpr int kMaxGraspCandidates = 200;
// Round grasps: a pad holds where the part's surface is within 30 degrees of square to the
// closing direction (a cylinder's line of contact; a gear's tooth tips and the flanks beside
// them). Closing directions tried about an axis the TCP approaches along, from the first
// (horizontal, or the robot's left), in degrees.
constexpr double kRoundHoldCos = 0.866;
constexpr double kRoundClosingAngles_deg[] = {0, 90, 45, 135};
// Approaching along its axis, the fingertips go as deep as for planar faces, then only this
// share of the way down the feature (where deeper fingers would meet what stands beside it).
constexpr double kRoundTipShares[] = {0.75, 0.5, 0.25};
// Two-move removals: the first move goes this share, 1/4 to 4/4, of its free stretch (less a
// 1 mm back-off so that it ends clear), and a stretch shorter than 5 mm is not tried.
constexpr int kFirstMoveSteps = 4;
constexpr double kBackOff_m = 1e-3;
constexpr double kMinFirstMove_m = 5e-3;
// An overlap present at the assembled pose is checked at this many poses per straight move.
constexpr int kOverlapSamples = 20;

// Axis-aligned bounds in W; empty until a point is added.
using Bounds = Eigen::AlignedBox3d;

Bounds BoundsOf(const parts::TriangleMesh& mesh_P, const Isometry3d& X_WP) {
  Bounds b;
  for (const Vector3d& v : mesh_P.vertices) b.extend(X_WP * v);
  return b;
}

Isometry3d Translation(const Vector3d& p) {
  Isometry3d X = Isometry3d::Identity();
  X.translation() = p;
  return X;
}

// The distance along unit `d` that takes `moving` clear of `others` (separated along one
// axis by kClearance_m), or 0 when they are apart already.
double ClearDistance(const Bounds& moving, const Bounds& others, const Vector3d& d) {
  if (others.isEmpty()) return kClearance_m;
  double best = 1e300;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-9) continue;
    const double need = d[k] > 0 ? others.max()[k] + kClearance_m - moving.min()[k]
                                 : moving.max()[k] - (others.min()[k] - kClearance_m);
    best = std::min(best, std::max(need, 0.0) / std::abs(d[k]));
  }
  return std::max(best, kClearance_m);
}

struct Candidate {
  Vector3d d;
  std::string source;
};

// Directions a part may leave by: its mate frames' z axes (both ways), its principal axes
// (both ways), then up.
std::vector<Candidate> Directions(const ScenePart& part) {
  std::vector<Candidate> out;
  auto add = [&](const Vector3d& d, const std::string& source) {
    for (const Candidate& c : out) {
      if (c.d.dot(d) > kSameDirectionCos) return;
    }
    out.push_back({d.normalized(), source});
  };
  const Matrix3d R_WP = part.X_WP_assembled->linear();
  add(Vector3d::UnitZ(), "up");
  for (const parts::MateFrame& f : part.frames) {
    const Vector3d z = R_WP * f.X_PF.linear().col(2);
    add(f.role == parts::FrameRole::kAlignment ? z : Vector3d(-z), "mate " + f.name);
    add(f.role == parts::FrameRole::kAlignment ? Vector3d(-z) : z, "mate " + f.name + " reversed");
  }
  const Eigen::SelfAdjointEigenSolver<Matrix3d> inertia(part.mass.I_Cm_P);
  for (int k = 0; k < 3; ++k) {
    const Vector3d a = R_WP * inertia.eigenvectors().col(k);
    add(a, "principal axis");
    add(-a, "principal axis");
  }
  return out;
}

// Joins a time-stamped move to `p_W` to `task`, orientation as the start's.
void MoveTo(KeyframeTask& task, const Vector3d& p_W, double speed_m_s) {
  const Keyframe& last = task.keyframes.back();
  const double length = (p_W - last.X_WP.translation()).norm();
  if (length < 1e-9) return;
  const double duration = std::max(kMinSegment_s, std::ceil(length / speed_m_s * 10) / 10);
  Isometry3d X = last.X_WP;
  X.translation() = p_W;
  task.keyframes.push_back({std::round((last.t_s + duration) * 10) / 10, X});
}

// Frame names: the reference on part P for Q is "mate_Q", the alignment on Q is "on_P".
void OrientMates(Scene& scene) {
  for (int later = 0; later < static_cast<int>(scene.parts.size()); ++later) {
    ScenePart& part = scene.parts[later];
    for (parts::MateFrame& f : part.frames) {
      if (f.role != parts::FrameRole::kReference || f.name.rfind("mate_", 0) != 0) continue;
      const std::string other = f.name.substr(5);
      const int earlier = scene.FindPart(other);
      if (earlier < 0 || earlier > later) continue;
      // `other` comes first: it carries.
      for (parts::MateFrame& g : scene.parts[earlier].frames) {
        if (g.name == "on_" + part.id && g.role == parts::FrameRole::kAlignment) {
          g.name = "mate_" + part.id;
          g.role = parts::FrameRole::kReference;
          f.name = "on_" + other;
          f.role = parts::FrameRole::kAlignment;
        }
      }
    }
  }
}

// A planar face of a mesh in W: triangles whose normals agree within kFaceCos and whose
// planes lie within kFacePlane_m of the first one's.
struct Face {
  Vector3d n = Vector3d::UnitZ();  // outward unit normal
  double d = 0;                    // plane n . x = d
  double area_m2 = 0;
  std::vector<int> triangles;
};

std::vector<Face> PlanarFaces(const parts::TriangleMesh& mesh_P, const Isometry3d& X_WP) {
  std::vector<Vector3d> v_W;
  v_W.reserve(mesh_P.vertices.size());
  for (const Vector3d& v : mesh_P.vertices) v_W.push_back(X_WP * v);
  std::vector<Face> faces;
  // Faces by a cell of their normal, so that a triangle is compared with nearby faces only.
  std::unordered_map<std::int64_t, std::vector<int>> cells;
  auto cell = [](const Vector3d& n, int dx, int dy, int dz) {
    const auto c = [](double x, int o) {
      return static_cast<std::int64_t>(std::floor(x / kNormalCell)) + o + 64;
    };
    return (c(n.x(), dx) * 256 + c(n.y(), dy)) * 256 + c(n.z(), dz);
  };
  for (int t = 0; t < static_cast<int>(mesh_P.triangles.size()); ++t) {
    const auto& tri = mesh_P.triangles[t];
    const Vector3d& a = v_W[tri[0]];
    const Vector3d cross = (v_W[tri[1]] - a).cross(v_W[tri[2]] - a);
    const double twice_area = cross.norm();
    if (!(twice_area > 1e-14)) continue;
    const Vector3d n = cross / twice_area;
    const double d = n.dot((a + v_W[tri[1]] + v_W[tri[2]]) / 3);
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx) {
      for (int dy = -1; dy <= 1 && found < 0; ++dy) {
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          const auto it = cells.find(cell(n, dx, dy, dz));
          if (it == cells.end()) continue;
          for (int f : it->second) {
            if (faces[f].n.dot(n) > kFaceCos && std::abs(faces[f].d - d) < kFacePlane_m) {
              found = f;
              break;
            }
          }
        }
      }
    }
    if (found < 0) {
      found = static_cast<int>(faces.size());
      faces.push_back({n, d, 0, {}});
      cells[cell(n, 0, 0, 0)].push_back(found);
    }
    faces[found].area_m2 += twice_area / 2;
    faces[found].triangles.push_back(t);
  }
  std::vector<Face> large;
  for (Face& f : faces) {
    if (f.area_m2 >= kMinFaceArea_m2) large.push_back(std::move(f));
  }
  return large;
}

// True when the point with coordinates (u, v) along unit `eu`, `ev` (both in the face's plane)
// lies on `face`, within kOnFace_m.
bool OnFace(const Face& face, const parts::TriangleMesh& mesh_P, const Isometry3d& X_WP,
            const Vector3d& eu, const Vector3d& ev, double u, double v) {
  for (int t : face.triangles) {
    Eigen::Vector2d q[3];
    for (int k = 0; k < 3; ++k) {
      const Vector3d w = X_WP * mesh_P.vertices[mesh_P.triangles[t][k]];
      q[k] = Eigen::Vector2d(w.dot(eu), w.dot(ev));
    }
    const Eigen::Vector2d p(u, v);
    bool inside = true;
    for (int k = 0; k < 3 && inside; ++k) {
      const Eigen::Vector2d e = q[(k + 1) % 3] - q[k];
      const double cross = e.x() * (p - q[k]).y() - e.y() * (p - q[k]).x();
      const double area =
          (q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x();
      if ((area > 0 ? cross : -cross) < -kOnFace_m * e.norm()) inside = false;
    }
    if (inside) return true;
  }
  return false;
}

// A pair of parallel faces, outward normals opposite, `width_m` apart.
struct FacePair {
  int a = 0, b = 0;  // faces; `a`'s normal is the closing direction
  Vector3d n;        // unit, from face b to face a
  double width_m = 0;
  double mid = 0;  // the middle plane: n . x = mid
  double smaller_area_m2 = 0;
};

// The pairs of parallel faces of `faces` whose width is within the opening, firmest first:
// by the smaller face's area, larger first, then narrower, then by face order.
std::vector<FacePair> FacePairs(const std::vector<Face>& faces, double opening_m) {
  std::vector<FacePair> pairs;
  for (int i = 0; i < static_cast<int>(faces.size()); ++i) {
    for (int j = 0; j < static_cast<int>(faces.size()); ++j) {
      if (faces[i].n.dot(faces[j].n) > -kParallelCos) continue;
      // Face i is on the +n side of face j: a point x of face j has n_i . x = -d_j.
      const double width = faces[i].d + faces[j].d;
      if (width < kMinGraspWidth_m || width > opening_m - kOpeningMargin_m) continue;
      if (i > j) continue;  // each pair once, closing along the first face's normal
      const Vector3d n = (faces[i].n - faces[j].n).normalized();
      pairs.push_back({i, j, n, width, (faces[i].d - faces[j].d) / 2,
                       std::min(faces[i].area_m2, faces[j].area_m2)});
    }
  }
  std::stable_sort(pairs.begin(), pairs.end(), [](const FacePair& x, const FacePair& y) {
    if (x.smaller_area_m2 != y.smaller_area_m2) return x.smaller_area_m2 > y.smaller_area_m2;
    return x.width_m < y.width_m;
  });
  return pairs;
}

// One grasp to try: the TCP pose at the assembled pose, the width the fingers close to.
struct GraspCandidate {
  Isometry3d X_WG;
  double width_m = 0;
  double radius_m = 0;  // across a round feature of this radius; 0: on planar faces
};

// The approaches of the TCP tried for a part at its assembled pose, in order: from above,
// then horizontally from the robot's side, from its left, from its right, from the far side.
std::vector<Vector3d> Approaches(const Isometry3d& X_WP, const Vector3d& p_WR) {
  Vector3d toward = X_WP.translation() - p_WR;
  toward.z() = 0;
  toward = toward.norm() > 1e-9 ? toward.normalized() : Vector3d::UnitY();
  const Vector3d left = Vector3d::UnitZ().cross(toward);
  return {-Vector3d::UnitZ(), toward, -left, left, -toward};
}

// The grasp candidates of `part` at its assembled pose, in the order tried: for each
// approach (from above, then horizontally from the robot's side, from its left, from its
// right, from the far side), the face pairs square to it, firmest first, and on each pair
// the TCP at the middle of the smaller face's extent across the approach, then towards its
// ends; along the approach, kGraspDepth_m (at most kGraspDepthShare of the face's extent)
// past the face's near edge, the fingertips kept short of the part's far side. A point is
// kept when the middle of the pads' overlap with the faces lies on both faces.
std::vector<GraspCandidate> GraspCandidates(const ScenePart& part, const Vector3d& p_WR,
                                            double opening_m) {
  const Isometry3d& X_WP = *part.X_WP_assembled;
  const std::vector<Face> faces = PlanarFaces(part.mesh_P, X_WP);
  const std::vector<FacePair> pairs = FacePairs(faces, opening_m);
  std::vector<GraspCandidate> out;
  for (const Vector3d& a : Approaches(X_WP, p_WR)) {
    for (const FacePair& pair : pairs) {
      if (std::abs(pair.n.dot(a)) > kSquareSin) continue;
      const Vector3d z = (a - a.dot(pair.n) * pair.n).normalized();
      const Vector3d y = pair.n;
      const Vector3d x = y.cross(z);
      const Face& small = faces[pair.smaller_area_m2 == faces[pair.a].area_m2 ? pair.a : pair.b];
      double z_lo = 1e300, z_hi = -1e300, x_lo = 1e300, x_hi = -1e300;
      for (int t : small.triangles) {
        for (int k = 0; k < 3; ++k) {
          const Vector3d w = X_WP * part.mesh_P.vertices[part.mesh_P.triangles[t][k]];
          z_lo = std::min(z_lo, w.dot(z));
          z_hi = std::max(z_hi, w.dot(z));
          x_lo = std::min(x_lo, w.dot(x));
          x_hi = std::max(x_hi, w.dot(x));
        }
      }
      // The fingertips stay short of the part's far side (the table under it at the start).
      double far = -1e300;
      for (const Vector3d& v : part.mesh_P.vertices) far = std::max(far, (X_WP * v).dot(z));
      const double zg = std::min(z_lo + std::min(kGraspDepth_m, kGraspDepthShare * (z_hi - z_lo)),
                                 far - kFingerTip_m - kFingerLift_m);
      // The middle of where the pads overlap the faces.
      const double pad_lo = std::max(z_lo, zg - kPadBehind_m),
                   pad_hi = std::min(z_hi, zg + kFingerTip_m);
      if (pad_hi <= pad_lo) continue;
      const double zc = (pad_lo + pad_hi) / 2;
      for (double offset : kGraspOffsets) {
        const double xg = (x_lo + x_hi) / 2 + offset * (x_hi - x_lo) / 2;
        if (!OnFace(faces[pair.a], part.mesh_P, X_WP, z, x, zc, xg) ||
            !OnFace(faces[pair.b], part.mesh_P, X_WP, z, x, zc, xg)) {
          continue;
        }
        GraspCandidate c;
        c.X_WG.setIdentity();
        c.X_WG.linear().col(0) = x;
        c.X_WG.linear().col(1) = y;
        c.X_WG.linear().col(2) = z;
        c.X_WG.translation() = pair.mid * y + zg * z + xg * x;
        c.width_m = pair.width_m;
        out.push_back(c);
      }
    }
  }
  return out;
}

// The axes a part's round features are looked for about, in P: its mate frames' z axes (a
// shaft's, a bore's), then its principal axes.
std::vector<Vector3d> RoundAxes(const ScenePart& part) {
  std::vector<Vector3d> axes;
  for (const parts::MateFrame& f : part.frames) axes.push_back(f.X_PF.linear().col(2));
  const Eigen::SelfAdjointEigenSolver<Matrix3d> inertia(part.mass.I_Cm_P);
  for (int k = 0; k < 3; ++k) axes.push_back(inertia.eigenvectors().col(k));
  return axes;
}

// The round features of `part` (parts::FindRoundFeatures about RoundAxes), in W at its
// assembled pose, the largest area first.
std::vector<parts::RoundFeature> RoundFeaturesW(const ScenePart& part) {
  const Isometry3d& X_WP = *part.X_WP_assembled;
  std::vector<parts::RoundFeature> features =
      parts::FindRoundFeatures(part.mesh_P, RoundAxes(part));
  for (parts::RoundFeature& f : features) {
    f.point = X_WP * f.point;  // the extent, measured from it, moves with it
    f.axis = X_WP.linear() * f.axis;
  }
  std::stable_sort(features.begin(), features.end(),
                   [](const parts::RoundFeature& x, const parts::RoundFeature& y) {
                     return x.area_m2 > y.area_m2;
                   });
  return features;
}

// The grasp candidates across the round features of `part` at its assembled pose (`mesh_W`:
// its mesh there), in the order tried: for each approach (as for planar faces), each feature,
// the largest area first. Approaching along its axis (within 5 degrees), the TCP goes on the
// axis kGraspDepth_m past the feature's near end (at most kGraspDepthShare of its length,
// the fingertips kept short of the part's far side), then with the fingertips
// kRoundTipShares of the way down it, and the fingers close along each of
// kRoundClosingAngles_deg about it; approaching across its axis, the fingers close across
// it, the pads over the axis, at the middle of the feature's length, then at 40% and 70% of
// the way to either end. The width is measured through the part along the closing line
// through the axis at the middle of the pads' overlap with the feature: where it enters and
// leaves the mesh, both surfaces square to the closing direction within kRoundHoldCos.
std::vector<GraspCandidate> RoundGraspCandidates(const ScenePart& part,
                                                 const parts::TriangleMesh& mesh_W,
                                                 const std::vector<parts::RoundFeature>& features,
                                                 const Vector3d& p_WR, double opening_m) {
  const Isometry3d& X_WP = *part.X_WP_assembled;
  const std::vector<Vector3d> approaches = Approaches(X_WP, p_WR);
  const Vector3d left = -approaches[2];
  std::vector<GraspCandidate> out;
  // The candidate with the TCP `zg` along z from the closing line's origin `o_W` (the line
  // crossing at zc), if the line through the part holds a grasp within the opening.
  auto add = [&](const Vector3d& o_W, const Vector3d& y, const Vector3d& z, double shift_z,
                 double radius_m) {
    const std::optional<parts::LineCrossing> crossing = parts::CrossMesh(mesh_W, o_W, y);
    if (!crossing) return;
    const double width = crossing->t_max - crossing->t_min;
    if (width < kMinGraspWidth_m || width > opening_m - kOpeningMargin_m) return;
    if (crossing->n_min.dot(-y) < kRoundHoldCos || crossing->n_max.dot(y) < kRoundHoldCos) return;
    GraspCandidate c;
    c.X_WG.setIdentity();
    c.X_WG.linear().col(0) = y.cross(z);
    c.X_WG.linear().col(1) = y;
    c.X_WG.linear().col(2) = z;
    c.X_WG.translation() = o_W + y * (crossing->t_min + crossing->t_max) / 2 + z * shift_z;
    c.width_m = width;
    c.radius_m = radius_m;
    out.push_back(c);
  };
  for (const Vector3d& a : approaches) {
    // The fingertips stay short of the part's far side (the table under it at the start).
    double far = -1e300;
    for (const Vector3d& v : mesh_W.vertices) far = std::max(far, v.dot(a));
    for (const parts::RoundFeature& f : features) {
      const double along = f.axis.dot(a);
      if (std::abs(along) >= std::sqrt(1 - kSquareSin * kSquareSin)) {
        const Vector3d z = along > 0 ? f.axis : Vector3d(-f.axis);
        const double end_a = (f.point + f.lo_m * f.axis).dot(z),
                     end_b = (f.point + f.hi_m * f.axis).dot(z);
        const double z_lo = std::min(end_a, end_b), z_hi = std::max(end_a, end_b);
        std::vector<double> depths = {
            std::min(z_lo + std::min(kGraspDepth_m, kGraspDepthShare * (z_hi - z_lo)),
                     far - kFingerTip_m - kFingerLift_m)};
        for (double share : kRoundTipShares) {
          const double zg = z_lo + share * (z_hi - z_lo) - kFingerTip_m;
          if (zg < depths.front()) depths.push_back(zg);
        }
        Vector3d e1 = Vector3d::UnitZ().cross(z);
        if (e1.norm() < 0.1) e1 = left - z * z.dot(left);
        e1.normalize();
        const Vector3d e2 = z.cross(e1);
        for (double zg : depths) {
          const double pad_lo = std::max(z_lo, zg - kPadBehind_m),
                       pad_hi = std::min(z_hi, zg + kFingerTip_m);
          if (pad_hi <= pad_lo) continue;
          const double zc = (pad_lo + pad_hi) / 2;
          const Vector3d o_W = f.point + z * (zc - f.point.dot(z));
          for (double angle_deg : kRoundClosingAngles_deg) {
            const double angle = angle_deg * kRadPerDeg;
            add(o_W, std::cos(angle) * e1 + std::sin(angle) * e2, z, zg - zc, f.radius_m);
          }
        }
      } else if (std::abs(along) <= kSquareSin) {
        const Vector3d z = (a - along * f.axis).normalized();
        const Vector3d y = z.cross(f.axis).normalized();
        // The pads over the axis: the TCP on it, or short of it by what keeps the fingertips
        // clear of the far side.
        const double zc = f.point.dot(z);
        const double zg = std::min(zc, far - kFingerTip_m - kFingerLift_m);
        if (zg + kFingerTip_m <= zc || zg - kPadBehind_m >= zc) continue;
        for (double offset : kGraspOffsets) {
          const double t = (f.lo_m + f.hi_m) / 2 + offset * (f.hi_m - f.lo_m) / 2;
          add(f.point + t * f.axis, y, z, zg - zc, f.radius_m);
        }
      }
    }
  }
  return out;
}

// The TCP path of `task` in the robot base R: the keyframe motion sampled at the file's rate
// with no hand noise (what `asmv trace synth` makes, less the tremor).
std::vector<robots::TimedPose> TcpPath(const KeyframeTask& task, const KeyframeFile& file,
                                       const Isometry3d& X_WR) {
  KeyframeFile one;
  one.rate_hz = file.rate_hz;
  one.noise = HandNoise{0, 0, 0};
  one.tasks = {task};
  const Trace trace = SynthesizeTrace(one);
  std::vector<robots::TimedPose> path;
  for (const auto& s : trace.tasks[0].samples) path.push_back({s.t_s, X_WR.inverse() * s.X_WG});
  return path;
}

// Counts of what the refused grasp candidates of a part met, for the message naming it.
struct GraspRefusals {
  int candidates = 0;                      // on planar faces
  int round_candidates = 0;                // across round features
  std::map<std::string, int> fingers_hit;  // by obstacle
  int unreachable = 0;
  double first_unreachable_t_s = 0;
};

std::string DescribeRefusals(const std::string& part, int faces, int pairs, int round_features,
                             double opening_m, const GraspRefusals& r) {
  std::string why =
      "part '" + part + "': no grasp passes: " + std::to_string(faces) + " planar faces, " +
      std::to_string(pairs) + " pairs of parallel faces within the gripper opening (" +
      Significant(opening_m, 4) + " m less " + Significant(kOpeningMargin_m, 2) + " m), " +
      std::to_string(r.candidates) + " grasp points on both faces of a pair; " +
      std::to_string(round_features) + " round features (outward cylinders), " +
      std::to_string(r.round_candidates) + " grasp points across them within the opening";
  for (const auto& [obstacle, count] : r.fingers_hit) {
    why += "; the fingers hit " + obstacle + " at " + std::to_string(count);
  }
  if (r.unreachable > 0) {
    why += "; the arm cannot follow the path at " + std::to_string(r.unreachable) +
           " (first out of reach at t = " + Trimmed(r.first_unreachable_t_s, 3) + " s)";
  }
  return why;
}

}  // namespace

TeachResult TeachAuto(const Scene& input, const TeachOptions& options) {
  Scene scene = input;
  const int n = static_cast<int>(scene.parts.size());
  for (const ScenePart& part : scene.parts) {
    if (!part.X_WP_assembled) {
      throw Error(scene.path + ": part '" + part.id + "' has no assembled_pose to teach from");
    }
  }
  // A workstation and a robot, when the scene has none.
  const bool robot_given = scene.robot.has_value();
  if (!robot_given) {
    SceneRobot& robot = scene.robot.emplace();
    robot.urdf_path = options.robot_urdf;
    robot.X_WR = Isometry3d(Eigen::AngleAxisd(kPi / 2, Vector3d::UnitZ()));
    robot.gripper_opening_m = 0.0;  // set below, from what its finger joints allow
    scene.workstation = Workstation{};
    scene.workstation.table_size_m = kTableSize_m;
    scene.workstation.X_WT = Translation(kTableCentre_m);
    Bounds assembly;
    for (const ScenePart& part : scene.parts) {
      assembly.extend(BoundsOf(part.mesh_P, *part.X_WP_assembled));
    }
    const Vector3d shift(-(assembly.min().x() + assembly.max().x()) / 2,
                         kAssemblyY_m - (assembly.min().y() + assembly.max().y()) / 2,
                         -assembly.min().z());
    for (ScenePart& part : scene.parts)
      part.X_WP_assembled = Translation(shift) * *part.X_WP_assembled;
  }
  const ReplayRobot arm = MakeReplayRobot(*scene.robot);
  if (arm.finger_positions.empty() || arm.finger_links.empty()) {
    throw Error(scene.robot->urdf_path +
                ": no prismatic finger joint with a finger link of collision geometry off the "
                "arm's chain; teach auto opens the fingers across each grasp and needs a "
                "gripper with one");
  }
  if (!robot_given) {
    scene.robot->gripper_opening_m = std::min(options.gripper_opening_m, 2 * arm.finger_travel_m);
  }
  const double opening = scene.robot->gripper_opening_m;

  // The collision world: every part's mesh at its assembled pose and the table, as obstacles;
  // every part's collision shapes as a moving body.
  CollisionWorld world;
  const Isometry3d X_WT = scene.workstation.X_WT;
  const parts::TriangleMesh table_mesh = scene.workstation.mesh_path.empty()
                                             ? parts::MakeBox(scene.workstation.table_size_m)
                                             : scene.workstation.mesh_T;
  std::vector<ObstacleId> obstacle(n);
  std::vector<BodyId> body(n);
  std::vector<Bounds> bounds(n);
  for (int p = 0; p < n; ++p) {
    const ScenePart& part = scene.parts[p];
    obstacle[p] = world.AddObstacle(part.id, part.mesh_P, *part.X_WP_assembled);
    body[p] = world.AddMovingBody(part.id, PartCollisionShapes(part, options.decomposition));
    bounds[p] = BoundsOf(part.mesh_P, *part.X_WP_assembled);
  }
  const ObstacleId table = world.AddObstacle(kWorkstationName, table_mesh, X_WT);
  SweepOptions sweep;
  sweep.touch_tolerance_m = scene.physics.touch_tolerance_m;

  // Disassembly: the highest part that can leave first.
  std::vector<bool> present(n, true);
  std::vector<int> removed;
  std::vector<std::vector<Isometry3d>> removal_path(n);
  TeachResult result;
  while (static_cast<int>(removed.size()) < n) {
    std::vector<int> order;
    for (int p = 0; p < n; ++p) {
      if (present[p]) order.push_back(p);
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return bounds[a].max().z() > bounds[b].max().z(); });
    std::string tried;
    bool done = false;
    for (int p : order) {
      const ScenePart& part = scene.parts[p];
      Bounds others;
      std::set<ObstacleId> ignore = {obstacle[p]};
      for (int q = 0; q < n; ++q) {
        if (q == p) continue;
        if (present[q]) {
          others.extend(bounds[q]);
        } else {
          ignore.insert(obstacle[q]);
        }
      }
      const double travel_z =
          std::max(others.isEmpty() ? bounds[p].max().z() : others.max().z(), bounds[p].max().z()) +
          kTravelMargin_m;
      const Isometry3d& X0 = *part.X_WP_assembled;
      // Exported models may overlap a little at the assembled pose: an obstacle the part
      // is in at the start is swept past when the overlap never deepens along the path.
      std::map<ObstacleId, double> start_depth;
      for (const Penetration& pen : world.Penetrations(body[p], X0, ignore, sweep)) {
        start_depth[pen.obstacle] = pen.depth_m;
      }
      // The earliest hit of the part along `path` (segment, then fraction), if any.
      auto first_hit = [&](const std::vector<Isometry3d>& path) -> std::optional<ObstacleHit> {
        SweepRequest request;
        request.body = body[p];
        request.X_WB = path;
        request.ignore = ignore;
        for (const auto& [id, depth] : start_depth) request.ignore.insert(id);
        SweepResult swept = world.Sweep(request, sweep);
        for (size_t s = 0; s + 1 < path.size() && !start_depth.empty(); ++s) {
          for (int k = 1; k <= kOverlapSamples; ++k) {
            const double f = static_cast<double>(k) / kOverlapSamples;
            Isometry3d X = path[s];
            X.translation() += f * (path[s + 1].translation() - path[s].translation());
            for (const Penetration& pen : world.Penetrations(body[p], X, ignore, sweep)) {
              const auto it = start_depth.find(pen.obstacle);
              if (it != start_depth.end() && pen.depth_m > it->second + sweep.touch_tolerance_m) {
                ObstacleHit hit;
                hit.obstacle = pen.obstacle;
                hit.obstacle_name = pen.obstacle_name;
                hit.sample = static_cast<int>(s);
                hit.fraction = f;
                swept.hits.push_back(hit);
              }
            }
          }
        }
        if (swept.hits.empty()) return std::nullopt;
        return *std::min_element(
            swept.hits.begin(), swept.hits.end(), [](const auto& x, const auto& y) {
              return std::make_pair(x.sample, x.fraction) < std::make_pair(y.sample, y.fraction);
            });
      };
      // The moves from X0 through `moves`, then up to travel above what remains.
      auto path_of = [&](const std::vector<RemovalMove>& moves, double* lift) {
        std::vector<Isometry3d> path = {X0};
        Vector3d shift = Vector3d::Zero();
        for (const RemovalMove& m : moves) {
          shift += m.direction_W * m.distance_m;
          path.push_back(Translation(shift) * X0);
        }
        const double rise = travel_z - (bounds[p].min().z() + shift.z());
        *lift = rise > 0 ? rise + kClearance_m : 0;
        if (*lift > 0) path.push_back(Translation(Vector3d(0, 0, *lift)) * path.back());
        return path;
      };
      auto shifted = [&](const Vector3d& by) {
        return Bounds(bounds[p].min() + by, bounds[p].max() + by);
      };
      const std::vector<Candidate> directions = Directions(part);
      std::string part_tried;
      std::optional<Removal> found;
      // One straight move along each direction, until the part is clear of the rest.
      for (const Candidate& c : directions) {
        const std::vector<RemovalMove> moves = {
            {c.d, ClearDistance(bounds[p], others, c.d), c.source}};
        double lift = 0;
        const std::vector<Isometry3d> path = path_of(moves, &lift);
        const std::optional<ObstacleHit> hit = first_hit(path);
        if (!hit) {
          found = Removal{part.id, moves, lift};
          removal_path[p] = path;
          break;
        }
        part_tried += (part_tried.empty() ? "" : ", ") + FormatYamlTriple(c.d, 3) + " (" +
                      c.source + ": hits " + hit->obstacle_name + ")";
      }
      // Two: part of the free stretch along one direction, then along another until clear.
      for (size_t i = 0; i < directions.size() && !found; ++i) {
        const Candidate& c1 = directions[i];
        const double reach = ClearDistance(bounds[p], others, c1.d);
        const std::optional<ObstacleHit> stop = first_hit({X0, Translation(c1.d * reach) * X0});
        const double free = (stop ? stop->fraction * reach : reach) - kBackOff_m;
        if (free < kMinFirstMove_m) continue;
        for (int k = 1; k <= kFirstMoveSteps && !found; ++k) {
          const double s = free * k / kFirstMoveSteps;
          for (const Candidate& c2 : directions) {
            if (std::abs(c2.d.dot(c1.d)) > kSameDirectionCos) continue;
            const std::vector<RemovalMove> moves = {
                {c1.d, s, c1.source},
                {c2.d, ClearDistance(shifted(c1.d * s), others, c2.d), c2.source}};
            double lift = 0;
            const std::vector<Isometry3d> path = path_of(moves, &lift);
            if (!first_hit(path)) {
              found = Removal{part.id, moves, lift};
              removal_path[p] = path;
              break;
            }
          }
        }
      }
      if (found) {
        result.removals.push_back(*found);
        present[p] = false;
        removed.push_back(p);
        done = true;
        break;
      }
      tried += "\n  " + part.id + ": " + part_tried;
    }
    if (!done) {
      throw Error(scene.path +
                  ": these parts cannot be taken apart by straight moves (each "
                  "direction tried, and what it hits; no two of them in turn are free "
                  "either):" +
                  tried);
    }
  }

  // Insertion order: the reverse of the removals.
  std::vector<int> insertion(removed.rbegin(), removed.rend());
  std::vector<ScenePart> ordered;
  std::vector<std::vector<Isometry3d>> paths;
  for (int p : insertion) {
    ordered.push_back(scene.parts[p]);
    paths.push_back(removal_path[p]);
  }
  std::map<std::string, int> index_of;  // world obstacle index of each part
  for (int p = 0; p < n; ++p) index_of[scene.parts[p].id] = p;
  scene.parts = std::move(ordered);
  OrientMates(scene);
  // A seat on the workstation for the first part and every part that mates with none before.
  for (int k = 0; k < n; ++k) {
    ScenePart& part = scene.parts[k];
    const bool mated = std::any_of(part.frames.begin(), part.frames.end(), [](const auto& f) {
      return f.role == parts::FrameRole::kAlignment;
    });
    if (k > 0 && mated) continue;
    scene.workstation.frames.push_back(
        {part.id + "_seat", parts::FrameRole::kReference, *part.X_WP_assembled});
    part.frames.push_back({"seat", parts::FrameRole::kAlignment, Isometry3d::Identity()});
  }

  // Start poses in a row in front of the robot, alternately right and left, each part in its
  // assembled orientation standing on the table, the row clear of the assembly; then the
  // keyframes and the grasps.
  Bounds assembly;
  double deepest = 0;  // the largest start footprint along y
  for (const ScenePart& part : scene.parts) {
    assembly.extend(BoundsOf(part.mesh_P, *part.X_WP_assembled));
    Isometry3d R = *part.X_WP_assembled;
    R.translation().setZero();
    const Bounds b = BoundsOf(part.mesh_P, R);
    deepest = std::max(deepest, b.max().y() - b.min().y());
  }
  const double row_y = std::min(kStartY_m, assembly.min().y() - kStartGap_m - deepest / 2);
  double next_x[2] = {kStartFirstX_m, -kStartFirstX_m};
  result.keyframes.tasks.clear();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(arm.chain->num_joints());  // as the replay starts
  for (int k = 0; k < n; ++k) {
    ScenePart& part = scene.parts[k];
    if (!input.robot) {
      Isometry3d R = *part.X_WP_assembled;
      R.translation().setZero();
      const Bounds b = BoundsOf(part.mesh_P, R);
      const int side = k % 2;
      const double width = b.max().x() - b.min().x();
      const double x = side == 0 ? next_x[0] - b.min().x() : next_x[1] - b.max().x();
      next_x[side] += side == 0 ? width + kStartGap_m : -(width + kStartGap_m);
      part.X_WP_start =
          Translation(Vector3d(x, row_y - (b.min().y() + b.max().y()) / 2, -b.min().z())) * R;
    }
    KeyframeTask& task = result.keyframes.tasks.emplace_back();
    task.part = part.id;
    const int p = index_of.at(part.id);
    task.keyframes.push_back({0.0, part.X_WP_start});
    // Up from the start to where the removal ended (above what was left of the assembly),
    // across, and back along the removal.
    const std::vector<Isometry3d>& removal = paths[k];
    const Vector3d high = removal.back().translation();
    const double travel_z = std::max(high.z(), part.X_WP_start.translation().z() + kClearance_m);
    MoveTo(task,
           Vector3d(part.X_WP_start.translation().x(), part.X_WP_start.translation().y(), travel_z),
           kInsertSpeed_m_s);
    MoveTo(task, Vector3d(high.x(), high.y(), travel_z), kTransferSpeed_m_s);
    for (auto it = removal.rbegin(); it != removal.rend(); ++it) {
      MoveTo(task, it->translation(), kInsertSpeed_m_s);
    }

    // The grasp: the first candidate whose fingers are clear of the part itself at the
    // assembled pose and of the table and the parts inserted before along the whole path,
    // and whose path the arm follows; those clear of every other part at the assembled pose
    // first.
    std::set<ObstacleId> not_there;  // the parts inserted later
    for (int later = k; later < n; ++later)
      not_there.insert(obstacle[index_of.at(scene.parts[later].id)]);
    std::set<ObstacleId> only_self;
    for (int other = 0; other < n; ++other) {
      if (other != p) only_self.insert(obstacle[other]);
    }
    only_self.insert(table);
    const Isometry3d& X_WP = *part.X_WP_assembled;
    // Planar faces first (a pad on a face holds over an area, on a cylinder along a line),
    // then across round features; at most kMaxGraspCandidates of each.
    std::vector<GraspCandidate> candidates =
        GraspCandidates(part, scene.robot->X_WR.translation(), opening);
    const parts::TriangleMesh mesh_W = parts::TransformMesh(X_WP, part.mesh_P);
    const std::vector<parts::RoundFeature> round = RoundFeaturesW(part);
    const std::vector<GraspCandidate> across =
        RoundGraspCandidates(part, mesh_W, round, scene.robot->X_WR.translation(), opening);
    GraspRefusals refusals;
    refusals.candidates = static_cast<int>(candidates.size());
    refusals.round_candidates = static_cast<int>(across.size());
    if (candidates.size() > kMaxGraspCandidates) candidates.resize(kMaxGraspCandidates);
    candidates.insert(candidates.end(), across.begin(),
                      across.begin() + std::min<size_t>(across.size(), kMaxGraspCandidates));
    std::optional<TaughtGrasp> chosen, fallback;
    Eigen::VectorXd fallback_q;
    // The fingers by opening: kFingerLift_m off each face for the clearance checks, and on
    // the faces (the grasp's width) as the replay, plan and validate move them.
    std::map<double, BodyId> fingers_of;
    const auto fingers_at = [&](double opening_m) {
      if (!fingers_of.count(opening_m)) {
        fingers_of[opening_m] =
            world.AddMovingBody(part.id + " fingers", FingerShapesInTcpFrame(arm, opening_m));
      }
      return fingers_of.at(opening_m);
    };
    // Another order may place any other part first: the candidates whose fingers, as plan and
    // validate model them, are clear of every other part at its assembled pose are tried
    // first (in their order), then the rest (in theirs).
    const std::set<ObstacleId> self_and_table = {obstacle[p], table};
    std::vector<bool> clear_of_all(candidates.size());
    for (size_t c = 0; c < candidates.size(); ++c) {
      clear_of_all[c] = world
                            .Penetrations(fingers_at(candidates[c].width_m), candidates[c].X_WG,
                                          self_and_table, sweep)
                            .empty();
    }
    std::vector<int> ranked(candidates.size());
    for (size_t c = 0; c < candidates.size(); ++c) ranked[c] = static_cast<int>(c);
    std::stable_partition(ranked.begin(), ranked.end(), [&](int c) { return clear_of_all[c]; });
    for (int r = 0; r < static_cast<int>(ranked.size()) && !chosen; ++r) {
      const int c = ranked[r];
      const GraspCandidate& candidate = candidates[c];
      const BodyId fingers = fingers_at(candidate.width_m + 2 * kFingerLift_m);
      const Isometry3d X_PG = X_WP.inverse() * candidate.X_WG;
      const std::vector<Penetration> self =
          world.Penetrations(fingers, candidate.X_WG, only_self, sweep);
      if (!self.empty()) {
        ++refusals.fingers_hit[self.front().obstacle_name];
        continue;
      }
      SweepRequest request;
      request.body = fingers;
      request.ignore = not_there;
      for (const Keyframe& key : task.keyframes) request.X_WB.push_back(key.X_WP * X_PG);
      const SweepResult swept = world.Sweep(request, sweep);
      if (!swept.hits.empty()) {
        ++refusals.fingers_hit[swept.hits.front().obstacle_name];
        continue;
      }
      task.X_PG = X_PG;
      const robots::PathResult followed =
          robots::FollowPath(*arm.chain, TcpPath(task, result.keyframes, arm.X_WR), q);
      if (!followed.all_reachable()) {
        if (refusals.unreachable++ == 0)
          refusals.first_unreachable_t_s = followed.unreachable.front().t_s;
        continue;
      }
      TaughtGrasp grasp{part.id,
                        X_PG,
                        candidate.width_m,
                        candidate.X_WG.linear().col(1),
                        candidate.X_WG.linear().col(2),
                        r,
                        candidate.radius_m,
                        {},
                        clear_of_all[c]};
      // Plan and validate sweep the fingers with their pads on the faces (on the part, which
      // they ignore), not kFingerLift_m off them: a grasp they pass too is preferred; the
      // first that only they refute (something within kFingerLift_m of a face) is kept in
      // case none does.
      request.body = fingers_at(candidate.width_m);
      const SweepResult modelled = world.Sweep(request, sweep);
      if (!modelled.hits.empty()) {
        if (!fallback) {
          grasp.modelled_fingers_meet = modelled.hits.front().obstacle_name;
          fallback = grasp;
          fallback_q = followed.samples.back().q;
        }
        continue;
      }
      q = followed.samples.back().q;
      chosen = grasp;
    }
    if (!chosen && fallback) {
      chosen = fallback;
      q = fallback_q;
    }
    if (!chosen) {
      const std::vector<Face> faces = PlanarFaces(part.mesh_P, X_WP);
      throw Error(scene.path + ": " +
                  DescribeRefusals(part.id, static_cast<int>(faces.size()),
                                   static_cast<int>(FacePairs(faces, opening).size()),
                                   static_cast<int>(round.size()), opening, refusals) +
                  (std::max(refusals.candidates, refusals.round_candidates) > kMaxGraspCandidates
                       ? " (the first " + std::to_string(kMaxGraspCandidates) + " of each tried)"
                       : std::string()));
    }
    task.X_PG = chosen->X_PG;
    task.finger_opening_m = chosen->width_m;
    result.grasps.push_back(*chosen);
  }
  result.keyframes.path = "";
  scene.keyframes_path.clear();
  result.scene = std::move(scene);
  return result;
}

std::string FormatKeyframesYaml(const KeyframeFile& keyframes,
                                const std::vector<std::string>& comments) {
  std::ostringstream out;
  for (const std::string& line : comments) out << "# " << line << "\n";
  out << "version: 1\n"
      << "rate_hz: " << Shortest(keyframes.rate_hz) << "\n"
      << "seed: " << keyframes.seed << "\n"
      << "tasks:\n";
  for (const KeyframeTask& task : keyframes.tasks) {
    out << "  - part: " << task.part << "\n"
        << "    grasp: " << FormatYamlPose(task.X_PG, 1.0, 6) << "\n";
    if (task.finger_opening_m)
      out << "    finger_opening: " << Shortest(*task.finger_opening_m) << "\n";
    out << "    keyframes:\n";
    for (const Keyframe& k : task.keyframes) {
      out << "      - {t: " << Trimmed(k.t_s, 3)
          << ", position: " << FormatYamlTriple(k.X_WP.translation(), 6)
          << ", rpy_deg: " << FormatYamlTriple(RollPitchYawOf(k.X_WP.linear()) * kDegPerRad, 6)
          << "}\n";
    }
  }
  return out.str();
}

}  // namespace asmv::sim
