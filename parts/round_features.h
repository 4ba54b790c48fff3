#pragma once
// Round features of a part: cylinders (a shaft, a hub, a gear's tooth tips all round) found
// from the mesh's surface, with their axis, radius and extent; and the fit of an axis to
// surface samples whose normals spread around it, shared with mate inference.
//
// Frames: the mesh's own (normally the part frame P; the assembly frame A for mate
// inference). Metres.

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "parts/mesh.h"
#include "tools/base/constants.h"

namespace asmv::parts {

/// A piece of surface: a point on it, its outward unit normal, the area it stands for (m^2).
struct SurfaceSample {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double w = 0;
};

/// The rotation whose z is unit `z` and whose x is the frame's x projected onto the plane
/// normal to z (its y when x lies within about 6 degrees of z).
Eigen::Matrix3d FrameAxesAbout(const Eigen::Vector3d& z);

/// The point of the plane through the origin normal to `R`'s z nearest, in least squares, to
/// the lines along the samples' normals (projected into that plane), in the plane's (x, y)
/// coordinates (along R's x and y, metres). `spread`, if given, gets the smaller eigenvalue
/// of the normals' in-plane scatter per unit of the samples' area (0 when they all point one
/// way: the point is then not fixed; a full cylinder gives 0.5).
Eigen::Vector2d FitAxisPoint(const std::vector<SurfaceSample>& band, const Eigen::Matrix3d& R,
                             double* spread = nullptr);

/// Normals around an axis must spread at least this much (FitAxisPoint's `spread`) for the
/// axis to be fixed by them: a slot's two parallel faces give 0, a notch's four faces or a
/// bore 0.5. Shared by round features and coaxial mates.
inline constexpr double kMinSpread = 0.1;
/// The share of a band's (or a contact's) area that must agree with the round reading of it:
/// nine tenths.
inline constexpr double kMinConsistentShare = 0.9;

/// A band of surface measured as a cylinder about an axis.
struct CylinderBand {
  double radius_m = 0;  ///< area-weighted mean distance of the samples from the axis
  int outward = 0;      ///< +1: normals point away from the axis (a shaft), -1: towards (a bore)
};

/// `band` measured as a cylinder about the axis along `R`'s z through the point `c` (plane
/// coordinates of R, as FitAxisPoint gives): nine tenths of its area within 5% of the mean
/// radius and with normals radial within `cos_limit` (all one way), covering at least 9 of
/// 12 equal sectors around the axis. Nullopt otherwise.
std::optional<CylinderBand> MeasureCylinderBand(const std::vector<SurfaceSample>& band,
                                                const Eigen::Matrix3d& R, const Eigen::Vector2d& c,
                                                double cos_limit);

struct RoundFeatureOptions {
  /// A surface is around an axis when its normal is within this angle of perpendicular to it,
  /// and radial when within this angle of pointing away from it.
  double normal_angle_rad = 10.0 * kRadPerDeg;
  /// Features of less surface area than this are left out (m^2): a 5 x 5 mm pad's worth.
  double min_area_m2 = 25e-6;
};

/// An outward cylinder of a mesh: the surface facing away from an axis at one radius, all
/// round it.
struct RoundFeature {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, the mesh's frame
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< on the axis, the mesh's frame, metres
  double radius_m = 0;        ///< area-weighted mean distance of its triangles' centroids
  double max_radius_m = 0;    ///< the farthest of its vertices from the axis
  double lo_m = 0, hi_m = 0;  ///< its extent along `axis`, measured from `point`, metres
  double area_m2 = 0;
};

/// The outward cylinders of `mesh` about each of `axes` (unit vectors in the mesh's frame;
/// directions within about 1 degree of one before are skipped): the triangles whose normals
/// are perpendicular to the axis fix the axis's position (FitAxisPoint; none when their
/// normals do not spread around it), those of them facing away from it are grouped by
/// radius (a group ends where the next triangle's centroid lies more than 5% nearer the axis),
/// and each group that MeasureCylinderBand accepts and that has at least
/// `options.min_area_m2` is a feature. In the order of `axes`, then of radius, outermost
/// first.
std::vector<RoundFeature> FindRoundFeatures(const TriangleMesh& mesh,
                                            const std::vector<Eigen::Vector3d>& axes,
                                            const RoundFeatureOptions& options = {});

/// Where the line through `origin` along unit `direction` enters and leaves `mesh` (both in
/// the mesh's frame): the smallest and largest line parameter (metres) at which it crosses a
/// triangle, with those triangles' unit normals; nullopt when it misses the mesh.
struct LineCrossing {
  double t_min = 0, t_max = 0;
  Eigen::Vector3d n_min = Eigen::Vector3d::Zero(), n_max = Eigen::Vector3d::Zero();
};
std::optional<LineCrossing> CrossMesh(const TriangleMesh& mesh, const Eigen::Vector3d& origin,
                                      const Eigen::Vector3d& direction);

}  // namespace asmv::parts
