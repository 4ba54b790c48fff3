#pragma once
// The paper's deduction matrix: direct constraints from the oracle, implicit ones inferred.

#include <map>
#include <utility>
#include <vector>

#include "planner/oracle.h"
#include "planner/precedence_graph.h"

namespace asmv::planner {

/// Cell values of the deduction matrix, as the paper writes them.
inline constexpr int kUnset = -9;    ///< lower-left region, never processed
inline constexpr int kDirect = 1;    ///< PC(Pi, Pj) found by the oracle
inline constexpr int kImplied = -1;  ///< PC(Pi, Pj) inferred by propagation
inline constexpr int kNone = 0;      ///< no precedence between Pi and Pj

struct DeductionOptions {
  /// Ask the oracle about every cell, even those propagation can infer (for cross-checks).
  /// A cell is then kDirect when the oracle says so, else kImplied when inferable.
  bool check_all = false;
};

/// The filled matrix and how it was filled.
struct DeductionResult {
  int part_count = 0;  ///< n
  /// cells[i][j - 1] = m(i, j) for rows i = 0..n-1 and columns j = 1..n.
  std::vector<std::vector<int>> cells;
  int geometric_checks = 0;  ///< oracle calls
  int inferred = 0;          ///< cells set to kImplied by propagation
  /// Every oracle answer, keyed by (i, j).
  std::map<std::pair<PartIndex, PartIndex>, DirectAnswer> answers;
  /// For each kImplied cell (i, j), the intermediate part u with m(i,u) and m(u,j) set.
  std::map<std::pair<PartIndex, PartIndex>, PartIndex> implied_via;

  /// m(i, j) for 0 <= i <= n-1, 1 <= j <= n.
  int at(PartIndex i, PartIndex j) const { return cells[i.value()][j.value() - 1]; }
  /// The precedence graph of the direct constraints between parts (workstation row
  /// dropped: the workstation precedes everything). Vertex k is part P(k+1).
  PrecedenceGraph Graph() const;
};

/// Fills the deduction matrix for parts P1..Pn in taught order. Column by column
/// (j = 1..n) and, inside a column, from row j-1 up to row 0: m(i, j) = kImplied when some
/// u with i < u < j has m(i, u) and m(u, j) both non-zero; otherwise the oracle decides
/// (kDirect or kNone). m(0, 1) is kDirect without a check: the first part stands on the
/// workstation.
DeductionResult Deduce(int part_count, GeometricOracle& oracle,
                       const DeductionOptions& options = {});

}  // namespace asmv::planner
