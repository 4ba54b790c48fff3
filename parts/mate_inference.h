#pragma once
// Mates inferred from an assembled model: for every pair of parts, where their surfaces touch
// (within a gap) with opposing normals, whether the contact is planar (faces on faces) or
// coaxial (a peg in a hole, a shaft in a bore, a prism in a notch: contact normals spread
// around a common axis), and the mate frame that goes with it. A shaft in a bore with a
// radial clearance above the gap (a clearance fit) is coaxial too: the two cylinders are
// measured (radii, axis offset) where their surfaces face each other within the clearance
// limit. Only surfaces within that reach of each other are searched (bounding-volume tree).
//
// Frames: A the assembly (the frame all meshes are given in), F the mate frame. Metres.

#include <Eigen/Geometry>
#include <vector>

#include "parts/mesh.h"
#include "tools/base/constants.h"

namespace asmv::parts {

struct MateInferenceOptions {
  /// Surfaces closer than this touch (metres): above the clearance of the fits to be found,
  /// below the distance between faces that only face each other (the teeth of meshing
  /// gears stand 0.19 mm apart in the IndustReal set).
  double contact_gap_m = 1e-4;
  /// A shaft in a bore is a coaxial mate up to this radial clearance (metres), whether they
  /// touch or not: below 1 mm, so that parts 1 mm apart are not mated; above the 0.5 mm of
  /// the IndustReal gears on their shafts.
  double max_fit_clearance_m = 7.5e-4;
  /// Touching surfaces must face each other: their normals opposite within this angle.
  double normal_angle_rad = 10.0 * kPi / 180.0;
  /// Surfaces are sampled at this spacing (metres); 0: 1/60 of the pair's smaller largest
  /// bounding-box edge.
  double sample_spacing_m = 0;
  /// Contacts of less area than this fraction of the smaller part's squared largest edge are
  /// left out (edges and corners that graze).
  double min_area_fraction = 1e-4;
};

enum class MateKind {
  kPlanar,   ///< faces on faces: z of the frame along the contact normal
  kCoaxial,  ///< around a common axis: z of the frame along it
};

/// "planar" or "coaxial".
const char* MateKindName(MateKind kind);

/// One inferred mate between two parts, with its evidence.
struct InferredMate {
  int carrier = 0;  ///< index of the part that carries (the reference frame goes on it)
  int placed = 0;   ///< index of the part placed onto it (the alignment frame)
  MateKind kind = MateKind::kPlanar;
  /// The mate frame in A: origin at the contact's centre (planar) or on the axis at the
  /// contact's middle (coaxial); z along the contact normal or the axis, pointing from the
  /// carrier towards the placed part (the way the placed part leaves); x the assembly's x
  /// projected onto the plane normal to z (its y when x is too close to z).
  Eigen::Isometry3d X_AF = Eigen::Isometry3d::Identity();
  /// Area in touch, m^2: the smaller of the two parts' sampled surface areas within the gap.
  double contact_area_m2 = 0;
  /// Largest and mean distance between the surfaces over the contact, metres.
  double max_gap_m = 0;
  double mean_gap_m = 0;
  /// Coaxial: mean distance of the contact from the axis, metres (0 for planar); for a
  /// clearance fit, the radius of the inner cylinder (the shaft).
  double radius_m = 0;
  /// A clearance fit: the mate is a shaft in a bore measured within the clearance limit
  /// (the contact fields above then describe the contact within the gap, if any).
  bool clearance_fit = false;
  /// Clearance fit: radius of the outer cylinder (the bore), the radial clearance (bore
  /// radius less shaft radius), the distance between the two cylinders' axes, and the area
  /// of the narrower of the two facing cylinder bands. Metres, m^2.
  double outer_radius_m = 0;
  double clearance_m = 0;
  double axis_offset_m = 0;
  double fit_area_m2 = 0;
};

/// The mates of the parts `meshes_A` (closed meshes, all in the assembly frame A), pairs in
/// index order (i < j), at most one per pair. Coaxial when, for one of the principal
/// directions of the contact normals, nine tenths of the contact area have normals
/// perpendicular to it or along it (within the normal angle), at least 5% perpendicular and
/// pointing more than one way around it (a bore, a notch; not the two faces of a slot).
/// Otherwise coaxial when the surfaces within the fit clearance of each other hold a
/// clearance fit: for one principal direction of their normals, the facing bands of both
/// parts perpendicular to it are cylinders about one axis (nine tenths of each band's area
/// with radial normals and within 5% of the band's mean radius, the band going at least
/// three quarters of the way round), the one inside, the other outside, radial clearance
/// and axis offset within the limit. Else planar along the dominant contact normal. The
/// carrier is the part below for a planar contact normal within 45 degrees of A's z, else
/// the part whose centre of volume is lower along z (then the larger; then the lower index).
std::vector<InferredMate> InferMates(const std::vector<TriangleMesh>& meshes_A,
                                     const MateInferenceOptions& options = {});

}  // namespace asmv::parts
