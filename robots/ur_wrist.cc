#include "robots/ur_wrist.h"

#include <cmath>

#include "robots/kinematics.h"
#include "tools/base/constants.h"

namespace asmv::robots::internal {
namespace {

// Axes count as parallel, perpendicular or meeting within this (URDFs round pi/2 to 1e-10).
constexpr double kGeometry = 1e-7;
// The fitted table must reproduce the chain's poses to this; IK polishes the rest.
constexpr double kFit = 1e-6;

Eigen::Isometry3d Dh(double theta, double d, double a, double alpha) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = Eigen::Vector3d(a * std::cos(theta), a * std::sin(theta), d);
  return X;
}

constexpr std::array<double, 6> kAlpha = {kPi / 2, 0, 0, kPi / 2, -kPi / 2, 0};

Eigen::Isometry3d Forward(const UrWrist& ur, const std::array<double, 6>& theta) {
  const std::array<double, 6> d = {0, 0, 0, ur.d4, ur.d5, 0};
  const std::array<double, 6> a = {0, ur.a2, ur.a3, 0, 0, 0};
  Eigen::Isometry3d X = ur.X_R0;
  for (int i = 0; i < 6; ++i) X = X * Dh(theta[i], d[i], a[i], kAlpha[i]);
  return X * ur.X_6G;
}

struct Line {
  Eigen::Vector3d point;
  Eigen::Vector3d direction;
};

// The point where two lines meet (the midpoint of their closest points), or false.
bool Meet(const Line& l1, const Line& l2, Eigen::Vector3d* point) {
  const Eigen::Vector3d n = l1.direction.cross(l2.direction);
  if (n.norm() < kGeometry) return false;
  const Eigen::Vector3d w = l2.point - l1.point;
  const double t1 = w.cross(l2.direction).dot(n) / n.squaredNorm();
  const double t2 = w.cross(l1.direction).dot(n) / n.squaredNorm();
  const Eigen::Vector3d p1 = l1.point + t1 * l1.direction;
  const Eigen::Vector3d p2 = l2.point + t2 * l2.direction;
  if ((p1 - p2).norm() > kGeometry) return false;
  *point = 0.5 * (p1 + p2);
  return true;
}

// Angle from a to b about axis (all unit, a and b perpendicular to axis).
double AngleAbout(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& axis) {
  return std::atan2(a.cross(b).dot(axis), a.dot(b));
}

}  // namespace

std::shared_ptr<const UrWrist> FitUrWrist(const KinematicChain& chain) {
  if (chain.num_joints() != 6) return nullptr;
  for (int j : chain.joint_indices()) {
    const JointType type = chain.model().joints()[j].type;
    if (type != JointType::kRevolute && type != JointType::kContinuous) return nullptr;
  }
  // Joint axis lines at q = 0 from the Jacobian: w = z and v = z x (p_G - p), so that
  // p_G + z x v lies on the axis.
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  Eigen::Isometry3d X_RG0;
  Jacobian J;
  chain.PoseAndJacobian(zero, &X_RG0, &J);
  std::array<Line, 6> axis;
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d z = J.col(i).tail<3>();
    if (std::abs(z.norm() - 1) > kGeometry) return nullptr;
    axis[i] = {X_RG0.translation() + z.cross(J.col(i).head<3>()), z};
  }
  auto parallel = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return a.cross(b).norm() < kGeometry;
  };
  auto perpendicular = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::abs(a.dot(b)) < kGeometry;
  };
  if (!perpendicular(axis[0].direction, axis[1].direction) ||
      !parallel(axis[1].direction, axis[2].direction) ||
      !parallel(axis[1].direction, axis[3].direction) ||
      !perpendicular(axis[3].direction, axis[4].direction) ||
      !perpendicular(axis[4].direction, axis[5].direction)) {
    return nullptr;
  }

  UrWrist ur;
  // DH z axes: the joint axes, the parallel ones turned to agree with z1.
  std::array<Eigen::Vector3d, 7> z;
  for (int i = 0; i < 6; ++i) {
    ur.sign[i] = (i == 2 || i == 3) && axis[i].direction.dot(axis[1].direction) < 0 ? -1 : 1;
    z[i] = ur.sign[i] * axis[i].direction;
  }
  z[6] = z[5];
  std::array<Eigen::Vector3d, 7> o;  // DH frame origins
  std::array<Eigen::Vector3d, 7> x;  // DH x axes
  if (!Meet(axis[0], axis[1], &o[1])) return nullptr;
  o[0] = o[1];
  x[1] = z[0].cross(z[1]).normalized();
  x[0] = x[1];
  // Frames 2 and 3 in the plane through o1 normal to the parallel axes (d2 = d3 = 0).
  o[2] = axis[2].point + (o[1] - axis[2].point).dot(z[1]) * z[1];
  o[3] = axis[3].point + (o[1] - axis[3].point).dot(z[1]) * z[1];
  ur.a2 = (o[2] - o[1]).norm();
  ur.a3 = (o[3] - o[2]).norm();
  if (ur.a2 < kGeometry || ur.a3 < kGeometry) return nullptr;
  x[2] = (o[2] - o[1]) / ur.a2;
  x[3] = (o[3] - o[2]) / ur.a3;
  if (!Meet(axis[3], axis[4], &o[4]) || !Meet(axis[4], axis[5], &o[5])) return nullptr;
  ur.d4 = (o[4] - o[3]).dot(z[3]);
  ur.d5 = (o[5] - o[4]).dot(z[4]);
  x[4] = z[3].cross(z[4]).normalized();
  x[5] = z[5].cross(z[4]).normalized();
  x[6] = x[5];
  o[6] = o[5];
  for (int i = 0; i < 6; ++i) ur.offset[i] = AngleAbout(x[i], x[i + 1], z[i]);

  ur.X_R0.linear().col(0) = x[0];
  ur.X_R0.linear().col(1) = z[0].cross(x[0]);
  ur.X_R0.linear().col(2) = z[0];
  ur.X_R0.translation() = o[0];
  Eigen::Isometry3d X_R6 = Eigen::Isometry3d::Identity();
  X_R6.linear().col(0) = x[6];
  X_R6.linear().col(1) = z[6].cross(x[6]);
  X_R6.linear().col(2) = z[6];
  X_R6.translation() = o[6];
  ur.X_6G = X_R6.inverse() * X_RG0;

  // The table must reproduce the chain (this also catches any sign left wrong above).
  std::uint64_t state = 12345;
  for (int trial = 0; trial < 8; ++trial) {
    Eigen::VectorXd q(6);
    std::array<double, 6> theta;
    for (int i = 0; i < 6; ++i) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      q[i] = (static_cast<double>(state >> 11) * 0x1.0p-53 - 0.5) * 2 * kPi;
      theta[i] = ur.sign[i] * q[i] + ur.offset[i];
    }
    const Eigen::Isometry3d expected = chain.Pose(q);
    const Eigen::Isometry3d fitted = Forward(ur, theta);
    if ((expected.matrix() - fitted.matrix()).cwiseAbs().maxCoeff() > kFit) return nullptr;
  }
  return std::make_shared<const UrWrist>(ur);
}

