#include "sim/scene.h"

#include <cstdio>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>

#include "parts/convex_hull.h"
#include "parts/mesh_import.h"
#include "planner/part_index.h"
#include "parts/shapes.h"
#include "tools/base/error.h"
#include "tools/base/yaml_input.h"

#include "robots/robot_model.h"
#include "tools/base/constants.h"
#include "tools/base/number_format.h"

namespace asmv::sim {
namespace {

namespace fs = std::filesystem;
using Eigen::Isometry3d;
using Eigen::Vector3d;

// No robot cell is larger: a part mesh reaching farther from its origin is in the wrong unit
// (millimetres read as metres is the common mistake), or broken.
constexpr double kLargestCell_m = 100.0;

class SceneReader {
 public:
  SceneReader(const YamlFile& file, const SceneLoadOptions& options)
      : file_(file), options_(options) {}

  Scene Read() {
    const YAML::Node& root = file_.root();
    if (!root.IsMap()) file_.Fail(root, "expected a scene (a map with version, parts, ...)");
    file_.RejectUnknownKeys(root, {"version", "units", "workstation", "parts", "robot", "trace",
                                   "keyframes", "physics", "camera"});
    Scene scene;
    scene.path = file_.path();
    scene.directory = fs::path(file_.path()).parent_path().string();
    scene_dir_ = scene.directory;
    const YAML::Node version = file_.Required(root, "version");
    scene.version = file_.As<int>(version, "an integer version");
    if (scene.version != 1) file_.Fail(version, "unsupported scene version (this build reads 1)");
    if (root["units"]) scene.units = ReadUnit(root["units"]);
    length_scale_ = MetresPer(scene.units);
    if (root["physics"]) scene.physics = ReadPhysics(root["physics"]);
    if (root["camera"]) scene.camera = ReadCamera(root["camera"]);
    scene.workstation = ReadWorkstation(file_.Required(root, "workstation"));
    const YAML::Node parts = file_.Required(root, "parts");
    if (!parts.IsSequence() || parts.size() == 0) file_.Fail(parts, "expected a list of parts");
    if (parts.size() > static_cast<size_t>(planner::kMaxParts)) {
      file_.Fail(parts, std::to_string(parts.size()) + " parts, more than the " +
                            std::to_string(planner::kMaxParts) + " a product may have");
    }
    std::map<std::string, YAML::Node> seen;
    for (const YAML::Node& node : parts) {
      ScenePart part = ReadPart(node);
      const auto [it, inserted] = seen.emplace(part.id, node);
      if (!inserted) {
        file_.Fail(node["id"], "duplicate part id '" + part.id + "' (first at " +
                                   file_.Where(it->second) + ")");
      }
      scene.parts.push_back(std::move(part));
    }
    if (root["robot"]) scene.robot = ReadRobot(root["robot"]);
    if (root["trace"]) scene.trace_path = Resolve(root["trace"], "a trace file name");
    if (root["keyframes"]) {
      scene.keyframes_path = Resolve(root["keyframes"], "a keyframe file name");
      RequireFile(root["keyframes"], scene.keyframes_path, "keyframe file");
    }
    return scene;
  }

 private:
  LengthUnit ReadUnit(const YAML::Node& node) const {
    const std::string name = file_.As<std::string>(node, "a unit name");
    if (const std::optional<LengthUnit> unit = ParseLengthUnit(name)) return *unit;
    file_.Fail(node, "unknown unit '" + name + "' (expected m, cm or mm)");
  }

  double Number(const YAML::Node& node, const char* what) const {
    const double value = file_.As<double>(node, what);
    if (!std::isfinite(value)) file_.Fail(node, std::string("expected ") + what + ", got a non-finite number");
    return value;
  }
  double Positive(const YAML::Node& node, const char* what) const {
    const double value = Number(node, what);
    if (!(value > 0)) file_.Fail(node, std::string("expected ") + what + " (positive)");
    return value;
  }
  double NonNegative(const YAML::Node& node, const char* what) const {
    const double value = Number(node, what);
    if (value < 0) file_.Fail(node, std::string("expected ") + what + " (zero or more)");
    return value;
  }

