// asmv robot info|fk|ik: inspect a URDF robot, its forward and inverse kinematics.

#include <charconv>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "tools/base/constants.h"
#include "tools/base/error.h"
#include "robots/kinematics.h"
#include "robots/robot_model.h"
#include "tools/asmv/commands.h"
#include "tools/asmv/number_list.h"
#include "tools/base/number_format.h"

namespace asmv::cli {
namespace {

using robots::KinematicChain;
using robots::RobotModel;

struct RobotOptions {
  std::string urdf;
  std::vector<std::string> package_paths;
  std::string base;  // "" = the root link
  std::string tip;
  std::string q;
  std::string pose;
  std::string seed;
  bool json = false;
};

std::string Numbers(const Eigen::VectorXd& values, const char* separator) {
  std::string out;
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    out += (i ? separator : "") + Shortest(values[i]);
  }
  return out;
}

RobotModel Load(const RobotOptions& o) {
  robots::RobotLoadOptions load;
  load.package_paths = o.package_paths;
  return RobotModel::LoadFile(o.urdf, load);
}

std::string BaseOf(const RobotModel& model, const RobotOptions& o) {
  return o.base.empty() ? model.links()[0].name : o.base;
}

// The values of --q (or --seed) for a chain, with the count checked against the chain and
// each value against its joint's limits.
Eigen::VectorXd ChainValues(const KinematicChain& chain, const std::string& text,
                            const std::string& option) {
  const Eigen::VectorXd q = ParseNumberList(text, option);
  if (q.size() != chain.num_joints()) {
    throw Error(chain.model().source() + ": " + option + " has " + std::to_string(q.size()) +
                " values but the chain from '" + chain.base_link() + "' to '" + chain.tip_link() +
                "' has " + std::to_string(chain.num_joints()) + " joints");
  }
  const std::vector<std::string> names = chain.joint_names();
  for (int i = 0; i < q.size(); ++i) {
    if (!(q[i] >= chain.lower()[i] && q[i] <= chain.upper()[i])) {
      throw Error(chain.model().source() + ": " + option + " value " + std::to_string(i + 1) +
                  " (" + Shortest(q[i]) + ") is outside the limits [" + Shortest(chain.lower()[i]) +
                  ", " + Shortest(chain.upper()[i]) + "] of joint '" + names[i] + "'");
    }
  }
  return q;
}

nlohmann::json PoseJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond quaternion(X.linear());
  nlohmann::json matrix = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) {
    matrix.push_back({X(r, 0), X(r, 1), X(r, 2), X(r, 3)});
  }
  return {{"position_m", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"quaternion_wxyz", {quaternion.w(), quaternion.x(), quaternion.y(), quaternion.z()}},
          {"matrix", matrix}};
}

std::string PoseText(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond quaternion(X.linear());
  return "position_m: " + Numbers(X.translation(), " ") + "\nquaternion_wxyz: " +
         Numbers(Eigen::Vector4d(quaternion.w(), quaternion.x(), quaternion.y(), quaternion.z()),
                 " ") +
         "\n";
}

std::string GeometryText(const robots::Geometry& geometry) {
  if (const auto* box = std::get_if<robots::BoxGeometry>(&geometry)) {
    return "box " + Numbers(box->size_m, " ") + " m";
  }
  if (const auto* cylinder = std::get_if<robots::CylinderGeometry>(&geometry)) {
    return "cylinder radius " + Shortest(cylinder->radius_m) + " m, length " +
           Shortest(cylinder->length_m) + " m";
  }
  if (const auto* sphere = std::get_if<robots::SphereGeometry>(&geometry)) {
    return "sphere radius " + Shortest(sphere->radius_m) + " m";
  }
  const auto& mesh = std::get<robots::MeshGeometry>(geometry);
  return "mesh " + mesh.path + " scale " + Numbers(mesh.scale, " ");
}

nlohmann::json GeometryJson(const robots::Shape& shape) {
  nlohmann::json out = {{"name", shape.name}, {"pose", PoseJson(shape.X_LS)}};
  if (const auto* box = std::get_if<robots::BoxGeometry>(&shape.geometry)) {
    out["type"] = "box";
    out["size_m"] = {box->size_m.x(), box->size_m.y(), box->size_m.z()};
  } else if (const auto* cylinder = std::get_if<robots::CylinderGeometry>(&shape.geometry)) {
    out["type"] = "cylinder";
    out["radius_m"] = cylinder->radius_m;
    out["length_m"] = cylinder->length_m;
  } else if (const auto* sphere = std::get_if<robots::SphereGeometry>(&shape.geometry)) {
    out["type"] = "sphere";
    out["radius_m"] = sphere->radius_m;
  } else {
    const auto& mesh = std::get<robots::MeshGeometry>(shape.geometry);
    out["type"] = "mesh";
    out["uri"] = mesh.uri;
    out["path"] = mesh.path;
    out["scale"] = {mesh.scale.x(), mesh.scale.y(), mesh.scale.z()};
  }
  return out;
}

