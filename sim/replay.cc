#include "sim/replay.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <tuple>
#include <type_traits>
#include <variant>

#include "parts/convex_hull.h"
#include "tools/base/error.h"
#include "tools/base/log.h"
#include "sim/bullet/collision_world.h"
#include "tools/base/constants.h"
#include "tools/base/number_format.h"

namespace asmv::sim {
namespace {

// A snapped pose this close to the scene's assembled pose is the same pose.
constexpr double kSamePoseM = 1e-6;
constexpr double kSamePoseRad = 1e-6;
// Once snapped, a further alignment frame mates too when it lies this close to a free
// reference frame: well under any fit clearance, well above rounding in frame poses.
constexpr double kFurtherMateM = 1e-4;
constexpr double kFurtherMateRad = 1e-3;

std::string Mm(double metres) { return Fixed(metres * 1000, 3) + " mm"; }

double AxisAngle(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const double c = std::clamp(a.linear().col(2).dot(b.linear().col(2)), -1.0, 1.0);
  return std::acos(c);
}

// Collision shapes of a robot link in its frame, from its URDF collision elements.
std::vector<parts::CollisionShape> LinkShapes(const robots::Link& link) {
  std::vector<parts::CollisionShape> shapes;
  for (const robots::Shape& shape : link.collision) {
    std::visit(
        [&](const auto& g) {
          using T = std::decay_t<decltype(g)>;
          if constexpr (std::is_same_v<T, robots::BoxGeometry>) {
            shapes.push_back(parts::BoxShape{g.size_m / 2, shape.X_LS});
          } else if constexpr (std::is_same_v<T, robots::CylinderGeometry>) {
            shapes.push_back(parts::CylinderShape{g.radius_m, g.length_m, shape.X_LS});
          } else if constexpr (std::is_same_v<T, robots::SphereGeometry>) {
            shapes.push_back(parts::SphereShape{g.radius_m, shape.X_LS});
          } else {
            // A mesh link is swept as the convex hull of its vertices: conservative.
            const parts::TriangleMesh mesh = robots::LoadMesh(g);
            parts::ConvexPiece piece;
            for (const Eigen::Vector3d& v : mesh.vertices) piece.points_P.push_back(shape.X_LS * v);
            shapes.push_back(std::move(piece));
          }
        },
        shape.geometry);
  }
  return shapes;
}

// True when the link's pose depends on a movable joint (it moves with the arm).
bool LinkMoves(const robots::RobotModel& model, int link) {
  for (int l = link; model.links()[l].parent_joint >= 0;) {
    const robots::Joint& joint = model.joints()[model.links()[l].parent_joint];
    if (joint.is_movable()) return true;
    l = joint.parent_link;
  }
  return false;
}

ReplayRobot MakeRobot(const SceneRobot& scene_robot) {
  const robots::RobotModel model = robots::RobotModel::LoadFile(scene_robot.urdf_path);
  ReplayRobot robot;
  robot.chain = std::make_shared<robots::KinematicChain>(model, model.links()[0].name, scene_robot.tcp_link);
  robot.X_WR = scene_robot.X_WR;
  for (int l = 0; l < static_cast<int>(model.links().size()); ++l) {
    if (!LinkMoves(model, l)) continue;
    std::vector<parts::CollisionShape> shapes = LinkShapes(model.links()[l]);
    if (shapes.empty()) continue;
    robot.links.push_back({l, model.links()[l].name, std::move(shapes)});
  }
  return robot;
}

// Frames lined up at release: the reference frame (on the workstation or a placed part)
// nearest to one of the released part's alignment frames.
struct Candidate {
  int owner = 0;  // 0 workstation, else Pk
  std::string owner_name, reference, alignment;
  Eigen::Isometry3d X_WF_reference;
  Eigen::Isometry3d X_PF_alignment;
  double distance_m = 0, angle_rad = 0;
};

// Total penetration depth of the robot's moving links into the world at joint values q.
double RobotPenetration(const CollisionWorld& world, const ReplayRobot& robot, const std::vector<BodyId>& link_body,
                        const Eigen::VectorXd& q, const std::set<ObstacleId>& ignore, const SweepOptions& options) {
  const std::vector<Eigen::Isometry3d> X_RL = robot.chain->LinkPoses(q);
  double total = 0;
  for (size_t l = 0; l < robot.links.size(); ++l) {
    for (const Penetration& p : world.Penetrations(link_body[l], robot.X_WR * X_RL[robot.links[l].link], ignore, options)) {
      total += p.depth_m;
    }
  }
  return total;
}

// The arm's configuration at a task's first sample: of the IK solutions found from the
// previous configuration and from seeds spread over the joint ranges, the collision-free
// one nearest to the previous configuration (else the least penetrating). Following the
// path from there keeps the branch (an arm folded through the table is a valid IK
// solution, but not the one a robot would take).
Eigen::VectorXd StartConfiguration(const CollisionWorld& world, const ReplayRobot& robot,
                                   const std::vector<BodyId>& link_body, const Eigen::Isometry3d& X_RG,
                                   const Eigen::VectorXd& previous, const std::set<ObstacleId>& ignore,
                                   const SweepOptions& options) {
  constexpr int kSeeds = 24;
  const robots::KinematicChain& chain = *robot.chain;
  std::mt19937_64 generator(1);  // fixed: the same choice on every run
  std::vector<Eigen::VectorXd> seeds = {previous};
  for (int k = 0; k < kSeeds; ++k) {
    Eigen::VectorXd q(chain.num_joints());
    for (int d = 0; d < q.size(); ++d) {
      const double lo = std::isfinite(chain.lower()[d]) ? chain.lower()[d] : -kPi;
      const double hi = std::isfinite(chain.upper()[d]) ? chain.upper()[d] : kPi;
      q[d] = lo + (hi - lo) * static_cast<double>(generator() >> 11) * 0x1.0p-53;
    }
    seeds.push_back(q);
  }
  robots::IkOptions ik;
  ik.num_random_seeds = 0;
  std::optional<Eigen::VectorXd> best;
  double best_penetration = 0, best_distance = 0;
  for (const Eigen::VectorXd& seed : seeds) {
    const robots::IkResult solved = robots::SolveIk(chain, X_RG, seed, ik);
    if (!solved.solved()) continue;
    const double penetration = RobotPenetration(world, robot, link_body, solved.q, ignore, options);
    const double distance = (solved.q - previous).norm();
    if (!best || penetration < best_penetration || (penetration == best_penetration && distance < best_distance)) {
      best = solved.q;
      best_penetration = penetration;
      best_distance = distance;
    }
  }
  return best ? *best : previous;
}

}  // namespace

std::vector<parts::CollisionShape> PartCollisionShapes(const ScenePart& part,
                                                       const parts::DecompositionOptions& options) {
  if (part.collision_source != CollisionSource::kDecompose) return part.collision_shapes;
  parts::DecompositionOptions named = options;
  named.mesh_name = part.mesh_path;
  std::vector<parts::CollisionShape> shapes;
  int flat = 0;
  for (parts::ConvexPiece& piece : parts::Decompose(part.mesh_P, named).pieces) {
    // A sliver that spans no volume adds nothing to the solid and cannot be swept.
    if (parts::ComputeConvexHull(piece.points_P).vertices.empty()) {
      ++flat;
      continue;
    }
    shapes.push_back(std::move(piece));
  }
  if (flat > 0) {
    log::Warning(part.mesh_path + ": " + std::to_string(flat) + " flat convex piece(s) of the decomposition left out");
  }
  return shapes;
}

ReplayResult Replay(const Scene& scene, const Trace& trace, const ReplayOptions& options) {
  const int n = static_cast<int>(scene.parts.size());
  const std::string where = trace.path.empty() ? std::string("trace") : trace.path;
  // Taught order from the trace; every scene part exactly once.
  std::vector<int> scene_index;
  for (const TraceTask& task : trace.tasks) {
    const int p = scene.FindPart(task.part);
    if (p < 0) throw Error(where + ": task names unknown part '" + task.part + "'");
    if (std::count(scene_index.begin(), scene_index.end(), p)) throw Error(where + ": part '" + task.part + "' is taught twice");
    if (task.grasp_sample < 0 || task.release_sample < task.grasp_sample ||
        task.release_sample >= static_cast<int>(task.samples.size())) {
      throw Error(where + ": task '" + task.part + "': grasp or release sample out of range");
    }
    scene_index.push_back(p);
  }
  for (int p = 0; p < n; ++p) {
    if (!std::count(scene_index.begin(), scene_index.end(), p)) {
      throw Error(where + ": part '" + scene.parts[p].id + "' of " + scene.path + " is not taught");
    }
  }

  ReplayResult result;
  SweepOptions sweep;
  sweep.touch_tolerance_m = scene.physics.touch_tolerance_m;
  CollisionWorld world;
  world.AddObstacle(kWorkstationName, scene.workstation.mesh_T, scene.workstation.X_WT);
  std::vector<ObstacleId> part_obstacle(n);
  std::vector<BodyId> part_body(n);
  if (!options.part_shapes.empty()) {
    ASMV_CHECK(static_cast<int>(options.part_shapes.size()) == n);
    result.part_shapes = options.part_shapes;
  }
  for (int p = 0; p < n; ++p) {
    part_obstacle[p] = world.AddObstacle(scene.parts[p].id, scene.parts[p].mesh_P, scene.parts[p].X_WP_start);
    if (options.part_shapes.empty()) result.part_shapes.push_back(PartCollisionShapes(scene.parts[p], options.decomposition));
    part_body[p] = world.AddMovingBody(scene.parts[p].id, result.part_shapes[p]);
  }
  std::vector<BodyId> link_body;
  Eigen::VectorXd q_robot;
  if (options.use_robot && scene.robot) {
    result.robot = MakeRobot(*scene.robot);
    for (const ReplayRobot::MovingLink& link : result.robot->links) {
      link_body.push_back(world.AddMovingBody(link.name, link.shapes_L));
    }
    q_robot = Eigen::VectorXd::Zero(result.robot->chain->num_joints());
  }

  // Reference frames of what is in place: the workstation's, then each placed part's.
  std::vector<Candidate> references;
  for (const parts::MateFrame& f : scene.workstation.frames) {
    if (f.role == parts::FrameRole::kReference) references.push_back({0, kWorkstationName, f.name, "", f.X_PF, {}, 0, 0});
  }
  std::set<std::pair<int, std::string>> occupied;

  for (int k = 0; k < static_cast<int>(trace.tasks.size()); ++k) {
    const TraceTask& task = trace.tasks[k];
    const int p = scene_index[k];
    const ScenePart& part = scene.parts[p];
    TaskReplay replay;
    replay.part = part.id;
    replay.part_index = k + 1;
    replay.scene_part = p;
    replay.first_sample = task.grasp_sample;
    // Rigid grasp: the part keeps the pose it had relative to the TCP at the grasp sample.
    const Eigen::Isometry3d X_GP = task.samples[task.grasp_sample].X_WG.inverse() * part.X_WP_start;
    for (int s = task.grasp_sample; s <= task.release_sample; ++s) {
      replay.X_WP.push_back(task.samples[s].X_WG * X_GP);
      replay.time_s.push_back(task.samples[s].t_s);
    }

    // Alignment completion: the free reference frame nearest to an alignment frame.
    const Eigen::Isometry3d& X_WP_release = replay.X_WP.back();
    std::optional<Candidate> best, nearest;
    for (const parts::MateFrame& a : part.frames) {
      if (a.role != parts::FrameRole::kAlignment) continue;
      const Eigen::Isometry3d X_WA = X_WP_release * a.X_PF;
      for (const Candidate& r : references) {
        if (occupied.count({r.owner, r.reference})) continue;
        Candidate c = r;
        c.alignment = a.name;
        c.X_PF_alignment = a.X_PF;
        c.distance_m = (X_WA.translation() - r.X_WF_reference.translation()).norm();
        c.angle_rad = AxisAngle(X_WA, r.X_WF_reference);
        const auto closer = [](const Candidate& x, const std::optional<Candidate>& y) {
          return !y || x.distance_m < y->distance_m || (x.distance_m == y->distance_m && x.angle_rad < y->angle_rad);
        };
        if (closer(c, nearest)) nearest = c;
        if (c.distance_m <= scene.physics.alignment_distance_m && c.angle_rad <= scene.physics.alignment_angle_rad &&
            closer(c, best)) {
          best = c;
        }
      }
    }
    if (best) {
      replay.mates.push_back(
          Mate{best->owner, best->owner_name, best->reference, best->alignment, best->distance_m, best->angle_rad});
      replay.X_WP_final = best->X_WF_reference * best->X_PF_alignment.inverse();
      occupied.insert({best->owner, best->reference});
      for (const parts::MateFrame& a : part.frames) {
        if (a.role != parts::FrameRole::kAlignment || a.name == best->alignment) continue;
        const Eigen::Isometry3d X_WA_final = replay.X_WP_final * a.X_PF;
        for (const Candidate& r : references) {
          if (occupied.count({r.owner, r.reference})) continue;
          if ((X_WA_final.translation() - r.X_WF_reference.translation()).norm() > kFurtherMateM ||
              AxisAngle(X_WA_final, r.X_WF_reference) > kFurtherMateRad) {
            continue;
          }
          const Eigen::Isometry3d X_WA_release = X_WP_release * a.X_PF;
          replay.mates.push_back(Mate{r.owner, r.owner_name, r.reference, a.name,
                                      (X_WA_release.translation() - r.X_WF_reference.translation()).norm(),
                                      AxisAngle(X_WA_release, r.X_WF_reference)});
          occupied.insert({r.owner, r.reference});
          break;
        }
      }
      if (part.X_WP_assembled) {
        const Eigen::Isometry3d X_diff = part.X_WP_assembled->inverse() * replay.X_WP_final;
        if (X_diff.translation().norm() > kSamePoseM || Eigen::AngleAxisd(X_diff.linear()).angle() > kSamePoseRad) {
          result.warnings.push_back("part '" + part.id + "': snapped onto " + best->owner_name + "." + best->reference +
                                    ", " + Mm(X_diff.translation().norm()) + " from its assembled pose");
        }
      }
    } else {
      replay.X_WP_final = X_WP_release;
      if (nearest) {
        replay.miss = AlignmentMiss{nearest->owner_name, nearest->reference, nearest->alignment, nearest->distance_m,
                                    nearest->angle_rad};
      } else {
        replay.miss = AlignmentMiss{};
      }
    }
    // The swept path ends with the snap into the final pose.
    replay.X_WP.push_back(replay.X_WP_final);
    replay.time_s.push_back(replay.time_s.back());

    const auto add_collisions = [&](const SweepResult& sweep_result, const std::string& moving) {
      for (const ObstacleHit& hit : sweep_result.hits) {
        const int sample = replay.first_sample + std::min(hit.sample, static_cast<int>(replay.X_WP.size()) - 2);
        replay.collisions.push_back({moving, hit.obstacle_name, sample, hit.time_s, hit.point_W, hit.depth_m});
      }
    };
    SweepRequest part_path;
    part_path.body = part_body[p];
    part_path.X_WB = replay.X_WP;
    part_path.time_s = replay.time_s;
    part_path.ignore = {part_obstacle[p]};
    add_collisions(world.Sweep(part_path, sweep), part.id);

    if (result.robot) {
      const ReplayRobot& robot = *result.robot;
      std::vector<robots::TimedPose> tcp;
      for (int s = task.grasp_sample; s <= task.release_sample; ++s) {
        tcp.push_back({task.samples[s].t_s, robot.X_WR.inverse() * task.samples[s].X_WG});
      }
      q_robot = StartConfiguration(world, robot, link_body, tcp.front().X_RG, q_robot, {part_obstacle[p]}, sweep);
      const robots::PathResult path = robots::FollowPath(*robot.chain, tcp, q_robot);
      for (const robots::PathEvent& e : path.unreachable) replay.unreachable.push_back({e.index + replay.first_sample, e.t_s});
      for (const robots::PathEvent& e : path.jumps) replay.joint_jumps.push_back({e.index + replay.first_sample, e.t_s});
      for (const robots::PathSample& s : path.samples) replay.q.push_back(s.q);
      replay.q.push_back(replay.q.back());  // the snap moves the part, not the arm
      q_robot = replay.q.back();
      std::vector<SweepRequest> link_paths(robot.links.size());
      for (size_t l = 0; l < robot.links.size(); ++l) {
        link_paths[l].body = link_body[l];
        link_paths[l].ignore = {part_obstacle[p]};  // the fingers hold the part
      }
      for (size_t s = 0; s + 1 < replay.q.size(); ++s) {
        const std::vector<Eigen::Isometry3d> X_RL = robot.chain->LinkPoses(replay.q[s]);
        for (size_t l = 0; l < robot.links.size(); ++l) {
          link_paths[l].X_WB.push_back(robot.X_WR * X_RL[robot.links[l].link]);
          link_paths[l].time_s.push_back(replay.time_s[s]);
        }
      }
      for (size_t l = 0; l < robot.links.size(); ++l) add_collisions(world.Sweep(link_paths[l], sweep), robot.links[l].name);
    }
    std::sort(replay.collisions.begin(), replay.collisions.end(), [](const ReplayCollision& a, const ReplayCollision& b) {
      return std::tie(a.sample, a.moving, a.obstacle) < std::tie(b.sample, b.moving, b.obstacle);
    });
    for (const ReplayCollision& c : replay.collisions) {
      std::ostringstream line;
      line.precision(4);
      line << "task " << k + 1 << " (" << part.id << "): " << c.moving << " collides with " << c.obstacle
           << " at sample " << c.sample << " (t = " << c.time_s << " s), depth " << Mm(c.depth_m);
      result.warnings.push_back(line.str());
    }

    // The part is in place: it becomes an obstacle there and offers its reference frames.
    world.SetObstaclePose(part_obstacle[p], replay.X_WP_final);
    for (const parts::MateFrame& f : part.frames) {
      if (f.role == parts::FrameRole::kReference) {
        references.push_back({k + 1, part.id, f.name, "", replay.X_WP_final * f.X_PF, {}, 0, 0});
      }
    }
    result.tasks.push_back(std::move(replay));
  }
  return result;
}

}  // namespace asmv::sim
