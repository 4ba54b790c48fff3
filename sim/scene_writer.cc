#include "sim/scene_writer.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <type_traits>
#include <variant>

#include "tools/base/constants.h"
#include "tools/base/error.h"
#include "tools/base/number_format.h"

namespace asmv::sim {
namespace {

namespace fs = std::filesystem;
using Eigen::Isometry3d;
using Eigen::Vector3d;

// Angles in degrees to 1e-6: far below any fit, and exact for the round angles people type.
constexpr int kAngleDecimals = 6;

bool SamePhysics(const PhysicsSettings& a, const PhysicsSettings& b) {
  return a.time_step_s == b.time_step_s && a.gravity_m_s2 == b.gravity_m_s2 &&
         a.touch_tolerance_m == b.touch_tolerance_m &&
         a.alignment_distance_m == b.alignment_distance_m &&
         a.alignment_angle_rad == b.alignment_angle_rad && a.settle_time_s == b.settle_time_s &&
         a.stable_drift_m == b.stable_drift_m && a.stable_tilt_rad == b.stable_tilt_rad;
}

class SceneYamlWriter {
 public:
  SceneYamlWriter(const Scene& scene, const SceneWriteOptions& options)
      : scene_(scene),
        options_(options),
        metres_per_unit_(MetresPer(scene.units)),
        decimals_(static_cast<int>(
            std::lround(-std::log10(options.length_resolution_m / metres_per_unit_)))) {}

  std::string Write() {
    for (const std::string& line : options_.header_comments) out_ << Comment(line) << "\n";
    out_ << "version: " << scene_.version << "\n"
         << "units: " << LengthUnitName(scene_.units) << "\n";
    WriteWorkstation(scene_.workstation);
    if (scene_.robot) WriteRobot(*scene_.robot);
    if (!scene_.keyframes_path.empty())
      out_ << "keyframes: " << Path(scene_.keyframes_path) << "\n";
    if (!scene_.trace_path.empty()) out_ << "trace: " << Path(scene_.trace_path) << "\n";
    if (!SamePhysics(scene_.physics, PhysicsSettings{})) WritePhysics(scene_.physics);
    out_ << "parts:\n";
    for (std::size_t i = 0; i < scene_.parts.size(); ++i) {
      if (i < options_.part_comments.size() && !options_.part_comments[i].empty()) {
        out_ << "  " << Comment(options_.part_comments[i]) << "\n";
      }
      WritePart(scene_.parts[i]);
    }
    return out_.str();
  }

 private:
  static std::string Comment(const std::string& line) { return line.empty() ? "#" : "# " + line; }
  static std::string Number(double value) { return Shortest(value + 0.0); }  // -0 as 0

  std::string Length(double metres) const { return Trimmed(metres / metres_per_unit_, decimals_); }
  std::string Lengths(const Vector3d& metres) const {
    return FormatYamlTriple(metres / metres_per_unit_, decimals_);
  }
  std::string Pose(const Isometry3d& X) const {
    return FormatYamlPose(X, metres_per_unit_, decimals_);
  }
  // A primitive's pose: rpy_deg only when rotated.
  std::string PrimitivePose(const Isometry3d& X_PS) const {
    if (X_PS.linear() == Eigen::Matrix3d::Identity()) {
      return "{position: " + Lengths(X_PS.translation()) + "}";
    }
    return Pose(X_PS);
  }
  std::string Path(const std::string& path) const {
    // A relative path (resolved against a relative scene folder: "dir/../mesh.stl") is made
    // absolute when the folder is, or no relative path would join them.
    fs::path p(path);
    const fs::path folder(scene_.directory);
    if (!p.empty() && p.is_relative() && folder.is_absolute()) p = fs::absolute(p);
    const fs::path relative = p.lexically_normal().lexically_relative(folder.lexically_normal());
    return relative.empty() ? path : relative.string();
  }

  void WriteFrames(const std::vector<parts::MateFrame>& frames, const std::string& indent) {
    if (frames.empty()) return;
    out_ << indent << "frames:\n";
    for (const parts::MateFrame& f : frames) {
      out_ << indent << "  - {name: " << f.name << ", role: " << parts::FrameRoleName(f.role)
           << ", pose: " << Pose(f.X_PF) << "}\n";
    }
  }

  void WriteWorkstation(const Workstation& ws) {
    out_ << "workstation:\n";
    if (ws.mesh_path.empty()) {
      out_ << "  table:\n"
           << "    size: " << Lengths(ws.table_size_m) << "\n"
           << "    pose: " << Pose(ws.X_WT) << "\n";
    } else {
      out_ << "  mesh: " << Path(ws.mesh_path) << "\n"
           << "  pose: " << Pose(ws.X_WT) << "\n";
    }
    if (ws.friction != kDefaultFriction) out_ << "  friction: " << Number(ws.friction) << "\n";
    WriteFrames(ws.frames, "  ");
  }

  void WriteRobot(const SceneRobot& robot) {
    out_ << "robot:\n"
         << "  urdf: " << Path(robot.urdf_path) << "\n"
         << "  base_pose: " << Pose(robot.X_WR) << "\n"
         << "  tcp_link: " << robot.tcp_link << "\n"
         << "  gripper_opening: " << Length(robot.gripper_opening_m) << "\n";
  }

