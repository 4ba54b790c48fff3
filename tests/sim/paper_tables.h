#pragma once
// The deduction matrices of the paper's two examples, copied from the paper, with the numbers
// of geometric checks and of feasible sequences its text gives for them. The shipped scenes
// scenes/die-set and scenes/pendulum are built to reproduce them.

#include <ostream>
#include <string>
#include <vector>

#include "planner/deduction.h"

namespace asmv::testing {

/// One of the paper's tables. Part indices are the paper's: 0 the workstation, 1..n the
/// parts in taught order.
struct PaperTable {
  std::string scene;  ///< the shipped scene that reproduces it (scenes/<scene>)
  /// m(i, j) at [i][j - 1]: rows i = 0..n-1, columns j = 1..n; planner::kUnset below the
  /// diagonal.
  std::vector<std::vector<int>> cells;
  int geometric_checks = 0;  ///< oracle calls of the deduction
  long sequences = 0;        ///< feasible assembly sequences
};

/// Test parameters print as their scene's name.
inline void PrintTo(const PaperTable& table, std::ostream* os) { *os << table.scene; }

/// Table 1: the die-set (rows P0..P5, columns P1..P6), 11 checks, 10 sequences.
inline const PaperTable& PaperTable1() {
  constexpr int X = planner::kUnset;
  static const PaperTable table{"die-set",
                                {
                                    {1, -1, -1, -1, -1, -1},
                                    {X, 1, 1, -1, -1, 1},
                                    {X, X, 0, 1, -1, 0},
                                    {X, X, X, 1, -1, 0},
                                    {X, X, X, X, 1, 0},
                                    {X, X, X, X, X, 0},
                                },
                                11,
                                10};
  return table;
}

/// Table 2: the pendulum (rows tab, P1..P8, columns P1..P9), 30 checks, 840 sequences.
inline const PaperTable& PaperTable2() {
  constexpr int X = planner::kUnset;
  static const PaperTable table{"pendulum",
                                {
                                    {1, -1, -1, -1, -1, -1, -1, -1, -1},
                                    {X, 1, 1, 1, 1, 1, -1, -1, -1},
                                    {X, X, 0, 0, 0, 0, 1, 0, -1},
                                    {X, X, X, 0, 0, 0, 1, 0, -1},
                                    {X, X, X, X, 0, 0, 0, 0, 1},
                                    {X, X, X, X, X, 0, 0, 0, 1},
                                    {X, X, X, X, X, X, 0, 1, -1},
                                    {X, X, X, X, X, X, X, 0, 1},
                                    {X, X, X, X, X, X, X, X, 1},
                                },
                                30,
                                840};
  return table;
}

}  // namespace asmv::testing
