#include "tools/scenegen/design_internal.h"

#include <algorithm>
#include <cmath>

#include "tools/base/constants.h"
#include "tools/base/error.h"

namespace asmv::scenegen {

using Eigen::Isometry3d;
using Eigen::Vector3d;
using parts::FrameRole;
using parts::MateFrame;

// Every dimension of the shipped scenes is written in millimetres and converted here, once.
constexpr double kMetresPerMm = 1e-3;
double Mm(double v) { return v * kMetresPerMm; }
Vector3d MmPoint(double x, double y, double z) { return Vector3d(Mm(x), Mm(y), Mm(z)); }

Isometry3d At(double x_mm, double y_mm, double z_mm) {
  Isometry3d X = Isometry3d::Identity();
  X.translation() = MmPoint(x_mm, y_mm, z_mm);
  return X;
}

Isometry3d GraspClosingAlongY(double x_mm, double y_mm, double z_mm) {
  Isometry3d X = At(x_mm, y_mm, z_mm);
  X.linear() = Eigen::AngleAxisd(kPi, Vector3d::UnitX()).toRotationMatrix();
  return X;
}
Isometry3d GraspClosingAlongX(double x_mm, double y_mm, double z_mm) {
  Isometry3d X = At(x_mm, y_mm, z_mm);
  X.linear() =
      (Eigen::AngleAxisd(kPi / 2, Vector3d::UnitZ()) * Eigen::AngleAxisd(kPi, Vector3d::UnitX()))
          .toRotationMatrix();
  return X;
}

MateFrame Frame(const std::string& name, FrameRole role, double x_mm, double y_mm, double z_mm) {
  return MateFrame{name, role, At(x_mm, y_mm, z_mm)};
}

void PlaceWorkstation(SceneDesign& design) {
  design.table_size_m = MmPoint(1200, 900, 50);
  design.X_WT = At(0, 300, -25);  // top surface at z = 0, the robot at its back edge
  design.X_WR = Isometry3d::Identity();
  design.X_WR.linear() = Eigen::AngleAxisd(kPi / 2, Vector3d::UnitZ()).toRotationMatrix();
}

Isometry3d InAssembly(double x_mm, double y_mm, double z_mm) {
  return At(x_mm, y_mm + kAssemblyY_mm, z_mm);
}

Motion::Motion(const Isometry3d& X_WP_start) : rotation_(X_WP_start.linear()) {
  keyframes_.push_back({0.0, X_WP_start});
}

Motion& Motion::To(const Vector3d& p_W, double speed_m_s) {
  const PartKeyframe& last = keyframes_.back();
  const double distance = (p_W - last.X_WP.translation()).norm();
  if (distance == 0) return *this;  // already there
  const double duration =
      std::ceil(std::max(kMinSegment_s, distance / speed_m_s) * 10.0 - 1e-9) / 10.0;
  Isometry3d X = Isometry3d::Identity();
  X.linear() = rotation_;
  X.translation() = p_W;
  keyframes_.push_back({std::round((last.t_s + duration) * 10.0) / 10.0, X});
  return *this;
}

Vector3d Motion::Last() const { return keyframes_.back().X_WP.translation(); }

std::vector<PartKeyframe> Motion::Done(const Isometry3d& X_WP_goal) {
  if ((Last() - X_WP_goal.translation()).norm() > 1e-12) {
    throw Error("scenegen: a taught motion does not end at the assembled pose");
  }
  return keyframes_;
}

Vector3d WithZ(const Vector3d& p, double z) { return Vector3d(p.x(), p.y(), z); }

std::vector<PartKeyframe> VerticalInsertion(const ScenePartDesign& part, double lowest_z_P,
                                            double travel_bottom_z, double stretch) {
  const Vector3d start = part.X_WP_start.translation();
  const Vector3d goal = part.X_WP_assembled.translation();
  const double travel_z = travel_bottom_z - lowest_z_P;
  Motion motion(part.X_WP_start);
  motion.To(WithZ(start, travel_z), kTransferSpeed_m_s)
      .To(WithZ(goal, travel_z), kTransferSpeed_m_s)
      .To(WithZ(goal, goal.z() + stretch), kTransferSpeed_m_s)
      .To(goal, kInsertSpeed_m_s);
  return motion.Done(part.X_WP_assembled);
}

}  // namespace asmv::scenegen
