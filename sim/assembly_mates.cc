#include "sim/assembly_mates.h"

#include <cmath>

#include "parts/shapes.h"
#include "tools/base/constants.h"
#include "tools/base/error.h"
#include "tools/base/number_format.h"
#include "tools/base/yaml_input.h"

namespace asmv::sim {
namespace {

using Eigen::Isometry3d;
using Eigen::Vector3d;

Eigen::Matrix3d FixedAxesRotation(const Vector3d& rpy_rad) {
  return (Eigen::AngleAxisd(rpy_rad.z(), Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy_rad.y(), Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy_rad.x(), Vector3d::UnitX()))
      .toRotationMatrix();
}

class PoseReader {
 public:
  PoseReader(const YamlFile& file, double metres_per_unit)
      : file_(file), metres_per_unit_(metres_per_unit) {}

  Isometry3d Read(const YAML::Node& node) const {
    if (node.IsSequence()) return FromSix(node);
    if (!node.IsMap()) Fail(node);
    if (node["final_state"]) return FromSix(node["final_state"]);
    file_.RejectUnknownKeys(node, {"position", "rpy_deg", "quaternion", "final_state"});
    Isometry3d X = Isometry3d::Identity();
    X.translation() = Numbers(file_.Required(node, "position"), 3) * metres_per_unit_;
    if (node["rpy_deg"] && node["quaternion"]) {
      file_.Fail(node, "give either rpy_deg or quaternion, not both");
    }
    if (node["rpy_deg"]) X.linear() = FixedAxesRotation(Numbers(node["rpy_deg"], 3) * kRadPerDeg);
    if (node["quaternion"]) {
      const Eigen::VectorXd q = Numbers(node["quaternion"], 4);
      const Eigen::Quaterniond quaternion(q[0], q[1], q[2], q[3]);
      if (std::abs(quaternion.norm() - 1.0) > kUnitQuaternionTolerance) {
        file_.Fail(node["quaternion"], "quaternion is not of unit length");
      }
      X.linear() = quaternion.normalized().toRotationMatrix();
    }
    return X;
  }

 private:
  [[noreturn]] void Fail(const YAML::Node& node) const {
    file_.Fail(node,
               "expected a pose: {position: [x, y, z], rpy_deg: [r, p, y]}, [x, y, z, rx, ry, rz] "
               "(radians) or {final_state: [x, y, z, rx, ry, rz]}");
  }
  Eigen::VectorXd Numbers(const YAML::Node& node, int count) const {
    if (!node.IsSequence() || static_cast<int>(node.size()) != count) Fail(node);
    Eigen::VectorXd v(count);
    for (int k = 0; k < count; ++k) {
      v[k] = file_.As<double>(node[k], "a number");
      if (!std::isfinite(v[k])) file_.Fail(node[k], "expected a finite number");
    }
    return v;
  }
  Isometry3d FromSix(const YAML::Node& node) const {
    const Eigen::VectorXd v = Numbers(node, 6);
    Isometry3d X = Isometry3d::Identity();
    X.translation() = v.head<3>() * metres_per_unit_;
    X.linear() = FixedAxesRotation(v.tail<3>());
    return X;
  }

