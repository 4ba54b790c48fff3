#include "parts/mate_inference.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "parts/mass_properties.h"
#include "parts/round_features.h"
#include "parts/surface_distance.h"

namespace asmv::parts {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Triangles are quartered at most this many times (4^10 pieces): only the large triangles of
// flat faces come near it, and only their pieces near the other part are divided. A thin
// piece (its height over its longest edge less than kThin of that edge) is halved across that
// edge instead, at most kMaxHalvings times, and sampled once it holds no more than
// kThinLeafArea of a square of the spacing: quartering keeps a piece's shape and would cut a
// sliver 40 mm long into (40 mm / spacing)^2 pieces, and the fans of slivers that tessellate
// a gear's faces hold each less area than a piece at the spacing.
constexpr int kMaxDepth = 10;
constexpr double kThin = 0.25;
constexpr int kMaxHalvings = 40;
constexpr double kThinLeafArea = 0.5;
// Coaxial: at least this share of the contact area lies around the axis (a gear's bore is a
// small share beside the face it rests on), the normals there spread (the smaller
// eigenvalue of their in-plane scatter is at least kMinSpread of their area: the two
// parallel faces of a slot give 0, a notch's four faces or a bore 0.5), and nearly all the
// contact is around the axis or across it (kMinConsistentShare: shoulders, the floor of a
// blind hole); kMinSpread and kMinConsistentShare as for round features
// (parts/round_features.h).
constexpr double kMinSideShare = 0.05;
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

// Samples of `mesh`'s surface within `reach` of `other` with normals opposite within the
// angle, each piece's centroid standing for its area. `sign` turns the normals into the
// pair's first part's outward normals (+1 for the first part, -1 for the second). Only
// triangles whose bounding boxes come within `reach` of one of `other`'s are examined, and
// the searches of the other surface go no farther than a piece could reach.
void ContactSamples(const TriangleMesh& mesh, const internal::TriangleTree& other,
                    const Box& other_box, double spacing, double reach,
                    const MateInferenceOptions& options, double sign, std::vector<Sample>& out) {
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
    if (!box.Overlaps(other_box, reach) || !other.AnyBoxWithin(box.lo, box.hi, reach)) continue;
    double area = 0;
    const Vector3d n = Normal(mesh, t, &area);
    if (area <= 0) continue;
    // Divide the triangle (in four by its edge midpoints, a thin piece in two across its longest
    // edge) down to the spacing, leaving out the pieces farther from the other surface than the
    // reach: a piece's points are within its circumscribing radius R of its centroid g, so none
    // is nearer than d(g) - R.
    auto visit = [&](auto& self, const Vector3d& p0, const Vector3d& p1, const Vector3d& p2,
                     double piece_area, int depth, int halvings) -> void {
      Box piece;
      piece.Add(p0);
      piece.Add(p1);
      piece.Add(p2);
      if (!piece.Overlaps(other_box, reach)) return;
      const Vector3d g = (p0 + p1 + p2) / 3;
      const double e[3] = {(p1 - p0).norm(), (p2 - p1).norm(), (p0 - p2).norm()};
      const int k = static_cast<int>(std::max_element(e, e + 3) - e);  // edge k: p_k, p_k+1
      const double longest = e[k];
      const bool thin = 2 * piece_area < kThin * longest * longest;
      const bool halve =
          thin && halvings < kMaxHalvings && piece_area > kThinLeafArea * spacing * spacing;
      if (longest > spacing && (halve || (!thin && depth < kMaxDepth))) {
        const double R = std::max({(p0 - g).norm(), (p1 - g).norm(), (p2 - g).norm()});
        if (other.Nearest(g, R + reach).triangle < 0) return;
        if (halve) {
          const Vector3d* p[3] = {&p0, &p1, &p2};
          const Vector3d& a = *p[k];
          const Vector3d& b = *p[(k + 1) % 3];
          const Vector3d& c = *p[(k + 2) % 3];
          const Vector3d m = (a + b) / 2;
          self(self, a, m, c, piece_area / 2, depth, halvings + 1);
          self(self, m, b, c, piece_area / 2, depth, halvings + 1);
          return;
        }
        const Vector3d m01 = (p0 + p1) / 2, m12 = (p1 + p2) / 2, m20 = (p2 + p0) / 2;
        self(self, p0, m01, m20, piece_area / 4, depth + 1, halvings);
        self(self, m01, p1, m12, piece_area / 4, depth + 1, halvings);
        self(self, m20, m12, p2, piece_area / 4, depth + 1, halvings);
        self(self, m01, m12, m20, piece_area / 4, depth + 1, halvings);
        return;
      }
      const internal::TriangleTree::Hit hit = other.Nearest(g, reach);
      if (hit.triangle < 0) return;
      const Vector3d m = Normal(other.mesh(), hit.triangle, nullptr);
      if (n.dot(m) > -cos_limit) return;
      // Facing the other surface's face, not beside its edge: the nearest point is the foot
      // of the perpendicular to the face's plane.
      const Vector3d& q = other.mesh().vertices[other.mesh().triangles[hit.triangle][0]];
      if (hit.distance - std::abs((g - q).dot(m)) > kBesideEdge * options.contact_gap_m) return;
      out.push_back({g, sign * n, piece_area, hit.distance});
    };
    visit(visit, a, b, c, area, 0, 0);
  }
}