// Limits as JSON numbers, or null when unbounded (JSON has no infinity).
nlohmann::json Limit(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nullptr;
}

// The chain shown by `info`: --tip if given, else the link `tcp`, else `tool0` (the names
// of the shipped and the ROS-Industrial arms), else the end of the chain with the most joints
// from the base (the first such link in the model's order).
std::string DefaultTip(const RobotModel& model, int base) {
  for (const char* name : {"tcp", "tool0"}) {
    if (model.FindLink(name) >= 0) return name;
  }
  std::vector<int> depth(model.links().size(), -1);
  depth[base] = 0;
  int best = base;
  for (const auto& joint : model.joints()) {
    if (depth[joint.parent_link] < 0) continue;
    depth[joint.child_link] = depth[joint.parent_link] + (joint.position_index >= 0 ? 1 : 0);
    if (depth[joint.child_link] > depth[best]) best = joint.child_link;
  }
  return model.links()[best].name;
}

void RunInfo(const RobotOptions& o) {
  const RobotModel model = Load(o);
  const std::string base = BaseOf(model, o);
  const std::string tip = o.tip.empty() ? DefaultTip(model, model.LinkIndex(base)) : o.tip;
  const KinematicChain chain(model, base, tip);
  if (o.json) {
    nlohmann::json out;
    out["name"] = model.name();
    out["file"] = model.source();
    out["chain"] = {{"base", base}, {"tip", tip}, {"joints", chain.joint_names()}};
    out["joints"] = nlohmann::json::array();
    for (const auto& joint : model.joints()) {
      nlohmann::json j = {{"name", joint.name},
                          {"type", robots::JointTypeName(joint.type)},
                          {"parent", model.links()[joint.parent_link].name},
                          {"child", model.links()[joint.child_link].name},
                          {"axis", {joint.axis_J.x(), joint.axis_J.y(), joint.axis_J.z()}},
                          {"lower", Limit(joint.lower)},
                          {"upper", Limit(joint.upper)},
                          {"max_velocity", joint.max_velocity}};
      if (joint.mimic) {
        j["mimic"] = {{"joint", model.joints()[joint.mimic->master_joint].name},
                      {"multiplier", joint.mimic->multiplier},
                      {"offset", joint.mimic->offset}};
      }
      out["joints"].push_back(j);
    }
    out["links"] = nlohmann::json::array();
    for (const auto& link : model.links()) {
      nlohmann::json shapes = nlohmann::json::array();
      for (const auto& shape : link.collision) shapes.push_back(GeometryJson(shape));
      out["links"].push_back({{"name", link.name}, {"collision", shapes}});
    }
    out["warnings"] = model.warnings();
    std::cout << out.dump(2) << '\n';
    return;
  }
  std::cout << "robot " << model.name() << " (" << model.source() << ")\n";
  std::cout << "chain " << base << " -> " << tip << ": " << chain.num_joints() << " joints\n";
  std::cout << "joints:\n";
  for (const auto& joint : model.joints()) {
    std::cout << "  " << joint.name << ": " << robots::JointTypeName(joint.type) << ", "
              << model.links()[joint.parent_link].name << " -> "
              << model.links()[joint.child_link].name;
    if (joint.is_movable()) {
      std::cout << ", axis " << Numbers(joint.axis_J, " ") << ", limits [" << Shortest(joint.lower)
                << ", " << Shortest(joint.upper) << "]";
    }
    if (joint.mimic) {
      std::cout << ", mimics " << model.joints()[joint.mimic->master_joint].name << " x "
                << Shortest(joint.mimic->multiplier) << " + " << Shortest(joint.mimic->offset);
    }
    std::cout << '\n';
  }
  std::cout << "links:\n";
  for (const auto& link : model.links()) {
    std::cout << "  " << link.name << ": " << link.collision.size() << " collision shape"
              << (link.collision.size() == 1 ? "" : "s") << '\n';
    for (const auto& shape : link.collision) {
      std::cout << "    " << GeometryText(shape.geometry) << " at "
                << Numbers(shape.X_LS.translation(), " ") << '\n';
    }
  }
  for (const auto& warning : model.warnings()) std::cout << "warning: " << warning << '\n';
}

void RunFk(const RobotOptions& o) {
  const RobotModel model = Load(o);
  const KinematicChain chain(model, BaseOf(model, o), o.tip);
  const Eigen::VectorXd q = ChainValues(chain, o.q, "--q");
  const Eigen::Isometry3d X_RG = chain.Pose(q);
  if (o.json) {
    nlohmann::json out = PoseJson(X_RG);
    out["base"] = chain.base_link();
    out["tip"] = chain.tip_link();
    std::cout << out.dump(2) << '\n';
  } else {
    std::cout << PoseText(X_RG);
  }
}

