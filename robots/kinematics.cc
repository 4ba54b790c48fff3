#include "robots/kinematics.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "tools/base/error.h"
#include "robots/ur_wrist.h"
#include "tools/base/constants.h"

namespace asmv::robots {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
// Damping added to the residual-dependent term of Levenberg-Marquardt: keeps the normal
// equations solvable at singular configurations without slowing convergence elsewhere.
constexpr double kBaseDamping = 1e-9;
// Solutions whose joint values differ by less than this (rad or m) count as one.
constexpr double kDistinctSolution = 1e-6;

// SplitMix64: a small portable generator, so that seeds are the same on every platform.
class SeedGenerator {
 public:
  explicit SeedGenerator(std::uint64_t seed) : state_(seed) {}
  double Uniform(double lo, double hi) {
    state_ += 0x9e3779b97f4a7c15ULL;
    std::uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    const double unit = static_cast<double>(z >> 11) * 0x1.0p-53;
    return lo + (hi - lo) * unit;
  }

 private:
  std::uint64_t state_;
};

struct Residual {
  Eigen::Matrix<double, 6, 1> e;  // [p_target - p; rotation vector of R_target R^T], in R
  double position_m = 0.0;
  double orientation_rad = 0.0;
  double energy = 0.0;  // e.e / 2
};

Residual ComputeResidual(const Eigen::Isometry3d& X_RG, const Eigen::Isometry3d& target) {
  Residual r;
  r.e.head<3>() = target.translation() - X_RG.translation();
  Eigen::Quaterniond dq(Eigen::Matrix3d(target.linear() * X_RG.linear().transpose()));
  if (dq.w() < 0) dq.coeffs() = -dq.coeffs();
  const double sin_half = dq.vec().norm();
  const double angle = 2.0 * std::atan2(sin_half, dq.w());
  r.e.tail<3>() = sin_half > 0 ? Eigen::Vector3d(dq.vec() * (angle / sin_half))
                               : Eigen::Vector3d(2.0 * dq.vec());
  r.position_m = r.e.head<3>().norm();
  r.orientation_rad = angle;
  r.energy = 0.5 * r.e.squaredNorm();
  return r;
}

struct Attempt {
  Eigen::VectorXd q;
  Residual residual;
  bool converged = false;
};

bool Converged(const Residual& r, const IkOptions& options) {
  return r.position_m <= options.position_tolerance_m &&
         r.orientation_rad <= options.orientation_tolerance_rad;
}

Eigen::VectorXd Clamp(const KinematicChain& chain, const Eigen::VectorXd& q) {
  return q.cwiseMax(chain.lower()).cwiseMin(chain.upper());
}

// Levenberg-Marquardt from q0 with the damping E + kBaseDamping (E the residual energy, after
// Sugihara 2011), steps projected onto the joint limits and rejected when they increase E.
Attempt Descend(const KinematicChain& chain, const Eigen::Isometry3d& target,
                const Eigen::VectorXd& q0, const IkOptions& options) {
  const int n = chain.num_joints();
  Attempt a;
  a.q = Clamp(chain, q0);
  Eigen::Isometry3d X_RG;
  Jacobian J(6, n);
  chain.PoseAndJacobian(a.q, &X_RG, &J);
  a.residual = ComputeResidual(X_RG, target);
  double damping_scale = 1.0;
  Eigen::MatrixXd A(n, n);
  Eigen::VectorXd g(n);
  Eigen::VectorXd q_new(n);
  Jacobian J_new(6, n);
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    if (Converged(a.residual, options)) break;
    const double lambda = (a.residual.energy + kBaseDamping) * damping_scale;
    // A joint whose step would cross its limit stops at the limit, and the remaining joints
    // are solved again for what it leaves of the residual (plain clamping stalls there).
    Eigen::VectorXd dq = Eigen::VectorXd::Zero(n);
    Eigen::Matrix<double, 6, 1> e = a.residual.e;
    Jacobian J_free = J;
    std::vector<bool> at_limit(n, false);
    for (int pass = 0; pass <= n; ++pass) {
      A.noalias() = J_free.transpose() * J_free;
      A.diagonal().array() += lambda;
      g.noalias() = J_free.transpose() * e;
      const Eigen::VectorXd step = A.ldlt().solve(g);
      bool clipped = false;
      for (int i = 0; i < n; ++i) {
        const double wanted = a.q[i] + step[i];
        if (!at_limit[i] && (wanted > chain.upper()[i] || wanted < chain.lower()[i])) {
          dq[i] = std::clamp(wanted, chain.lower()[i], chain.upper()[i]) - a.q[i];
          e -= J.col(i) * dq[i];
          J_free.col(i).setZero();
          at_limit[i] = clipped = true;
        }
      }
      if (!clipped) {
        for (int i = 0; i < n; ++i) {
          if (!at_limit[i]) dq[i] = step[i];
        }
        break;
      }
    }
    q_new = Clamp(chain, a.q + dq);
    if ((q_new - a.q).squaredNorm() < 1e-30) break;  // no progress possible (limits, minimum)
    chain.PoseAndJacobian(q_new, &X_RG, &J_new);
    const Residual r_new = ComputeResidual(X_RG, target);
    if (r_new.energy < a.residual.energy) {
      a.q = q_new;
      a.residual = r_new;
      J = J_new;
      damping_scale = std::max(1.0, damping_scale * 0.1);
    } else {
      damping_scale *= 10.0;
      if (damping_scale > 1e12) break;
    }
  }
  a.converged = Converged(a.residual, options);
  return a;
}

