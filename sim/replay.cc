#include "sim/replay.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <random>
#include <set>
#include <tuple>
#include <type_traits>
#include <utility>
#include <variant>

#include "parts/convex_hull.h"
#include "sim/bullet/collision_world.h"
#include "tools/base/constants.h"
#include "tools/base/error.h"
#include "tools/base/log.h"
#include "tools/base/number_format.h"
#include "tools/base/workers.h"

namespace asmv::sim {
namespace {

// A snapped pose this close to the scene's assembled pose is the same pose.
constexpr double kSamePoseM = 1e-6;
constexpr double kSamePoseRad = 1e-6;

// Collision shapes of a robot link in its frame, from its URDF collision elements.
// Throws asmv::Error naming the URDF, the link and the mesh when a collision mesh cannot be
// read or its hull spans no volume (physics refuses a flat piece).
std::vector<parts::CollisionShape> LinkShapes(const robots::RobotModel& model,
                                              const robots::Link& link) {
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
            const std::string where =
                model.source() + ": link '" + link.name + "': collision mesh '" + g.uri + "'";
            parts::TriangleMesh mesh;
            try {
              mesh = robots::LoadMesh(g);
            } catch (const Error& e) {
              throw Error(where + ": " + e.what());
            }
            parts::ConvexPiece piece;
            for (const Eigen::Vector3d& v : mesh.vertices) piece.points_P.push_back(shape.X_LS * v);
            if (!parts::SpansVolume(piece.points_P)) {
              throw Error(where + ": its convex hull is flat (the vertices span no volume)");
            }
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

// Total penetration depth of the robot's moving links into the world at joint values q.
double RobotPenetration(const CollisionWorld& world, const ReplayRobot& robot,
                        const std::vector<BodyId>& link_body, const Eigen::VectorXd& q,
                        std::optional<double> finger_opening_m, const std::set<ObstacleId>& ignore,
                        const SweepOptions& options) {
  const std::vector<Eigen::Isometry3d> X_WL = RobotLinkPoses(robot, q, finger_opening_m);
  double total = 0;
  for (size_t l = 0; l < robot.links.size(); ++l) {
    for (const Penetration& p : world.Penetrations(link_body[l], X_WL[l], ignore, options)) {
      total += p.depth_m;
    }
  }
  return total;
}

// An IK solution for a task's first TCP pose and how deep the arm there reaches into the
// world (metres, summed over the links).
struct StartCandidate {
  Eigen::VectorXd q;
  double penetration = 0;
};

// The IK solutions for the TCP pose X_RG from seeds spread over the joint ranges (the same
// seeds for every task), each with its penetration into `world`.
std::vector<StartCandidate> SpreadCandidates(const CollisionWorld& world, const ReplayRobot& robot,
                                             const std::vector<BodyId>& link_body,
                                             const Eigen::Isometry3d& X_RG,
                                             std::optional<double> finger_opening_m,
                                             const std::set<ObstacleId>& ignore,
                                             const SweepOptions& options) {
  constexpr int kSeeds = 24;
  const robots::KinematicChain& chain = *robot.chain;
  std::mt19937_64 generator(1);  // fixed: the same choice on every run
  robots::IkOptions ik;
  ik.num_random_seeds = 0;
  std::vector<StartCandidate> candidates;
  for (int k = 0; k < kSeeds; ++k) {
    Eigen::VectorXd seed(chain.num_joints());
    for (int d = 0; d < seed.size(); ++d) {
      const double lo = std::isfinite(chain.lower()[d]) ? chain.lower()[d] : -kPi;
      const double hi = std::isfinite(chain.upper()[d]) ? chain.upper()[d] : kPi;
      seed[d] = lo + (hi - lo) * static_cast<double>(generator() >> 11) * 0x1.0p-53;
    }
    const robots::IkResult solved = robots::SolveIk(chain, X_RG, seed, ik);
    if (!solved.solved()) continue;
    candidates.push_back({solved.q, RobotPenetration(world, robot, link_body, solved.q,
                                                     finger_opening_m, ignore, options)});
  }
  return candidates;
}

// The arm's configuration at a task's first sample: of the IK solutions found from the
// previous configuration and from seeds spread over the joint ranges (`spread`, from
// SpreadCandidates in a world standing as `world` does), the collision-free one nearest to
// the previous configuration (else the least penetrating). Following the path from there
// keeps the branch (an arm folded through the table is a valid IK solution, but not the one
// a robot would take).
Eigen::VectorXd StartConfiguration(const CollisionWorld& world, const ReplayRobot& robot,
                                   const std::vector<BodyId>& link_body,
                                   const Eigen::Isometry3d& X_RG, const Eigen::VectorXd& previous,
                                   std::optional<double> finger_opening_m,
                                   const std::set<ObstacleId>& ignore, const SweepOptions& options,
                                   const std::vector<StartCandidate>& spread) {
  robots::IkOptions ik;
  ik.num_random_seeds = 0;
  std::optional<Eigen::VectorXd> best;
  double best_penetration = 0, best_distance = 0;
  const auto consider = [&](const Eigen::VectorXd& q, double penetration) {
    const double distance = (q - previous).norm();
    if (!best || penetration < best_penetration ||
        (penetration == best_penetration && distance < best_distance)) {
      best = q;
      best_penetration = penetration;
      best_distance = distance;
    }
  };
  const robots::IkResult from_previous = robots::SolveIk(*robot.chain, X_RG, previous, ik);
  if (from_previous.solved()) {
    consider(from_previous.q, RobotPenetration(world, robot, link_body, from_previous.q,
                                               finger_opening_m, ignore, options));
  }
  for (const StartCandidate& c : spread) consider(c.q, c.penetration);
  return best ? *best : previous;
}

// The scene part taught by each task (trace order). Throws asmv::Error naming the trace unless
// every scene part is taught exactly once with its grasp and release samples in range.
std::vector<int> TaughtParts(const Scene& scene, const Trace& trace) {
  const std::string where = trace.path.empty() ? std::string("trace") : trace.path;
  std::vector<int> scene_index;
  for (const TraceTask& task : trace.tasks) {
    const int p = scene.FindPart(task.part);
    if (p < 0) throw Error(where + ": task names unknown part '" + task.part + "'");
    if (std::count(scene_index.begin(), scene_index.end(), p)) {
      throw Error(where + ": part '" + task.part + "' is taught twice");
    }
    if (task.grasp_sample < 0 || task.release_sample < task.grasp_sample ||
        task.release_sample >= static_cast<int>(task.samples.size())) {
      throw Error(where + ": task '" + task.part + "': grasp or release sample out of range");
    }
    if (task.finger_opening_m) {
      const double opening = *task.finger_opening_m;
      if (!(opening >= 0) || !std::isfinite(opening)) {
        throw Error(where + ": task '" + task.part + "': finger_opening " + Shortest(opening) +
                    " m is not a finite distance >= 0");
      }
      if (scene.robot && opening > scene.robot->gripper_opening_m) {
        throw Error(where + ": task '" + task.part + "': finger_opening " + Shortest(opening) +
                    " m is wider than the gripper opens (gripper_opening " +
                    Shortest(scene.robot->gripper_opening_m) + " m in " + scene.path + ")");
      }
    }
    scene_index.push_back(p);
  }
  for (int p = 0; p < static_cast<int>(scene.parts.size()); ++p) {
    if (!std::count(scene_index.begin(), scene_index.end(), p)) {
      throw Error(where + ": part '" + scene.parts[p].id + "' of " + scene.path + " is not taught");
    }
  }
  return scene_index;
}

// The world a replay moves through: the workstation and every part at its start pose as
// obstacles (obstacle 0 the workstation, 1 + p scene part p), each part and each moving robot
// link as a body.
struct ReplayWorld {
  ReplayWorld(const Scene& scene,
              const std::vector<std::vector<parts::CollisionShape>>& part_shapes,
              const std::optional<ReplayRobot>& robot) {
    world.AddObstacle(kWorkstationName, scene.workstation.mesh_T, scene.workstation.X_WT);
    for (size_t p = 0; p < scene.parts.size(); ++p) {
      part_obstacle.push_back(
          world.AddObstacle(scene.parts[p].id, scene.parts[p].mesh_P, scene.parts[p].X_WP_start));
      part_body.push_back(world.AddMovingBody(scene.parts[p].id, part_shapes[p]));
    }
    if (robot) {
      for (const ReplayRobot::MovingLink& link : robot->links) {
        link_body.push_back(world.AddMovingBody(link.name, link.shapes_L));
      }
    }
  }

  CollisionWorld world;
  std::vector<ObstacleId> part_obstacle;  // by scene part
  std::vector<BodyId> part_body;          // by scene part
  std::vector<BodyId> link_body;          // by ReplayRobot::links
};

// Task k (scene part p) up to the release: the part carried rigidly from the grasp sample,
// keeping the pose it had relative to the TCP there.
TaskReplay CarryPart(const TraceTask& task, const ScenePart& part, int k, int p) {
  TaskReplay replay;
  replay.part = part.id;
  replay.part_index = k + 1;
  replay.scene_part = p;
  replay.first_sample = task.grasp_sample;
  replay.finger_opening_m = task.finger_opening_m;
  replay.X_GP = task.samples[task.grasp_sample].X_WG.inverse() * part.X_WP_start;
  for (int s = task.grasp_sample; s <= task.release_sample; ++s) {
    replay.X_WP.push_back(task.samples[s].X_WG * replay.X_GP);
    replay.time_s.push_back(task.samples[s].t_s);
  }
  return replay;
}

// Takes the mates' reference frames out of the free ones.
void TakeReferences(const std::vector<Mate>& mates, std::vector<ReferenceFrame>& free_references) {
  for (const Mate& mate : mates) {
    std::erase_if(free_references, [&](const ReferenceFrame& r) {
      return r.owner == mate.reference_owner && r.frame == mate.reference_frame;
    });
  }
}

// How far the snapped pose lies from the part's assembled pose, when it has one and they differ.
std::optional<SnapOffAssembled> SnapOffset(const ScenePart& part, const TaskReplay& replay) {
  if (replay.mates.empty() || !part.X_WP_assembled) return std::nullopt;
  const Eigen::Isometry3d X_diff = part.X_WP_assembled->inverse() * replay.X_WP_final;
  const double distance_m = X_diff.translation().norm();
  const double angle_rad = Eigen::AngleAxisd(X_diff.linear()).angle();
  if (!(distance_m > kSamePoseM || angle_rad > kSamePoseRad)) return std::nullopt;
  return SnapOffAssembled{replay.mates[0].reference_owner_name, replay.mates[0].reference_frame,
                          distance_m, angle_rad};
}

// Records the hits of a sweep along the task's path as collisions of `moving`.
void AddCollisions(const SweepResult& swept, const std::string& moving, TaskReplay& replay) {
  for (const ObstacleHit& hit : swept.hits) {
    replay.collisions.push_back({moving, hit.obstacle_name, TraceSample(replay, hit.sample),
                                 hit.time_s, hit.point_W, hit.depth_m});
  }
}

// The TCP poses of a task from grasp to release, in the robot's base frame.
std::vector<robots::TimedPose> TcpPath(const TraceTask& task, const ReplayRobot& robot) {
  std::vector<robots::TimedPose> tcp;
  for (int s = task.grasp_sample; s <= task.release_sample; ++s) {
    tcp.push_back({task.samples[s].t_s, robot.X_WR.inverse() * task.samples[s].X_WG});
  }
  return tcp;
}

// Sets the world as it stands for task k of `tasks` (scene parts `scene_index`): the parts
// of the tasks before it at their final poses, the others at their start poses.
void SetWorldForTask(ReplayWorld& world, const Scene& scene, const std::vector<int>& scene_index,
                     const std::vector<TaskReplay>& tasks, int k) {
  for (int j = 0; j < static_cast<int>(tasks.size()); ++j) {
    const int q = scene_index[j];
    world.world.SetObstaclePose(world.part_obstacle[q],
                                j < k ? tasks[j].X_WP_final : scene.parts[q].X_WP_start);
  }
}

// The arm through task `task`: the start configuration (StartConfiguration from `q_robot`,
// the configuration the task before ended in), then the TCP path followed by IK; the joint
// path, unreachable samples and jumps go into `replay`. `q_robot` becomes the last
// configuration.
void FollowWithArm(const TraceTask& task, const ReplayRobot& robot, const ReplayWorld& world,
                   ObstacleId held, const SweepOptions& sweep,
                   const std::vector<StartCandidate>& spread, Eigen::VectorXd& q_robot,
                   TaskReplay& replay) {
  const std::vector<robots::TimedPose> tcp = TcpPath(task, robot);
  q_robot = StartConfiguration(world.world, robot, world.link_body, tcp.front().X_RG, q_robot,
                               task.finger_opening_m, {held}, sweep, spread);
  const robots::PathResult path = robots::FollowPath(*robot.chain, tcp, q_robot);
  for (const robots::PathEvent& e : path.unreachable) {
    replay.unreachable.push_back({e.index + replay.first_sample, e.t_s});
  }
  for (const robots::PathEvent& e : path.jumps) {
    replay.joint_jumps.push_back({e.index + replay.first_sample, e.t_s});
  }
  for (const robots::PathSample& s : path.samples) replay.q.push_back(s.q);
  replay.q.push_back(replay.q.back());  // the snap moves the part, not the arm
  q_robot = replay.q.back();
}

// The collisions of a replayed task (scene part p): its part's path, then (with a robot)
// each link's, in `world` as it stood for the task.
void SweepTaskPaths(const ReplayWorld& world, const std::optional<ReplayRobot>& robot, int p,
                    const std::string& part_id, const SweepOptions& sweep, TaskReplay& replay) {
  SweepRequest part_path;
  part_path.body = world.part_body[p];
  part_path.X_WB = replay.X_WP;
  part_path.time_s = replay.time_s;
  part_path.ignore = {world.part_obstacle[p]};
  AddCollisions(world.world.Sweep(part_path, sweep), part_id, replay);
  if (robot) {
    // The fingers hold the part: it is no obstacle to the links.
    const std::vector<SweepRequest> link_paths =
        RobotLinkSweeps(*robot, replay, world.link_body, {world.part_obstacle[p]});
    for (size_t l = 0; l < robot->links.size(); ++l) {
      AddCollisions(world.world.Sweep(link_paths[l], sweep), robot->links[l].name, replay);
    }
  }
  std::sort(replay.collisions.begin(), replay.collisions.end(),
            [](const ReplayCollision& a, const ReplayCollision& b) {
              return std::tie(a.sample, a.moving, a.obstacle) <
                     std::tie(b.sample, b.moving, b.obstacle);
            });
}

}  // namespace

namespace {

// The pieces of a decomposition that span a volume (a sliver that spans none adds nothing
// to the solid and cannot be swept), with a warning naming the part for those left out and
// for a decomposition stopped by its work budget.
std::vector<parts::CollisionShape> UsablePieces(const ScenePart& part,
                                                parts::Decomposition decomposition) {
  std::vector<parts::CollisionShape> shapes;
  int flat = 0;
  for (parts::ConvexPiece& piece : decomposition.pieces) {
    if (!parts::SpansVolume(piece.points_P)) {
      ++flat;
      continue;
    }
    shapes.push_back(std::move(piece));
  }
  if (flat > 0) {
    log::Warning(part.mesh_path + ": " + std::to_string(flat) +
                 " flat convex piece(s) of the decomposition left out");
  }
  if (decomposition.fidelity.work_budget_exhausted) {
    log::Warning(part.mesh_path + ": the convex decomposition stopped at its work budget (" +
                 std::to_string(decomposition.fidelity.piece_count) + " pieces, volume error " +
                 Significant(100 * decomposition.fidelity.volume_error, 3) + "%)");
  }
  return shapes;
}

}  // namespace

parts::DecompositionOptions PartDecompositionOptions(const ScenePart& part,
                                                     const parts::DecompositionOptions& options) {
  parts::DecompositionOptions named = options;
  named.mesh_name = part.mesh_path;
  if (part.concavity_fraction) {
    named.max_concavity_fraction = *part.concavity_fraction;
  } else if (part.concavity_m) {
    const parts::DecompositionOptions defaults;
    named.max_concavity_fraction = 0.0;
    named.max_concavity_m = *part.concavity_m;
    named.concavity_resolution_m =
        *part.concavity_m * defaults.concavity_resolution_m / defaults.max_concavity_m;
  }
  return named;
}

std::vector<parts::CollisionShape> PartCollisionShapes(const ScenePart& part,
                                                       const parts::DecompositionOptions& options) {
  if (part.collision_source != CollisionSource::kDecompose) return part.collision_shapes;
  return UsablePieces(part, parts::Decompose(part.mesh_P, PartDecompositionOptions(part, options)));
}

std::vector<parts::Decomposition> DecomposeParts(const Scene& scene,
                                                 const parts::DecompositionOptions& options,
                                                 int jobs) {
  std::vector<const parts::TriangleMesh*> meshes;
  std::vector<parts::DecompositionOptions> each;
  std::vector<size_t> index;
  for (size_t i = 0; i < scene.parts.size(); ++i) {
    if (scene.parts[i].collision_source != CollisionSource::kDecompose) continue;
    meshes.push_back(&scene.parts[i].mesh_P);
    each.push_back(PartDecompositionOptions(scene.parts[i], options));
    index.push_back(i);
  }
  std::vector<parts::Decomposition> decomposed = parts::DecomposeEach(meshes, each, jobs);
  std::vector<parts::Decomposition> result(scene.parts.size());
  for (size_t k = 0; k < index.size(); ++k) result[index[k]] = std::move(decomposed[k]);
  return result;
}

std::vector<std::vector<parts::CollisionShape>> SceneCollisionShapes(
    const Scene& scene, const parts::DecompositionOptions& options, int jobs) {
  std::vector<parts::Decomposition> decomposed = DecomposeParts(scene, options, jobs);
  std::vector<std::vector<parts::CollisionShape>> shapes;
  for (size_t i = 0; i < scene.parts.size(); ++i) {
    const ScenePart& part = scene.parts[i];
    shapes.push_back(part.collision_source == CollisionSource::kDecompose
                         ? UsablePieces(part, std::move(decomposed[i]))
                         : part.collision_shapes);
  }
  return shapes;
}

ReplayRobot MakeReplayRobot(const SceneRobot& scene_robot) {
  const std::shared_ptr<const robots::RobotModel> loaded =
      scene_robot.model ? scene_robot.model
                        : std::make_shared<const robots::RobotModel>(
                              robots::RobotModel::LoadFile(scene_robot.urdf_path));
  const robots::RobotModel& model = *loaded;
  ReplayRobot robot;
  robot.chain =
      std::make_shared<robots::KinematicChain>(model, model.links()[0].name, scene_robot.tcp_link);
  robot.X_WR = scene_robot.X_WR;
  for (int l = 0; l < static_cast<int>(model.links().size()); ++l) {
    if (!LinkMoves(model, l)) continue;
    std::vector<parts::CollisionShape> shapes = LinkShapes(model, model.links()[l]);
    if (shapes.empty()) continue;
    robot.links.push_back({l, model.links()[l].name, std::move(shapes)});
  }
  // The finger joints: prismatic, off the chain; those that mimic nothing take the opening.
  const std::vector<int>& on_chain = robot.chain->joint_indices();
  std::vector<bool> finger_joint(model.joints().size(), false);
  for (size_t j = 0; j < model.joints().size(); ++j) {
    const robots::Joint& joint = model.joints()[j];
    if (joint.type != robots::JointType::kPrismatic ||
        std::count(on_chain.begin(), on_chain.end(), static_cast<int>(j))) {
      continue;
    }
    finger_joint[j] = true;
    if (joint.position_index < 0) continue;  // a mimic joint follows its leader
    robot.finger_positions.push_back(joint.position_index);
    robot.finger_travel_m = std::min(robot.finger_travel_m, joint.upper);
    // Each finger moves half the opening: a gripper_opening past what the joint allows would
    // put the fingers where the robot cannot.
    if (scene_robot.gripper_opening_m / 2 > joint.upper) {
      throw Error(scene_robot.urdf_path + ": finger joint '" + joint.name + "' moves at most " +
                  Shortest(joint.upper) + " m, less than half the scene's gripper_opening (" +
                  Shortest(scene_robot.gripper_opening_m) + " m)");
    }
  }
  for (size_t l = 0; l < robot.links.size(); ++l) {
    for (int link = robot.links[l].link; model.links()[link].parent_joint >= 0;) {
      const int j = model.links()[link].parent_joint;
      if (finger_joint[j]) {
        robot.finger_links.push_back(static_cast<int>(l));
        break;
      }
      link = model.joints()[j].parent_link;
    }
  }
  return robot;
}

std::vector<Eigen::Isometry3d> RobotLinkPoses(const ReplayRobot& robot, const Eigen::VectorXd& q,
                                              std::optional<double> finger_opening_m) {
  Eigen::VectorXd others;
  if (finger_opening_m && !robot.finger_positions.empty()) {
    others = robot.chain->model().DefaultPositions();
    for (int i : robot.finger_positions) others[i] = *finger_opening_m / 2;
  }
  const std::vector<Eigen::Isometry3d> X_RL = robot.chain->LinkPoses(q, others);
  std::vector<Eigen::Isometry3d> X_WL;
  X_WL.reserve(robot.links.size());
  for (const ReplayRobot::MovingLink& link : robot.links)
    X_WL.push_back(robot.X_WR * X_RL[link.link]);
  return X_WL;
}

std::vector<parts::CollisionShape> FingerShapesInTcpFrame(const ReplayRobot& robot,
                                                          double finger_opening_m) {
  // The fingers hang off the link that carries the TCP: their pose in G is the same at any
  // arm configuration; the chain at zero is one.
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.chain->num_joints());
  const Eigen::Isometry3d X_GW = (robot.X_WR * robot.chain->Pose(q)).inverse();
  const std::vector<Eigen::Isometry3d> X_WL = RobotLinkPoses(robot, q, finger_opening_m);
  std::vector<parts::CollisionShape> shapes_G;
  for (int l : robot.finger_links) {
    const Eigen::Isometry3d X_GL = X_GW * X_WL[l];
    for (parts::CollisionShape shape : robot.links[l].shapes_L) {
      std::visit(
          [&](auto& s) {
            if constexpr (std::is_same_v<std::decay_t<decltype(s)>, parts::ConvexPiece>) {
              for (Eigen::Vector3d& p : s.points_P) p = X_GL * p;
            } else {
              s.X_PS = X_GL * s.X_PS;
            }
          },
          shape);
      shapes_G.push_back(std::move(shape));
    }
  }
  return shapes_G;
}

std::vector<SweepRequest> RobotLinkSweeps(const ReplayRobot& robot, const TaskReplay& task,
                                          const std::vector<BodyId>& link_bodies,
                                          const std::set<ObstacleId>& ignore) {
  ASMV_CHECK(link_bodies.size() == robot.links.size());
  ASMV_CHECK(task.q.size() == task.time_s.size());
  std::vector<SweepRequest> paths(robot.links.size());
  for (size_t l = 0; l < robot.links.size(); ++l) {
    paths[l].body = link_bodies[l];
    paths[l].ignore = ignore;
  }
  for (size_t s = 0; s + 1 < task.q.size(); ++s) {
    const std::vector<Eigen::Isometry3d> X_WL =
        RobotLinkPoses(robot, task.q[s], task.finger_opening_m);
    for (size_t l = 0; l < robot.links.size(); ++l) {
      paths[l].X_WB.push_back(X_WL[l]);
      paths[l].time_s.push_back(task.time_s[s]);
    }
  }
  return paths;
}

int TraceSample(const TaskReplay& task, int path_sample) {
  return task.first_sample + std::min(path_sample, static_cast<int>(task.X_WP.size()) - 2);
}

std::vector<ReplayFinding> ReplayFindings(const ReplayResult& replay) {
  std::vector<ReplayFinding> findings;
  for (const TaskReplay& task : replay.tasks) {
    if (task.snap_off_assembled) {
      findings.push_back({task.part_index, task.part, *task.snap_off_assembled});
    }
    for (const ReplayCollision& c : task.collisions) {
      findings.push_back({task.part_index, task.part, c});
    }
  }
  return findings;
}

ReplayResult Replay(const Scene& scene, const Trace& trace, const ReplayOptions& options) {
  const std::vector<int> scene_index = TaughtParts(scene, trace);
  ReplayResult result;
  if (options.part_shapes.empty()) {
    for (const ScenePart& part : scene.parts) {
      result.part_shapes.push_back(PartCollisionShapes(part, options.decomposition));
    }
  } else {
    ASMV_CHECK(options.part_shapes.size() == scene.parts.size());
    result.part_shapes = options.part_shapes;
  }
  if (options.use_robot && scene.robot) result.robot = MakeReplayRobot(*scene.robot);
  ReplayWorld world(scene, result.part_shapes, result.robot);
  SweepOptions sweep;
  sweep.touch_tolerance_m = scene.physics.touch_tolerance_m;
  AlignmentTolerances tolerances;
  tolerances.distance_m = scene.physics.alignment_distance_m;
  tolerances.angle_rad = scene.physics.alignment_angle_rad;

  // Reference frames of what is in place and not yet mated: the workstation's (given in W),
  // then each placed part's.
  std::vector<ReferenceFrame> free_references;
  for (const parts::MateFrame& f : scene.workstation.frames) {
    if (f.role == parts::FrameRole::kReference) {
      free_references.push_back({0, kWorkstationName, f.name, f.X_PF});
    }
  }
  for (int k = 0; k < static_cast<int>(trace.tasks.size()); ++k) {
    const int p = scene_index[k];
    const ScenePart& part = scene.parts[p];
    TaskReplay replay = CarryPart(trace.tasks[k], part, k, p);

    AlignmentResult aligned =
        FindMate(free_references, part.frames, replay.X_WP.back(), tolerances);
    replay.mates = std::move(aligned.mates);
    replay.X_WP_final = aligned.X_WP_final;
    replay.miss = std::move(aligned.miss);
    TakeReferences(replay.mates, free_references);
    replay.snap_off_assembled = SnapOffset(part, replay);
    // The swept path ends with the snap into the final pose.
    replay.X_WP.push_back(replay.X_WP_final);
    replay.time_s.push_back(replay.time_s.back());
    // The part is in place: it offers its reference frames.
    for (const parts::MateFrame& f : part.frames) {
      if (f.role == parts::FrameRole::kReference) {
        free_references.push_back({k + 1, part.id, f.name, replay.X_WP_final * f.X_PF});
      }
    }
    result.tasks.push_back(std::move(replay));
  }

  // What needs the world as it stood for each task (SetWorldForTask) runs on workers, each
  // in a world of its own (the first in `world`) taking the next task from a counter: the
  // arm's start candidates (from seeds that do not depend on the task before), then the
  // paths swept. Only the poses decide the outcome, so it does not depend on the workers.
  const int n = static_cast<int>(result.tasks.size());
  const int threads = WorkerCount(options.threads, n);
  std::vector<std::optional<ReplayWorld>> own(threads);
  const auto on_workers = [&](const std::function<void(ReplayWorld&, int)>& each) {
    std::atomic<int> next{0};
    RunWorkers(threads, [&](int t) {
      for (int k = next++; k < n; k = next++) {
        if (t > 0 && !own[t]) own[t].emplace(scene, result.part_shapes, result.robot);
        ReplayWorld& at = t == 0 ? world : *own[t];
        SetWorldForTask(at, scene, scene_index, result.tasks, k);
        each(at, k);
      }
    });
  };
  if (result.robot) {
    std::vector<std::vector<StartCandidate>> spread(n);
    on_workers([&](ReplayWorld& at, int k) {
      const TraceTask& task = trace.tasks[k];
      spread[k] = SpreadCandidates(at.world, *result.robot, at.link_body,
                                   TcpPath(task, *result.robot).front().X_RG, task.finger_opening_m,
                                   {at.part_obstacle[scene_index[k]]}, sweep);
    });
    // Task after task: each starts from the configuration the one before ended in.
    Eigen::VectorXd q_robot = Eigen::VectorXd::Zero(result.robot->chain->num_joints());
    for (int k = 0; k < n; ++k) {
      const int p = scene_index[k];
      SetWorldForTask(world, scene, scene_index, result.tasks, k);
      FollowWithArm(trace.tasks[k], *result.robot, world, world.part_obstacle[p], sweep, spread[k],
                    q_robot, result.tasks[k]);
    }
  }
  on_workers([&](ReplayWorld& at, int k) {
    const int p = scene_index[k];
    SweepTaskPaths(at, result.robot, p, scene.parts[p].id, sweep, result.tasks[k]);
  });
  return result;
}

}  // namespace asmv::sim
