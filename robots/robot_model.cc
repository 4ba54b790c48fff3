#include "robots/robot_model.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <string_view>

#include "parts/mesh_import.h"
#include "tools/base/file_read.h"
#include "tools/base/error.h"
#include "tools/base/utf8.h"

namespace asmv::robots {
namespace {

namespace fs = std::filesystem;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Deepest nesting of XML elements in a URDF (docs/cli.md, "Limits"): the XML reader recurses
// once per level, so deeper text could exhaust the stack.
constexpr int kMaxUrdfXmlDepth = 100;

// urdfdom reports problems through console_bridge, a process-wide logger that prints to the
// console by default. Parsing swaps in a handler that collects the messages instead, so that
// they end up in the asmv::Error and nothing is printed.
class CollectingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

// The deepest nesting of XML elements in `text`, counted up to `limit` + 1 (then it stops):
// a scan of tags that skips comments, CDATA, processing instructions, declarations and
// quoted attribute values. The XML reader recurses once per level, so the depth is bounded
// before the text reaches it.
int XmlElementDepth(std::string_view text, int limit) {
  int depth = 0, deepest = 0;
  size_t i = 0;
  const auto skip_past = [&](std::string_view end) {
    const size_t at = text.find(end, i);
    i = at == std::string_view::npos ? text.size() : at + end.size();
  };
  while (deepest <= limit && (i = text.find('<', i)) != std::string_view::npos) {
    const std::string_view rest = text.substr(i);
    if (rest.starts_with("<!--")) {
      skip_past("-->");
    } else if (rest.starts_with("<![CDATA[")) {
      skip_past("]]>");
    } else if (rest.starts_with("<?")) {
      skip_past("?>");
    } else if (rest.starts_with("<!") || rest.starts_with("</")) {
      if (rest.starts_with("</")) --depth;
      skip_past(">");
    } else {
      ++i;
      char quote = 0;
      char last = 0;
      for (; i < text.size() && (quote != 0 || text[i] != '>'); ++i) {
        if (quote == 0 && (text[i] == '"' || text[i] == '\'')) {
          quote = text[i];
        } else if (text[i] == quote) {
          quote = 0;
        }
        if (text[i] != ' ' && text[i] != '\t' && text[i] != '\n' && text[i] != '\r') last = text[i];
      }
      ++i;
      if (last != '/') deepest = std::max(deepest, ++depth);
    }
  }
  return deepest;
}

urdf::ModelInterfaceSharedPtr ParseUrdf(const std::string& text, std::string* messages) {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  CollectingHandler handler;
  console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(text);
  } catch (const std::exception& e) {
    handler.messages += (handler.messages.empty() ? "" : "; ") + std::string(e.what());
  }
  console_bridge::useOutputHandler(previous);
  *messages = handler.messages;
  return model;
}

// The joints must make a tree before it is walked: urdfdom keeps only the last parent of a
// link with two, adds the link to both parents' children, and lets a loop through, so a walk
// from the root would visit a link twice, or for ever.
void CheckTree(const urdf::ModelInterface& urdf_model, const std::string& where) {
  if (urdf_model.links_.size() > static_cast<size_t>(kMaxRobotLinks)) {
    throw Error(where + std::to_string(urdf_model.links_.size()) + " links, more than the " +
                std::to_string(kMaxRobotLinks) + " a robot may have");
  }
  std::map<std::string, std::string> parent_joint;  // child link -> its joint
  for (const auto& [name, joint] : urdf_model.joints_) {
    const auto [it, inserted] = parent_joint.emplace(joint->child_link_name, name);
    if (!inserted) {
      throw Error(where + "link '" + joint->child_link_name + "' has two parent joints, '" +
                  it->second + "' and '" + name + "' (a URDF robot is a tree)");
    }
  }
  // Each link has at most one parent now, so walking up from any link either reaches a link
  // without one or comes round a loop; the walk is bounded by the number of links.
  const std::string& root = urdf_model.getRoot()->name;
  for (const auto& [name, link] : urdf_model.links_) {
    std::vector<std::string> joints;
    std::string at = name;
    for (auto up = parent_joint.find(at); up != parent_joint.end(); up = parent_joint.find(at)) {
      joints.push_back(up->second);
      at = urdf_model.joints_.at(up->second)->parent_link_name;
      if (at == name || joints.size() > urdf_model.links_.size()) {
        std::string names;
        for (const std::string& j : joints) names += (names.empty() ? "'" : ", '") + j + "'";
        throw Error(where + "joints " + names + " form a loop through link '" + name +
                    "' (a URDF robot is a tree)");
      }
    }
    if (at != root) {
      throw Error(where + "link '" + name + "' is not connected to the root link '" + root + "'");
    }
    if (joints.size() > static_cast<size_t>(kMaxChainJoints)) {
      throw Error(where + "link '" + name + "' is " + std::to_string(joints.size()) +
                  " joints from the root, more than the " + std::to_string(kMaxChainJoints) +
                  " a chain may have (the joint next to it: '" + joints.front() + "')");
    }
  }
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

std::vector<std::string> SearchPaths(const RobotLoadOptions& options) {
  std::vector<std::string> paths = options.package_paths;
  if (options.use_environment) {
    if (const char* env = std::getenv("ASMV_PACKAGE_PATH")) {
      std::stringstream stream(env);
      std::string item;
      while (std::getline(stream, item, ':')) {
        if (!item.empty()) paths.push_back(item);
      }
    }
  }
  return paths;
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ", ") + item;
  return out.empty() ? "(none)" : out;
}

// Resolves a mesh URI to an existing file, or returns "" and explains why in *why.
std::string ResolveMeshPath(const std::string& uri, const std::string& base_dir,
                            const std::vector<std::string>& search_paths, std::string* why) {
  constexpr std::string_view kPackage = "package://";
  constexpr std::string_view kFile = "file://";
  if (uri.starts_with(kPackage)) {
    const std::string rest = uri.substr(kPackage.size());
    const size_t slash = rest.find('/');
    if (slash == std::string::npos || slash == 0) {
      *why = "malformed package URI (expected package://NAME/PATH)";
      return "";
    }
    const std::string package = rest.substr(0, slash);
    const std::string relative = rest.substr(slash + 1);
    for (const auto& dir : search_paths) {
      const fs::path folder = fs::path(dir).lexically_normal();
      const fs::path in_folder = folder / package / relative;
      if (fs::is_regular_file(in_folder)) return in_folder.lexically_normal().string();
      // The folder may be the package itself ("a/b/" names "b" too).
      const fs::path name =
          folder.has_filename() ? folder.filename() : folder.parent_path().filename();
      const fs::path in_package = folder / relative;
      if (name == package && fs::is_regular_file(in_package)) {
        return in_package.lexically_normal().string();
      }
    }
    *why = "package '" + package + "' not found in the package search paths (" +
           Join(search_paths) + "; add one with --package-path or ASMV_PACKAGE_PATH)";
    return "";
  }
  fs::path path = uri.starts_with(kFile) ? fs::path(uri.substr(kFile.size())) : fs::path(uri);
  if (path.is_relative()) path = fs::path(base_dir) / path;
  if (fs::is_regular_file(path)) return path.lexically_normal().string();
  *why = "file " + path.lexically_normal().string() + " not found";
  return "";
}

// The joint as urdfdom read it, checked; parent and child links are set by the caller.
Joint ConvertJoint(const urdf::Joint& urdf_joint, const std::string& where) {
  Joint joint;
  joint.name = urdf_joint.name;
  joint.X_PJ = ToIsometry(urdf_joint.parent_to_joint_origin_transform);
  const std::string joint_where = where + "joint '" + urdf_joint.name + "': ";
  switch (urdf_joint.type) {
    case urdf::Joint::FIXED:
      joint.type = JointType::kFixed;
      break;
    case urdf::Joint::REVOLUTE:
      joint.type = JointType::kRevolute;
      break;
    case urdf::Joint::CONTINUOUS:
      joint.type = JointType::kContinuous;
      break;
    case urdf::Joint::PRISMATIC:
      joint.type = JointType::kPrismatic;
      break;
    default:
      throw Error(joint_where +
                  "unsupported joint type (expected fixed, revolute, continuous or "
                  "prismatic)");
  }
  if (joint.is_movable()) {
    const Eigen::Vector3d axis(urdf_joint.axis.x, urdf_joint.axis.y, urdf_joint.axis.z);
    if (!(axis.norm() > 1e-12) || !axis.allFinite()) {
      throw Error(joint_where + "the axis has zero length");
    }
    joint.axis_J = axis.normalized();
  }
  joint.lower = -kInf;
  joint.upper = kInf;
  if ((joint.type == JointType::kRevolute || joint.type == JointType::kPrismatic) &&
      urdf_joint.limits) {
    joint.lower = urdf_joint.limits->lower;
    joint.upper = urdf_joint.limits->upper;
    if (!(joint.lower <= joint.upper)) {
      throw Error(joint_where + "lower limit " + std::to_string(joint.lower) +
                  " is above the upper limit " + std::to_string(joint.upper));
    }
  }
  if (urdf_joint.limits) joint.max_velocity = urdf_joint.limits->velocity;
  return joint;
}

}  // namespace