bool IsPrismatic(const KinematicChain& chain, int variable) {
  return chain.model().joints()[chain.joint_indices()[variable]].type == JointType::kPrismatic;
}

// Moves each revolute joint by whole turns towards `reference`, to the nearest value within
// its limits; false when some joint has none.
bool NearestTurns(const KinematicChain& chain, Eigen::VectorXd* q,
                  const Eigen::VectorXd& reference) {
  for (int i = 0; i < chain.num_joints(); ++i) {
    if (IsPrismatic(chain, i)) continue;
    const double k0 = std::round((reference[i] - (*q)[i]) / kTwoPi);
    double best = std::numeric_limits<double>::quiet_NaN();
    for (double k : {0.0, k0 - 2, k0 - 1, k0, k0 + 1, k0 + 2}) {
      const double candidate = (*q)[i] + k * kTwoPi;
      if (candidate < chain.lower()[i] || candidate > chain.upper()[i]) continue;
      if (std::isnan(best) || std::abs(candidate - reference[i]) < std::abs(best - reference[i])) {
        best = candidate;
      }
    }
    if (std::isnan(best)) return false;
    (*q)[i] = best;
  }
  return true;
}

// Uniform within the limits ([-pi, pi] for an unbounded joint).
Eigen::VectorXd RandomStart(const KinematicChain& chain, SeedGenerator& generator) {
  Eigen::VectorXd start(chain.num_joints());
  for (int i = 0; i < chain.num_joints(); ++i) {
    const bool bounded = std::isfinite(chain.lower()[i]) && std::isfinite(chain.upper()[i]);
    start[i] = bounded ? generator.Uniform(chain.lower()[i], chain.upper()[i])
                       : generator.Uniform(-kTwoPi / 2, kTwoPi / 2);
  }
  return start;
}

// Rejects a pose that is not finite or whose rotation is far from one, and returns it with
// the rotation made exactly orthonormal (poses read from files carry rounded quaternions).
Eigen::Isometry3d CheckedPose(const KinematicChain& chain, const Eigen::Isometry3d& X,
                              const std::string& what) {
  if (!X.matrix().allFinite()) {
    throw Error(chain.model().source() + ": " + what + " is not finite (NaN or infinity)");
  }
  const double deviation =
      (X.linear().transpose() * X.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (deviation > 1e-3) {
    throw Error(chain.model().source() + ": " + what + " has a rotation that is not orthonormal");
  }
  Eigen::Isometry3d out = X;
  out.linear() = Eigen::Quaterniond(Eigen::Matrix3d(X.linear())).normalized().toRotationMatrix();
  return out;
}

}  // namespace

