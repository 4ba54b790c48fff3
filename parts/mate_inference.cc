#include "parts/mate_inference.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <memory>

#include "parts/mass_properties.h"
#include "parts/surface_distance.h"

namespace asmv::parts {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Triangles are halved at most this many times (4^10 pieces): only the large triangles of
// flat faces come near it, and only their pieces near the other part are divided.
constexpr int kMaxDepth = 10;
// Coaxial: at least this share of the contact area lies around the axis (a gear's bore is a
// small share beside the face it rests on), the normals there spread (the smaller
// eigenvalue of their in-plane scatter is at least kMinSpread of their area: the two
// parallel faces of a slot give 0, a notch's four faces or a bore 0.5), and nearly all the
// contact is around the axis or across it (shoulders, the floor of a blind hole).
constexpr double kMinSideShare = 0.05;
constexpr double kMinSpread = 0.1;
constexpr double kMinConsistentShare = 0.9;
// A sample whose distance to the other surface exceeds its distance to the nearest face's
// plane by more than this share of the gap lies beside the face, not over it.
constexpr double kBesideEdge = 1e-3;
// A normal within 45 degrees of z makes a contact "horizontal": the part below carries.
constexpr double kHorizontalCos = 0.7071067811865476;

struct Box {
  Vector3d lo = Vector3d::Constant(1e300), hi = Vector3d::Constant(-1e300);
  void Add(const Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool Overlaps(const Box& o, double margin) const {
    return ((lo.array() - margin) <= o.hi.array()).all() &&
           ((o.lo.array() - margin) <= hi.array()).all();
  }
  double Largest() const { return (hi - lo).maxCoeff(); }
};

struct Sample {
  Vector3d p;  // on the surface, A
  Vector3d n;  // outward normal of the first part of the pair, A
  double w;    // area, m^2
  double gap;  // distance to the other surface, m
};

Vector3d Normal(const TriangleMesh& mesh, int t, double* area) {
  const Eigen::Vector3i& f = mesh.triangles[t];
  const Vector3d c = (mesh.vertices[f[1]] - mesh.vertices[f[0]])
                         .cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
  const double norm = c.norm();
  if (area) *area = norm / 2;
  return norm > 0 ? Vector3d(c / norm) : Vector3d::Zero();
}

// Samples of `mesh`'s surface near `other` (within `gap`, normals opposite within the
// angle), each piece's centroid standing for its area. `sign` turns the normals into
// the pair's first part's outward normals (+1 for the first part, -1 for the second).
void ContactSamples(const TriangleMesh& mesh, const internal::TriangleTree& other,
                    const Box& other_box, double spacing, const MateInferenceOptions& options,
                    double sign, std::vector<Sample>& out) {
  const double cos_limit = std::cos(options.normal_angle_rad);
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const Eigen::Vector3i& f = mesh.triangles[t];
    const Vector3d& a = mesh.vertices[f[0]];
    const Vector3d& b = mesh.vertices[f[1]];
    const Vector3d& c = mesh.vertices[f[2]];
    Box box;
    box.Add(a);
    box.Add(b);
    box.Add(c);
    if (!box.Overlaps(other_box, options.contact_gap_m)) continue;
    double area = 0;
    const Vector3d n = Normal(mesh, t, &area);
    if (area <= 0) continue;
    // Halve the triangle (four by its edge midpoints) down to the spacing, leaving out the
    // pieces farther from the other surface than the gap: a piece's points are within its
    // circumscribing radius R of its centroid g, so none is nearer than d(g) - R.
    const double cos_limit_n = cos_limit;
    auto visit = [&](auto& self, const Vector3d& p0, const Vector3d& p1, const Vector3d& p2,
                     double piece_area, int depth) -> void {
      Box piece;
      piece.Add(p0);
      piece.Add(p1);
      piece.Add(p2);
      if (!piece.Overlaps(other_box, options.contact_gap_m)) return;
      const Vector3d g = (p0 + p1 + p2) / 3;
      const double longest = std::max({(p1 - p0).norm(), (p2 - p1).norm(), (p0 - p2).norm()});
      const internal::TriangleTree::Hit hit = other.Nearest(g);
      if (hit.triangle < 0) return;
      if (longest > spacing && depth < kMaxDepth) {
        const double R = std::max({(p0 - g).norm(), (p1 - g).norm(), (p2 - g).norm()});
        if (hit.distance - R > options.contact_gap_m) return;
        const Vector3d m01 = (p0 + p1) / 2, m12 = (p1 + p2) / 2, m20 = (p2 + p0) / 2;
        self(self, p0, m01, m20, piece_area / 4, depth + 1);
        self(self, m01, p1, m12, piece_area / 4, depth + 1);
        self(self, m20, m12, p2, piece_area / 4, depth + 1);
        self(self, m01, m12, m20, piece_area / 4, depth + 1);
        return;
      }
      if (hit.distance > options.contact_gap_m) return;
      const Vector3d m = Normal(other.mesh(), hit.triangle, nullptr);
      if (n.dot(m) > -cos_limit_n) return;
      // Facing the other surface's face, not beside its edge: the nearest point is the foot
      // of the perpendicular to the face's plane.
      const Vector3d& q = other.mesh().vertices[other.mesh().triangles[hit.triangle][0]];
      if (hit.distance - std::abs((g - q).dot(m)) > kBesideEdge * options.contact_gap_m) return;
      out.push_back({g, sign * n, piece_area, hit.distance});
    };
    visit(visit, a, b, c, area, 0);
  }
}

// A unit vector normal to `z`: A's x projected, or its y when x lies too close to z.
Matrix3d FrameAxes(const Vector3d& z) {
  Vector3d x = Vector3d::UnitX() - z * z.x();
  if (x.norm() < 0.1) x = Vector3d::UnitY() - z * z.y();
  x.normalize();
  Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

struct PartInfo {
  Box box;
  Vector3d centroid;
  double volume;
  std::unique_ptr<internal::TriangleTree> tree;
};

}  // namespace

const char* MateKindName(MateKind kind) {
  return kind == MateKind::kCoaxial ? "coaxial" : "planar";
}

std::vector<InferredMate> InferMates(const std::vector<TriangleMesh>& meshes_A,
                                     const MateInferenceOptions& options) {
  std::vector<PartInfo> info(meshes_A.size());
  for (size_t i = 0; i < meshes_A.size(); ++i) {
    for (const Vector3d& v : meshes_A[i].vertices) info[i].box.Add(v);
    const MassProperties mass = ComputeMassProperties(meshes_A[i], 1.0);
    info[i].centroid = mass.p_PCm;
    info[i].volume = mass.volume_m3;
    info[i].tree = std::make_unique<internal::TriangleTree>(meshes_A[i]);
  }
  const double sin_limit = std::sin(options.normal_angle_rad);
  std::vector<InferredMate> mates;
  for (int i = 0; i < static_cast<int>(meshes_A.size()); ++i) {
    for (int j = i + 1; j < static_cast<int>(meshes_A.size()); ++j) {
      if (!info[i].box.Overlaps(info[j].box, options.contact_gap_m)) continue;
      const double size = std::min(info[i].box.Largest(), info[j].box.Largest());
      const double spacing = options.sample_spacing_m > 0 ? options.sample_spacing_m : size / 60;
      std::vector<Sample> side_i, side_j;
      ContactSamples(meshes_A[i], *info[j].tree, info[j].box, spacing, options, 1.0, side_i);
      ContactSamples(meshes_A[j], *info[i].tree, info[i].box, spacing, options, -1.0, side_j);
      double area_i = 0, area_j = 0;
      for (const Sample& s : side_i) area_i += s.w;
      for (const Sample& s : side_j) area_j += s.w;
      const double area = std::min(area_i, area_j);
      if (area <= options.min_area_fraction * size * size) continue;
      // Both sides' samples, each side weighted to half: normals outward of part i.
      std::vector<Sample> all;
      for (Sample s : side_i) all.push_back({s.p, s.n, s.w / (2 * area_i), s.gap});
      for (Sample s : side_j) all.push_back({s.p, s.n, s.w / (2 * area_j), s.gap});
      Matrix3d M = Matrix3d::Zero();
      double max_gap = 0, mean_gap = 0;
      for (const Sample& s : all) {
        M += s.w * s.n * s.n.transpose();
        max_gap = std::max(max_gap, s.gap);
        mean_gap += s.w * s.gap;
      }
      const Eigen::SelfAdjointEigenSolver<Matrix3d> eigen(M);  // ascending eigenvalues
      // The axis, if any: of the principal directions of the normals, the one that the
      // most contact is consistent with (normals perpendicular to it, or along it), with
      // normals around it pointing more than one way.
      const double cos_limit = std::cos(options.normal_angle_rad);
      Vector3d axis = Vector3d::Zero();
      double best_consistent = -1, side_w = 0;
      for (int e = 0; e < 3; ++e) {
        const Vector3d a = eigen.eigenvectors().col(e).normalized();
        double side = 0, along = 0;
        Matrix3d S = Matrix3d::Zero();
        for (const Sample& s : all) {
          const double c = std::abs(s.n.dot(a));
          if (c < sin_limit) {
            side += s.w;
            S += s.w * s.n * s.n.transpose();
          } else if (c >= cos_limit) {
            along += s.w;
          }
        }
        const Eigen::SelfAdjointEigenSolver<Matrix3d> spread(S);
        if (side < kMinSideShare || spread.eigenvalues()(1) < kMinSpread * side) continue;
        if (side + along < kMinConsistentShare || side + along <= best_consistent) continue;
        best_consistent = side + along;
        axis = a;
        side_w = side;
      }
      const bool coaxial = best_consistent > 0;

      InferredMate mate;
      mate.contact_area_m2 = area;
      mate.max_gap_m = max_gap;
      mate.mean_gap_m = mean_gap;
      Vector3d z, origin;
      if (coaxial) {
        mate.kind = MateKind::kCoaxial;
        // The axis line: the point c of the plane normal to it (through the contact's
        // centroid) nearest, in least squares, to every sample's normal line.
        const Matrix3d R = FrameAxes(axis);
        Eigen::Matrix2d lhs = Eigen::Matrix2d::Zero();
        Eigen::Vector2d rhs = Eigen::Vector2d::Zero();
        Vector3d centroid = Vector3d::Zero();
        for (const Sample& s : all) {
          if (std::abs(s.n.dot(axis)) >= sin_limit) continue;
          centroid += s.w * s.p;
          Eigen::Vector2d n2(s.n.dot(R.col(0)), s.n.dot(R.col(1)));
          n2.normalize();
          const Eigen::Vector2d p2(s.p.dot(R.col(0)), s.p.dot(R.col(1)));
          const Eigen::Matrix2d P = Eigen::Matrix2d::Identity() - n2 * n2.transpose();
          lhs += s.w * P;
          rhs += s.w * P * p2;
        }
        centroid /= side_w;
        const Eigen::Vector2d c2 = lhs.ldlt().solve(rhs);
        origin = R.col(0) * c2.x() + R.col(1) * c2.y() + axis * centroid.dot(axis);
        double radius = 0;
        for (const Sample& s : all) {
          if (std::abs(s.n.dot(axis)) >= sin_limit) continue;
          const Vector3d d = s.p - origin;
          radius += s.w * (d - axis * d.dot(axis)).norm();
        }
        mate.radius_m = radius / side_w;
        z = axis;
      } else {
        mate.kind = MateKind::kPlanar;
        // The dominant normal: of the larger of the two sides of the main direction.
        const Vector3d e = eigen.eigenvectors().col(2).normalized();
        Vector3d sum[2] = {Vector3d::Zero(), Vector3d::Zero()};
        Vector3d at[2] = {Vector3d::Zero(), Vector3d::Zero()};
        double w[2] = {0, 0};
        for (const Sample& s : all) {
          const double c = s.n.dot(e);
          const int k = c >= cos_limit ? 0 : (c <= -cos_limit ? 1 : -1);
          if (k < 0) continue;
          sum[k] += s.w * s.n;
          at[k] += s.w * s.p;
          w[k] += s.w;
        }
        const int k = w[0] >= w[1] ? 0 : 1;
        z = sum[k].normalized();
        origin = at[k] / w[k];
      }
      // Who carries: the part below.
      bool i_carries;
      if (mate.kind == MateKind::kPlanar && std::abs(z.z()) >= kHorizontalCos) {
        i_carries = z.z() > 0;  // part i's outward normal points up: i is below
      } else {
        const double dz = info[i].centroid.z() - info[j].centroid.z();
        if (std::abs(dz) > 1e-6 * size) {
          i_carries = dz < 0;
        } else {
          i_carries = info[i].volume >= info[j].volume;
        }
      }
      mate.carrier = i_carries ? i : j;
      mate.placed = i_carries ? j : i;
      if (mate.kind == MateKind::kPlanar) {
        if (!i_carries) z = -z;  // from the carrier into the placed part
      } else {
        const double along = (info[mate.placed].centroid - info[mate.carrier].centroid).dot(z);
        if (along < -1e-6 * size || (std::abs(along) <= 1e-6 * size && z.z() < 0)) z = -z;
      }
      mate.X_AF.linear() = FrameAxes(z);
      mate.X_AF.translation() = origin;
      mates.push_back(mate);
    }
  }
  return mates;
}

}  // namespace asmv::parts
