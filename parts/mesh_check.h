#pragma once
// Checks a part mesh before it is used for mass properties, collision and dynamics, and
// says in readable lines what is wrong with it.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "parts/mesh.h"

namespace asmv::parts {

/// Options of CheckMesh.
struct MeshCheckOptions {
  /// A part whose largest bounding-box side exceeds this is probably in the wrong unit
  /// (millimetres read as metres). Metres.
  double max_plausible_size_m = 5.0;
  /// A part whose largest bounding-box side is under this is probably in the wrong unit
  /// (metres scaled down once more). Metres.
  double min_plausible_size_m = 0.001;
  /// A triangle whose area is at most this fraction of the squared bounding-box diagonal
  /// counts as degenerate (zero area up to rounding of the stored coordinates).
  double degenerate_area_fraction = 1e-14;
  /// A boundary vertex this close to a boundary edge lies on it (a T-junction). Metres.
  double t_junction_tolerance_m = 1e-6;
};

/// What CheckMesh found. Counts refer to the input's triangle and vertex indices.
struct MeshReport {
  std::size_t vertex_count = 0;
  std::size_t triangle_count = 0;
  std::size_t non_finite_vertices = 0;   ///< vertices with a NaN or infinite coordinate
  std::size_t bad_indices = 0;           ///< triangles indexing outside `vertices`
  std::size_t degenerate_triangles = 0;  ///< a repeated vertex, or (near) zero area
  std::size_t duplicate_triangles = 0;   ///< same three vertices as an earlier triangle
  std::size_t boundary_edges = 0;        ///< edges used by one triangle only (holes)
  std::size_t non_manifold_edges = 0;    ///< edges used by more than two triangles
  std::size_t misoriented_edges = 0;     ///< edges both of whose triangles run the same way
  std::size_t t_junction_edges = 0;      ///< boundary edges with boundary vertices on them
  std::size_t shell_count = 0;           ///< connected pieces (triangles sharing vertices)

  bool finite = false;                 ///< every coordinate finite and every index valid
  bool closed = false;                 ///< every edge shared by exactly two triangles
  bool consistently_oriented = false;  ///< every shared edge run once each way
  double volume_m3 = 0.0;              ///< signed enclosed volume (meaningful when closed)
  Eigen::Vector3d min_corner_m = Eigen::Vector3d::Zero();  ///< bounding box, mesh frame
  Eigen::Vector3d max_corner_m = Eigen::Vector3d::Zero();
  double largest_size_m = 0.0;  ///< largest bounding-box side

  /// Readable lines, each a reason the mesh cannot be used for mass properties and
  /// dynamics (non-finite coordinates, open, non-manifold, inconsistent orientation,
  /// duplicate faces, zero or negative volume).
  std::vector<std::string> problems;
  /// Readable lines about things tolerated: degenerate triangles, implausible size,
  /// several shells, and T-junctions (which SplitTJunctions in mesh_repair.h repairs).
  std::vector<std::string> warnings;

  /// True when there are no problems: closed, oriented outward, positive volume, finite.
  bool usable_for_dynamics() const { return problems.empty(); }
};

/// Checks `mesh` (metres). Never throws for a bad mesh: everything found is in the report.
MeshReport CheckMesh(const TriangleMesh& mesh, const MeshCheckOptions& options = {});

/// A multi-line readable summary of `report` (counts, size, volume, then problems and
/// warnings), each line prefixed by `name` (usually the file).
std::string FormatMeshReport(const MeshReport& report, const std::string& name);

}  // namespace asmv::parts