KinematicChain::KinematicChain(const RobotModel& model, const std::string& base_link,
                               const std::string& tip_link, const Eigen::Isometry3d& X_EG)
    : model_(model), base_link_(base_link), tip_link_(tip_link), X_EG_(X_EG) {
  base_index_ = model.LinkIndex(base_link);
  const int tip_index = model.LinkIndex(tip_link);
  if (!X_EG.matrix().allFinite()) {
    throw Error(model.source() + ": the tool frame on '" + tip_link + "' is not finite");
  }
  // Walk up from the tip to the base.
  std::vector<int> path;  // joints, tip first
  int link = tip_index;
  while (link != base_index_) {
    const int joint = model.links()[link].parent_joint;
    if (joint < 0) {
      std::string up;
      for (int l = tip_index;; l = model.joints()[model.links()[l].parent_joint].parent_link) {
        up = model.links()[l].name + (up.empty() ? "" : " -> " + up);
        if (model.links()[l].parent_joint < 0) break;
      }
      throw Error(model.source() + ": no chain from base link '" + base_link + "' to tip link '" +
                  tip_link + "': '" + base_link + "' is not an ancestor of '" + tip_link +
                  "' (root to tip: " + up + ")");
    }
    path.push_back(joint);
    link = model.joints()[joint].parent_link;
  }
  std::reverse(path.begin(), path.end());

  for (int j : path) {
    const Joint& joint = model.joints()[j];
    if (joint.position_index >= 0) joint_indices_.push_back(j);
  }
  lower_.resize(num_joints());
  upper_.resize(num_joints());
  for (int i = 0; i < num_joints(); ++i) {
    lower_[i] = model.joints()[joint_indices_[i]].lower;
    upper_[i] = model.joints()[joint_indices_[i]].upper;
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int j : path) {
    const Joint& joint = model.joints()[j];
    X = X * joint.X_PJ;
    if (!joint.is_movable()) continue;
    Step step;
    step.X_before = X;
    step.axis = joint.axis_J;
    step.prismatic = joint.type == JointType::kPrismatic;
    const int master = joint.mimic ? joint.mimic->master_joint : j;
    const auto found = std::find(joint_indices_.begin(), joint_indices_.end(), master);
    if (found == joint_indices_.end()) {
      throw Error(model.source() + ": joint '" + joint.name + "' on the chain from '" + base_link +
                  "' to '" + tip_link + "' mimics '" + model.joints()[master].name +
                  "', which is not on that chain");
    }
    step.variable = static_cast<int>(found - joint_indices_.begin());
    if (joint.mimic) {
      step.multiplier = joint.mimic->multiplier;
      step.offset = joint.mimic->offset;
    }
    steps_.push_back(step);
    X = Eigen::Isometry3d::Identity();
  }
  X_last_G_ = X * X_EG;
  ur_wrist_ = internal::FitUrWrist(*this);
}

std::vector<std::string> KinematicChain::joint_names() const {
  std::vector<std::string> names;
  for (int j : joint_indices_) names.push_back(model_.joints()[j].name);
  return names;
}

bool KinematicChain::WithinLimits(const Eigen::VectorXd& q, double tolerance) const {
  return q.size() == num_joints() && (q.array() >= lower_.array() - tolerance).all() &&
         (q.array() <= upper_.array() + tolerance).all();
}

void KinematicChain::CheckJointValues(const Eigen::VectorXd& q) const {
  if (q.size() != num_joints()) {
    throw Error(model_.source() + ": the chain from '" + base_link_ + "' to '" + tip_link_ +
                "' has " + std::to_string(num_joints()) + " joints, got " +
                std::to_string(q.size()) + " joint values");
  }
  if (!q.allFinite()) throw Error(model_.source() + ": joint values must be finite");
}

Eigen::Isometry3d KinematicChain::Pose(const Eigen::VectorXd& q) const {
  CheckJointValues(q);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (const Step& step : steps_) {
    const double value = step.multiplier * q[step.variable] + step.offset;
    X = X * step.X_before;
    if (step.prismatic) {
      X.translation() += X.linear() * (value * step.axis);
    } else {
      X.linear() = X.linear() * Eigen::AngleAxisd(value, step.axis).toRotationMatrix();
    }
  }
  return X * X_last_G_;
}

