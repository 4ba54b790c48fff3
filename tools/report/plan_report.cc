#include "tools/report/plan_report.h"

#include <sstream>
#include <type_traits>
#include <variant>

#include "tools/base/constants.h"
#include "tools/base/number_format.h"

namespace asmv::report {
namespace {

std::string Mm(double metres) { return Fixed(metres * kMmPerM, 3) + " mm"; }

}  // namespace

std::string FindingText(const sim::ReplayFinding& finding) {
  return std::visit(
      [&](const auto& what) -> std::string {
        using T = std::decay_t<decltype(what)>;
        if constexpr (std::is_same_v<T, sim::SnapOffAssembled>) {
          return "part '" + finding.part + "': snapped onto " + what.reference_owner_name + "." +
                 what.reference_frame + ", " + Mm(what.distance_m) + " from its assembled pose";
        } else {
          return "task " + std::to_string(finding.part_index) + " (" + finding.part +
                 "): " + what.moving + " collides with " + what.obstacle + " at sample " +
                 std::to_string(what.sample) + " (t = " + Significant(what.time_s, 4) +
                 " s), depth " + Mm(what.depth_m);
        }
      },
      finding.what);
}

std::vector<std::string> FindingLines(const std::vector<sim::ReplayFinding>& findings) {
  std::vector<std::string> lines;
  for (const sim::ReplayFinding& finding : findings) lines.push_back(FindingText(finding));
  return lines;
}

std::string MateText(const sim::PlanMate& m) {
  return m.part + "." + m.mate.alignment_frame + " -> " + m.mate.reference_owner_name + "." +
         m.mate.reference_frame + " (released " + Fixed(m.mate.distance_m * kMmPerM, 2) + " mm, " +
         Fixed(m.mate.angle_rad * 180 / kPi, 2) + " deg off)";
}

Json MatesJson(const std::vector<sim::PlanMate>& mates) {
  Json list = Json::array();
  for (const sim::PlanMate& m : mates) {
    Json j;
    j["part"] = m.part;
    j["alignment_frame"] = m.mate.alignment_frame;
    j["reference_part"] = m.mate.reference_owner_name;
    j["reference_frame"] = m.mate.reference_frame;
    j["release_distance_m"] = m.mate.distance_m;
    j["release_angle_rad"] = m.mate.angle_rad;
    list.push_back(std::move(j));
  }
  return list;
}

planner::PrecedenceSpec DirectConstraints(const sim::PlanResult& plan) {
  planner::PrecedenceSpec spec;
  spec.parts = plan.parts;
  for (const auto& [cell, answer] : plan.deduction.answers) {
    if (answer.holds && plan.deduction.at(cell.first, cell.second) == planner::kDirect) {
      spec.direct.push_back({cell.first, cell.second, answer.reason, answer.detail, ""});
    }
  }
  return spec;
}

Json TimingsJson(const std::vector<sim::PlanPhase>& phases) {
  Json t = Json::object();
  for (const sim::PlanPhase& phase : phases) t[phase.name] = phase.wall_s;
  return t;
}

Json PlanJson(const sim::PlanResult& plan, bool timings) {
  Json out = DeductionJson(plan.deduction, plan.parts);
  out["mates"] = MatesJson(plan.mates);
  out["warnings"] = FindingLines(plan.warnings);
  AddCountJson(plan.count, out);
  Json list = Json::array();
  for (const auto& s : plan.sequences) list.push_back(SequenceJson(s, plan.parts));
  out["sequences"] = std::move(list);
  out["sweeps"] = plan.sweeps;
  out["casts"] = plan.casts;
  if (timings) out["timings_s"] = TimingsJson(plan.timings);
  return out;
}

std::string PlanText(const sim::PlanResult& plan, bool timings) {
  std::ostringstream out;
  out << MatrixTable(plan.deduction, plan.parts) << "\nconstraints:\n"
      << ConstraintList(plan.deduction, plan.parts) << "\nmates:\n";
  for (const sim::PlanMate& mate : plan.mates) out << "  " << MateText(mate) << '\n';
  if (!plan.warnings.empty()) {
    out << "\nwarnings:\n";
    for (const std::string& w : FindingLines(plan.warnings)) out << "  " << w << '\n';
  }
  out << "\nfeasible sequences: " << CountText(plan.count) << '\n';
  for (size_t k = 0; k < plan.sequences.size(); ++k) {
    out << k << "  " << SequenceText(plan.sequences[k], plan.parts) << '\n';
  }
  if (timings) {
    out << "\ntimings:\n";
    for (const sim::PlanPhase& phase : plan.timings) {
      out << "  " << phase.name << ": " << Fixed(phase.wall_s, 3) << " s\n";
    }
    out << "  sweeps made: " << plan.sweeps << ", convex casts: " << plan.casts << '\n';
  }
  return out.str();
}

}  // namespace asmv::report
