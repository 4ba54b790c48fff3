#pragma once
// Mass, centre of mass and inertia of a part from its closed mesh.

#include <Eigen/Core>

#include "parts/mesh.h"

namespace asmv::parts {

/// Mass properties of a solid part, expressed in the part frame P.
struct MassProperties {
  double volume_m3 = 0.0;
  double mass_kg = 0.0;
  /// Centre of mass Cm measured from the part origin, expressed in P. Metres.
  Eigen::Vector3d p_PCm = Eigen::Vector3d::Zero();
  /// Inertia tensor about the centre of mass, axes of P. kg m^2 (symmetric).
  Eigen::Matrix3d I_Cm_P = Eigen::Matrix3d::Zero();
};

/// Mass properties of the uniform solid bounded by `mesh` (metres; closed and oriented
/// outward, as CheckMesh reports it) with density `density_kg_m3`. Exact for the
/// polyhedron (sums over the tetrahedra the triangles make with the centroid).
/// Throws asmv::Error for a non-positive or non-finite density, for a mesh that is not
/// closed and consistently oriented (the message lists CheckMesh's problems), or when the
/// enclosed volume is not positive (inside out or flat). Callers add the file name.
MassProperties ComputeMassProperties(const TriangleMesh& mesh, double density_kg_m3);

/// Same, for a part of total mass `mass_kg` (the density is mass / volume).
MassProperties ComputeMassPropertiesFromMass(const TriangleMesh& mesh, double mass_kg);

}  // namespace asmv::parts
