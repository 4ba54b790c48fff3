#include "sim/teach_auto.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include "parts/shapes.h"
#include "sim/bullet/collision_world.h"
#include "sim/replay.h"
#include "sim/scene_writer.h"
#include "tools/base/constants.h"
#include "tools/base/error.h"
#include "tools/base/log.h"
#include "tools/base/number_format.h"

namespace asmv::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// The workstation given to a scene without a robot: the shipped scenes' (scenegen): a
// 1200 x 900 x 50 mm table with its top at z = 0, the robot base at the origin facing +y,
// the assembly 0.5 m in front of it, the parts' start poses in a row 0.3 m in front.
const Vector3d kTableSize_m(1.2, 0.9, 0.05);
const Vector3d kTableCentre_m(0, 0.3, -0.025);
constexpr double kAssemblyY_m = 0.5;
constexpr double kStartY_m = 0.3;
constexpr double kStartFirstX_m = 0.15;  // nearest start spot beside the robot's front
constexpr double kStartGap_m = 0.03;
// Moves clear the rest of the assembly by this much, and travel this high above it.
constexpr double kClearance_m = 0.02;
constexpr double kTravelMargin_m = 0.05;
// Directions within this angle of one already tried are the same direction.
constexpr double kSameDirectionCos = 0.9998;  // 1.1 degrees
// Demonstrating hand: transfer and insertion speeds, the shortest move (as scenegen).
constexpr double kTransferSpeed_m_s = 0.25;
constexpr double kInsertSpeed_m_s = 0.05;
constexpr double kMinSegment_s = 0.5;
// Top-down grasp: the TCP this far below the part's top (fingertips 15 mm below the TCP),
// at most this share of the part's height; the pads need this margin inside the opening.
constexpr double kGraspDepth_m = 0.01;
constexpr double kGraspDepthShare = 0.4;
constexpr double kOpeningMargin_m = 0.01;
constexpr double kFingerReach_m = 0.015;
// Fingertips stay this far above the part's bottom, and pads this far off its sides when
// their clearance is checked.
constexpr double kFingerLift_m = 0.002;
// Grasp points tried along the part's top, as shares of its half length from the middle.
constexpr double kGraspOffsets[] = {0, 0.4, -0.4, 0.7, -0.7};
// An overlap present at the assembled pose is checked at this many poses per straight move.
constexpr int kOverlapSamples = 20;

// Axis-aligned bounds in W; empty until a point is added.
using Bounds = Eigen::AlignedBox3d;

Bounds BoundsOf(const parts::TriangleMesh& mesh_P, const Isometry3d& X_WP) {
  Bounds b;
  for (const Vector3d& v : mesh_P.vertices) b.extend(X_WP * v);
  return b;
}

Isometry3d Translation(const Vector3d& p) {
  Isometry3d X = Isometry3d::Identity();
  X.translation() = p;
  return X;
}

// The distance along unit `d` that takes `moving` clear of `others` (separated along one
// axis by kClearance_m), or 0 when they are apart already.
double ClearDistance(const Bounds& moving, const Bounds& others, const Vector3d& d) {
  if (others.isEmpty()) return kClearance_m;
  double best = 1e300;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-9) continue;
    const double need = d[k] > 0 ? others.max()[k] + kClearance_m - moving.min()[k]
                                 : moving.max()[k] - (others.min()[k] - kClearance_m);
    best = std::min(best, std::max(need, 0.0) / std::abs(d[k]));
  }
  return std::max(best, kClearance_m);
}

std::string Direction(const Vector3d& d) {
  return "[" + Trimmed(d.x() + 0.0, 3) + ", " + Trimmed(d.y() + 0.0, 3) + ", " + Trimmed(d.z() + 0.0, 3) + "]";
}

struct Candidate {
  Vector3d d;
  std::string source;
};