double Area(const std::vector<Sample>& samples) {
  double area = 0;
  for (const Sample& s : samples) area += s.w;
  return area;
}

std::vector<Sample> WithinGap(const std::vector<Sample>& samples, double gap) {
  std::vector<Sample> within;
  for (const Sample& s : samples) {
    if (s.gap <= gap) within.push_back(s);
  }
  return within;
}

// Both sides' samples, each side weighted to half: normals outward of part i.
std::vector<Sample> Balanced(const std::vector<Sample>& side_i, const std::vector<Sample>& side_j) {
  const double area_i = Area(side_i), area_j = Area(side_j);
  std::vector<Sample> all;
  for (const Sample& s : side_i) all.push_back({s.p, s.n, s.w / (2 * area_i), s.gap});
  for (const Sample& s : side_j) all.push_back({s.p, s.n, s.w / (2 * area_j), s.gap});
  return all;
}

// Principal directions of the samples' normals (columns, by ascending weight).
Matrix3d NormalDirections(const std::vector<Sample>& samples) {
  Matrix3d M = Matrix3d::Zero();
  for (const Sample& s : samples) M += s.w * s.n * s.n.transpose();
  return Eigen::SelfAdjointEigenSolver<Matrix3d>(M).eigenvectors();
}

// The samples as surface samples (their gaps left out).
std::vector<SurfaceSample> Surface(const std::vector<Sample>& samples) {
  std::vector<SurfaceSample> out;
  out.reserve(samples.size());
  for (const Sample& s : samples) out.push_back({s.p, s.n, s.w});
  return out;
}

struct ClearanceFit {
  Vector3d axis = Vector3d::Zero();
  Vector3d origin = Vector3d::Zero();  // on the axis at the middle of the bands
  double inner_radius = 0, outer_radius = 0, axis_offset = 0, area = 0;
};

