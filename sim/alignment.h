#pragma once
// Alignment completion at release: the free reference frame a released part lines up with,
// the pose it snaps into, and the further alignment frames that coincide with free reference
// frames once it has snapped (a cover resting on three posts mates with all three).
//
// Frames: W world, P the released part, F a mate frame (reference or alignment).

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "parts/frames.h"
#include "tools/base/constants.h"

namespace asmv::sim {

/// Name of the workstation (P0) in reports.
inline constexpr const char* kWorkstationName = "workstation";

/// A reference frame a released part was mated to.
struct Mate {
  int reference_owner = 0;           ///< 0 for the workstation, else the part's taught index k (Pk)
  std::string reference_owner_name;  ///< kWorkstationName or the part id
  std::string reference_frame;
  std::string alignment_frame;  ///< the released part's frame
  double distance_m = 0;        ///< between the two frames' origins at release
  double angle_rad = 0;         ///< between their z axes at release
};

/// Why no mate was found: the nearest pair of frames and how far apart they were (all empty
/// and zero when there was no pair: no alignment frame, or no free reference frame).
struct AlignmentMiss {
  std::string reference_owner_name;
  std::string reference_frame;
  std::string alignment_frame;
  double distance_m = 0;
  double angle_rad = 0;
};

/// A reference frame that is free to be mated: on the workstation or on a part in place.
struct ReferenceFrame {
  int owner = 0;           ///< 0 for the workstation, else the part's taught index k (Pk)
  std::string owner_name;  ///< kWorkstationName or the part id
  std::string frame;       ///< the frame's name
  Eigen::Isometry3d X_WF = Eigen::Isometry3d::Identity();
};

/// When frames line up. The defaults are those of the scene file (docs/formats.md).
struct AlignmentTolerances {
  /// An alignment frame lines up with a reference frame when their origins are within this
  /// distance (metres) and their z axes within `angle_rad`.
  double distance_m = 0.01;
  double angle_rad = 10.0 * kPi / 180.0;
  /// Once snapped, a further alignment frame mates too when it lies this close to a free
  /// reference frame: well under any fit clearance, well above rounding in frame poses.
  double further_distance_m = 1e-4;
  double further_angle_rad = 1e-3;
};

/// The outcome of the search.
struct AlignmentResult {
  /// The mates made, empty when nothing lined up. The first is the pair the part snapped
  /// by; the others are further alignment frames that, once snapped, coincide with free
  /// reference frames.
  std::vector<Mate> mates;
  /// The part's pose after the snap (the release pose when there is no mate), in W.
  Eigen::Isometry3d X_WP_final = Eigen::Isometry3d::Identity();
  /// The nearest pair of frames, when there is no mate.
  std::optional<AlignmentMiss> miss;
};

/// Finds the mate of a part released at `X_WP_release` with the mate frames `part_frames`
/// (X_PF; only the alignment frames are used) among `free_references`. Of the pairs (alignment
/// frame, reference frame) within `tolerances.distance_m` and `tolerances.angle_rad`, the
/// part snaps by the one whose origins are nearest (then whose z axes are nearest; then the
/// first in the order of `part_frames` and `free_references`): X_WP_final = X_WF * X_PF^-1.
/// Every further alignment frame then mates with the first reference frame not yet taken that
/// lies within the further tolerances of it; a mate's distance and angle are measured at
/// release. A reference frame is known by its owner and name: one taken is not mated again.
AlignmentResult FindMate(const std::vector<ReferenceFrame>& free_references,
                         const std::vector<parts::MateFrame>& part_frames,
                         const Eigen::Isometry3d& X_WP_release,
                         const AlignmentTolerances& tolerances = {});

}  // namespace asmv::sim
