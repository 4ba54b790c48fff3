#include "tools/report/validation_json.h"

#include <algorithm>

#include "tools/base/error.h"

namespace asmv::report {
namespace {

Json Vector(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

template <typename T>
T Get(const Json& json, const char* key, const std::string& where) {
  if (!json.is_object() || !json.contains(key)) throw Error(where + ": missing '" + key + "'");
  try {
    return json.at(key).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw Error(where + ": '" + key + "' has the wrong type");
  }
}

}  // namespace

Json StabilityJson(const sim::StabilityResult& result) {
  Json json;
  json["verdict"] = sim::StabilityVerdictName(result.verdict);
  json["cause"] = result.cause;
  Json bodies = Json::array();
  for (const sim::BodyDrift& body : result.bodies) {
    bodies.push_back({{"body", body.body},
                      {"name", body.name},
                      {"drift_m", body.drift_m},
                      {"tilt_deg", body.tilt_deg},
                      {"max_drift_m", body.max_drift_m},
                      {"max_tilt_deg", body.max_tilt_deg},
                      {"moved", body.moved},
                      {"moved_at_s", body.moved_at_s}});
  }
  json["bodies"] = std::move(bodies);
  json["first_moved"] = result.first_moved;
  json["max_end_speed_m_s"] = result.max_end_speed_m_s;
  json["max_end_angular_speed_rad_s"] = result.max_end_angular_speed_rad_s;
  json["fastest"] = result.fastest;
  json["max_window_speed_m_s"] = result.max_window_speed_m_s;
  json["max_window_angular_speed_rad_s"] = result.max_window_angular_speed_rad_s;
  json["all_asleep"] = result.all_asleep;
  json["simulated_time_s"] = result.simulated_time_s;
  json["steps"] = result.steps;
  json["time_step_s"] = result.time_step_s;
  if (result.divergence) {
    json["divergence"] = {{"kind", sim::DivergenceKindName(result.divergence->kind)},
                          {"body", result.divergence->body},
                          {"description", result.divergence->description}};
  }
  return json;
}

sim::StabilityResult StabilityFromJson(const Json& json, const std::string& where) {
  sim::StabilityResult result;
  const std::string verdict = Get<std::string>(json, "verdict", where);
  bool known = false;
  for (sim::StabilityVerdict v : {sim::StabilityVerdict::kStable, sim::StabilityVerdict::kUnstable,
                                  sim::StabilityVerdict::kDiverged}) {
    if (verdict == sim::StabilityVerdictName(v)) result.verdict = v, known = true;
  }
  if (!known) throw Error(where + ": unknown verdict '" + verdict + "'");
  result.cause = Get<std::string>(json, "cause", where);
  for (const Json& body : Get<Json>(json, "bodies", where)) {
    sim::BodyDrift drift;
    drift.body = Get<int>(body, "body", where);
    drift.name = Get<std::string>(body, "name", where);
    drift.drift_m = Get<double>(body, "drift_m", where);
    drift.tilt_deg = Get<double>(body, "tilt_deg", where);
    drift.max_drift_m = Get<double>(body, "max_drift_m", where);
    drift.max_tilt_deg = Get<double>(body, "max_tilt_deg", where);
    drift.moved = Get<bool>(body, "moved", where);
    drift.moved_at_s = Get<double>(body, "moved_at_s", where);
    result.bodies.push_back(std::move(drift));
  }
  result.first_moved = Get<int>(json, "first_moved", where);
  result.max_end_speed_m_s = Get<double>(json, "max_end_speed_m_s", where);
  result.max_end_angular_speed_rad_s = Get<double>(json, "max_end_angular_speed_rad_s", where);
  result.fastest = Get<int>(json, "fastest", where);
  result.max_window_speed_m_s = Get<double>(json, "max_window_speed_m_s", where);
  result.max_window_angular_speed_rad_s =
      Get<double>(json, "max_window_angular_speed_rad_s", where);
  result.all_asleep = Get<bool>(json, "all_asleep", where);
  result.simulated_time_s = Get<double>(json, "simulated_time_s", where);
  result.steps = Get<std::int64_t>(json, "steps", where);
  result.time_step_s = Get<double>(json, "time_step_s", where);
  if (json.contains("divergence")) {
    const Json& d = json["divergence"];
    sim::Divergence divergence;
    const std::string kind = Get<std::string>(d, "kind", where);
    for (sim::DivergenceKind k : {sim::DivergenceKind::kNonFinite, sim::DivergenceKind::kLeftWorkspace,
                                  sim::DivergenceKind::kEnergyGrowth}) {
      if (kind == sim::DivergenceKindName(k)) divergence.kind = k;
    }
    divergence.body = Get<int>(d, "body", where);
    divergence.description = Get<std::string>(d, "description", where);
    result.divergence = std::move(divergence);
  }
  return result;
}

Json EvidenceJson(const sim::PlacementCheck& check) {
  Json evidence = Json::object();
  if (check.contact) {
    const sim::BlockingContact& c = *check.contact;
    evidence["moving"] = c.moving;
    evidence["obstacle"] = c.obstacle;
    evidence["by"] = c.robot ? "robot" : "part";
    evidence["sample"] = c.sample;
    evidence["time_s"] = c.time_s;
    evidence["point_m"] = Vector(c.point_W);
    evidence["depth_m"] = c.depth_m;
  }
  if (!check.unreachable.empty()) {
    Json samples = Json::array();
    for (const robots::PathEvent& e : check.unreachable) {
      samples.push_back({{"sample", e.index}, {"time_s", e.t_s}});
    }
    evidence["unreachable_samples"] = std::move(samples);
    evidence["note"] = "reach does not depend on the order";
  }
  if (check.stability) {
    const sim::StabilityResult& s = *check.stability;
    Json moved = Json::array();
    for (const sim::BodyDrift& body : s.bodies) {
      if (body.moved) {
        moved.push_back({{"part", body.name}, {"drift_m", body.drift_m}, {"tilt_deg", body.tilt_deg}});
      }
    }
    evidence["moved"] = std::move(moved);
    evidence["first_moved"] = s.first_moved >= 0 ? Json(s.bodies[s.first_moved].name) : Json();
    evidence["first_moved_at_s"] = s.first_moved >= 0 ? Json(s.bodies[s.first_moved].moved_at_s) : Json();
    evidence["max_end_speed_m_s"] = s.max_end_speed_m_s;
    evidence["simulated_s"] = s.simulated_time_s;
    if (s.divergence) {
      evidence["divergence"] = s.divergence->description;
      evidence["time_step_s"] = s.time_step_s;
    }
  }
  return evidence;
}

sim::PlacementCheck FailingCheckFromRow(const Json& row, const std::string& where) {
  sim::PlacementCheck check;
  const std::string verdict = Get<std::string>(row, "verdict", where);
  bool known = false;
  for (sim::Verdict v : {sim::Verdict::kUnreachable, sim::Verdict::kBlocked, sim::Verdict::kUnstable,
                         sim::Verdict::kDiverged}) {
    if (verdict == sim::VerdictName(v)) {
      check.verdict = v;
      known = true;
    }
  }
  if (!known) throw Error(where + ": '" + verdict + "' is not the verdict of a failing placement");
  check.cause = Get<std::string>(row, "cause", where);
  const Json evidence = Get<Json>(row, "evidence", where);
  if (evidence.is_object() && evidence.contains("obstacle")) {
    sim::BlockingContact c;
    c.moving = Get<std::string>(evidence, "moving", where);
    c.obstacle = Get<std::string>(evidence, "obstacle", where);
    c.robot = Get<std::string>(evidence, "by", where) == "robot";
    c.sample = Get<int>(evidence, "sample", where);
    c.time_s = Get<double>(evidence, "time_s", where);
    const auto point = Get<std::vector<double>>(evidence, "point_m", where);
    if (point.size() != 3) throw Error(where + ": 'point_m' is not three numbers");
    c.point_W = Eigen::Vector3d(point[0], point[1], point[2]);
    c.depth_m = Get<double>(evidence, "depth_m", where);
    check.contact = std::move(c);
  }
  return check;
}

Json SequenceRowJson(const std::optional<std::string>& rank, const std::vector<planner::Vertex>& sequence,
                     const sim::SequenceVerdict& verdict, const std::vector<std::string>& part_ids,
                     const std::optional<std::vector<std::string>>& violates) {
  Json row;
  row["rank"] = rank ? Json(*rank) : Json();
  Json ids = Json::array();
  for (planner::Vertex v : sequence) ids.push_back(part_ids[v.value()]);
  row["sequence"] = std::move(ids);
  row["verdict"] = sim::VerdictName(verdict.verdict);
  const bool failed = verdict.verdict != sim::Verdict::kValid;
  row["step"] = failed ? Json(verdict.step) : Json();
  row["part"] = failed ? Json(part_ids[verdict.part]) : Json();
  row["cause"] = failed && verdict.check ? Json(verdict.check->cause) : Json();
  row["evidence"] = failed && verdict.check ? EvidenceJson(*verdict.check) : Json();
  if (violates) row["violates"] = *violates;
  return row;
}

Json PlacementJson(const planner::PartSet& before, planner::Vertex part,
                   const sim::PlacementCheck& check, const std::vector<std::string>& part_ids) {
  Json ids = Json::array();
  for (planner::Vertex v : before.Members()) ids.push_back(part_ids[v.value()]);
  Json row;
  row["placement"] = {
      {"onto", std::move(ids)},
      {"part", part_ids[part.value()]},
      {"verdict", sim::VerdictName(check.verdict)},
      {"cause", check.verdict == sim::Verdict::kValid ? Json() : Json(check.cause)}};
  return row;
}

Json SubassemblyJson(const planner::PartSet& parts, const sim::StabilityResult& result,
                     const std::vector<std::string>& part_ids) {
  Json ids = Json::array();
  for (planner::Vertex v : parts.Members()) ids.push_back(part_ids[v.value()]);
  Json row;
  row["parts"] = std::move(ids);
  row["settle"] = StabilityJson(result);
  return row;
}

std::pair<planner::PartSet, sim::StabilityResult> SubassemblyFromJson(
    const Json& json, const std::vector<std::string>& part_ids, const std::string& where) {
  planner::PartSet parts(static_cast<int>(part_ids.size()));
  for (const Json& id : Get<Json>(json, "parts", where)) {
    const auto it = std::find(part_ids.begin(), part_ids.end(), id.is_string() ? id.get<std::string>() : "");
    if (it == part_ids.end()) throw Error(where + ": unknown part " + id.dump());
    parts.insert(planner::Vertex(static_cast<int>(it - part_ids.begin())));
  }
  return {parts, StabilityFromJson(Get<Json>(json, "settle", where), where)};
}

}  // namespace asmv::report