  void WritePhysics(const PhysicsSettings& physics) {
    const Vector3d& g = physics.gravity_m_s2;
    out_ << "physics:\n"
         << "  time_step: " << Number(physics.time_step_s) << "\n"
         << "  gravity: [" << Number(g.x()) << ", " << Number(g.y()) << ", " << Number(g.z())
         << "]\n"
         << "  touch_tolerance: " << Length(physics.touch_tolerance_m) << "\n"
         << "  alignment_distance: " << Length(physics.alignment_distance_m) << "\n"
         << "  alignment_angle_deg: "
         << Trimmed(physics.alignment_angle_rad * kDegPerRad, kAngleDecimals) << "\n";
    // The stability settings only when set: scenes written before they existed stay the same.
    const PhysicsSettings defaults;
    if (physics.settle_time_s != defaults.settle_time_s) {
      out_ << "  settle_time: " << Number(physics.settle_time_s) << "\n";
    }
    if (physics.stable_drift_m != defaults.stable_drift_m) {
      out_ << "  stable_drift: " << Length(physics.stable_drift_m) << "\n";
    }
    if (physics.stable_tilt_rad != defaults.stable_tilt_rad) {
      out_ << "  stable_tilt_deg: " << Trimmed(physics.stable_tilt_rad * kDegPerRad, kAngleDecimals)
           << "\n";
    }
  }

  void WriteCollision(const ScenePart& part) {
    if (part.collision_source == CollisionSource::kDecompose) {
      out_ << "    collision: decompose\n";
      return;
    }
    const bool pieces = part.collision_source == CollisionSource::kPieces;
    out_ << "    collision:\n      " << (pieces ? "pieces" : "primitives") << ":\n";
    for (const parts::CollisionShape& shape : part.collision_shapes) {
      if (pieces != std::holds_alternative<parts::ConvexPiece>(shape)) {
        throw Error("part '" + part.id + "': its collision is " +
                    CollisionSourceName(part.collision_source) + ", but it holds a " +
                    (pieces ? "primitive" : "convex piece"));
      }
      out_ << "        - " << Shape(shape) << "\n";
    }
  }

  std::string Shape(const parts::CollisionShape& shape) const {
    auto with_pose = [&](const Isometry3d& X_PS) {
      return X_PS.matrix() == Eigen::Matrix4d::Identity() ? std::string("}")
                                                          : ", pose: " + PrimitivePose(X_PS) + "}";
    };
    return std::visit(
        [&](const auto& s) -> std::string {
          using T = std::decay_t<decltype(s)>;
          if constexpr (std::is_same_v<T, parts::ConvexPiece>) {
            std::string points;
            for (const Vector3d& p : s.points_P)
              points += (points.empty() ? "" : ", ") + Lengths(p);
            return "[" + points + "]";
          } else if constexpr (std::is_same_v<T, parts::BoxShape>) {
            return "box: {size: " + Lengths(2 * s.half_extents_m) + with_pose(s.X_PS);
          } else if constexpr (std::is_same_v<T, parts::CylinderShape>) {
            return "cylinder: {radius: " + Length(s.radius_m) + ", length: " + Length(s.length_m) +
                   with_pose(s.X_PS);
          } else {
            return "sphere: {radius: " + Length(s.radius_m) + with_pose(s.X_PS);
          }
        },
        shape);
  }

  void WritePart(const ScenePart& part) {
    out_ << "  - id: " << part.id << "\n"
         << "    mesh: " << Path(part.mesh_path) << "\n";
    if (part.collision_source != CollisionSource::kDecompose || options_.write_part_defaults) {
      WriteCollision(part);
    }
    if (part.concavity_m) out_ << "    concavity: " << Shortest(*part.concavity_m / metres_per_unit_) << "\n";
    if (part.concavity_fraction) out_ << "    concavity: " << Shortest(100 * *part.concavity_fraction) << "%\n";
    if (part.density_kg_m3) out_ << "    density: " << Number(*part.density_kg_m3) << "\n";
    if (part.mass_kg) out_ << "    mass: " << Number(*part.mass_kg) << "\n";
    if (part.friction != kDefaultFriction || options_.write_part_defaults) {
      out_ << "    friction: " << Number(part.friction) << "\n";
    }
    out_ << "    start_pose: " << Pose(part.X_WP_start) << "\n";
    if (part.X_WP_assembled) out_ << "    assembled_pose: " << Pose(*part.X_WP_assembled) << "\n";
    WriteFrames(part.frames, "    ");
  }

  const Scene& scene_;
  const SceneWriteOptions& options_;
  const double metres_per_unit_;
  const int decimals_;
  std::ostringstream out_;
};

}  // namespace

std::string FormatSceneYaml(const Scene& scene, const SceneWriteOptions& options) {
  return SceneYamlWriter(scene, options).Write();
}

Vector3d RollPitchYawOf(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return Vector3d(roll, pitch, yaw);
}

std::string FormatYamlTriple(const Vector3d& v, int decimals) {
  std::string text = "[";
  for (int k = 0; k < 3; ++k) {
    if (k > 0) text += ", ";
    text += Trimmed(v[k], decimals);
  }
  text += "]";
  return text;
}

std::string FormatYamlPose(const Isometry3d& X, double metres_per_unit, int decimals) {
  return "{position: " + FormatYamlTriple(X.translation() / metres_per_unit, decimals) +
         ", rpy_deg: " + FormatYamlTriple(RollPitchYawOf(X.linear()) * kDegPerRad, kAngleDecimals) +
         "}";
}

}  // namespace asmv::sim
