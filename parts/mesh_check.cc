#include "parts/mesh_check.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

#include "parts/mesh_internal.h"
#include "parts/mesh_repair.h"
#include "tools/base/number_format.h"

namespace asmv::parts {
namespace {

std::string Metres(double value) { return Significant(value, 6) + " m"; }

}  // namespace

MeshReport CheckMesh(const TriangleMesh& mesh, const MeshCheckOptions& options) {
  MeshReport report;
  report.vertex_count = mesh.vertices.size();
  report.triangle_count = mesh.triangles.size();

  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (!v.allFinite()) {
      ++report.non_finite_vertices;
      continue;
    }
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  if (report.non_finite_vertices == mesh.vertices.size()) lo = hi = Eigen::Vector3d::Zero();
  report.min_corner_m = lo;
  report.max_corner_m = hi;
  report.largest_size_m = (hi - lo).maxCoeff();
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double degenerate_area =
      options.degenerate_area_fraction * std::max((hi - lo).squaredNorm(), 1e-300);

  // Directed edges of the triangles that have three distinct valid vertices, packed as
  // (smaller index << 31 | larger index) << 1 | (runs from smaller to larger): indices are
  // below 2^31, so one integer sort groups each edge's uses.
  std::vector<std::uint64_t> edges;
  edges.reserve(3 * mesh.triangles.size());
  std::vector<std::array<int, 3>> sorted_triangles;
  sorted_triangles.reserve(mesh.triangles.size());
  internal::DisjointSets shells(mesh.vertices.size());
  std::vector<bool> used(mesh.vertices.size(), false);
  double six_volume = 0.0;
  const int n = static_cast<int>(mesh.vertices.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    if ((t.array() < 0).any() || (t.array() >= n).any()) {
      ++report.bad_indices;
      continue;
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      ++report.degenerate_triangles;
      continue;
    }
    const Eigen::Vector3d a = mesh.vertices[t[0]] - centre, b = mesh.vertices[t[1]] - centre,
                          c = mesh.vertices[t[2]] - centre;
    if (!(a.allFinite() && b.allFinite() && c.allFinite())) continue;
    if (0.5 * (b - a).cross(c - a).norm() <= degenerate_area) ++report.degenerate_triangles;
    six_volume += a.dot(b.cross(c));
    for (int k = 0; k < 3; ++k) {
      const auto u = static_cast<std::uint64_t>(t[k]),
                 w = static_cast<std::uint64_t>(t[(k + 1) % 3]);
      edges.push_back((std::min(u, w) << 31 | std::max(u, w)) << 1 | (u < w ? 1 : 0));
      shells.Join(t[k], t[(k + 1) % 3]);
      used[t[k]] = true;
    }
    std::array<int, 3> sorted = {t[0], t[1], t[2]};
    std::sort(sorted.begin(), sorted.end());
    sorted_triangles.push_back(sorted);
  }
  report.volume_m3 = six_volume / 6.0;
  report.finite = report.non_finite_vertices == 0 && report.bad_indices == 0;

  std::sort(sorted_triangles.begin(), sorted_triangles.end());
  for (size_t i = 1; i < sorted_triangles.size(); ++i) {
    if (sorted_triangles[i] == sorted_triangles[i - 1]) ++report.duplicate_triangles;
  }

  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    size_t upward = 0;
    while (j < edges.size() && edges[j] >> 1 == edges[i] >> 1) upward += edges[j++] & 1;
    const size_t uses = j - i;
    if (uses == 1) ++report.boundary_edges;
    if (uses > 2) ++report.non_manifold_edges;
    if (uses == 2 && upward != 1) ++report.misoriented_edges;
    i = j;
  }
  report.closed = report.boundary_edges == 0 && report.non_manifold_edges == 0 &&
                  report.bad_indices == 0 && !mesh.triangles.empty();
  report.consistently_oriented = report.misoriented_edges == 0;
  for (int v = 0; v < n; ++v) {
    if (used[v] && shells.Find(v) == static_cast<size_t>(v)) ++report.shell_count;
  }