// A shaft in a bore among the samples within the fit clearance (module comment), or nullopt.
// `min_area`: the smallest band area that counts.
std::optional<ClearanceFit> FindClearanceFit(const std::vector<Sample>& side_i,
                                             const std::vector<Sample>& side_j,
                                             const MateInferenceOptions& options, double min_area) {
  if (side_i.empty() || side_j.empty()) return std::nullopt;
  const double sin_limit = std::sin(options.normal_angle_rad);
  const double cos_limit = std::cos(options.normal_angle_rad);
  const Matrix3d directions = NormalDirections(Balanced(side_i, side_j));
  std::optional<ClearanceFit> best;
  for (int e = 0; e < 3; ++e) {
    const Vector3d axis = directions.col(e).normalized();
    std::vector<Sample> band_i, band_j;
    for (const Sample& s : side_i) {
      if (std::abs(s.n.dot(axis)) < sin_limit) band_i.push_back(s);
    }
    for (const Sample& s : side_j) {
      if (std::abs(s.n.dot(axis)) < sin_limit) band_j.push_back(s);
    }
    const double area = std::min(Area(band_i), Area(band_j));
    if (area <= min_area || (best && area <= best->area)) continue;
    const Matrix3d R = FrameAxesAbout(axis);
    const std::vector<Sample> both = Balanced(band_i, band_j);
    double spread_i = 0, spread_j = 0;
    const Eigen::Vector2d c = FitAxisPoint(Surface(both), R);
    const Eigen::Vector2d c_i = FitAxisPoint(Surface(band_i), R, &spread_i);
    const Eigen::Vector2d c_j = FitAxisPoint(Surface(band_j), R, &spread_j);
    if (spread_i < kMinSpread || spread_j < kMinSpread) continue;
    const std::optional<CylinderBand> cyl_i = MeasureCylinderBand(Surface(band_i), R, c, cos_limit);
    const std::optional<CylinderBand> cyl_j = MeasureCylinderBand(Surface(band_j), R, c, cos_limit);
    // Normals are part i's outward ones on both sides: both point away from the axis when i
    // is the shaft, towards it when i holds the bore.
    if (!cyl_i || !cyl_j || cyl_i->outward != cyl_j->outward) continue;
    const bool i_inside = cyl_i->outward > 0;
    if (i_inside != (cyl_i->radius_m < cyl_j->radius_m)) continue;
    ClearanceFit fit;
    fit.inner_radius = std::min(cyl_i->radius_m, cyl_j->radius_m);
    fit.outer_radius = std::max(cyl_i->radius_m, cyl_j->radius_m);
    fit.axis_offset = (c_i - c_j).norm();
    if (fit.outer_radius - fit.inner_radius > options.max_fit_clearance_m ||
        fit.axis_offset > options.max_fit_clearance_m) {
      continue;
    }
    double along = 0;
    for (const Sample& s : both) along += s.w * s.p.dot(axis);  // the weights sum to 1
    fit.axis = axis;
    fit.origin = R.col(0) * c.x() + R.col(1) * c.y() + axis * along;
    fit.area = area;
    best = fit;
  }
  return best;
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
  const double cos_limit = std::cos(options.normal_angle_rad);
  const double reach = std::max(options.contact_gap_m, options.max_fit_clearance_m);
  std::vector<InferredMate> mates;
  for (int i = 0; i < static_cast<int>(meshes_A.size()); ++i) {
    for (int j = i + 1; j < static_cast<int>(meshes_A.size()); ++j) {
      if (!info[i].box.Overlaps(info[j].box, reach)) continue;
      const double size = std::min(info[i].box.Largest(), info[j].box.Largest());
      const double spacing = options.sample_spacing_m > 0 ? options.sample_spacing_m : size / 60;
      const double min_area = options.min_area_fraction * size * size;
      std::vector<Sample> near_i, near_j;  // within the reach
      ContactSamples(meshes_A[i], *info[j].tree, info[j].box, spacing, reach, options, 1.0, near_i);
      ContactSamples(meshes_A[j], *info[i].tree, info[i].box, spacing, reach, options, -1.0,
                     near_j);
      const std::vector<Sample> side_i = WithinGap(near_i, options.contact_gap_m);
      const std::vector<Sample> side_j = WithinGap(near_j, options.contact_gap_m);
      const double area = std::min(Area(side_i), Area(side_j));
      const bool touch = area > min_area;

      InferredMate mate;
      Vector3d z = Vector3d::Zero(), origin = Vector3d::Zero();
      bool coaxial = false;
      if (touch) {
        const std::vector<Sample> all = Balanced(side_i, side_j);
        double max_gap = 0, mean_gap = 0;
        for (const Sample& s : all) {
          max_gap = std::max(max_gap, s.gap);
          mean_gap += s.w * s.gap;
        }
        mate.contact_area_m2 = area;
        mate.max_gap_m = max_gap;
        mate.mean_gap_m = mean_gap;
        // The axis, if any: of the principal directions of the normals, the one that the
        // most contact is consistent with (normals perpendicular to it, or along it), with
        // normals around it pointing more than one way.
        const Matrix3d directions = NormalDirections(all);
        Vector3d axis = Vector3d::Zero();
        double best_consistent = -1;
        for (int e = 0; e < 3; ++e) {
          const Vector3d a = directions.col(e).normalized();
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
        }
        coaxial = best_consistent > 0;
        if (coaxial) {
          // The axis line: the point of the plane normal to it (through the contact's
          // centroid) nearest, in least squares, to every sample's normal line.
          const Matrix3d R = FrameAxesAbout(axis);
          std::vector<Sample> around;
          double side_w = 0;
          for (const Sample& s : all) {
            if (std::abs(s.n.dot(axis)) >= sin_limit) continue;
            around.push_back(s);
            side_w += s.w;
          }
          Vector3d centroid = Vector3d::Zero();
          for (const Sample& s : around) centroid += s.w * s.p;
          centroid /= side_w;
          const Eigen::Vector2d c2 = FitAxisPoint(Surface(around), R);
          origin = R.col(0) * c2.x() + R.col(1) * c2.y() + axis * centroid.dot(axis);
          double radius = 0;
          for (const Sample& s : around) {
            const Vector3d d = s.p - origin;
            radius += s.w * (d - axis * d.dot(axis)).norm();
          }
          mate.radius_m = radius / side_w;
          z = axis;
        } else {
          // The dominant normal: of the larger of the two sides of the main direction.
          const Vector3d e = directions.col(2).normalized();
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
      }
      if (!coaxial) {
        // A shaft in a bore with more clearance than the gap.
        if (const std::optional<ClearanceFit> fit =
                FindClearanceFit(near_i, near_j, options, min_area)) {
          coaxial = true;
          mate.clearance_fit = true;
          mate.radius_m = fit->inner_radius;
          mate.outer_radius_m = fit->outer_radius;
          mate.clearance_m = fit->outer_radius - fit->inner_radius;
          mate.axis_offset_m = fit->axis_offset;
          mate.fit_area_m2 = fit->area;
          z = fit->axis;
          origin = fit->origin;
        } else if (!touch) {
          continue;
        }
      }
      mate.kind = coaxial ? MateKind::kCoaxial : MateKind::kPlanar;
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
      mate.X_AF.linear() = FrameAxesAbout(z);
      mate.X_AF.translation() = origin;
      mates.push_back(mate);
    }
  }
  return mates;
}

}  // namespace asmv::parts
