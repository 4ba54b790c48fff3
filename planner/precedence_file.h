#pragma once
// Precedence files: parts in taught order and direct constraints stated by the user (or
// exported by `asmv plan`).

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "planner/oracle.h"
#include "planner/precedence_graph.h"

namespace asmv::planner {

/// One stated direct constraint PC(before, after) with indices in taught order (0 is the
/// workstation), and where it was stated.
struct StatedConstraint {
  PartIndex before;
  PartIndex after;
  Reason reason = Reason::kGiven;
  std::string detail;
  std::string where;  ///< "file:line:column"
};

/// The contents of a precedence file.
struct PrecedenceSpec {
  std::vector<std::string> parts;  ///< P1..Pn in taught order: Pk at position k - 1
  std::vector<StatedConstraint> direct;

  /// "workstation" for P0, else the name of Pk. `part` must be at most n.
  std::string Name(PartIndex part) const;
  /// The graph of the constraints between parts (vertex k is P(k+1)).
  PrecedenceGraph Graph() const;
  /// Throws asmv::Error naming the first constraint that puts a part before one taught
  /// earlier: the deduction matrix needs the taught order to be a feasible sequence.
  void RequireTaughtOrderFeasible() const;
};

/// Reads a precedence file. Throws asmv::Error with file:line:column for malformed YAML,
/// an unknown or duplicate part, a part before itself, the workstation after a part, and a
/// cycle (named part by part).
PrecedenceSpec LoadPrecedenceFile(const std::string& path);
/// The same from text, reported as file `name` (for tests).
PrecedenceSpec ParsePrecedence(std::string_view text, const std::string& name);

/// Writes `spec` in the precedence file format.
std::string FormatPrecedence(const PrecedenceSpec& spec);

/// An oracle that answers from stated constraints. It keeps its own copy of the spec, so
/// it may outlive the one it was made from (`StatedOracle oracle(LoadPrecedenceFile(path))`
/// is safe).
class StatedOracle : public GeometricOracle {
 public:
  explicit StatedOracle(PrecedenceSpec spec) : spec_(std::move(spec)) {}
  DirectAnswer Check(PartIndex i, PartIndex j) override;
  const PrecedenceSpec& spec() const { return spec_; }

 private:
  PrecedenceSpec spec_;
};

}  // namespace asmv::planner
