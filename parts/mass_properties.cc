#include "parts/mass_properties.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "parts/mesh_check.h"
#include "tools/base/error.h"

namespace asmv::parts {
namespace {

void ValidatePositive(double value, const char* what) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw Error(std::string(what) + " must be positive and finite, got " + std::to_string(value));
  }
}

// Volume and first moment of the solid about `origin`: each triangle (a, b, c) spans with
// the origin a tetrahedron of signed volume a.(b x c)/6 and centroid (a + b + c)/4.
void VolumeAndCentroid(const TriangleMesh& mesh, const Eigen::Vector3d& origin, double& volume,
                       Eigen::Vector3d& centroid) {
  double six_volume = 0.0;
  Eigen::Vector3d twenty_four_moment = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]] - origin, b = mesh.vertices[t[1]] - origin,
                          c = mesh.vertices[t[2]] - origin;
    const double det = a.dot(b.cross(c));
    six_volume += det;
    twenty_four_moment += det * (a + b + c);
  }
  volume = six_volume / 6.0;
  centroid = origin + twenty_four_moment / (4.0 * six_volume);
}

}  // namespace

MassProperties ComputeMassProperties(const TriangleMesh& mesh, double density_kg_m3) {
  ValidatePositive(density_kg_m3, "density (kg/m^3)");
  // Integrating over an open or inconsistently oriented surface gives a number that means
  // nothing, so the surface is checked first.
  const MeshReport report = CheckMesh(mesh);
  if (!report.finite || !report.closed || !report.consistently_oriented ||
      report.duplicate_triangles > 0) {
    std::string reasons;
    for (const std::string& problem : report.problems)
      reasons += (reasons.empty() ? "" : "; ") + problem;
    throw Error("mass properties need a closed, consistently oriented mesh: " + reasons);
  }

  // Two passes for accuracy: the centroid about the bounding-box centre, then the second
  // moments about the centroid itself (no large parallel-axis cancellation).
  Eigen::Vector3d lo = mesh.vertices[0], hi = mesh.vertices[0];
  for (const Eigen::Vector3d& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  double volume = 0.0;
  Eigen::Vector3d centroid;
  VolumeAndCentroid(mesh, 0.5 * (lo + hi), volume, centroid);
  const double size = (hi - lo).maxCoeff();
  // Below this fraction of the bounding cube the volume is rounding noise of a flat mesh.
  const double kZeroVolumeFraction = 1e-12;
  if (!(volume > kZeroVolumeFraction * size * size * size)) {
    throw Error("mass properties: the mesh encloses no positive volume (" + std::to_string(volume) +
                " m^3): it is open, inside out or flat");
  }

  // Second moment C = integral of x x^T over the solid, about the centroid. For the
  // tetrahedron (0, a, b, c) with det = a.(b x c), C = det/120 (a a^T + b b^T + c c^T +
  // s s^T), s = a + b + c (the canonical tetrahedron's [[2,1,1],[1,2,1],[1,1,2]]/120 mapped
  // by [a b c]).
  Eigen::Matrix3d c_times_120 = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]] - centroid, b = mesh.vertices[t[1]] - centroid,
                          c = mesh.vertices[t[2]] - centroid;
    const double det = a.dot(b.cross(c));
    const Eigen::Vector3d s = a + b + c;
    c_times_120 +=
        det * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  const Eigen::Matrix3d second_moment = density_kg_m3 * c_times_120 / 120.0;

  MassProperties result;
  result.volume_m3 = volume;
  result.mass_kg = density_kg_m3 * volume;
  result.p_PCm = centroid;
  // I = trace(C) Id - C for a mass distribution with second moment C.
  result.I_Cm_P = second_moment.trace() * Eigen::Matrix3d::Identity() - second_moment;
  result.I_Cm_P = 0.5 * (result.I_Cm_P + result.I_Cm_P.transpose()).eval();
  return result;
}

MassProperties ComputeMassPropertiesFromMass(const TriangleMesh& mesh, double mass_kg) {
  ValidatePositive(mass_kg, "mass (kg)");
  const MassProperties unit_density = ComputeMassProperties(mesh, 1.0);
  const double density = mass_kg / unit_density.volume_m3;
  MassProperties result = unit_density;
  result.mass_kg = mass_kg;
  result.I_Cm_P = density * unit_density.I_Cm_P;
  return result;
}

}  // namespace asmv::parts
