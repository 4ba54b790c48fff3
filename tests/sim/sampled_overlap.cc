#include "tests/sim/sampled_overlap.h"

#include <algorithm>
#include <cmath>

namespace asmv::sim::testing {
namespace {

// Column centres sit off the grid by an irrational fraction, so that vertical lines do not
// run exactly through the round-numbered vertices and edges of generated meshes.
constexpr double kColumnOffset = 0.3819660112501051;

}  // namespace

ColumnSolid::ColumnSolid(const parts::TriangleMesh& mesh, double spacing_m) : spacing_(spacing_m) {
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  for (const Eigen::Vector3d& v : mesh.vertices) {
    lo = lo.cwiseMin(v.head<2>());
    hi = hi.cwiseMax(v.head<2>());
    radius_m_ = std::max(radius_m_, v.norm());
    box_.extend(v);
  }
  origin_ = lo - Eigen::Vector2d::Constant(spacing_);
  nx_ = static_cast<int>(std::ceil((hi.x() - origin_.x()) / spacing_)) + 2;
  ny_ = static_cast<int>(std::ceil((hi.y() - origin_.y()) / spacing_)) + 2;
  columns_.assign(static_cast<size_t>(nx_) * ny_, {});
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (area == 0) continue;  // vertical: a vertical line does not cross it
    const double x0 = std::min({a.x(), b.x(), c.x()}), x1 = std::max({a.x(), b.x(), c.x()});
    const double y0 = std::min({a.y(), b.y(), c.y()}), y1 = std::max({a.y(), b.y(), c.y()});
    const int i0 = std::max(0, static_cast<int>(std::floor((x0 - origin_.x()) / spacing_ - kColumnOffset)));
    const int i1 = std::min(nx_ - 1, static_cast<int>(std::ceil((x1 - origin_.x()) / spacing_ - kColumnOffset)));
    const int j0 = std::max(0, static_cast<int>(std::floor((y0 - origin_.y()) / spacing_ - kColumnOffset)));
    const int j1 = std::min(ny_ - 1, static_cast<int>(std::ceil((y1 - origin_.y()) / spacing_ - kColumnOffset)));
    for (int i = i0; i <= i1; ++i) {
      for (int j = j0; j <= j1; ++j) {
        const double x = origin_.x() + (i + kColumnOffset) * spacing_;
        const double y = origin_.y() + (j + kColumnOffset) * spacing_;
        // Barycentric coordinates of (x, y) in the projected triangle.
        const double u = ((b.x() - x) * (c.y() - y) - (c.x() - x) * (b.y() - y)) / area;
        const double v = ((c.x() - x) * (a.y() - y) - (a.x() - x) * (c.y() - y)) / area;
        const double w = 1 - u - v;
        if (u < 0 || v < 0 || w < 0) continue;
        columns_[static_cast<size_t>(i) * ny_ + j].push_back(u * a.z() + v * b.z() + w * c.z());
      }
    }
  }
  for (auto& column : columns_) {
    std::sort(column.begin(), column.end());
    if (column.size() % 2) column.clear();  // grazing an edge: leave the column empty
  }
}

const std::vector<double>* ColumnSolid::Column(double x, double y) const {
  const int i = static_cast<int>(std::lround((x - origin_.x()) / spacing_ - kColumnOffset));
  const int j = static_cast<int>(std::lround((y - origin_.y()) / spacing_ - kColumnOffset));
  if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return nullptr;
  return &columns_[static_cast<size_t>(i) * ny_ + j];
}

bool ColumnSolid::Inside(const Eigen::Vector3d& p, double margin) const {
  const double offsets[5][2] = {{0, 0}, {margin, 0}, {-margin, 0}, {0, margin}, {0, -margin}};
  for (const auto& d : offsets) {
    const std::vector<double>* column = Column(p.x() + d[0], p.y() + d[1]);
    if (!column) return false;
    bool inside = false;
    for (size_t k = 0; k + 1 < column->size() && !inside; k += 2) {
      inside = p.z() >= (*column)[k] + margin && p.z() <= (*column)[k + 1] - margin;
    }
    if (!inside) return false;
    if (margin == 0) break;
  }
  return true;
}

std::vector<Eigen::Vector3d> ColumnSolid::InteriorPoints(double step, double margin) const {
  std::vector<Eigen::Vector3d> points;
  const int stride = std::max(1, static_cast<int>(std::lround(step / spacing_)));
  for (int i = 0; i < nx_; i += stride) {
    for (int j = 0; j < ny_; j += stride) {
      const std::vector<double>& column = columns_[static_cast<size_t>(i) * ny_ + j];
      const double x = origin_.x() + (i + kColumnOffset) * spacing_;
      const double y = origin_.y() + (j + kColumnOffset) * spacing_;
      for (size_t k = 0; k + 1 < column.size(); k += 2) {
        for (double z = column[k] + margin; z <= column[k + 1] - margin; z += step) {
          const Eigen::Vector3d p(x, y, z);
          if (Inside(p, margin)) points.push_back(p);
        }
      }
    }
  }
  return points;
}

int FirstSampledOverlap(const ColumnSolid& a, const std::vector<Eigen::Isometry3d>& X_WA,
                        const std::vector<Eigen::Vector3d>& points_B, const Eigen::Isometry3d& X_WB, double step,
                        double margin) {
  // B's interior points in the world, sorted by x for a quick look-up of those in A's box.
  std::vector<Eigen::Vector3d> points;
  for (const Eigen::Vector3d& p : points_B) points.push_back(X_WB * p);
  std::sort(points.begin(), points.end(), [](const Eigen::Vector3d& p, const Eigen::Vector3d& q) { return p.x() < q.x(); });

  for (size_t k = 0; k + 1 < X_WA.size() || (k == 0 && X_WA.size() == 1); ++k) {
    const Eigen::Isometry3d& from = X_WA[k];
    const Eigen::Isometry3d& to = X_WA.size() == 1 ? from : X_WA[k + 1];
    // No point of A moves more than half a step between dense poses.
    const double angle = Eigen::AngleAxisd(from.linear().transpose() * to.linear()).angle();
    const double travel = (to.translation() - from.translation()).norm() + angle * a.radius_m();
    const int steps = std::max(1, static_cast<int>(std::ceil(travel / (0.5 * step))));
    const Eigen::Quaterniond q0(from.linear()), q1(to.linear());
    for (int s = 0; s <= steps; ++s) {
      const double f = static_cast<double>(s) / steps;
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = q0.slerp(f, q1).toRotationMatrix();
      X.translation() = (1 - f) * from.translation() + f * to.translation();
      const Eigen::Isometry3d X_AW = X.inverse();
      Eigen::AlignedBox3d box_W;  // A's box at this pose, in the world
      for (int c = 0; c < 8; ++c) box_W.extend(X * a.box().corner(static_cast<Eigen::AlignedBox3d::CornerType>(c)));
      auto it = std::lower_bound(points.begin(), points.end(), box_W.min().x(),
                                 [](const Eigen::Vector3d& p, double x) { return p.x() < x; });
      for (; it != points.end() && it->x() <= box_W.max().x(); ++it) {
        if (box_W.contains(*it) && a.Inside(X_AW * *it, margin)) return static_cast<int>(k);
      }
    }
  }
  return -1;
}

}  // namespace asmv::sim::testing
