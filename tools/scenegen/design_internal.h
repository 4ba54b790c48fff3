#pragma once
// Building blocks of the shipped scenes' descriptions, internal to scenegen: dimensions in
// millimetres, top-down grasps, mate frames, the workstation every shipped scene shares, and
// taught motions made of straight moves. Frames and units as in shipped_scenes.h: every
// pose and length a function returns is in metres; arguments named `_mm` are millimetres.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "parts/frames.h"
#include "tools/scenegen/shipped_scenes.h"

namespace asmv::scenegen {

/// `v_mm` millimetres in metres.
double Mm(double v_mm);
/// The point (x, y, z), given in millimetres, in metres.
Eigen::Vector3d MmPoint(double x_mm, double y_mm, double z_mm);
/// The translation by (x, y, z), given in millimetres, without rotation.
Eigen::Isometry3d At(double x_mm, double y_mm, double z_mm);

/// Taught motion: transfer and insertion speeds of the demonstrating hand, and the shortest
/// move it makes.
inline constexpr double kTransferSpeed_m_s = 0.25;
inline constexpr double kInsertSpeed_m_s = 0.05;
inline constexpr double kMinSegment_s = 0.5;
/// A vertical insertion slows down for its last stretch above the goal. The hand's tremor
/// fades over that stretch (sim/trace_synth.h), so a fit engaged over its last third or less
/// (spigots 15..20 mm, pins 25 mm) is entered with little tremor left.
inline constexpr double kInsertStretch_mm = 60;

/// A top-down grasp X_PG at (x, y, z) mm in the part frame: TCP z down, the gripper closing
/// along TCP y (robots/ur5e/ur5e_gripper.urdf), here along the part's y axis.
Eigen::Isometry3d GraspClosingAlongY(double x_mm, double y_mm, double z_mm);
/// The same, closing along the part's x axis.
Eigen::Isometry3d GraspClosingAlongX(double x_mm, double y_mm, double z_mm);

/// A mate frame X_PF at (x, y, z) mm in its part, axes as the part's.
parts::MateFrame Frame(const std::string& name, parts::FrameRole role, double x_mm, double y_mm,
                       double z_mm);

/// The shipped scenes' workstation: the 1200 x 900 x 50 mm table with its top at z = 0, the
/// robot base at the world origin on the table top at the table's back edge, its reach
/// direction (base_link +x) turned towards +y, where the assembly and the parts are.
void PlaceWorkstation(SceneDesign& design);

/// The assembly frame A in the world: 0.5 m in front of the robot base.
inline constexpr double kAssemblyY_mm = 500;
/// The pose X_WP of a part whose frame is at (x, y, z) mm in A, axes as the world's.
Eigen::Isometry3d InAssembly(double x_mm, double y_mm, double z_mm);

/// Builds the keyframes of one task: the part keeps its orientation (start and assembled
/// orientations are the same in the shipped scenes) and moves on straight segments.
class Motion {
 public:
  /// Starts at the pick, X_WP_start, at t = 0.
  explicit Motion(const Eigen::Isometry3d& X_WP_start);
  /// Straight move to `p_W` (world, metres) at `speed_m_s`; the duration is rounded up to
  /// 0.1 s, and at least kMinSegment_s. A move to where the part already is adds nothing.
  Motion& To(const Eigen::Vector3d& p_W, double speed_m_s);
  /// The part's position (world, metres) at the end of the last move.
  Eigen::Vector3d Last() const;
  /// The keyframes. Throws asmv::Error when the last move does not end at X_WP_goal.
  std::vector<PartKeyframe> Done(const Eigen::Isometry3d& X_WP_goal);

 private:
  Eigen::Matrix3d rotation_;
  std::vector<PartKeyframe> keyframes_;
};

/// `p` with its z replaced by `z` (metres).
Eigen::Vector3d WithZ(const Eigen::Vector3d& p, double z);

/// Pick, lift straight up until the part's lowest point (at z = `lowest_z_P` in its frame,
/// metres) is at `travel_bottom_z` above the table, move above the goal, go down, and insert
/// the last `stretch` (metres) slowly.
std::vector<PartKeyframe> VerticalInsertion(const ScenePartDesign& part, double lowest_z_P,
                                            double travel_bottom_z,
                                            double stretch = Mm(kInsertStretch_mm));

}  // namespace asmv::scenegen