// Directions a part may leave by: its mate frames' z axes (both ways), its principal axes
// (both ways), then up.
std::vector<Candidate> Directions(const ScenePart& part) {
  std::vector<Candidate> out;
  auto add = [&](const Vector3d& d, const std::string& source) {
    for (const Candidate& c : out) {
      if (c.d.dot(d) > kSameDirectionCos) return;
    }
    out.push_back({d.normalized(), source});
  };
  const Matrix3d R_WP = part.X_WP_assembled->linear();
  add(Vector3d::UnitZ(), "up");
  for (const parts::MateFrame& f : part.frames) {
    const Vector3d z = R_WP * f.X_PF.linear().col(2);
    add(f.role == parts::FrameRole::kAlignment ? z : Vector3d(-z), "mate " + f.name);
    add(f.role == parts::FrameRole::kAlignment ? Vector3d(-z) : z, "mate " + f.name + " reversed");
  }
  const Eigen::SelfAdjointEigenSolver<Matrix3d> inertia(part.mass.I_Cm_P);
  for (int k = 0; k < 3; ++k) {
    const Vector3d a = R_WP * inertia.eigenvectors().col(k);
    add(a, "principal axis");
    add(-a, "principal axis");
  }
  return out;
}

// Joins a time-stamped move to `p_W` to `task`, orientation as the start's.
void MoveTo(KeyframeTask& task, const Vector3d& p_W, double speed_m_s) {
  const Keyframe& last = task.keyframes.back();
  const double length = (p_W - last.X_WP.translation()).norm();
  if (length < 1e-9) return;
  const double duration = std::max(kMinSegment_s, std::ceil(length / speed_m_s * 10) / 10);
  Isometry3d X = last.X_WP;
  X.translation() = p_W;
  task.keyframes.push_back({std::round((last.t_s + duration) * 10) / 10, X});
}

// Frame names: the reference on part P for Q is "mate_Q", the alignment on Q is "on_P".
void OrientMates(Scene& scene) {
  for (int later = 0; later < static_cast<int>(scene.parts.size()); ++later) {
    ScenePart& part = scene.parts[later];
    for (parts::MateFrame& f : part.frames) {
      if (f.role != parts::FrameRole::kReference || f.name.rfind("mate_", 0) != 0) continue;
      const std::string other = f.name.substr(5);
      const int earlier = scene.FindPart(other);
      if (earlier < 0 || earlier > later) continue;
      // `other` comes first: it carries.
      for (parts::MateFrame& g : scene.parts[earlier].frames) {
        if (g.name == "on_" + part.id && g.role == parts::FrameRole::kAlignment) {
          g.name = "mate_" + part.id;
          g.role = parts::FrameRole::kReference;
          f.name = "on_" + other;
          f.role = parts::FrameRole::kAlignment;
        }
      }
    }
  }
}

// Top-down grasp X_PG of `part` at its assembled pose: closing across the narrower of the
// horizontal principal directions of its top, the TCP on the middle line between the two
// sides, at the first of a few points along it (the centre, then towards the ends) where the
// fingers are clear of the other parts and of the table. `clear` says whether fingers
// holding a part of that width at X_WG are clear.
template <typename Clear>
Isometry3d TopDownGrasp(const ScenePart& part, double opening_m, const Clear& clear) {
  const Isometry3d& X_WP = *part.X_WP_assembled;
  const Bounds b = BoundsOf(part.mesh_P, X_WP);
  const double height = b.max().z() - b.min().z();
  const double depth = std::min(kGraspDepth_m, kGraspDepthShare * height);
  // The fingertips stay above the part's bottom (the table under it).
  const double tcp_z = std::max(b.max().z() - depth, b.min().z() + kFingerReach_m + kFingerLift_m);
  // The part's vertices the fingers reach (from the fingertips up to the top).
  std::vector<Vector3d> band;
  for (const Vector3d& v : part.mesh_P.vertices) {
    const Vector3d w = X_WP * v;
    if (w.z() >= tcp_z - kFingerReach_m) band.push_back(w);
  }
  Vector3d centre = Vector3d::Zero();
  for (const Vector3d& w : band) centre += w;
  centre /= std::max<size_t>(band.size(), 1);
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Vector3d& w : band) {
    const Eigen::Vector2d d = (w - centre).head<2>();
    scatter += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> axes(scatter);
  double width = 1e300;
  Eigen::Vector2d close = Eigen::Vector2d::UnitX(), along = Eigen::Vector2d::UnitY();
  double mid_u = 0, lo_v = 0, hi_v = 0;
  for (int k = 0; k < 2; ++k) {
    const Eigen::Vector2d u = axes.eigenvectors().col(k).normalized();
    const Eigen::Vector2d v(-u.y(), u.x());
    double lo = 1e300, hi = -1e300, vlo = 1e300, vhi = -1e300;
    for (const Vector3d& w : band) {
      lo = std::min(lo, w.head<2>().dot(u));
      hi = std::max(hi, w.head<2>().dot(u));
      vlo = std::min(vlo, w.head<2>().dot(v));
      vhi = std::max(vhi, w.head<2>().dot(v));
    }
    if (hi - lo < width) {
      width = hi - lo;
      close = u;
      along = v;
      mid_u = (lo + hi) / 2;
      lo_v = vlo;
      hi_v = vhi;
    }
  }
  if (width > opening_m - kOpeningMargin_m) {
    throw Error("part '" + part.id + "': no top-down grasp fits the gripper opening (" +
                Significant(opening_m, 4) + " m): the narrowest width across its top is " +
                Significant(width, 4) + " m");
  }
  // TCP z down (a half turn about x), its y (the closing direction) along `close`.
  const double yaw = std::atan2(close.x(), -close.y());
  const Eigen::Matrix3d R_WG = (Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(kPi, Vector3d::UnitX()))
                                   .toRotationMatrix();
  const double v_mid = (lo_v + hi_v) / 2, half = (hi_v - lo_v) / 2;
  Isometry3d first;
  for (int k = 0; k < static_cast<int>(std::size(kGraspOffsets)); ++k) {
    const Eigen::Vector2d xy = close * mid_u + along * (v_mid + kGraspOffsets[k] * half);
    Isometry3d X_WG = Translation(Vector3d(xy.x(), xy.y(), tcp_z));
    X_WG.linear() = R_WG;
    if (k == 0) first = X_WG;
    if (clear(X_WG, width)) return X_WP.inverse() * X_WG;
  }
  log::Warning("part '" + part.id + "': no top-down grasp with the fingers clear of the other "
               "parts at the assembled pose; grasped at the middle of its top");
  return X_WP.inverse() * first;
}

