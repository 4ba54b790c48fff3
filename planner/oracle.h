#pragma once
// The planner's only view of geometry: an oracle that says whether one part must come
// before another, and why.

#include <array>
#include <optional>
#include <string>

#include "planner/part_index.h"

namespace asmv::planner {

/// Why a direct precedence constraint PC(Pi, Pj) holds.
enum class Reason {
  kMate,        ///< Pj was aligned to a reference frame on Pi.
  kPartSweep,   ///< Pi's taught motion passes through Pj at Pj's final pose.
  kRobotSweep,  ///< the gripper or arm passes through Pj's final pose during Pi's task.
  kGiven,       ///< stated by the user (a precedence file), not derived from geometry.
};

/// "mate", "part-sweep", "robot-sweep", "given".
const char* ReasonName(Reason reason);

/// Where a sweep found the overlap behind a kPartSweep or kRobotSweep constraint.
struct SweepHit {
  int sample = -1;                  ///< index of the trace sample where the overlap starts
  double time_s = 0;                ///< time of that sample, seconds
  std::array<double, 3> point_W{};  ///< contact point in the world frame, metres
  double depth_m = 0;               ///< penetration depth, metres
  std::string moving_body;          ///< what moved: the part, "gripper" or a robot link name
};

/// The oracle's answer for one pair of parts.
struct DirectAnswer {
  bool holds = false;              ///< PC(Pi, Pj) holds directly
  Reason reason = Reason::kGiven;  ///< meaningful when `holds`
  std::string detail;              ///< free-form, for reports ("peg.alignment -> block.hole_a")
  std::optional<SweepHit> hit;     ///< set for sweep reasons
};

/// Geometric reasoning about pairs of parts in the taught order.
class GeometricOracle {
 public:
  virtual ~GeometricOracle() = default;
  /// Whether PC(Pi, Pj) holds directly, for 0 <= i < j <= n (i = 0 is the workstation).
  virtual DirectAnswer Check(PartIndex i, PartIndex j) = 0;
};

}  // namespace asmv::planner
