#include "tools/report/planner_report.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

#include "tools/base/number_format.h"

namespace asmv::report {
namespace {

using planner::DeductionResult;
using planner::kDirect;
using planner::kImplied;
using planner::kNone;
using planner::PartIndex;

std::string PartName(const std::vector<std::string>& parts, PartIndex i) {
  return i.is_workstation() ? "workstation" : parts[i.value() - 1];
}

std::string EvidenceText(const planner::DirectAnswer& answer) {
  std::string text = planner::ReasonName(answer.reason);
  if (answer.hit) {
    const planner::SweepHit& hit = *answer.hit;
    text += ": " + hit.moving_body + " at sample " + std::to_string(hit.sample) +
            " (t = " + Fixed(hit.time_s, 3) + " s), depth " + Fixed(hit.depth_m * 1e3, 2) +
            " mm at (" + Fixed(hit.point_W[0], 4) + ", " + Fixed(hit.point_W[1], 4) + ", " +
            Fixed(hit.point_W[2], 4) + ") m";
  }
  if (!answer.detail.empty()) text += (answer.hit ? "; " : ": ") + answer.detail;
  return text;
}

// The answer behind a direct cell, or nothing for m(0,1) outside check-all mode.
const planner::DirectAnswer* AnswerOf(const DeductionResult& d, PartIndex i, PartIndex j) {
  const auto found = d.answers.find({i, j});
  return found == d.answers.end() ? nullptr : &found->second;
}

}  // namespace

std::string MatrixTable(const DeductionResult& d, const std::vector<std::string>& parts) {
  const int n = d.part_count;
  std::ostringstream out;
  out << "M    ";
  for (int j = 1; j <= n; ++j) out << (j < 10 ? "   P" : "  P") << j;
  out << '\n';
  for (int i = 0; i < n; ++i) {
    out << 'P' << i << (i < 10 ? "   " : "  ");
    for (int j = 1; j <= n; ++j) {
      const std::string v = std::to_string(d.at(PartIndex(i), PartIndex(j)));
      out << std::string(5 - v.size(), ' ') << v;
    }
    out << '\n';
  }
  out << "\nP0 = workstation";
  for (int k = 1; k <= n; ++k) out << ", P" << k << " = " << parts[k - 1];
  out << "\n1 direct, -1 implied, 0 none, -9 not processed\n";
  out << "geometric checks: " << d.geometric_checks << ", inferred: " << d.inferred << '\n';
  return out.str();
}

std::string ConstraintList(const DeductionResult& d, const std::vector<std::string>& parts) {
  std::ostringstream out;
  for (PartIndex j(1); j <= PartIndex(d.part_count); ++j) {
    for (PartIndex i = planner::kWorkstation; i < j; ++i) {
      const int v = d.at(i, j);
      if (v == kNone) continue;
      out << "  " << PartName(parts, i) << " before " << PartName(parts, j);
      if (v == kDirect) {
        const planner::DirectAnswer* answer = AnswerOf(d, i, j);
        out << "  direct, "
            << (answer ? EvidenceText(*answer) : "workstation: the first part stands on it");
      } else if (v == kImplied) {
        out << "  implied via " << PartName(parts, d.implied_via.at({i, j}));
      }
      out << '\n';
    }
  }
  return out.str();
}

std::string CountText(const planner::SequenceCount& count) {
  if (count.exact) return count.lower.get_str();
  return "between " + count.lower.get_str() + " and " + count.upper.get_str() + " (" + count.note +
         ")";
}

std::string SequenceText(std::span<const planner::Vertex> sequence,
                         const std::vector<std::string>& parts) {
  std::string text;
  for (planner::Vertex v : sequence) text += (text.empty() ? "" : " ") + parts[v.value()];
  return text;
}

Json DeductionJson(const DeductionResult& d, const std::vector<std::string>& parts) {
  Json out;
  out["parts"] = parts;
  Json matrix = Json::array();
  for (const auto& row : d.cells) matrix.push_back(row);
  out["matrix"] = std::move(matrix);
  out["geometric_checks"] = d.geometric_checks;
  out["inferred"] = d.inferred;
  Json constraints = Json::array();
  for (PartIndex j(1); j <= PartIndex(d.part_count); ++j) {
    for (PartIndex i = planner::kWorkstation; i < j; ++i) {
      const int v = d.at(i, j);
      if (v == kNone) continue;
      Json c;
      c["before"] = PartName(parts, i);
      c["after"] = PartName(parts, j);
      if (v == kDirect) {
        c["kind"] = "direct";
        const planner::DirectAnswer* answer = AnswerOf(d, i, j);
        c["reason"] = answer ? planner::ReasonName(answer->reason) : "workstation";
        Json evidence = Json::object();
        if (answer) {
          evidence["detail"] = answer->detail;
          if (answer->hit) {
            const planner::SweepHit& hit = *answer->hit;
            evidence["moving_body"] = hit.moving_body;
            evidence["sample"] = hit.sample;
            evidence["time_s"] = hit.time_s;
            evidence["point_m"] = hit.point_W;
            evidence["depth_m"] = hit.depth_m;
          }
        }
        c["evidence"] = std::move(evidence);
      } else {
        c["kind"] = "implied";
        c["reason"] = "transitive";
        c["via"] = PartName(parts, d.implied_via.at({i, j}));
      }
      constraints.push_back(std::move(c));
    }
  }
  out["constraints"] = std::move(constraints);
  return out;
}

void AddCountJson(const planner::SequenceCount& count, Json& out) {
  if (count.exact) {
    out["sequence_count"] = count.lower.get_str();
    return;
  }
  out["sequence_count"] = nullptr;
  out["sequence_count_bounds"] = {count.lower.get_str(), count.upper.get_str()};
  out["sequence_count_note"] = count.note;
}

Json SequenceJson(std::span<const planner::Vertex> sequence,
                  const std::vector<std::string>& parts) {
  Json names = Json::array();
  for (planner::Vertex v : sequence) names.push_back(parts[v.value()]);
  return names;
}

}  // namespace asmv::report