// The two fingers (robots/ur5e/ur5e_gripper.urdf: boxes 20 x 15 x 60 mm, from 45 mm behind
// the TCP to 15 mm past it along its z) closed on a part `width_m` wide, in the TCP frame G.
std::vector<parts::CollisionShape> FingerShapes(double width_m) {
  std::vector<parts::CollisionShape> shapes;
  for (double side : {-1.0, 1.0}) {
    parts::BoxShape box;
    box.half_extents_m = Vector3d(0.01, 0.0075, 0.03);
    box.X_PS = Translation(Vector3d(0, side * (width_m / 2 + 0.0075 + kFingerLift_m), -0.015));
    shapes.push_back(box);
  }
  return shapes;
}

}  // namespace

TeachResult TeachAuto(const Scene& input, const TeachOptions& options) {
  Scene scene = input;
  const int n = static_cast<int>(scene.parts.size());
  for (const ScenePart& part : scene.parts) {
    if (!part.X_WP_assembled) {
      throw Error(scene.path + ": part '" + part.id + "' has no assembled_pose to teach from");
    }
  }
  // A workstation and a robot, when the scene has none.
  if (!scene.robot) {
    SceneRobot& robot = scene.robot.emplace();
    robot.urdf_path = options.robot_urdf;
    robot.X_WR = Isometry3d(Eigen::AngleAxisd(kPi / 2, Vector3d::UnitZ()));
    robot.gripper_opening_m = options.gripper_opening_m;
    scene.workstation = Workstation{};
    scene.workstation.table_size_m = kTableSize_m;
    scene.workstation.X_WT = Translation(kTableCentre_m);
    Bounds assembly;
    for (const ScenePart& part : scene.parts) {
      assembly.extend(BoundsOf(part.mesh_P, *part.X_WP_assembled));
    }
    const Vector3d shift(-(assembly.min().x() + assembly.max().x()) / 2,
                         kAssemblyY_m - (assembly.min().y() + assembly.max().y()) / 2, -assembly.min().z());
    for (ScenePart& part : scene.parts) part.X_WP_assembled = Translation(shift) * *part.X_WP_assembled;
  }
  const double opening = scene.robot->gripper_opening_m;

  // The collision world: every part's mesh at its assembled pose and the table, as obstacles;
  // every part's collision shapes as a moving body.
  CollisionWorld world;
  const Isometry3d X_WT = scene.workstation.X_WT;
  const parts::TriangleMesh table_mesh = scene.workstation.mesh_path.empty()
                                             ? parts::MakeBox(scene.workstation.table_size_m)
                                             : scene.workstation.mesh_T;
  std::vector<ObstacleId> obstacle(n);
  std::vector<BodyId> body(n);
  std::vector<Bounds> bounds(n);
  for (int p = 0; p < n; ++p) {
    const ScenePart& part = scene.parts[p];
    obstacle[p] = world.AddObstacle(part.id, part.mesh_P, *part.X_WP_assembled);
    body[p] = world.AddMovingBody(part.id, PartCollisionShapes(part, options.decomposition));
    bounds[p] = BoundsOf(part.mesh_P, *part.X_WP_assembled);
  }
  world.AddObstacle(kWorkstationName, table_mesh, X_WT);
  SweepOptions sweep;
  sweep.touch_tolerance_m = scene.physics.touch_tolerance_m;

  // Disassembly: the highest part that can leave first.
  std::vector<bool> present(n, true);
  std::vector<int> removed;
  std::vector<std::vector<Isometry3d>> removal_path(n);
  TeachResult result;
  while (static_cast<int>(removed.size()) < n) {
    std::vector<int> order;
    for (int p = 0; p < n; ++p) {
      if (present[p]) order.push_back(p);
    }
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return bounds[a].max().z() > bounds[b].max().z(); });
    std::string tried;
    bool done = false;
    for (int p : order) {
      const ScenePart& part = scene.parts[p];
      Bounds others;
      std::set<ObstacleId> ignore = {obstacle[p]};
      for (int q = 0; q < n; ++q) {
        if (q == p) continue;
        if (present[q]) {
          others.extend(bounds[q]);
        } else {
          ignore.insert(obstacle[q]);
        }
      }
      const double travel_z = std::max(others.isEmpty() ? bounds[p].max().z() : others.max().z(),
                                        bounds[p].max().z()) + kTravelMargin_m;
      std::string part_tried;
      for (const Candidate& c : Directions(part)) {
        const double distance = ClearDistance(bounds[p], others, c.d);
        const Isometry3d& X0 = *part.X_WP_assembled;
        const Isometry3d X1 = Translation(c.d * distance) * X0;
        // Then up, to travel above what remains.
        const double rise = travel_z - (bounds[p].min().z() + c.d.z() * distance);
        std::vector<Isometry3d> path = {X0, X1};
        if (rise > 0) path.push_back(Translation(Vector3d(0, 0, rise + kClearance_m)) * X1);
        // Exported models may overlap a little at the assembled pose: an obstacle the part
        // is in at the start is swept past when the overlap never deepens along the path.
        std::map<ObstacleId, double> start_depth;
        for (const Penetration& pen : world.Penetrations(body[p], X0, ignore, sweep)) {
          start_depth[pen.obstacle] = pen.depth_m;
        }
        SweepRequest request;
        request.body = body[p];
        request.X_WB = path;
        request.ignore = ignore;
        for (const auto& [id, depth] : start_depth) request.ignore.insert(id);
        SweepResult swept = world.Sweep(request, sweep);
        for (size_t s = 0; s + 1 < path.size() && !start_depth.empty(); ++s) {
          for (int k = 1; k <= kOverlapSamples; ++k) {
            const double f = static_cast<double>(k) / kOverlapSamples;
            Isometry3d X = path[s];
            X.translation() += f * (path[s + 1].translation() - path[s].translation());
            for (const Penetration& pen : world.Penetrations(body[p], X, ignore, sweep)) {
              const auto it = start_depth.find(pen.obstacle);
              if (it != start_depth.end() && pen.depth_m > it->second + sweep.touch_tolerance_m) {
                swept.hits.push_back({pen.obstacle, pen.obstacle_name, static_cast<int>(s), f});
              }
            }
          }
        }
        if (swept.hits.empty()) {
          removal_path[p] = path;
          result.removals.push_back({part.id, c.d, distance, c.source});
          done = true;
          break;
        }
        part_tried += (part_tried.empty() ? "" : ", ") + Direction(c.d) + " (" + c.source +
                      ": hits " + swept.hits.front().obstacle_name + ")";
      }
      if (done) {
        present[p] = false;
        removed.push_back(p);
        break;
      }
      tried += "\n  " + part.id + ": " + part_tried;
    }
    if (!done) {
      throw Error(scene.path + ": these parts cannot be taken apart by straight moves (each "
                  "direction tried, and what it hits):" + tried);
    }
  }

  // Insertion order: the reverse of the removals.
  std::vector<int> insertion(removed.rbegin(), removed.rend());
  std::vector<ScenePart> ordered;
  std::vector<std::vector<Isometry3d>> paths;
  for (int p : insertion) {
    ordered.push_back(scene.parts[p]);
    paths.push_back(removal_path[p]);
  }
  std::map<std::string, int> index_of;  // world obstacle index of each part
  for (int p = 0; p < n; ++p) index_of[scene.parts[p].id] = p;
  scene.parts = std::move(ordered);
  OrientMates(scene);
  // A seat on the workstation for the first part and every part that mates with none before.
  for (int k = 0; k < n; ++k) {
    ScenePart& part = scene.parts[k];
    const bool mated = std::any_of(part.frames.begin(), part.frames.end(), [](const auto& f) {
      return f.role == parts::FrameRole::kAlignment;
    });
    if (k > 0 && mated) continue;
    scene.workstation.frames.push_back(
        {part.id + "_seat", parts::FrameRole::kReference, *part.X_WP_assembled});
    part.frames.push_back({"seat", parts::FrameRole::kAlignment, Isometry3d::Identity()});
  }

  // Start poses in a row in front of the robot, alternately right and left, each part in its
  // assembled orientation standing on the table; then the keyframes.
  double next_x[2] = {kStartFirstX_m, -kStartFirstX_m};
  result.keyframes.tasks.clear();
  for (int k = 0; k < n; ++k) {
    ScenePart& part = scene.parts[k];
    if (!input.robot) {
      Isometry3d R = *part.X_WP_assembled;
      R.translation().setZero();
      const Bounds b = BoundsOf(part.mesh_P, R);
      const int side = k % 2;
      const double width = b.max().x() - b.min().x();
      const double x = side == 0 ? next_x[0] - b.min().x() : next_x[1] - b.max().x();
      next_x[side] += side == 0 ? width + kStartGap_m : -(width + kStartGap_m);
      part.X_WP_start =
          Translation(Vector3d(x, kStartY_m - (b.min().y() + b.max().y()) / 2, -b.min().z())) * R;
    }
    KeyframeTask& task = result.keyframes.tasks.emplace_back();
    task.part = part.id;
    const int p = index_of.at(part.id);
    task.X_PG = TopDownGrasp(part, opening, [&](const Isometry3d& X_WG, double width) {
      const BodyId fingers = world.AddMovingBody(part.id + " fingers", FingerShapes(width));
      return world.Penetrations(fingers, X_WG, {obstacle[p]}, sweep).empty();
    });
    task.keyframes.push_back({0.0, part.X_WP_start});
    // Up from the start to where the removal ended (above what was left of the assembly),
    // across, and back along the removal.
    const std::vector<Isometry3d>& removal = paths[k];
    const Vector3d high = removal.back().translation();
    const double travel_z = std::max(high.z(), part.X_WP_start.translation().z() + kClearance_m);
    MoveTo(task, Vector3d(part.X_WP_start.translation().x(), part.X_WP_start.translation().y(), travel_z),
           kInsertSpeed_m_s);
    MoveTo(task, Vector3d(high.x(), high.y(), travel_z), kTransferSpeed_m_s);
    for (auto it = removal.rbegin(); it != removal.rend(); ++it) {
      MoveTo(task, it->translation(), kInsertSpeed_m_s);
    }
  }
  result.keyframes.path = "";
  scene.keyframes_path.clear();
  result.scene = std::move(scene);
  return result;
}

std::string FormatKeyframesYaml(const KeyframeFile& keyframes,
                                const std::vector<std::string>& comments) {
  std::ostringstream out;
  for (const std::string& line : comments) out << "# " << line << "\n";
  out << "version: 1\n"
      << "rate_hz: " << Shortest(keyframes.rate_hz) << "\n"
      << "seed: " << keyframes.seed << "\n"
      << "tasks:\n";
  for (const KeyframeTask& task : keyframes.tasks) {
    out << "  - part: " << task.part << "\n"
        << "    grasp: " << FormatYamlPose(task.X_PG, 1.0, 6) << "\n"
        << "    keyframes:\n";
    for (const Keyframe& k : task.keyframes) {
      out << "      - {t: " << Trimmed(k.t_s, 3)
          << ", position: " << FormatYamlTriple(k.X_WP.translation(), 6) << ", rpy_deg: "
          << FormatYamlTriple(RollPitchYawOf(k.X_WP.linear()) * kDegPerRad, 6) << "}\n";
    }
  }
  return out.str();
}

}  // namespace asmv::sim