  // camera: {direction: [x, y, z]} or {eye: [x, y, z], target: [x, y, z]}, lengths in the
  // scene's units, and fov_deg.
  SceneCamera ReadCamera(const YAML::Node& node) const {
    if (!node.IsMap()) file_.Fail(node, "expected a camera: direction, or eye and target");
    file_.RejectUnknownKeys(node, {"direction", "eye", "target", "fov_deg"});
    SceneCamera camera;
    if (node["direction"]) {
      if (node["eye"] || node["target"]) {
        file_.Fail(node, "a camera has a direction or an eye and a target, not both");
      }
      const Vector3d direction = Triple(node["direction"], "a view direction");
      if (!(direction.norm() > 0)) file_.Fail(node["direction"], "a view direction cannot be zero");
      camera.direction_W = direction.normalized();
    } else {
      camera.eye_W = Triple(file_.Required(node, "eye"), "an eye position") * length_scale_;
      camera.target_W = Triple(file_.Required(node, "target"), "a target position") * length_scale_;
      if (!((camera.target_W - camera.eye_W).norm() > 0)) {
        file_.Fail(node, "the camera's eye and target are the same point");
      }
    }
    if (node["fov_deg"]) {
      const double fov = Number(node["fov_deg"], "a field of view in degrees");
      if (!(fov > 0 && fov < 180)) file_.Fail(node["fov_deg"], "expected a field of view between 0 and 180 degrees");
      camera.vertical_fov_rad = fov * kRadPerDeg;
    }
    return camera;
  }

  Vector3d Triple(const YAML::Node& node, const char* what) const {
    if (!node.IsSequence() || node.size() != 3) {
      file_.Fail(node, std::string("expected ") + what + " as a list of 3 numbers");
    }
    return Vector3d(Number(node[0], what), Number(node[1], what), Number(node[2], what));
  }