void RunIk(const RobotOptions& o) {
  const RobotModel model = Load(o);
  const KinematicChain chain(model, BaseOf(model, o), o.tip);
  const Eigen::VectorXd pose = ParseNumberList(o.pose, "--pose");
  if (pose.size() != 7) {
    throw Error("--pose: expected 7 values x,y,z,qw,qx,qy,qz, got " + std::to_string(pose.size()));
  }
  // A cell is metres across: a position farther than this is a units mistake or a typo.
  constexpr double kFarthestPosition_m = 1e3;
  if (pose.head<3>().allFinite() && pose.head<3>().norm() > kFarthestPosition_m) {
    throw Error("--pose: the position (" + Shortest(pose[0]) + ", " + Shortest(pose[1]) + ", " +
                Shortest(pose[2]) + ") m is not within " + Shortest(kFarthestPosition_m) +
                " m of the base");
  }
  Eigen::Quaterniond quaternion(pose[3], pose[4], pose[5], pose[6]);
  if (std::isfinite(quaternion.norm()) && std::abs(quaternion.norm() - 1) > kUnitQuaternionTolerance) {
    throw Error("--pose: the quaternion qw,qx,qy,qz is not of unit length (norm " +
                Shortest(quaternion.norm()) + ")");
  }
  quaternion.normalize();
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
  target.linear() = quaternion.toRotationMatrix();
  target.translation() = pose.head<3>();
  // Default seed: zero, moved into the limits, for each chain joint.
  const Eigen::VectorXd seed = o.seed.empty()
                                   ? Eigen::VectorXd(Eigen::VectorXd::Zero(chain.num_joints())
                                                         .cwiseMax(chain.lower())
                                                         .cwiseMin(chain.upper()))
                                   : ChainValues(chain, o.seed, "--seed");
  robots::IkOptions options;
  options.explore_all_seeds = true;
  const robots::IkResult result = robots::SolveIk(chain, target, seed, options);
  if (o.json) {
    nlohmann::json out = {
        {"status", result.solved() ? "solved" : "unreachable"},
        {"joints", chain.joint_names()},
        {"q", std::vector<double>(result.q.data(), result.q.data() + result.q.size())},
        {"position_error_m", result.position_error_m},
        {"orientation_error_rad", result.orientation_error_rad},
        {"solutions_found", result.solutions_found},
        {"seeds_tried", result.seeds_tried},
        {"closed_form", result.closed_form}};
    std::cout << out.dump(2) << '\n';
  } else {
    std::cout << "status: " << (result.solved() ? "solved" : "unreachable") << '\n'
              << "q: " << Numbers(result.q, ",") << '\n'
              << "position_error_m: " << Shortest(result.position_error_m) << '\n'
              << "orientation_error_rad: " << Shortest(result.orientation_error_rad) << '\n'
              << "solutions_found: " << result.solutions_found
              << (result.closed_form ? " (closed form)"
                                     : " (of " + std::to_string(result.seeds_tried) + " seeds)")
              << '\n';
  }
}

void AddCommon(CLI::App* command, RobotOptions* o) {
  command->add_option("urdf", o->urdf, "The robot's URDF file")->required();
  command->add_option("--package-path", o->package_paths,
                      "Folder searched for package:// meshes (repeatable; also "
                      "ASMV_PACKAGE_PATH, colon-separated)");
  command->add_option("--base", o->base, "Base link of the chain (default: the root link)");
  command->add_flag("--json", o->json, "Print JSON (keys in docs/cli.md)");
}

}  // namespace

void AddRobotCommands(CLI::App& app) {
  CLI::App* robot = app.add_subcommand("robot", "Inspect a URDF robot: links, joints, kinematics");
  robot->require_subcommand(1);

  auto info = std::make_shared<RobotOptions>();
  CLI::App* info_command =
      robot->add_subcommand("info", "Chain, joints with limits, links with collision geometry");
  AddCommon(info_command, info.get());
  info_command->add_option("--tip", info->tip,
                           "Tip link of the chain shown (default: the end of the longest chain)");
  info_command->callback([info] { RunInfo(*info); });

  auto fk = std::make_shared<RobotOptions>();
  CLI::App* fk_command = robot->add_subcommand("fk", "Pose of the tip link in the base link");
  AddCommon(fk_command, fk.get());
  fk_command->add_option("--tip", fk->tip, "Tip link")->required();
  fk_command->add_option("--q", fk->q, "Joint values a,b,c,... (rad or m), base to tip")
      ->required();
  fk_command->callback([fk] { RunFk(*fk); });

  auto ik = std::make_shared<RobotOptions>();
  CLI::App* ik_command =
      robot->add_subcommand("ik", "Joint values that put the tip link at a pose in the base link");
  AddCommon(ik_command, ik.get());
  ik_command->add_option("--tip", ik->tip, "Tip link")->required();
  ik_command->add_option("--pose", ik->pose, "Target x,y,z,qw,qx,qy,qz (m; unit quaternion)")
      ->required();
  ik_command->add_option("--seed", ik->seed,
                         "Joint values to start from; of several solutions the nearest is "
                         "taken (default: zeros)");
  ik_command->callback([ik] { RunIk(*ik); });
}

}  // namespace asmv::cli
