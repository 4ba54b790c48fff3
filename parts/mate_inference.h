#pragma once
// Mates inferred from an assembled model: for every pair of parts, where their surfaces touch
// (within a gap) with opposing normals, whether the contact is planar (faces on faces) or
// coaxial (a peg in a hole, a shaft in a bore, a prism in a notch: contact normals spread
// around a common axis), and the mate frame that goes with it.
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
  /// Coaxial: mean distance of the contact from the axis, metres (0 for planar).
  double radius_m = 0;
};

/// The mates of the parts `meshes_A` (closed meshes, all in the assembly frame A), pairs in
/// index order (i < j), at most one per pair. Coaxial when, for one of the principal
/// directions of the contact normals, nine tenths of the contact area have normals
/// perpendicular to it or along it (within the normal angle), at least 5% perpendicular and
/// pointing more than one way around it (a bore, a notch; not the two faces of a slot);
/// else planar along the dominant contact normal. The carrier is
/// the part below for a contact normal within 45 degrees of A's z, else the part whose
/// centre of volume is lower along z (then the larger; then the lower index).
std::vector<InferredMate> InferMates(const std::vector<TriangleMesh>& meshes_A,
                                     const MateInferenceOptions& options = {});

}  // namespace asmv::parts
