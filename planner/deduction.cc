#include "planner/deduction.h"

#include "tools/base/error.h"

namespace asmv::planner {

const char* ReasonName(Reason reason) {
  switch (reason) {
    case Reason::kMate:
      return "mate";
    case Reason::kPartSweep:
      return "part-sweep";
    case Reason::kRobotSweep:
      return "robot-sweep";
    case Reason::kGiven:
      return "given";
  }
  return "unknown";
}

PrecedenceGraph DeductionResult::Graph() const {
  std::vector<Edge> edges;
  for (int i = 1; i < part_count; ++i) {
    for (int j = i + 1; j <= part_count; ++j) {
      const PartIndex before(i);
      const PartIndex after(j);
      if (at(before, after) == kDirect) edges.push_back({VertexOf(before), VertexOf(after)});
    }
  }
  return PrecedenceGraph(part_count, edges);
}

DeductionResult Deduce(int part_count, GeometricOracle& oracle, const DeductionOptions& options) {
  ASMV_CHECK(part_count >= 1);
  DeductionResult result;
  result.part_count = part_count;
  result.cells.assign(part_count, std::vector<int>(part_count, kUnset));
  // Rows and columns are part indices; the loops run on their values.
  auto cell = [&](int i, int j) -> int& { return result.cells[i][j - 1]; };

  for (int j = 1; j <= part_count; ++j) {
    for (int i = j - 1; i >= 0; --i) {
      const std::pair<PartIndex, PartIndex> ij{PartIndex(i), PartIndex(j)};
      // Rows below i in this column and every earlier column are final, so the search
      // for an intermediate part only reads finished cells.
      int via = -1;
      for (int u = i + 1; u < j && via < 0; ++u) {
        if (cell(i, u) != kNone && cell(u, j) != kNone) via = u;
      }
      const bool first_on_workstation = i == 0 && j == 1;
      if (!options.check_all && (via >= 0 || first_on_workstation)) {
        cell(i, j) = first_on_workstation ? kDirect : kImplied;
        if (via >= 0) {
          ++result.inferred;
          result.implied_via[ij] = PartIndex(via);
        }
        continue;
      }
      DirectAnswer answer = oracle.Check(ij.first, ij.second);
      ++result.geometric_checks;
      if (first_on_workstation || answer.holds) {
        cell(i, j) = kDirect;
      } else if (via >= 0) {
        cell(i, j) = kImplied;
        ++result.inferred;
        result.implied_via[ij] = PartIndex(via);
      } else {
        cell(i, j) = kNone;
      }
      result.answers.emplace(ij, std::move(answer));
    }
  }
  return result;
}

}  // namespace asmv::planner
