#include "parts/round_features.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace asmv::parts {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

// A cylinder's band: its samples within this share of its mean radius of the axis (the
// facets of a 10-gon and finer; a gear's teeth spread over more), kMinConsistentShare of its
// area consistent, and covering at least kMinCoveredSectors of kSectors equal sectors around
// it (a bore all round, a shaft in a split bearing; not the few teeth where two gears mesh).
// Normals around an axis spread at least kMinSpread (parts/round_features.h).
constexpr double kMaxRadiusSpread = 0.05;
constexpr int kSectors = 12;
constexpr int kMinCoveredSectors = 9;
// Axes within about 1 degree of one before are the same axis.
constexpr double kSameAxisCos = 0.99985;
// CrossMesh: a line within this sine of a triangle's plane is parallel to it (far below any
// grasp line's angle to a face it crosses); barycentric limits widened by this, about a
// thousand roundings of a coordinate.
constexpr double kParallel = 1e-12;
constexpr double kOnEdge = 1e-12;

}  // namespace

Matrix3d FrameAxesAbout(const Vector3d& z) {
  Vector3d x = Vector3d::UnitX() - z * z.x();
  if (x.norm() < 0.1) x = Vector3d::UnitY() - z * z.y();
  x.normalize();
  Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

Vector2d FitAxisPoint(const std::vector<SurfaceSample>& band, const Matrix3d& R, double* spread) {
  Eigen::Matrix2d lhs = Eigen::Matrix2d::Zero();
  Vector2d rhs = Vector2d::Zero();
  double area = 0;
  for (const SurfaceSample& s : band) {
    Vector2d n2(s.n.dot(R.col(0)), s.n.dot(R.col(1)));
    n2.normalize();
    const Vector2d p2(s.p.dot(R.col(0)), s.p.dot(R.col(1)));
    const Eigen::Matrix2d P = Eigen::Matrix2d::Identity() - n2 * n2.transpose();
    lhs += s.w * P;
    rhs += s.w * P * p2;
    area += s.w;
  }
  if (spread) {
    *spread = area > 0 ? Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(lhs).eigenvalues()(0) / area
                       : 0.0;
  }
  return lhs.ldlt().solve(rhs);
}

std::optional<CylinderBand> MeasureCylinderBand(const std::vector<SurfaceSample>& band,
                                                const Matrix3d& R, const Vector2d& c,
                                                double cos_limit) {
  double area = 0, radius = 0;
  for (const SurfaceSample& s : band) {
    const Vector2d p2(s.p.dot(R.col(0)), s.p.dot(R.col(1)));
    radius += s.w * (p2 - c).norm();
    area += s.w;
  }
  radius /= area;
  if (!(radius > 0)) return std::nullopt;
  double away = 0, towards = 0, off_radius = 0;
  std::vector<bool> covered(kSectors, false);
  for (const SurfaceSample& s : band) {
    const Vector2d d = Vector2d(s.p.dot(R.col(0)), s.p.dot(R.col(1))) - c;
    const Vector2d n2 = Vector2d(s.n.dot(R.col(0)), s.n.dot(R.col(1))).normalized();
    const double r = d.norm();
    if (std::abs(r - radius) > kMaxRadiusSpread * radius) off_radius += s.w;
    const double radial = r > 0 ? n2.dot(d / r) : 0;
    if (radial >= cos_limit) away += s.w;
    if (radial <= -cos_limit) towards += s.w;
    const double angle = std::atan2(d.y(), d.x()) + kPi;  // 0 .. 2 pi
    covered[std::min(kSectors - 1, static_cast<int>(angle / (2 * kPi) * kSectors))] = true;
  }
  if (off_radius > (1 - kMinConsistentShare) * area) return std::nullopt;
  if (std::count(covered.begin(), covered.end(), true) < kMinCoveredSectors) return std::nullopt;
  if (away >= kMinConsistentShare * area) return CylinderBand{radius, +1};
  if (towards >= kMinConsistentShare * area) return CylinderBand{radius, -1};
  return std::nullopt;
}

std::vector<RoundFeature> FindRoundFeatures(const TriangleMesh& mesh,
                                            const std::vector<Vector3d>& axes,
                                            const RoundFeatureOptions& options) {
  const double sin_limit = std::sin(options.normal_angle_rad);
  const double cos_limit = std::cos(options.normal_angle_rad);
  // Every triangle as a sample at its centroid.
  std::vector<SurfaceSample> samples;
  std::vector<int> triangle_of;
  for (int t = 0; t < static_cast<int>(mesh.triangles.size()); ++t) {
    const Eigen::Vector3i& f = mesh.triangles[t];
    const Vector3d& a = mesh.vertices[f[0]];
    const Vector3d cross = (mesh.vertices[f[1]] - a).cross(mesh.vertices[f[2]] - a);
    const double twice_area = cross.norm();
    if (!(twice_area > 0)) continue;
    samples.push_back(
        {(a + mesh.vertices[f[1]] + mesh.vertices[f[2]]) / 3, cross / twice_area, twice_area / 2});
    triangle_of.push_back(t);
  }
  std::vector<RoundFeature> features;
  std::vector<Vector3d> done;
  for (const Vector3d& given : axes) {
    const Vector3d axis = given.normalized();
    if (std::any_of(done.begin(), done.end(),
                    [&](const Vector3d& d) { return std::abs(d.dot(axis)) > kSameAxisCos; })) {
      continue;
    }
    done.push_back(axis);
    const Matrix3d R = FrameAxesAbout(axis);
    std::vector<SurfaceSample> around;
    std::vector<int> around_index;
    for (int s = 0; s < static_cast<int>(samples.size()); ++s) {
      if (std::abs(samples[s].n.dot(axis)) < sin_limit) {
        around.push_back(samples[s]);
        around_index.push_back(s);
      }
    }
    if (around.empty()) continue;
    double spread = 0;
    const Vector2d c = FitAxisPoint(around, R, &spread);
    if (spread < kMinSpread) continue;
    const Vector3d point = R.col(0) * c.x() + R.col(1) * c.y();
    // The samples facing away from the axis, outermost first.
    struct Outward {
      double r;
      int sample;
    };
    std::vector<Outward> outward;
    for (int s : around_index) {
      const Vector3d d = samples[s].p - point - axis * (samples[s].p - point).dot(axis);
      const double r = d.norm();
      if (r > 0 && samples[s].n.dot(d / r) >= cos_limit) outward.push_back({r, s});
    }
    std::stable_sort(outward.begin(), outward.end(),
                     [](const Outward& x, const Outward& y) { return x.r > y.r; });
    for (size_t begin = 0; begin < outward.size();) {
      size_t end = begin + 1;
      while (end < outward.size() &&
             outward[end - 1].r - outward[end].r <= kMaxRadiusSpread * outward[end - 1].r) {
        ++end;
      }
      std::vector<SurfaceSample> group;
      for (size_t k = begin; k < end; ++k) group.push_back(samples[outward[k].sample]);
      double area = 0;
      for (const SurfaceSample& s : group) area += s.w;
      const std::optional<CylinderBand> band =
          area >= options.min_area_m2 ? MeasureCylinderBand(group, R, c, cos_limit) : std::nullopt;
      if (band && band->outward > 0) {
        RoundFeature feature;
        feature.axis = axis;
        feature.point = point;
        feature.radius_m = band->radius_m;
        feature.area_m2 = area;
        feature.lo_m = 1e300;
        feature.hi_m = -1e300;
        for (size_t k = begin; k < end; ++k) {
          const Eigen::Vector3i& f = mesh.triangles[triangle_of[outward[k].sample]];
          for (int corner = 0; corner < 3; ++corner) {
            const Vector3d v = mesh.vertices[f[corner]] - point;
            const double along = v.dot(axis);
            feature.lo_m = std::min(feature.lo_m, along);
            feature.hi_m = std::max(feature.hi_m, along);
            feature.max_radius_m = std::max(feature.max_radius_m, (v - along * axis).norm());
          }
        }
        features.push_back(feature);
      }
      begin = end;
    }
  }
  return features;
}

std::optional<LineCrossing> CrossMesh(const TriangleMesh& mesh, const Vector3d& origin,
                                      const Vector3d& direction) {
  std::optional<LineCrossing> out;
  for (const Eigen::Vector3i& f : mesh.triangles) {
    // Moller-Trumbore, both sides, any line parameter.
    const Vector3d& a = mesh.vertices[f[0]];
    const Vector3d e1 = mesh.vertices[f[1]] - a, e2 = mesh.vertices[f[2]] - a;
    const Vector3d h = direction.cross(e2);
    const double det = e1.dot(h);
    // Parallel to the triangle, relative to its size (the line meets its neighbours).
    if (!(std::abs(det) > kParallel * e1.norm() * h.norm())) continue;
    const Vector3d s = origin - a;
    const double u = s.dot(h) / det;
    // Barycentric limits widened by rounding, so that a line through a shared edge or
    // vertex meets at least one of its triangles (a repeated hit changes no extreme).
    if (u < -kOnEdge || u > 1 + kOnEdge) continue;
    const Vector3d q = s.cross(e1);
    const double v = direction.dot(q) / det;
    if (v < -kOnEdge || u + v > 1 + kOnEdge) continue;
    const double t = e2.dot(q) / det;
    const Vector3d n = e1.cross(e2).normalized();
    if (!out) {
      out = LineCrossing{t, t, n, n};
      continue;
    }
    if (t < out->t_min) {
      out->t_min = t;
      out->n_min = n;
    }
    if (t > out->t_max) {
      out->t_max = t;
      out->n_max = n;
    }
  }
  return out;
}

}  // namespace asmv::parts
