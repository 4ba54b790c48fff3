#pragma once
// Internal to robots/: the closed-form inverse kinematics of arms shaped like Universal
// Robots' (six revolute joints: the first two axes meet at right angles, the next three are
// parallel, then two wrist axes meeting the previous one at right angles). Up to 8 solutions
// per pose: shoulder left/right, elbow up/down, wrist flipped or not.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <vector>

namespace asmv::robots {
class KinematicChain;
}

namespace asmv::robots::internal {

/// The chain as a standard DH table (T_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)) with
/// d1 = d2 = d3 = d6 = 0, a1 = a4 = a5 = a6 = 0, alpha = pi/2, 0, 0, pi/2, -pi/2, 0, between
/// fixed frames: X_RG = X_R0 * T_1 ... T_6 * X_6G, theta_i = sign_i * q_i + offset_i.
struct UrWrist {
  Eigen::Isometry3d X_R0 = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_6G = Eigen::Isometry3d::Identity();
  double a2 = 0, a3 = 0, d4 = 0, d5 = 0;
  std::array<double, 6> sign{};
  std::array<double, 6> offset{};
};

/// The chain's UR-type geometry, read from its joint axes at q = 0 and checked against its
/// forward kinematics at random configurations; nullptr when the chain is not of that type.
std::shared_ptr<const UrWrist> FitUrWrist(const KinematicChain& chain);

/// Every closed-form solution for X_RG (chain joint values, each joint within (-pi, pi] of
/// its offset; not checked against limits). At the wrist singularity (wrist axes 4 and 6 in
/// line) the last joint takes the value `q6_hint`.
std::vector<Eigen::VectorXd> UrWristSolutions(const UrWrist& ur, const Eigen::Isometry3d& X_RG,
                                              double q6_hint);

}  // namespace asmv::robots::internal