std::vector<Eigen::VectorXd> UrWristSolutions(const UrWrist& ur, const Eigen::Isometry3d& X_RG,
                                              double q6_hint) {
  std::vector<Eigen::VectorXd> solutions;
  const Eigen::Isometry3d X_06 = ur.X_R0.inverse() * X_RG * ur.X_6G.inverse();
  const Eigen::Vector3d p = X_06.translation();  // origin 5 (d6 = 0)
  // Shoulder: origin 5 lies d4 along z1 = (sin t1, -cos t1, 0) from the first axis.
  const double r = std::hypot(p.x(), p.y());
  if (r < std::abs(ur.d4) || r == 0) return solutions;
  const double phi = std::atan2(p.y(), p.x());
  const double psi = std::asin(ur.d4 / r);
  for (double t1 : {phi + psi, phi + kPi - psi}) {
    const Eigen::Vector3d z1(std::sin(t1), -std::cos(t1), 0);
    // Wrist 2: the tool axis z6 makes the angle t5 with z1.
    const double c5 = std::clamp(X_06.linear().col(2).dot(z1), -1.0, 1.0);
    for (double t5 : {std::acos(c5), -std::acos(c5)}) {
      const double s5 = std::sin(t5);
      // Wrist 3: z1 seen in frame 6 is (s5 cos t6, -s5 sin t6, cos t5).
      const Eigen::Vector3d z1_6 = X_06.linear().transpose() * z1;
      const double t6 = std::abs(s5) < 1e-12 ? ur.sign[5] * q6_hint + ur.offset[5]
                                             : std::atan2(-z1_6.y() / s5, z1_6.x() / s5);
      // The planar part: frame 4 in frame 1, and origin 3 = X_14 * (0, -d4, 0).
      const Eigen::Isometry3d X_14 = (Dh(t1, 0, 0, kAlpha[0])).inverse() * X_06 *
                                     Dh(t6, 0, 0, kAlpha[5]).inverse() *
                                     Dh(t5, ur.d5, 0, kAlpha[4]).inverse();
      const Eigen::Vector3d p13 = X_14 * Eigen::Vector3d(0, -ur.d4, 0);
      const double c3 =
          (p13.head<2>().squaredNorm() - ur.a2 * ur.a2 - ur.a3 * ur.a3) / (2 * ur.a2 * ur.a3);
      if (std::abs(c3) > 1 + 1e-12) continue;
      for (double t3 :
           {std::acos(std::clamp(c3, -1.0, 1.0)), -std::acos(std::clamp(c3, -1.0, 1.0))}) {
        const double t2 = std::atan2(p13.y(), p13.x()) -
                          std::atan2(ur.a3 * std::sin(t3), ur.a2 + ur.a3 * std::cos(t3));
        const double t234 = std::atan2(X_14.linear()(1, 0), X_14.linear()(0, 0));
        const std::array<double, 6> theta = {t1, t2, t3, t234 - t2 - t3, t5, t6};
        Eigen::VectorXd q(6);
        for (int i = 0; i < 6; ++i) {
          q[i] = std::remainder((theta[i] - ur.offset[i]) * ur.sign[i], 2 * kPi);
        }
        solutions.push_back(q);
      }
    }
  }
  return solutions;
}

}  // namespace asmv::robots::internal
