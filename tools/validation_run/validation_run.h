#pragma once
// A validation run as `asmv validate` makes it, as a library: plan the scene, select the
// sequences, settle the subassemblies they pass through (here, or elsewhere and adopted),
// judge every selected sequence, and produce the result files of docs/formats.md
// ("Validation results"). The command line, batch runs and distributed drivers share it;
// only where the settles are computed differs between them.
//
// A run with an output folder journals every finished settle (settled.journal.jsonl), so an
// interrupted run resumes without recomputing it.

#include <gmpxx.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planner/assembly_tree.h"
#include "planner/first_failure.h"
#include "planner/sequence_count.h"
#include "planner/part_set.h"
#include "planner/subassembly_lattice.h"
#include "sim/plan_pipeline.h"
#include "sim/validation.h"
#include "tools/validation_run/settle_journal.h"

namespace asmv::run {

using Json = nlohmann::ordered_json;

/// Which sequences a run checks.
struct SequenceSelection {
  enum class Kind { kAll, kSequence, kSequences, kRange, kSample };
  Kind kind = Kind::kAll;
  /// kSequence: part ids separated by spaces; kSequences: the candidates file; kRange: "K:M".
  std::string text;
  int sample = 0;     ///< kSample: how many
  uint64_t seed = 1;  ///< kSample
};

/// "all", "sequence", "sequences", "range", "sample".
const char* SelectionName(SequenceSelection::Kind kind);

/// One sequence to check: its rank in tree order (nullopt for a candidate outside the tree)
/// and its tasks.
struct SelectedSequence {
  std::optional<mpz_class> rank;
  std::vector<planner::Vertex> parts;
};

/// --all lists every sequence in sequences.jsonl up to this many feasible sequences; past it
/// no row is listed, and the counts by verdict over the lattice stay exact.
inline constexpr uint64_t kDefaultListLimit = 10'000'000;

/// The sequences `selection` names among the feasible ones of a precedence graph, given its
/// `index` and `tree` (part ids in taught order); for kAll none past `list_limit` feasible
/// sequences. Throws asmv::Error naming the file and line or the option for an unknown part,
/// a part twice or missing, an empty candidates file, a range outside the count.
std::vector<SelectedSequence> SelectSequences(const SequenceSelection& selection,
                                              const planner::SequenceIndex& index,
                                              const planner::AssemblyTree& tree,
                                              const std::vector<std::string>& part_ids,
                                              uint64_t list_limit = kDefaultListLimit);

struct ValidationRequest {
  std::string scene_path;  ///< folder or scene.yaml
  SequenceSelection selection;
  int jobs = 1;  ///< threads for the plan, the sweeps and the settles; results do not depend on it
  /// Where the result files and the journal go; empty: nothing is written. A run that does
  /// not resume first removes the result files of an earlier one there, so that a run
  /// interrupted later leaves no finished-looking results behind.
  std::string out_dir;
  /// Reuse the settles of an earlier run in out_dir (its journal and lattice.jsonl).
  bool resume = false;
  /// The decomposition cache (parts::DecompositionOptions::cache_dir); empty: none.
  std::string cache_dir;
  /// Progress of the local settles (done, total), from the thread that settles.
  std::function<void(size_t done, size_t total)> progress;
  /// With SequenceSelection::Kind::kAll: past this many feasible sequences, check a sample
  /// of this many instead, drawn with `selection.seed` (0: never).
  size_t sample_above = 0;
  /// With SequenceSelection::Kind::kAll: past this many feasible sequences sequences.jsonl
  /// gets no rows; every subassembly is still settled and every placement judged, and the
  /// counts by verdict over all of them stay exact (summary.json says so in `not_listed`).
  uint64_t list_limit = kDefaultListLimit;
};

/// The plan a run makes of its scene (the pipeline's options from `request`), for whoever
/// needs the same plan again.
sim::PlanRequest ValidationPlanRequest(const ValidationRequest& request);

/// What a run produced: the contents of its result files, and the figures people read.
struct ValidationOutputs {
  std::vector<Json> rows;          ///< sequences.jsonl, one per selected sequence
  Json summary;                    ///< summary.json (deterministic)
  std::vector<Json> lattice_rows;  ///< lattice.jsonl: subassemblies, then placements
  Json run;                        ///< run.json: timings, jobs, work done (varies per run)
};

/// One validation run. Construction plans the scene and selects the sequences (and reads
/// back the settles of an earlier run when resuming); Settle() or Adopt() provide the
/// settles; Finish() judges and assembles the outputs.
class ValidationRun {
 public:
  /// Throws asmv::Error as sim::RunPlanPipeline and SelectSequences do, for --resume
  /// without an output folder, and when the output folder cannot be made.
  explicit ValidationRun(ValidationRequest request);
  ValidationRun(const ValidationRun&) = delete;  // the validator's journal callback holds `this`
  ValidationRun& operator=(const ValidationRun&) = delete;

