// asmv sequences / asmv matrix: the symbolic planner on a precedence file.

#include <iostream>
#include <memory>

#include "planner/assembly_tree.h"
#include "planner/deduction.h"
#include "planner/precedence_file.h"
#include "planner/sequence_count.h"
#include "tools/asmv/commands.h"
#include "tools/base/error.h"
#include "tools/report/planner_report.h"

namespace asmv::cli {
namespace {

using report::AddCountJson;
using report::ConstraintList;
using report::CountText;
using report::DeductionJson;
using report::Json;
using report::MatrixTable;
using report::SequenceJson;
using report::SequenceText;

struct SequencesOptions {
  std::string precedence;
  bool count_only = false;
  std::string offset = "0";
  uint64_t limit = 100;
  int sample = 0;
  uint64_t seed = 1;
  bool json = false;
  size_t memory_budget_mib = 2048;
};

mpz_class ParseRank(const std::string& text) {
  mpz_class rank;
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
      rank.set_str(text, 10) != 0) {
    throw Error("--offset: expected a non-negative integer, got '" + text + "'");
  }
  return rank;
}

// Loads the file, fills the matrix from its stated constraints and counts the sequences.
struct PlannedPrecedence {
  planner::PrecedenceSpec spec;
  planner::DeductionResult deduction;
  planner::PrecedenceGraph graph{0, {}};
};

PlannedPrecedence Plan(const std::string& path) {
  PlannedPrecedence p;
  p.spec = planner::LoadPrecedenceFile(path);
  p.spec.RequireTaughtOrderFeasible();
  planner::StatedOracle oracle(p.spec);
  p.deduction = planner::Deduce(static_cast<int>(p.spec.parts.size()), oracle);
  p.graph = p.spec.Graph();
  return p;
}

void RunSequences(const SequencesOptions& o) {
  const PlannedPrecedence p = Plan(o.precedence);
  const std::vector<std::string>& parts = p.spec.parts;
  const planner::LatticeOptions lattice{.memory_budget_bytes = o.memory_budget_mib << 20};
  const planner::SequenceCount count = planner::CountSequences(p.graph, lattice);
  const mpz_class offset = ParseRank(o.offset);
  if (count.exact && offset > 0 && offset >= count.upper) {
    throw Error("--offset: " + offset.get_str() + " is past the " + count.upper.get_str() +
                " feasible sequences (ranks 0 to " + mpz_class(count.upper - 1).get_str() + ")");
  }

  std::vector<std::vector<planner::Vertex>> sequences;
  if (!o.count_only) {
    const planner::AssemblyTree tree(p.graph);
    if (o.sample > 0 || offset > 0) {
      const planner::SequenceIndex index(p.graph, lattice);
      if (o.sample > 0) {
        sequences = tree.Sample(index, o.sample, o.seed);
      } else {
        for (auto cursor = tree.At(index, offset);
             !cursor.done() && (o.limit == 0 || sequences.size() < o.limit); cursor.Next()) {
          sequences.emplace_back(cursor.sequence().begin(), cursor.sequence().end());
        }
      }
    } else {
      auto cursor = tree.Begin();
      do {
        sequences.emplace_back(cursor.sequence().begin(), cursor.sequence().end());
      } while ((o.limit == 0 || sequences.size() < o.limit) && cursor.Next());
    }
  }

  if (o.json) {
    Json out = DeductionJson(p.deduction, parts);
    AddCountJson(count, out);
    if (o.sample > 0) {
      out["sample_seed"] = o.seed;
    } else {
      out["offset"] = offset.get_str();
    }
    Json list = Json::array();
    for (const auto& s : sequences) list.push_back(SequenceJson(s, parts));
    out["sequences"] = std::move(list);
    std::cout << out.dump(2) << '\n';
    return;
  }
  std::cout << "feasible sequences: " << CountText(count) << '\n';
  if (o.count_only) return;
  if (o.sample > 0) {
    std::cout << o.sample << " drawn uniformly at random, seed " << o.seed << ":\n";
    for (const auto& s : sequences) std::cout << SequenceText(s, parts) << '\n';
    return;
  }
  mpz_class rank = offset;
  for (const auto& s : sequences) {
    std::cout << rank.get_str() << "  " << SequenceText(s, parts) << '\n';
    ++rank;
  }
}

void RunMatrix(const std::string& path, bool json) {
  const PlannedPrecedence p = Plan(path);
  const planner::SequenceCount count = planner::CountSequences(p.graph);
  if (json) {
    Json out = DeductionJson(p.deduction, p.spec.parts);
    AddCountJson(count, out);
    std::cout << out.dump(2) << '\n';
    return;
  }
  std::cout << MatrixTable(p.deduction, p.spec.parts) << "\nconstraints:\n"
            << ConstraintList(p.deduction, p.spec.parts)
            << "\nfeasible sequences: " << CountText(count) << '\n';
}

}  // namespace

void AddPlannerCommands(CLI::App& app) {
  auto options = std::make_shared<SequencesOptions>();
  CLI::App* sequences = app.add_subcommand("sequences",
                                           "Every feasible assembly sequence of a precedence file, "
                                           "in assembly-tree order, with the exact count");
  sequences
      ->add_option("--precedence", options->precedence, "Precedence file (YAML, docs/formats.md)")
      ->required()
      ->check(CLI::ExistingFile);
  sequences->add_flag("--count", options->count_only,
                      "Print only the number of feasible sequences");
  sequences
      ->add_option("--offset", options->offset,
                   "Start at this rank in tree order (0-based, any size)")
      ->capture_default_str();
  sequences->add_option("--limit", options->limit, "Print at most this many sequences (0: all)")
      ->capture_default_str()
      ->check(NonNegative());
  sequences
      ->add_option("--sample", options->sample,
                   "Draw this many sequences uniformly at random instead")
      ->check(NonNegative());
  sequences->add_option("--seed", options->seed, "Seed of --sample")
      ->capture_default_str()
      ->check(NonNegative());
  sequences->add_flag("--json", options->json, "Print JSON (keys in docs/cli.md)");
  sequences
      ->add_option("--memory-budget", options->memory_budget_mib,
                   "MiB the subassembly lattice may take; beyond it counts become bounds")
      ->capture_default_str()
      ->check(NonNegative());
  sequences->callback([options] { RunSequences(*options); });

  auto matrix_file = std::make_shared<std::string>();
  auto matrix_json = std::make_shared<bool>(false);
  CLI::App* matrix = app.add_subcommand(
      "matrix",
      "The deduction matrix of a precedence file, in the layout of the paper's Tables 1 and 2");
  matrix->add_option("--precedence", *matrix_file, "Precedence file (YAML, docs/formats.md)")
      ->required()
      ->check(CLI::ExistingFile);
  matrix->add_flag("--json", *matrix_json, "Print JSON (keys in docs/cli.md)");
  matrix->callback([matrix_file, matrix_json] { RunMatrix(*matrix_file, *matrix_json); });
}

}  // namespace asmv::cli