const char* JointTypeName(JointType type) {
  switch (type) {
    case JointType::kFixed:
      return "fixed";
    case JointType::kRevolute:
      return "revolute";
    case JointType::kContinuous:
      return "continuous";
    case JointType::kPrismatic:
      return "prismatic";
  }
  return "?";
}

RobotModel RobotModel::LoadFile(const std::string& urdf_path, const RobotLoadOptions& options) {
  const std::optional<std::string> text = ReadFileBytes(urdf_path);
  if (!text) throw Error(urdf_path + ": cannot read the URDF file");
  const std::string base_dir = fs::absolute(fs::path(urdf_path)).parent_path().string();
  return FromString(*text, urdf_path, base_dir, options);
}

RobotModel RobotModel::FromString(const std::string& urdf_text, const std::string& source_name,
                                  const std::string& base_dir, const RobotLoadOptions& options) {
  const std::string where = source_name + ": ";
  RequireUtf8(urdf_text, source_name);  // link and joint names end up in JSON
  if (XmlElementDepth(urdf_text, kMaxUrdfXmlDepth) > kMaxUrdfXmlDepth) {
    throw Error(where + "XML elements nested more than " + std::to_string(kMaxUrdfXmlDepth) +
                " deep (a URDF nests a handful: robot, link, collision, geometry, mesh)");
  }
  {
    // urdfdom's own message for text that is not XML at all is terse: say it first.
    TiXmlDocument document;
    document.Parse(urdf_text.c_str());
    if (document.ErrorId() == TiXmlBase::TIXML_ERROR_DOCUMENT_EMPTY) {
      throw Error(where + "not an XML document (no XML element in it)");
    }
    if (document.Error()) {
      throw Error(where + "not an XML document (line " + std::to_string(document.ErrorRow()) +
                  ", column " + std::to_string(document.ErrorCol()) + ": " + document.ErrorDesc() +
                  ")");
    }
  }
  std::string messages;
  const urdf::ModelInterfaceSharedPtr urdf_model = ParseUrdf(urdf_text, &messages);
  if (!urdf_model || !urdf_model->getRoot()) {
    throw Error(where + "not a valid URDF robot" + (messages.empty() ? "" : ": " + messages));
  }
  CheckTree(*urdf_model, where);

  RobotModel model;
  model.name_ = urdf_model->getName();
  model.source_ = source_name;
  const std::vector<std::string> search_paths = SearchPaths(options);

  auto convert_geometry = [&](const urdf::GeometrySharedPtr& geometry, const std::string& link,
                              const char* kind, Shape* shape) -> bool {
    switch (geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*geometry);
        shape->geometry = BoxGeometry{Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z)};
        return true;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cylinder = static_cast<const urdf::Cylinder&>(*geometry);
        shape->geometry = CylinderGeometry{cylinder.radius, cylinder.length};
        return true;
      }
      case urdf::Geometry::SPHERE:
        shape->geometry = SphereGeometry{static_cast<const urdf::Sphere&>(*geometry).radius};
        return true;
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
        MeshGeometry out;
        out.uri = mesh.filename;
        out.scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
        std::string why;
        out.path = ResolveMeshPath(mesh.filename, base_dir, search_paths, &why);
        if (out.path.empty()) {
          const std::string message =
              where + "link '" + link + "': " + kind + " mesh '" + mesh.filename + "': " + why;
          if (std::string(kind) == "collision") throw Error(message);
          model.warnings_.push_back(message);
        }
        shape->geometry = out;
        return true;
      }
    }
    return false;
  };

  // Depth-first from the root so that every parent precedes its children; a joint comes
  // with its child link, so that joint i moves link i + 1.
  struct Pending {
    urdf::LinkConstSharedPtr link;
    urdf::JointConstSharedPtr parent_joint;  // null for the root
    int parent_link = -1;
  };
  std::vector<Pending> stack = {{urdf_model->getRoot(), nullptr, -1}};
  std::vector<urdf::JointConstSharedPtr> urdf_joints;
  while (!stack.empty()) {
    const Pending pending = stack.back();
    stack.pop_back();
    const int link_index = static_cast<int>(model.links_.size());
    Link link;
    link.name = pending.link->name;
    if (pending.parent_joint) {
      Joint joint = ConvertJoint(*pending.parent_joint, where);
      joint.parent_link = pending.parent_link;
      joint.child_link = link_index;
      link.parent_joint = static_cast<int>(model.joints_.size());
      model.joints_.push_back(std::move(joint));
      urdf_joints.push_back(pending.parent_joint);
    }
    for (const auto& collision : pending.link->collision_array) {
      if (!collision || !collision->geometry) continue;
      Shape shape;
      shape.name = collision->name;
      shape.X_LS = ToIsometry(collision->origin);
      if (convert_geometry(collision->geometry, link.name, "collision", &shape)) {
        link.collision.push_back(std::move(shape));
      }
    }
    for (const auto& visual : pending.link->visual_array) {
      if (!visual || !visual->geometry) continue;
      Shape shape;
      shape.name = visual->name;
      shape.X_LS = ToIsometry(visual->origin);
      if (convert_geometry(visual->geometry, link.name, "visual", &shape)) {
        link.visual.push_back(std::move(shape));
      }
    }
    model.links_.push_back(std::move(link));
    // Push children in reverse so that they come out in urdfdom's order.
    const auto& children = pending.link->child_joints;
    for (auto it = children.rbegin(); it != children.rend(); ++it) {
      stack.push_back({urdf_model->getLink((*it)->child_link_name), *it, link_index});
    }
  }

  // Mimic joints refer to their master by name; resolve once every joint is known.
  for (size_t i = 0; i < model.joints_.size(); ++i) {
    Joint& joint = model.joints_[i];
    const auto& mimic = urdf_joints[i]->mimic;
    if (!mimic || !joint.is_movable()) continue;
    const int master = model.FindJoint(mimic->joint_name);
    const std::string joint_where = where + "joint '" + joint.name + "': ";
    if (master < 0) {
      throw Error(joint_where + "mimics unknown joint '" + mimic->joint_name + "'");
    }
    if (!model.joints_[master].is_movable() || urdf_joints[master]->mimic) {
      throw Error(joint_where + "mimics '" + mimic->joint_name +
                  "', which is fixed or itself a mimic joint");
    }
    joint.mimic = JointMimic{master, mimic->multiplier, mimic->offset};
  }
  for (Joint& joint : model.joints_) {
    if (joint.is_movable() && !joint.mimic) joint.position_index = model.num_positions_++;
  }
  return model;
}

