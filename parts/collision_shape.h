#pragma once
// Collision geometry of a part: convex pieces and primitives, all in the part frame P.
// Physics uses these shapes as they are (no margin is added or removed here).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <variant>
#include <vector>

namespace asmv::parts {

/// A convex solid given by its hull vertices in the part frame P (metres). Every point
/// is a vertex of the convex hull of the set (no interior or duplicate points when it
/// comes from Decompose); the solid is that hull.
struct ConvexPiece {
  std::vector<Eigen::Vector3d> points_P;
};

/// Box with half edge lengths `half_extents_m` along the axes of its frame S, centred on
/// S; `X_PS` is the box frame S in the part frame P.
struct BoxShape {
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_PS = Eigen::Isometry3d::Identity();
};

/// Solid cylinder of radius `radius_m` and length `length_m` along the z axis of its frame
/// S, centred on S; `X_PS` is S in the part frame P.
struct CylinderShape {
  double radius_m = 0.0;
  double length_m = 0.0;
  Eigen::Isometry3d X_PS = Eigen::Isometry3d::Identity();
};

/// Sphere of radius `radius_m` centred on its frame S; `X_PS` is S in the part frame P.
struct SphereShape {
  double radius_m = 0.0;
  Eigen::Isometry3d X_PS = Eigen::Isometry3d::Identity();
};

/// One collision shape of a part. A part's collision geometry is a list of these, whose
/// union is the solid physics sees.
using CollisionShape = std::variant<ConvexPiece, BoxShape, CylinderShape, SphereShape>;

}  // namespace asmv::parts