  const YamlFile& file_;
  const double metres_per_unit_;
};

// To the micrometre: finer is rounding noise of the meshes' coordinates.
std::string Length(double metres, LengthUnit unit) {
  const int decimals = static_cast<int>(std::lround(std::log10(MetresPer(unit) / 1e-6)));
  return Trimmed(metres / MetresPer(unit), decimals);
}

std::string Point(const Vector3d& p_m, LengthUnit unit) {
  return "[" + Length(p_m.x(), unit) + ", " + Length(p_m.y(), unit) + ", " +
         Length(p_m.z(), unit) + "]";
}

}  // namespace

std::map<std::string, Isometry3d> LoadAssembledPoses(const std::string& path,
                                                      double metres_per_unit) {
  const YamlFile file = YamlFile::Load(path);
  if (!file.root().IsMap()) {
    file.Fail(file.root(), "expected a map from part ids or mesh file names to poses");
  }
  const PoseReader reader(file, metres_per_unit);
  std::map<std::string, Isometry3d> poses;
  for (const auto& entry : file.root()) {
    const std::string key = file.As<std::string>(entry.first, "a part id or file name");
    if (!poses.emplace(key, reader.Read(entry.second)).second) {
      file.Fail(entry.first, "'" + key + "' is given twice");
    }
  }
  return poses;
}

std::vector<SceneMate> AddInferredMates(Scene& scene, const parts::MateInferenceOptions& options) {
  std::vector<int> index;  // scene part of each mesh
  std::vector<parts::TriangleMesh> meshes_W;
  for (int p = 0; p < static_cast<int>(scene.parts.size()); ++p) {
    const ScenePart& part = scene.parts[p];
    if (!part.X_WP_assembled) continue;
    index.push_back(p);
    meshes_W.push_back(parts::TransformMesh(*part.X_WP_assembled, part.mesh_P));
  }
  std::vector<SceneMate> mates;
  for (parts::InferredMate& inferred : parts::InferMates(meshes_W, options)) {
    inferred.carrier = index[inferred.carrier];
    inferred.placed = index[inferred.placed];
    ScenePart& carrier = scene.parts[inferred.carrier];
    ScenePart& placed = scene.parts[inferred.placed];
    SceneMate mate{inferred, carrier.id, placed.id, "mate_" + placed.id, "on_" + carrier.id};
    auto add = [&](ScenePart& part, const std::string& name, parts::FrameRole role) {
      for (const parts::MateFrame& f : part.frames) {
        if (f.name == name) throw Error("part '" + part.id + "' already has a frame '" + name + "'");
      }
      part.frames.push_back({name, role, part.X_WP_assembled->inverse() * inferred.X_AF});
    };
    add(carrier, mate.reference_frame, parts::FrameRole::kReference);
    add(placed, mate.alignment_frame, parts::FrameRole::kAlignment);
    mates.push_back(std::move(mate));
  }
  return mates;
}

std::string DescribeMate(const SceneMate& mate, LengthUnit unit) {
  const parts::InferredMate& m = mate.mate;
  const double area_unit = MetresPer(unit) * MetresPer(unit);
  std::string text = mate.carrier + " -> " + mate.placed + ": " + parts::MateKindName(m.kind) +
                     ", contact " + Significant(m.contact_area_m2 / area_unit, 4) + " " +
                     LengthUnitName(unit) + "^2, " +
                     (m.kind == parts::MateKind::kCoaxial ? "axis " : "normal ") + "[" +
                     Trimmed(m.X_AF(0, 2), 4) + ", " + Trimmed(m.X_AF(1, 2), 4) + ", " +
                     Trimmed(m.X_AF(2, 2), 4) + "] at " + Point(m.X_AF.translation(), unit) +
                     " " + LengthUnitName(unit) + ", gap max " + Length(m.max_gap_m, unit) +
                     " mean " + Length(m.mean_gap_m, unit) + " " + LengthUnitName(unit);
  if (m.clearance_fit) {
    text += ", clearance fit: shaft radius " + Length(m.radius_m, unit) + ", bore radius " +
            Length(m.outer_radius_m, unit) + ", clearance " + Length(m.clearance_m, unit) +
            ", axis offset " + Length(m.axis_offset_m, unit) + " " + LengthUnitName(unit) +
            ", facing " + Significant(m.fit_area_m2 / area_unit, 4) + " " + LengthUnitName(unit) +
            "^2";
  } else if (m.kind == parts::MateKind::kCoaxial) {
    text += ", radius " + Length(m.radius_m, unit) + " " + LengthUnitName(unit);
  }
  return text;
}

}  // namespace asmv::sim