void KinematicChain::PoseAndJacobian(const Eigen::VectorXd& q, Eigen::Isometry3d* X_RG,
                                     Jacobian* J) const {
  CheckJointValues(q);
  J->setZero(6, num_joints());
  // Joint axes and origins in R, then columns about the TCP origin.
  Eigen::Matrix<double, 3, Eigen::Dynamic> axes(3, steps_.size());
  Eigen::Matrix<double, 3, Eigen::Dynamic> origins(3, steps_.size());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (size_t s = 0; s < steps_.size(); ++s) {
    const Step& step = steps_[s];
    const double value = step.multiplier * q[step.variable] + step.offset;
    X = X * step.X_before;
    axes.col(s) = X.linear() * step.axis;
    origins.col(s) = X.translation();
    if (step.prismatic) {
      X.translation() += value * axes.col(s);
    } else {
      X.linear() = X.linear() * Eigen::AngleAxisd(value, step.axis).toRotationMatrix();
    }
  }
  *X_RG = X * X_last_G_;
  const Eigen::Vector3d p_RG = X_RG->translation();
  for (size_t s = 0; s < steps_.size(); ++s) {
    const Step& step = steps_[s];
    const Eigen::Vector3d z = axes.col(s);
    if (step.prismatic) {
      J->col(step.variable).head<3>() += step.multiplier * z;
    } else {
      J->col(step.variable).head<3>() += step.multiplier * z.cross(p_RG - origins.col(s));
      J->col(step.variable).tail<3>() += step.multiplier * z;
    }
  }
}

double KinematicChain::Manipulability(const Eigen::VectorXd& q) const {
  Eigen::Isometry3d X_RG;
  Jacobian J(6, num_joints());
  PoseAndJacobian(q, &X_RG, &J);
  const double det =
      num_joints() >= 6 ? (J * J.transpose()).determinant() : (J.transpose() * J).determinant();
  return std::sqrt(std::max(0.0, det));
}

Eigen::VectorXd KinematicChain::ModelPositions(const Eigen::VectorXd& q,
                                               const Eigen::VectorXd& others) const {
  CheckJointValues(q);
  Eigen::VectorXd positions = others.size() == 0 ? model_.DefaultPositions() : others;
  if (positions.size() != model_.num_positions()) {
    throw Error(model_.source() + ": expected " + std::to_string(model_.num_positions()) +
                " model joint values, got " + std::to_string(positions.size()));
  }
  for (int i = 0; i < num_joints(); ++i) {
    positions[model_.joints()[joint_indices_[i]].position_index] = q[i];
  }
  return positions;
}

std::vector<Eigen::Isometry3d> KinematicChain::LinkPoses(const Eigen::VectorXd& q,
                                                         const Eigen::VectorXd& others) const {
  // The model gives link poses in its root link M; the chain's base R may lie below it.
  std::vector<Eigen::Isometry3d> X_L = model_.LinkPoses(ModelPositions(q, others));  // X_ML
  const Eigen::Isometry3d X_RM = X_L[base_index_].inverse();
  for (Eigen::Isometry3d& X : X_L) X = X_RM * X;  // X_RL = X_RM * X_ML
  return X_L;
}

IkResult SolveIk(const KinematicChain& chain, const Eigen::Isometry3d& X_RG_requested,
                 const Eigen::VectorXd& seed, const IkOptions& options) {
  const Eigen::Isometry3d X_RG_target = CheckedPose(chain, X_RG_requested, "the target pose");
  chain.CheckJointValues(seed);
  std::vector<Eigen::VectorXd> solutions;
  auto add_solution = [&](Eigen::VectorXd q) {
    if (!NearestTurns(chain, &q, seed)) return;
    const bool known = std::any_of(solutions.begin(), solutions.end(), [&](const auto& other) {
      return (other - q).cwiseAbs().maxCoeff() < kDistinctSolution;
    });
    if (!known) solutions.push_back(std::move(q));
  };
  IkResult result;
  Attempt closest;
  if (options.use_closed_form && chain.has_closed_form()) {
    for (Eigen::VectorXd q : internal::UrWristSolutions(*chain.ur_wrist(), X_RG_target, seed[5])) {
      if (!NearestTurns(chain, &q, seed)) continue;  // outside the limits
      const Attempt refined = Descend(chain, X_RG_target, q, options);
      if (refined.converged) add_solution(refined.q);
    }
    result.closed_form = !solutions.empty();
  }
  if (solutions.empty()) {
    SeedGenerator generator(options.random_seed);
    for (int s = 0; s <= options.num_random_seeds; ++s) {
      const Eigen::VectorXd start = s == 0 ? seed : RandomStart(chain, generator);
      Attempt a = Descend(chain, X_RG_target, start, options);
      ++result.seeds_tried;
      if (a.converged) {
        add_solution(a.q);
        if (!options.explore_all_seeds) break;
      } else if (closest.q.size() == 0 || a.residual.energy < closest.residual.energy) {
        closest = std::move(a);
      }
    }
  }
  result.solutions_found = static_cast<int>(solutions.size());
  if (solutions.empty()) {
    result.status = IkStatus::kUnreachable;
    result.q = closest.q;
    result.position_error_m = closest.residual.position_m;
    result.orientation_error_rad = closest.residual.orientation_rad;
    return result;
  }
  const auto nearest =
      std::min_element(solutions.begin(), solutions.end(), [&](const auto& a, const auto& b) {
        return (a - seed).squaredNorm() < (b - seed).squaredNorm();
      });
  result.status = IkStatus::kSolved;
  result.q = *nearest;
  const Residual r = ComputeResidual(chain.Pose(result.q), X_RG_target);
  result.position_error_m = r.position_m;
  result.orientation_error_rad = r.orientation_rad;
  return result;
}

