#include "tools/report/dynamic_replay_report.h"

#include <sstream>

#include "tools/base/constants.h"
#include "tools/base/number_format.h"
#include "tools/report/validation_json.h"

namespace asmv::report {
namespace {

Json Vector(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

// The rotation of X as a unit quaternion, scalar first, with w >= 0 (one of its two signs,
// always the same one).
Eigen::Quaterniond Rotation(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return q;
}

Json PoseJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q = Rotation(X);
  return {{"position_m", Vector(X.translation())},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

std::string Mm(double metres) { return Fixed(metres * kMmPerM, 2) + " mm"; }
std::string Deg(double degrees) { return Fixed(degrees, 2) + " deg"; }
std::string PointMm(const Eigen::Vector3d& p_m) {
  std::string text = "(";
  for (int k = 0; k < 3; ++k) {
    if (k > 0) text += ", ";
    text += Fixed(p_m[k] * kMmPerM, 1);
  }
  return text + ") mm";
}

// Appends ",value" (values written as the shortest text that reads back the same).
void AddField(std::string& row, const std::string& value) {
  row += ',';
  row += value;
}

// The parts of a settle that moved past a threshold, as {part, drift_m, tilt_deg}.
Json MovedJson(const sim::StabilityResult& settle) {
  Json moved = Json::array();
  for (const sim::BodyDrift& body : settle.bodies) {
    if (body.moved)
      moved.push_back(
          {{"part", body.name}, {"drift_m", body.drift_m}, {"tilt_deg", body.tilt_deg}});
  }
  return moved;
}

// One task's events in order, as JSON; TimelineText words the same list.
std::vector<Json> TaskEvents(const sim::DynamicTask& task) {
  std::vector<Json> events;
  events.push_back(
      {{"event", "grasp"}, {"time_s", task.grasp_time_s}, {"sample", task.grasp_sample}});
  for (const sim::ReplayContact& c : task.contacts) {
    events.push_back({{"event", "contact"},
                      {"time_s", c.time_s},
                      {"sample", c.sample},
                      {"moving", c.moving},
                      {"other", c.other},
                      {"by", c.robot ? "robot" : "part"},
                      {"point_m", Vector(c.point_W)},
                      {"depth_m", c.depth_m},
                      {"max_depth_m", c.max_depth_m}});
  }
  events.push_back({{"event", "release"},
                    {"time_s", task.release_time_s},
                    {"sample", task.release_sample},
                    {"pose", PoseJson(task.X_WP_release)},
                    {"max_hold_error_m", task.max_hold_error_m},
                    {"max_hold_error_rad", task.max_hold_error_rad}});
  events.push_back({{"event", "snap"},
                    {"time_s", task.release_time_s},
                    {"distance_m", task.snap_distance_m},
                    {"angle_rad", task.snap_angle_rad}});
  const sim::StabilityResult& s = task.settle;
  events.push_back(
      {{"event", "settle"},
       {"time_s", task.release_time_s},
       {"end_time_s", task.settle_end_s},
       {"verdict", sim::StabilityVerdictName(s.verdict)},
       {"cause", s.cause.empty() ? Json() : Json(s.cause)},
       {"first_moved", s.first_moved >= 0 ? Json(s.bodies[s.first_moved].name) : Json()},
       {"moved", MovedJson(s)},
       {"result", StabilityJson(s)}});
  return events;
}

std::string EventText(const Json& e) {
  const std::string kind = e["event"].get<std::string>();
  if (kind == "grasp") return "sample " + std::to_string(e["sample"].get<int>());
  if (kind == "contact") {
    return (e["by"] == "robot" ? "the robot's " : "") + e["moving"].get<std::string>() +
           " touches " + e["other"].get<std::string>() + " at sample " +
           std::to_string(e["sample"].get<int>()) + ", " +
           PointMm(Eigen::Vector3d(e["point_m"][0].get<double>(), e["point_m"][1].get<double>(),
                                   e["point_m"][2].get<double>())) +
           ", " + Mm(e["depth_m"].get<double>()) + " deep (at most " +
           Mm(e["max_depth_m"].get<double>()) + ")";
  }
  if (kind == "release") {
    return "sample " + std::to_string(e["sample"].get<int>()) + ", held within " +
           Mm(e["max_hold_error_m"].get<double>()) + " and " +
           Deg(e["max_hold_error_rad"].get<double>() * kDegPerRad) + " of the TCP";
  }
  if (kind == "snap") {
    return Mm(e["distance_m"].get<double>()) + ", " +
           Deg(e["angle_rad"].get<double>() * kDegPerRad) + " onto its assembled pose";
  }
  std::string text = e["verdict"].get<std::string>() + " after " +
                     Fixed(e["end_time_s"].get<double>() - e["time_s"].get<double>(), 3) + " s";
  if (!e["cause"].is_null()) text += ": " + e["cause"].get<std::string>();
  std::string moved;
  for (const Json& m : e["moved"]) {
    moved += (moved.empty() ? "" : ", ") + m["part"].get<std::string>() + " " +
             Mm(m["drift_m"].get<double>()) + " " + Deg(m["tilt_deg"].get<double>());
  }
  if (!moved.empty()) text += "; moved: " + moved;
  return text;
}

std::vector<std::string> SequenceIds(const sim::DynamicReplayResult& result,
                                     const TimelineContext& context) {
  std::vector<std::string> ids;
  for (planner::Vertex v : result.sequence) ids.push_back(context.part_ids[v.value()]);
  return ids;
}

std::string Padded(std::string text, size_t width) {
  if (text.size() < width) text.resize(width, ' ');
  return text;
}

}  // namespace

Json TimelineJson(const sim::DynamicReplayResult& result, const TimelineContext& context) {
  Json json;
  json["scene"] = context.scene;
  json["sequence"] = SequenceIds(result, context);
  json["taught_order"] = context.taught_order;
  json["violates"] = context.violates;
  json["robot"] = result.robot;
  json["joints"] = result.joint_names;
  json["time_step_s"] = result.time_step_s;
  json["record_rate_hz"] = context.record_rate_hz ? Json(*context.record_rate_hz) : Json();
  json["records"] = result.records.size();
  Json tasks = Json::array();
  for (const sim::DynamicTask& task : result.tasks) {
    tasks.push_back({{"step", task.step}, {"part", task.part}, {"events", TaskEvents(task)}});
  }
  json["tasks"] = std::move(tasks);
  json["stopped"] = result.stopped;
  json["steps"] = result.steps;
  json["simulated_s"] = result.simulated_time_s;
  return json;
}

std::string TimelineText(const sim::DynamicReplayResult& result, const TimelineContext& context) {
  std::ostringstream out;
  std::string ids;
  for (const std::string& id : SequenceIds(result, context)) ids += (ids.empty() ? "" : " ") + id;
  out << "dynamic replay of " << context.scene << ": " << ids
      << (context.taught_order ? " (the taught order)" : "") << "\n";
  for (const std::string& v : context.violates)
    out << "breaks the precedence constraint " << v << "\n";
  if (result.robot) {
    out << "robot: " << result.joint_names.size() << " joints driven along each task's joint path";
  } else {
    out << "no robot in the scene: the parts move alone, held at the taught TCP";
  }
  out << "; time step " << Shortest(result.time_step_s) << " s\n\n";
  out << "  time s  step part              event     what\n";
  int stable = 0;
  for (const sim::DynamicTask& task : result.tasks) {
    stable += task.settle.verdict == sim::StabilityVerdict::kStable;
    for (const Json& e : TaskEvents(task)) {
      std::string time = Fixed(e["time_s"].get<double>(), 3);
      out << std::string(time.size() < 8 ? 8 - time.size() : 0, ' ') << time << "  "
          << Padded(std::to_string(task.step), 4) << " " << Padded(task.part, 17) << " "
          << Padded(e["event"].get<std::string>(), 9) << " " << EventText(e) << "\n";
    }
  }
  out << "\n"
      << result.tasks.size() << " of " << result.sequence.size() << " tasks, " << stable
      << " settle(s) stable; " << Fixed(result.simulated_time_s, 3) << " s simulated in "
      << result.steps << " steps, " << result.records.size() << " records\n";
  if (result.stopped) {
    out << "stopped after step " << result.tasks.back().step
        << ": the settle diverged, the world has no state "
        << "to carry on from\n";
  }
  return out.str();
}

std::string JointsCsv(const sim::DynamicReplayResult& result) {
  if (!result.robot) return "";
  std::string text = "time_s,task,part";
  for (const std::string& name : result.joint_names) AddField(text, name);
  text += "\n";
  for (const sim::ReplayRecord& r : result.records) {
    text += Shortest(r.time_s);
    AddField(text, std::to_string(r.step));
    AddField(text, result.tasks[r.step].part);
    for (int k = 0; k < r.q.size(); ++k) AddField(text, Shortest(r.q[k]));
    text += "\n";
  }
  return text;
}

std::string PosesCsv(const sim::DynamicReplayResult& result) {
  std::string text = "time_s,part,x,y,z,qw,qx,qy,qz\n";
  for (const sim::ReplayRecord& r : result.records) {
    for (size_t k = 0; k < r.X_WP.size(); ++k) {
      const Eigen::Vector3d& p = r.X_WP[k].translation();
      const Eigen::Quaterniond q = Rotation(r.X_WP[k]);
      text += Shortest(r.time_s);
      AddField(text, result.tasks[k].part);
      for (double v : {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()})
        AddField(text, Shortest(v));
      text += "\n";
    }
  }
  return text;
}

}  // namespace asmv::report