  // {position: [x, y, z], rpy_deg: [r, p, y]} or {position, quaternion: [w, x, y, z]}.
  Isometry3d Pose(const YAML::Node& node) const {
    if (!node.IsMap()) file_.Fail(node, "expected a pose {position: [x, y, z], rpy_deg: [r, p, y]}");
    file_.RejectUnknownKeys(node, {"position", "rpy_deg", "quaternion"});
    Isometry3d X = Isometry3d::Identity();
    X.translation() = Triple(file_.Required(node, "position"), "a position") * length_scale_;
    if (node["rpy_deg"] && node["quaternion"]) {
      file_.Fail(node, "give either rpy_deg or quaternion, not both");
    }
    if (node["rpy_deg"]) {
      const Vector3d rpy = Triple(node["rpy_deg"], "roll, pitch, yaw in degrees") *
                           kRadPerDeg;
      X.linear() = (Eigen::AngleAxisd(rpy.z(), Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(rpy.y(), Vector3d::UnitY()) *
                    Eigen::AngleAxisd(rpy.x(), Vector3d::UnitX()))
                       .toRotationMatrix();
    } else if (node["quaternion"]) {
      const YAML::Node q = node["quaternion"];
      if (!q.IsSequence() || q.size() != 4) file_.Fail(q, "expected a quaternion [w, x, y, z]");
      Eigen::Quaterniond quaternion(Number(q[0], "a quaternion"), Number(q[1], "a quaternion"),
                                    Number(q[2], "a quaternion"), Number(q[3], "a quaternion"));
      if (std::abs(quaternion.norm() - 1.0) > kUnitQuaternionTolerance) {
        file_.Fail(q, "quaternion is not of unit length (norm " + std::to_string(quaternion.norm()) + ")");
      }
      X.linear() = quaternion.normalized().toRotationMatrix();
    }
    return X;
  }

  std::string Resolve(const YAML::Node& node, const char* what) const {
    const std::string name = file_.As<std::string>(node, what);
    if (name.empty()) file_.Fail(node, std::string("expected ") + what);
    const fs::path path(name);
    return (path.is_absolute() ? path : fs::path(scene_dir_) / path).lexically_normal().string();
  }

  void RequireFile(const YAML::Node& node, const std::string& path, const char* what) const {
    std::error_code error;
    if (!fs::is_regular_file(path, error)) file_.Fail(node, std::string(what) + " not found: " + path);
  }

  std::vector<parts::MateFrame> Frames(const YAML::Node& node) const {
    if (!node.IsSequence()) file_.Fail(node, "expected a list of frames");
    std::vector<parts::MateFrame> frames;
    for (const YAML::Node& entry : node) {
      if (!entry.IsMap()) file_.Fail(entry, "expected a frame {name, role, pose}");
      file_.RejectUnknownKeys(entry, {"name", "role", "pose"});
      parts::MateFrame frame;
      frame.name = file_.As<std::string>(file_.Required(entry, "name"), "a frame name");
      const YAML::Node role = file_.Required(entry, "role");
      const auto parsed = parts::ParseFrameRole(file_.As<std::string>(role, "a frame role"));
      if (!parsed) file_.Fail(role, "unknown frame role (expected reference or alignment)");
      frame.role = *parsed;
      frame.X_PF = Pose(file_.Required(entry, "pose"));
      for (const parts::MateFrame& other : frames) {
        if (other.name == frame.name) file_.Fail(entry["name"], "duplicate frame name '" + frame.name + "'");
      }
      frames.push_back(std::move(frame));
    }
    return frames;
  }

  PhysicsSettings ReadPhysics(const YAML::Node& node) const {
    file_.RejectUnknownKeys(node, {"time_step", "gravity", "touch_tolerance", "alignment_distance",
                                   "alignment_angle_deg", "settle_time", "stable_drift",
                                   "stable_tilt_deg"});
    PhysicsSettings physics;
    if (node["time_step"]) physics.time_step_s = Positive(node["time_step"], "a time step in seconds");
    if (node["gravity"]) physics.gravity_m_s2 = Triple(node["gravity"], "gravity in m/s^2");
    if (node["touch_tolerance"]) {
      physics.touch_tolerance_m = NonNegative(node["touch_tolerance"], "a touch tolerance") * length_scale_;
    }
    if (node["alignment_distance"]) {
      physics.alignment_distance_m = Positive(node["alignment_distance"], "an alignment distance") * length_scale_;
    }
    if (node["alignment_angle_deg"]) {
      physics.alignment_angle_rad =
          Positive(node["alignment_angle_deg"], "an alignment angle in degrees") * kPi / 180.0;
    }
    if (node["settle_time"]) {
      physics.settle_time_s = Positive(node["settle_time"], "a settling time in seconds");
    }
    if (node["stable_drift"]) {
      physics.stable_drift_m = Positive(node["stable_drift"], "a drift threshold") * length_scale_;
    }
    if (node["stable_tilt_deg"]) {
      physics.stable_tilt_rad =
          Positive(node["stable_tilt_deg"], "a tilt threshold in degrees") * kRadPerDeg;
    }
    if (physics.settle_time_s < physics.time_step_s) {
      file_.Fail(node, "settle_time must be at least one time_step");
    }
    return physics;
  }

  parts::TriangleMesh ImportMesh(const YAML::Node& node, const std::string& path,
                                 std::vector<std::string>* warnings) const {
    RequireFile(node, path, "mesh file");
    // STL, OBJ and PLY carry no unit: they are in the scene's unit. COLLADA and glTF carry
    // their own, which the importer applies.
    const std::string extension = fs::path(path).extension().string();
    const bool has_own_unit = extension == ".dae" || extension == ".DAE" || extension == ".gltf" ||
                              extension == ".glb";
    parts::MeshImportOptions import;
    import.scale = has_own_unit ? 1.0 : length_scale_;
    try {
      parts::ImportedMesh imported = parts::ImportMesh(path, import);
      if (warnings) *warnings = imported.warnings;
      return std::move(imported.mesh);
    } catch (const Error& e) {
      file_.Fail(node, e.what());
    }
  }

  Workstation ReadWorkstation(const YAML::Node& node) {
    if (!node.IsMap()) file_.Fail(node, "expected a workstation {table: ..., frames: ...}");
    file_.RejectUnknownKeys(node, {"table", "mesh", "pose", "friction", "frames"});
    Workstation ws;
    if (node["table"] && node["mesh"]) file_.Fail(node, "give either table or mesh, not both");
    if (node["table"]) {
      const YAML::Node table = node["table"];
      if (!table.IsMap()) file_.Fail(table, "expected a table {size: [x, y, z], pose: ...}");
      file_.RejectUnknownKeys(table, {"size", "pose"});
      if (node["pose"]) file_.Fail(node["pose"], "the table's pose goes inside table:");
      const YAML::Node size = file_.Required(table, "size");
      ws.table_size_m = Triple(size, "the table size") * length_scale_;
      if (!(ws.table_size_m.minCoeff() > 0)) file_.Fail(size, "table size must be positive");
      if (table["pose"]) ws.X_WT = Pose(table["pose"]);
      ws.mesh_T = parts::MakeBox(ws.table_size_m);
    } else if (node["mesh"]) {
      ws.mesh_path = Resolve(node["mesh"], "a mesh file name");
      // The workstation is static: an open mesh is fine (it is used as a triangle mesh).
      if (options_.load_meshes) ws.mesh_T = ImportMesh(node["mesh"], ws.mesh_path, nullptr);
      else RequireFile(node["mesh"], ws.mesh_path, "mesh file");
      if (node["pose"]) ws.X_WT = Pose(node["pose"]);
    } else {
      file_.Fail(node, "the workstation needs a table or a mesh");
    }
    ws.friction = node["friction"] ? NonNegative(node["friction"], "a friction coefficient")
                                   : kDefaultFriction;
    if (node["frames"]) ws.frames = Frames(node["frames"]);
    return ws;
  }

  std::vector<parts::CollisionShape> Primitives(const YAML::Node& list) const {
    if (!list.IsSequence() || list.size() == 0) file_.Fail(list, "expected a list of primitives");
    std::vector<parts::CollisionShape> shapes;
    for (const YAML::Node& entry : list) {
      if (!entry.IsMap() || entry.size() != 1) {
        file_.Fail(entry, "expected one of {box: ...}, {cylinder: ...}, {sphere: ...}");
      }
      file_.RejectUnknownKeys(entry, {"box", "cylinder", "sphere"});
      const std::string kind = entry.begin()->first.Scalar();
      const YAML::Node spec = entry.begin()->second;
      if (!spec.IsMap()) file_.Fail(spec, "expected the " + kind + "'s size and pose");
      const Isometry3d X_PS = spec["pose"] ? Pose(spec["pose"]) : Isometry3d::Identity();
      if (kind == "box") {
        file_.RejectUnknownKeys(spec, {"size", "pose"});
        const Vector3d size = Triple(file_.Required(spec, "size"), "a box size") * length_scale_;
        if (!(size.minCoeff() > 0)) file_.Fail(spec["size"], "box size must be positive");
        shapes.push_back(parts::BoxShape{size / 2, X_PS});
      } else if (kind == "cylinder") {
        file_.RejectUnknownKeys(spec, {"radius", "length", "pose"});
        shapes.push_back(parts::CylinderShape{
            Positive(file_.Required(spec, "radius"), "a radius") * length_scale_,
            Positive(file_.Required(spec, "length"), "a length") * length_scale_, X_PS});
      } else {
        file_.RejectUnknownKeys(spec, {"radius", "pose"});
        shapes.push_back(parts::SphereShape{
            Positive(file_.Required(spec, "radius"), "a radius") * length_scale_, X_PS});
      }
    }
    return shapes;
  }

  std::vector<parts::CollisionShape> Pieces(const YAML::Node& list) const {
    if (!list.IsSequence() || list.size() == 0) file_.Fail(list, "expected a list of convex pieces");
    std::vector<parts::CollisionShape> shapes;
    for (const YAML::Node& piece : list) {
      if (!piece.IsSequence() || piece.size() < 4) {
        file_.Fail(piece, "expected a convex piece as a list of at least 4 points");
      }
      parts::ConvexPiece convex;
      for (const YAML::Node& point : piece) convex.points_P.push_back(Triple(point, "a point") * length_scale_);
      // Physics refuses a piece without volume (GJK depths on it mean nothing).
      if (!parts::SpansVolume(convex.points_P)) {
        file_.Fail(piece, "convex piece is flat (its points span no volume)");
      }
      shapes.push_back(std::move(convex));
    }
    return shapes;
  }

  // `concavity`: a length in the scene's unit, or a percentage of the part's size ("1%").
  void ReadConcavity(const YAML::Node& node, ScenePart& part) const {
    const std::string text = node.IsScalar() ? node.Scalar() : "";
    if (!text.empty() && text.back() == '%') {
      char* end = nullptr;
      const double percent = std::strtod(text.c_str(), &end);
      if (end != text.c_str() + text.size() - 1 || !(percent > 0 && percent < 100)) {
        file_.Fail(node, "concavity: expected a percentage of the part's size above 0% and below 100%");
      }
      part.concavity_fraction = percent / 100;
      return;
    }
    part.concavity_m = Positive(node, "a concavity threshold (a length, or a percentage such as 1%)") *
                       length_scale_;
  }

  ScenePart ReadPart(const YAML::Node& node) const {
    if (!node.IsMap()) file_.Fail(node, "expected a part {id, mesh, ...}");
    file_.RejectUnknownKeys(node, {"id", "mesh", "collision", "concavity", "density", "mass",
                                   "friction", "start_pose", "assembled_pose", "frames"});
    ScenePart part;
    part.id = file_.As<std::string>(file_.Required(node, "id"), "a part id");
    if (part.id.empty()) file_.Fail(node["id"], "expected a non-empty part id");
    const std::string where = "part '" + part.id + "': ";
    if (node["collision"]) {
      const YAML::Node collision = node["collision"];
      if (collision.IsScalar()) {
        if (collision.Scalar() != "decompose") {
          file_.Fail(collision, where + "collision must be decompose, {pieces: ...} or {primitives: ...}");
        }
      } else {
        if (!collision.IsMap() || collision.size() != 1) {
          file_.Fail(collision, where + "collision must be decompose, {pieces: ...} or {primitives: ...}");
        }
        file_.RejectUnknownKeys(collision, {"pieces", "primitives"});
        if (collision["pieces"]) {
          part.collision_source = CollisionSource::kPieces;
          part.collision_shapes = Pieces(collision["pieces"]);
        } else {
          part.collision_source = CollisionSource::kPrimitives;
          part.collision_shapes = Primitives(collision["primitives"]);
        }
      }
    }
    if (node["concavity"]) ReadConcavity(node["concavity"], part);
    if (node["density"] && node["mass"]) file_.Fail(node, where + "give either density or mass, not both");
    if (node["density"]) part.density_kg_m3 = Positive(node["density"], "a density in kg/m^3");
    if (node["mass"]) part.mass_kg = Positive(node["mass"], "a mass in kg");
    part.friction = node["friction"] ? NonNegative(node["friction"], "a friction coefficient")
                                     : kDefaultFriction;
    part.X_WP_start = Pose(file_.Required(node, "start_pose"));
    if (node["assembled_pose"]) part.X_WP_assembled = Pose(node["assembled_pose"]);
    if (node["frames"]) part.frames = Frames(node["frames"]);

    const YAML::Node mesh = file_.Required(node, "mesh");
    part.mesh_path = Resolve(mesh, "a mesh file name");
    if (!options_.load_meshes) {
      RequireFile(mesh, part.mesh_path, "mesh file");
      return part;
    }
    part.mesh_P = ImportMesh(mesh, part.mesh_path, &part.import_warnings);
    if (options_.repair) {
      try {
        parts::MeshRepair repaired = parts::RepairMesh(part.mesh_P, *options_.repair);
        part.mesh_P = std::move(repaired.mesh);
        part.repair = std::move(repaired.report);
      } catch (const Error& e) {
        file_.Fail(mesh, where + "mesh " + part.mesh_path + ": " + e.what());
      }
    }
    double reach_m = 0;  // farthest coordinate from the part's origin, metres
    for (const Eigen::Vector3d& v : part.mesh_P.vertices) reach_m = std::max(reach_m, v.cwiseAbs().maxCoeff());
    if (!(reach_m <= kLargestCell_m) && std::isfinite(reach_m)) {
      // The units that would bring it to a part's size (under 20 m), millimetres first: the
      // unit CAD exports most often.
      std::string hint;
      for (const LengthUnit unit : {LengthUnit::kMillimetre, LengthUnit::kCentimetre}) {
        const double scaled = reach_m / length_scale_ * MetresPer(unit);
        if (scaled < 20.0 && MetresPer(unit) < length_scale_) {
          hint += (hint.empty() ? "; in " : ", in ") + std::string(LengthUnitName(unit)) +
                  " it would reach " + Significant(scaled, 3) + " m";
        }
      }
      if (!hint.empty()) hint += " (set the scene's units)";
      file_.Fail(mesh, where + "mesh " + part.mesh_path + " reaches " + Significant(reach_m, 3) +
                           " m from the part's origin, more than any robot cell (" +
                           Significant(kLargestCell_m, 3) + " m)" + hint);
    }
    part.mesh_report = parts::CheckMesh(part.mesh_P);
    // Parts move: mass properties and collision need a closed solid.
    if (!part.mesh_report.usable_for_dynamics()) {
      std::string message = where + "mesh " + part.mesh_path + " cannot be used for dynamics:";
      for (const std::string& problem : part.mesh_report.problems) message += " " + problem + ";";
      message.pop_back();
      file_.Fail(mesh, message);
    }
    try {
      part.mass = part.mass_kg ? parts::ComputeMassPropertiesFromMass(part.mesh_P, *part.mass_kg)
                               : parts::ComputeMassProperties(
                                     part.mesh_P, part.density_kg_m3.value_or(kDefaultDensity_kg_m3));
    } catch (const Error& e) {
      file_.Fail(mesh, where + "mesh " + part.mesh_path + ": " + e.what());
    }
    return part;
  }

  SceneRobot ReadRobot(const YAML::Node& node) const {
    if (!node.IsMap()) file_.Fail(node, "expected a robot {urdf, base_pose, tcp_link, gripper_opening}");
    file_.RejectUnknownKeys(node, {"urdf", "base_pose", "tcp_link", "gripper_opening"});
    SceneRobot robot;
    const YAML::Node urdf = file_.Required(node, "urdf");
    robot.urdf_path = Resolve(urdf, "a URDF file name");
    RequireFile(urdf, robot.urdf_path, "URDF file");
    if (node["base_pose"]) robot.X_WR = Pose(node["base_pose"]);
    if (node["tcp_link"]) robot.tcp_link = file_.As<std::string>(node["tcp_link"], "a link name");
    if (node["gripper_opening"]) {
      robot.gripper_opening_m = Positive(node["gripper_opening"], "a gripper opening") * length_scale_;
    }
    try {
      robot.model =
          std::make_shared<const robots::RobotModel>(robots::RobotModel::LoadFile(robot.urdf_path));
      if (robot.model->FindLink(robot.tcp_link) < 0) {
        file_.Fail(node["tcp_link"] ? node["tcp_link"] : node,
                   "robot " + robot.urdf_path + " has no link '" + robot.tcp_link + "'");
      }
    } catch (const Error& e) {
      const std::string message = e.what();
      if (message.rfind(file_.path(), 0) == 0) throw;  // already names the scene file
      file_.Fail(urdf, message);
    }
    return robot;
  }

  const YamlFile& file_;
  const SceneLoadOptions& options_;
  std::string scene_dir_;
  double length_scale_ = 1.0;
};

}  // namespace

std::string SceneFilePath(const std::string& path) {
  if (std::filesystem::is_directory(path)) return (std::filesystem::path(path) / "scene.yaml").string();
  return path;
}

std::optional<LengthUnit> ParseLengthUnit(std::string_view name) {
  for (LengthUnit unit : {LengthUnit::kMetre, LengthUnit::kCentimetre, LengthUnit::kMillimetre}) {
    if (name == LengthUnitName(unit)) return unit;
  }
  return std::nullopt;
}

const char* LengthUnitName(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMetre: return "m";
    case LengthUnit::kCentimetre: return "cm";
    case LengthUnit::kMillimetre: return "mm";
  }
  return "m";
}

double MetresPer(LengthUnit unit) {
  switch (unit) {
    case LengthUnit::kMetre: return 1.0;
    case LengthUnit::kCentimetre: return 0.01;
    case LengthUnit::kMillimetre: return 0.001;
  }
  return 1.0;
}

const char* CollisionSourceName(CollisionSource source) {
  switch (source) {
    case CollisionSource::kDecompose: return "decompose";
    case CollisionSource::kPieces: return "pieces";
    case CollisionSource::kPrimitives: return "primitives";
  }
  return "decompose";
}

int Scene::FindPart(const std::string& id) const {
  for (size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

Scene LoadScene(const std::string& path, const SceneLoadOptions& options) {
  const YamlFile file = YamlFile::Load(path);
  return SceneReader(file, options).Read();
}

}  // namespace asmv::sim