PathResult FollowPath(const KinematicChain& chain, const std::vector<TimedPose>& path,
                      const Eigen::VectorXd& seed, const PathOptions& options) {
  chain.CheckJointValues(seed);
  std::vector<Eigen::Isometry3d> targets;
  targets.reserve(path.size());
  for (size_t i = 0; i < path.size(); ++i) {
    const std::string what =
        "path sample " + std::to_string(i) + " (t = " + std::to_string(path[i].t_s) + " s)";
    targets.push_back(CheckedPose(chain, path[i].X_RG, what));
    if (!std::isfinite(path[i].t_s)) {
      throw Error(chain.model().source() + ": " + what + " has a time that is not finite");
    }
  }
  IkOptions explore = options.ik;
  explore.explore_all_seeds = true;

  // The largest step relative to its threshold decides a jump.
  auto measure_step = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& reference,
                          PathSample* sample) {
    double worst_ratio = 0.0;
    for (int i = 0; i < chain.num_joints(); ++i) {
      const double step = std::abs(q[i] - reference[i]);
      const double ratio =
          step / (IsPrismatic(chain, i) ? options.jump_threshold_m : options.jump_threshold_rad);
      if (ratio > worst_ratio || sample->max_step_joint < 0) {
        worst_ratio = std::max(worst_ratio, ratio);
        sample->max_step = step;
        sample->max_step_joint = i;
      }
    }
    return worst_ratio > 1.0;
  };

  PathResult result;
  result.samples.reserve(path.size());
  Eigen::VectorXd reference = seed;
  for (size_t i = 0; i < path.size(); ++i) {
    PathSample sample;
    sample.t_s = path[i].t_s;
    bool accepted = false;
    if (i > 0) {
      Attempt warm = Descend(chain, targets[i], reference, options.ik);
      if (warm.converged) {
        Eigen::VectorXd q = warm.q;
        if (NearestTurns(chain, &q, reference) && !measure_step(q, reference, &sample)) {
          sample.q = q;
          sample.position_error_m = warm.residual.position_m;
          sample.orientation_error_rad = warm.residual.orientation_rad;
          accepted = true;
        }
      }
    }
    if (!accepted) {
      const IkResult solved = SolveIk(chain, targets[i], reference, explore);
      sample.q = solved.q;
      sample.position_error_m = solved.position_error_m;
      sample.orientation_error_rad = solved.orientation_error_rad;
      if (solved.solved()) {
        sample.max_step_joint = -1;
        sample.jump = measure_step(solved.q, reference, &sample) && i > 0;
        accepted = true;
      }
    }
    const PathEvent event{static_cast<int>(i), sample.t_s};
    if (accepted) {
      sample.reachable = true;
      sample.manipulability = chain.Manipulability(sample.q);
      if (sample.jump) result.jumps.push_back(event);
      if (sample.manipulability < options.singular_manipulability) {
        result.near_singular.push_back(event);
      }
      if (result.min_manipulability_index < 0 ||
          sample.manipulability < result.min_manipulability) {
        result.min_manipulability = sample.manipulability;
        result.min_manipulability_index = static_cast<int>(i);
      }
      reference = sample.q;
    } else {
      result.unreachable.push_back(event);
    }
    result.samples.push_back(std::move(sample));
  }
  return result;
}

}  // namespace asmv::robots