  auto count = [](size_t k, const char* what) { return std::to_string(k) + " " + what; };
  if (mesh.triangles.empty()) report.problems.push_back("no triangles");
  if (report.non_finite_vertices > 0) {
    report.problems.push_back(
        count(report.non_finite_vertices, "vertices with a NaN or infinite coordinate"));
  }
  if (report.bad_indices > 0) {
    report.problems.push_back(
        count(report.bad_indices, "triangles index a vertex that does not exist"));
  }
  if (report.boundary_edges > 0) {
    report.problems.push_back(
        "not closed: " +
        count(report.boundary_edges, "edges belong to one triangle only (holes in the surface)"));
  }
  if (report.boundary_edges > 0) {
    report.t_junction_edges = FindTJunctions(mesh, options.t_junction_tolerance_m).size();
  }
  if (report.non_manifold_edges > 0) {
    report.problems.push_back("not closed: " + count(report.non_manifold_edges,
                                                     "edges belong to more than two triangles"));
  }
  if (report.misoriented_edges > 0) {
    report.problems.push_back(
        "not consistently oriented: " +
        count(report.misoriented_edges, "edges are run the same way by both their triangles"));
  }
  if (report.duplicate_triangles > 0) {
    report.problems.push_back(count(report.duplicate_triangles, "duplicate triangles"));
  }
  // The enclosed volume means something only for a closed, consistently oriented surface.
  if (report.finite && report.closed && report.consistently_oriented) {
    const double scale = std::max(report.largest_size_m, 1e-300);
    // A closed mesh whose volume is tiny compared with its size encloses nothing.
    const double kZeroVolumeFraction = 1e-12;
    if (std::abs(report.volume_m3) <= kZeroVolumeFraction * scale * scale * scale) {
      report.problems.push_back("zero volume: the surface encloses nothing (flat or two-sided)");
    } else if (report.volume_m3 < 0.0) {
      report.problems.push_back("negative volume " + std::to_string(report.volume_m3) +
                                " m^3: the triangles face inward (inside out)");
    }
  }
  if (report.degenerate_triangles > 0) {
    report.warnings.push_back(
        count(report.degenerate_triangles, "degenerate triangles (repeated vertex or zero area)"));
  }
  if (report.finite && report.largest_size_m > options.max_plausible_size_m) {
    report.warnings.push_back("largest size " + Metres(report.largest_size_m) + " is over " +
                              Metres(options.max_plausible_size_m) +
                              ": the file is probably in another unit (millimetres?); set a scale");
  }
  if (report.finite && report.largest_size_m < options.min_plausible_size_m) {
    report.warnings.push_back("largest size " + Metres(report.largest_size_m) + " is under " +
                              Metres(options.min_plausible_size_m) +
                              ": the file is probably in another unit; check the scale");
  }
  if (report.t_junction_edges > 0) {
    report.warnings.push_back(
        count(report.t_junction_edges,
              "open edges have vertices lying on them (T-junctions: no "
              "visible gap); splitting them (SplitTJunctions) can close the surface"));
  }
  if (report.shell_count > 1) {
    report.warnings.push_back(count(report.shell_count, "separate shells in one part"));
  }
  return report;
}

std::string FormatMeshReport(const MeshReport& report, const std::string& name) {
  std::ostringstream out;
  out.precision(6);
  const Eigen::Vector3d size = report.max_corner_m - report.min_corner_m;
  out << name << ": " << report.triangle_count << " triangles, " << report.vertex_count
      << " vertices, size " << size.x() << " x " << size.y() << " x " << size.z() << " m, ";
  if (report.closed && report.consistently_oriented) {
    out << "closed, consistently oriented, volume " << report.volume_m3 << " m^3\n";
  } else {
    out << (report.closed ? "closed" : "open") << ", "
        << (report.consistently_oriented ? "consistently oriented" : "inconsistently oriented")
        << " (no volume)\n";
  }
  for (const std::string& line : report.problems) out << name << ": error: " << line << "\n";
  for (const std::string& line : report.warnings) out << name << ": warning: " << line << "\n";
  return out.str();
}

}  // namespace asmv::parts