  const sim::PlanResult& plan() const { return *plan_; }
  const std::vector<SelectedSequence>& selected() const { return selected_; }
  /// Settles read back from an earlier run.
  size_t resumed() const { return resumed_; }
  /// False for --all past ValidationRequest::list_limit feasible sequences: no row per
  /// sequence, only the exact counts over the lattice.
  bool listed() const { return listed_; }

  /// The subassemblies the selection (and the taught sequence) passes through that are not
  /// settled yet, in a fixed order (sorted by their bits).
  std::vector<planner::PartSet> Unsettled() const;
  /// Settles `sets` here with `jobs` threads, journalling each as it finishes. The wall
  /// time of every call adds up to run.json's "settling".
  void Settle(const std::vector<planner::PartSet>& sets);
  /// Takes `result`, computed elsewhere, as the settle of `parts`, and journals it.
  void Adopt(const planner::PartSet& parts, sim::StabilityResult result);
  /// The settle of `parts` as one journal line (report::SubassemblyJson), for sending to
  /// the run that adopts it. Throws asmv::Error when `parts` is not settled yet.
  Json SettleRecord(const planner::PartSet& parts) const;
  /// Reads a SettleRecord back (report::SubassemblyFromJson); `where` names its origin in
  /// the message of the asmv::Error thrown for a record that is not one.
  std::pair<planner::PartSet, sim::StabilityResult> ReadSettleRecord(
      const Json& record, const std::string& where) const;

  /// Judges here every placement the run needs that builds `after` (each (after - p, p) of
  /// the lattice with --all, of the selected and taught sequences otherwise), and returns
  /// each as one record for the run that adopts them: its lattice.jsonl placement row with
  /// the blocking contact as `evidence`. `after` should be settled already (else it is
  /// settled here). Records come by increasing part.
  std::vector<Json> PlacementRecords(const planner::PartSet& after);
  /// Takes a PlacementRecords record made elsewhere as the judgement of its placement; the
  /// subassembly it builds must be settled or adopted first. Throws asmv::Error naming
  /// `where` for a record that is not one, or one whose subassembly is not settled.
  void AdoptPlacementRecord(const Json& record, const std::string& where);

  /// Judges every selected sequence and the taught one, settling on demand whatever is still
  /// unsettled; with --all, counts every feasible sequence by first failure on the lattice.
  ValidationOutputs Finish();

 private:
  ValidationRequest request_;
  std::vector<sim::PlanPhase> timings_;
  std::shared_ptr<const sim::PlanResult> plan_;
  std::optional<planner::SequenceIndex> index_;  // of plan_->graph, made once
  std::optional<planner::AssemblyTree> tree_;
  std::vector<SelectedSequence> selected_;
  std::optional<planner::SubassemblyLattice> lattice_;
  std::optional<SettleJournal> journal_;
  std::unique_ptr<sim::SequenceValidator> validator_;
  // Without a lattice: the parts placed last onto each subassembly along the selected and
  // taught sequences, by the subassembly's bits after the placement.
  std::map<std::vector<uint64_t>, std::vector<int>> placements_into_;
  std::map<std::string, int> part_index_;  // vertex of each part id
  size_t resumed_ = 0;
  bool listed_ = true;
};

/// Removes the result files and the journal of a run from `out_dir`, if there (nothing
/// there looks finished afterwards).
void RemoveValidationOutputs(const std::string& out_dir);

/// Writes sequences.jsonl, lattice.jsonl, run.json and summary.json into `out_dir`, all or
/// nothing (summary.json last: a folder with it holds a finished run), then removes the
/// journal. Throws asmv::Error naming a file that cannot be written.
void WriteValidationOutputs(const std::string& out_dir, const ValidationOutputs& outputs);

}  // namespace asmv::run
