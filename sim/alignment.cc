#include "sim/alignment.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

namespace asmv::sim {
namespace {

double AxisAngle(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const double c = std::clamp(a.linear().col(2).dot(b.linear().col(2)), -1.0, 1.0);
  return std::acos(c);
}

// A pair of frames lined up at release.
struct Candidate {
  const ReferenceFrame* reference = nullptr;
  const parts::MateFrame* alignment = nullptr;
  double distance_m = 0, angle_rad = 0;
};

// Nearer origins first, then nearer axes; an equal pair keeps the one found first.
bool Closer(const Candidate& x, const std::optional<Candidate>& y) {
  return !y || x.distance_m < y->distance_m ||
         (x.distance_m == y->distance_m && x.angle_rad < y->angle_rad);
}

Mate MateOf(const ReferenceFrame& r, const parts::MateFrame& a, double distance_m,
            double angle_rad) {
  return Mate{r.owner, r.owner_name, r.frame, a.name, distance_m, angle_rad};
}

}  // namespace

AlignmentResult FindMate(const std::vector<ReferenceFrame>& free_references,
                         const std::vector<parts::MateFrame>& part_frames,
                         const Eigen::Isometry3d& X_WP_release,
                         const AlignmentTolerances& tolerances) {
  std::optional<Candidate> best, nearest;
  for (const parts::MateFrame& a : part_frames) {
    if (a.role != parts::FrameRole::kAlignment) continue;
    const Eigen::Isometry3d X_WA = X_WP_release * a.X_PF;
    for (const ReferenceFrame& r : free_references) {
      const Candidate c{&r, &a, (X_WA.translation() - r.X_WF.translation()).norm(),
                        AxisAngle(X_WA, r.X_WF)};
      if (Closer(c, nearest)) nearest = c;
      if (c.distance_m <= tolerances.distance_m && c.angle_rad <= tolerances.angle_rad &&
          Closer(c, best))
        best = c;
    }
  }
  AlignmentResult result;
  if (!best) {
    result.X_WP_final = X_WP_release;
    result.miss = AlignmentMiss{};
    if (nearest) {
      result.miss =
          AlignmentMiss{nearest->reference->owner_name, nearest->reference->frame,
                        nearest->alignment->name, nearest->distance_m, nearest->angle_rad};
    }
    return result;
  }
  result.mates.push_back(
      MateOf(*best->reference, *best->alignment, best->distance_m, best->angle_rad));
  result.X_WP_final = best->reference->X_WF * best->alignment->X_PF.inverse();
  std::set<std::pair<int, std::string>> taken = {{best->reference->owner, best->reference->frame}};
  for (const parts::MateFrame& a : part_frames) {
    if (a.role != parts::FrameRole::kAlignment || a.name == best->alignment->name) continue;
    const Eigen::Isometry3d X_WA_final = result.X_WP_final * a.X_PF;
    for (const ReferenceFrame& r : free_references) {
      if (taken.count({r.owner, r.frame})) continue;
      if ((X_WA_final.translation() - r.X_WF.translation()).norm() >
              tolerances.further_distance_m ||
          AxisAngle(X_WA_final, r.X_WF) > tolerances.further_angle_rad) {
        continue;
      }
      const Eigen::Isometry3d X_WA_release = X_WP_release * a.X_PF;
      result.mates.push_back(MateOf(r, a,
                                    (X_WA_release.translation() - r.X_WF.translation()).norm(),
                                    AxisAngle(X_WA_release, r.X_WF)));
      taken.insert({r.owner, r.frame});
      break;
    }
  }
  return result;
}

}  // namespace asmv::sim
