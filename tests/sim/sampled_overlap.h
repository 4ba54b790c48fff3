#pragma once
// An independent check of the sweeps, for tests: does part A, moved densely along a path,
// ever overlap part B at a fixed pose? Uses only the two triangle meshes (no Bullet, no
// convex pieces): each solid is rasterized into vertical columns (the intervals where a
// vertical line through the column centre is inside the mesh), and points sampled inside B
// are tested against A at poses close enough that no point of A moves more than half the
// sample spacing between them.

#include <Eigen/Geometry>

#include <vector>

#include "parts/mesh.h"

namespace asmv::sim::testing {

/// A closed mesh as columns of inside intervals, in its own frame.
class ColumnSolid {
 public:
  /// Columns `spacing_m` apart over the mesh's xy bounding box.
  ColumnSolid(const parts::TriangleMesh& mesh_P, double spacing_m);
  /// True when `p_P` and the four points `margin_m` away along +-x and +-y lie in columns
  /// whose interval holds them at least `margin_m` from both ends (nearest column used).
  bool Inside(const Eigen::Vector3d& p_P, double margin_m) const;
  /// Points on a grid `step_m` apart inside the solid by at least `margin_m`.
  std::vector<Eigen::Vector3d> InteriorPoints(double step_m, double margin_m) const;
  /// Largest distance of a mesh vertex from the frame origin.
  double radius_m() const { return radius_m_; }
  /// Bounding box of the mesh in its frame.
  const Eigen::AlignedBox3d& box() const { return box_; }

 private:
  const std::vector<double>* Column(double x, double y) const;
  double spacing_ = 0;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int nx_ = 0, ny_ = 0;
  std::vector<std::vector<double>> columns_;  // sorted crossings, pairs are inside intervals
  double radius_m_ = 0;
  Eigen::AlignedBox3d box_;
};

/// The first path pose index k (segment k to k+1, densely subdivided) where a point of
/// `points_B` (B's interior points, from InteriorPoints(step_m, margin_m)) lies inside A by
/// at least `margin_m`, or -1. `X_WA` is A's path, `X_WB` B's fixed pose.
int FirstSampledOverlap(const ColumnSolid& a, const std::vector<Eigen::Isometry3d>& X_WA,
                        const std::vector<Eigen::Vector3d>& points_B, const Eigen::Isometry3d& X_WB, double step_m,
                        double margin_m);

}  // namespace asmv::sim::testing