int RobotModel::FindLink(const std::string& name) const {
  for (size_t i = 0; i < links_.size(); ++i) {
    if (links_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::FindJoint(const std::string& name) const {
  for (size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int RobotModel::LinkIndex(const std::string& name) const {
  const int index = FindLink(name);
  if (index < 0) {
    std::vector<std::string> names;
    for (const auto& link : links_) names.push_back(link.name);
    throw Error(source_ + ": no link named '" + name + "' (links: " + Join(names) + ")");
  }
  return index;
}

int RobotModel::JointIndex(const std::string& name) const {
  const int index = FindJoint(name);
  if (index < 0) throw Error(source_ + ": no joint named '" + name + "'");
  return index;
}

int RobotModel::PositionIndex(const std::string& joint_name) const {
  const Joint& joint = joints_[JointIndex(joint_name)];
  if (joint.position_index < 0) {
    throw Error(source_ + ": joint '" + joint_name + "' is " +
                (joint.mimic ? "a mimic joint" : "fixed") + " and has no value of its own");
  }
  return joint.position_index;
}

Eigen::VectorXd RobotModel::JointValues(const Eigen::VectorXd& positions) const {
  if (positions.size() != num_positions_) {
    throw Error(source_ + ": expected " + std::to_string(num_positions_) + " joint values, got " +
                std::to_string(positions.size()));
  }
  if (!positions.allFinite()) throw Error(source_ + ": joint values must be finite");
  Eigen::VectorXd values = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(joints_.size()));
  for (size_t i = 0; i < joints_.size(); ++i) {
    if (joints_[i].position_index >= 0) values[i] = positions[joints_[i].position_index];
  }
  for (size_t i = 0; i < joints_.size(); ++i) {
    if (const auto& mimic = joints_[i].mimic) {
      values[i] = mimic->multiplier * values[mimic->master_joint] + mimic->offset;
    }
  }
  return values;
}

Eigen::VectorXd RobotModel::DefaultPositions() const {
  Eigen::VectorXd positions(num_positions_);
  for (const Joint& joint : joints_) {
    if (joint.position_index >= 0) {
      positions[joint.position_index] = std::clamp(0.0, joint.lower, joint.upper);
    }
  }
  return positions;
}

std::vector<Eigen::Isometry3d> RobotModel::LinkPoses(const Eigen::VectorXd& positions) const {
  const Eigen::VectorXd values = JointValues(positions);
  std::vector<Eigen::Isometry3d> X_RL(links_.size(), Eigen::Isometry3d::Identity());
  for (size_t i = 0; i < joints_.size(); ++i) {
    const Joint& joint = joints_[i];
    X_RL[joint.child_link] = X_RL[joint.parent_link] * joint.X_PJ * JointMotion(joint, values[i]);
  }
  return X_RL;
}

Eigen::Isometry3d JointMotion(const Joint& joint, double q) {
  Eigen::Isometry3d X_JC = Eigen::Isometry3d::Identity();
  switch (joint.type) {
    case JointType::kFixed:
      break;
    case JointType::kRevolute:
    case JointType::kContinuous:
      X_JC.linear() = Eigen::AngleAxisd(q, joint.axis_J).toRotationMatrix();
      break;
    case JointType::kPrismatic:
      X_JC.translation() = q * joint.axis_J;
      break;
  }
  return X_JC;
}

parts::TriangleMesh LoadMesh(const MeshGeometry& mesh) {
  if (mesh.path.empty()) throw Error("mesh '" + mesh.uri + "' was not found when loading");
  parts::TriangleMesh triangles = parts::ImportMesh(mesh.path).mesh;
  for (Eigen::Vector3d& vertex : triangles.vertices) vertex = vertex.cwiseProduct(mesh.scale);
  // A mirroring scale (an odd number of negative factors) turns the faces inside out.
  if (mesh.scale.prod() < 0) {
    for (Eigen::Vector3i& triangle : triangles.triangles) std::swap(triangle[1], triangle[2]);
  }
  return triangles;
}

}  // namespace asmv::robots
