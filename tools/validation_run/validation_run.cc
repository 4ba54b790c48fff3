#include "tools/validation_run/validation_run.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <utility>

#include "tools/base/atomic_file.h"
#include "tools/base/constants.h"
#include "tools/base/error.h"
#include "tools/report/plan_report.h"
#include "tools/report/sequence_file.h"
#include "tools/report/validation_json.h"

namespace asmv::run {
namespace {

namespace fs = std::filesystem;
using planner::PartSet;

// summary.json first: a folder with it holds a finished run.
constexpr const char* kResultFiles[] = {"summary.json", "sequences.jsonl", "lattice.jsonl", "run.json"};
using planner::Vertex;

std::pair<mpz_class, mpz_class> ParseRange(const std::string& text, const mpz_class& total) {
  const size_t colon = text.find(':');
  mpz_class from, to;
  if (colon == std::string::npos || from.set_str(text.substr(0, colon), 10) != 0 ||
      to.set_str(text.substr(colon + 1), 10) != 0 || from < 0 || to <= from) {
    throw Error("--range: expected K:M with 0 <= K < M (ranks K to M-1), got '" + text + "'");
  }
  if (to > total) {
    throw Error("--range: " + text + " goes past the " + total.get_str() +
                " feasible sequences (ranks 0 to " + mpz_class(total - 1).get_str() + ")");
  }
  return {from, to};
}

std::vector<Vertex> TaughtOrder(int n) {
  std::vector<Vertex> taught(n);
  for (int k = 0; k < n; ++k) taught[k] = Vertex(k);
  return taught;
}

PartSet SetOfWords(const std::vector<uint64_t>& words, int n) {
  PartSet parts(n);
  for (int k = 0; k < n; ++k) {
    if ((words[k >> 6] >> (k & 63)) & 1u) parts.insert(Vertex(k));
  }
  return parts;
}

std::string JsonLines(const std::vector<Json>& rows) {
  std::string text;
  for (const Json& row : rows) text += row.dump() + "\n";
  return text;
}

}  // namespace

const char* SelectionName(SequenceSelection::Kind kind) {
  switch (kind) {
    case SequenceSelection::Kind::kAll: return "all";
    case SequenceSelection::Kind::kSequence: return "sequence";
    case SequenceSelection::Kind::kSequences: return "sequences";
    case SequenceSelection::Kind::kRange: return "range";
    case SequenceSelection::Kind::kSample: return "sample";
  }
  return "?";
}

namespace {
// Whether `total` sequences are few enough to list one by one under `list_limit`.
bool Listable(const mpz_class& total, uint64_t list_limit) {
  return total <= mpz_class(static_cast<unsigned long>(list_limit));
}
}  // namespace

std::vector<SelectedSequence> SelectSequences(const SequenceSelection& selection,
                                              const planner::SequenceIndex& index,
                                              const planner::AssemblyTree& tree,
                                              const std::vector<std::string>& part_ids,
                                              uint64_t list_limit) {
  using Kind = SequenceSelection::Kind;
  std::vector<SelectedSequence> selected;
  switch (selection.kind) {
    case Kind::kSequence:
    case Kind::kSequences: {
      const auto candidates =
          selection.kind == Kind::kSequences
              ? report::ReadCandidateSequences(selection.text, part_ids)
              : report::ParseCandidateSequences(selection.text, "--sequence", part_ids);
      for (const report::CandidateSequence& candidate : candidates) {
        std::vector<Vertex> parts;
        for (int k : candidate.parts) parts.push_back(Vertex(k));
        selected.push_back({tree.Rank(index, parts), std::move(parts)});
      }
      break;
    }
    case Kind::kRange: {
      const auto [from, to] = ParseRange(selection.text, index.total());
      auto cursor = tree.At(index, from);
      for (mpz_class rank = from; rank < to && !cursor.done(); ++rank) {
        selected.push_back({rank, {cursor.sequence().begin(), cursor.sequence().end()}});
        cursor.Next();
      }
      break;
    }
    case Kind::kSample:
      for (std::vector<Vertex>& parts : tree.Sample(index, selection.sample, selection.seed)) {
        selected.push_back({tree.Rank(index, parts), std::move(parts)});
      }
      break;
    case Kind::kAll: {
      if (!Listable(index.total(), list_limit)) break;  // counted, not listed
      auto cursor = tree.Begin();
      for (mpz_class rank = 0; !cursor.done(); ++rank) {
        selected.push_back({rank, {cursor.sequence().begin(), cursor.sequence().end()}});
        if (!cursor.Next()) break;
      }
      break;
    }
  }
  return selected;
}

sim::PlanRequest ValidationPlanRequest(const ValidationRequest& request) {
  sim::PlanRequest plan_request;
  plan_request.scene_path = request.scene_path;
  plan_request.options.threads = request.jobs;
  plan_request.options.sequence_limit = 1;
  plan_request.options.sweep_all_pairs = true;  // the validator's sweeps, made once
  plan_request.options.decomposition.cache_dir = request.cache_dir;
  return plan_request;
}

ValidationRun::ValidationRun(ValidationRequest request) : request_(std::move(request)) {
  if (request_.resume && request_.out_dir.empty()) {
    throw Error("--resume needs --out DIR (where the interrupted run wrote)");
  }
  sim::PhaseClock phases(timings_);
  plan_ = std::make_shared<const sim::PlanResult>(sim::RunPlanPipeline(ValidationPlanRequest(request_)));
  phases.Done("plan");

  index_.emplace(plan_->graph);
  tree_.emplace(plan_->graph);
  if (request_.selection.kind == SequenceSelection::Kind::kAll && request_.sample_above > 0 &&
      index_->total() > request_.sample_above) {
    request_.selection.kind = SequenceSelection::Kind::kSample;
    request_.selection.sample = static_cast<int>(request_.sample_above);
  }
  const bool all = request_.selection.kind == SequenceSelection::Kind::kAll;
  listed_ = !all || Listable(index_->total(), request_.list_limit);
  selected_ =
      SelectSequences(request_.selection, *index_, *tree_, plan_->parts, request_.list_limit);
  for (size_t k = 0; k < plan_->parts.size(); ++k)
    part_index_[plan_->parts[k]] = static_cast<int>(k);
  if (!all) {
    std::vector<std::vector<Vertex>> sequences;
    for (const SelectedSequence& s : selected_) sequences.push_back(s.parts);
    sequences.push_back(TaughtOrder(static_cast<int>(plan_->parts.size())));
    for (const std::vector<Vertex>& sequence : sequences) {
      PartSet placed(static_cast<int>(plan_->parts.size()));
      for (Vertex part : sequence) {
        placed.insert(part);
        std::vector<int>& parts = placements_into_[placed.words()];
        if (std::find(parts.begin(), parts.end(), part.value()) == parts.end()) {
          parts.insert(std::upper_bound(parts.begin(), parts.end(), part.value()), part.value());
        }
      }
    }
  }
  if (all) {
    lattice_ = planner::SubassemblyLattice::Build(plan_->graph);
    if (!lattice_) {
      throw Error(plan_->scene->path + ": the lattice of subassemblies does not fit in memory");
    }
  }
  phases.Done("selection");

  if (!request_.out_dir.empty()) {
    std::error_code error;
    fs::create_directories(request_.out_dir, error);
    if (error) {
      throw Error(request_.out_dir + ": cannot create the output folder: " + error.message());
    }
    journal_.emplace((fs::path(request_.out_dir) / kSettleJournalName).string());
    if (!request_.resume) RemoveValidationOutputs(request_.out_dir);
  }
  sim::ValidationOptions options;
  options.jobs = request_.jobs;
  options.pair_sweeps = plan_->pair_sweeps;
  options.progress = request_.progress;
  if (journal_) {
    options.on_settled = [this](const PartSet& parts, const sim::StabilityResult& result) {
      journal_->Append(report::SubassemblyJson(parts, result, plan_->parts));
    };
  }
  const std::shared_ptr<const sim::ReplayResult> replay(plan_, &plan_->replay);
  validator_ = std::make_unique<sim::SequenceValidator>(plan_->scene, replay, plan_->graph, options);
  if (request_.resume) {
    // The settles of a finished earlier run (lattice.jsonl), then those of an interrupted one.
    for (const std::string& path : {(fs::path(request_.out_dir) / "lattice.jsonl").string(),
                                    journal_->path()}) {
      for (auto& [parts, result] : ReadSettles(path, plan_->parts)) {
        if (validator_->Settled(parts)) continue;
        validator_->Adopt(parts, std::make_shared<const sim::StabilityResult>(std::move(result)));
        ++resumed_;
      }
    }
  }
  phases.Done("sweeps");
  // The pair sweeps were made with the plan (PlanOptions::sweep_all_pairs): their time is
  // the sweeps', not the plan's.
  for (const sim::PlanPhase& made : plan_->timings) {
    if (made.name != "sweeps") continue;
    for (sim::PlanPhase& phase : timings_) {
      if (phase.name == "plan") phase.wall_s -= made.wall_s;
      if (phase.name == "sweeps") phase.wall_s += made.wall_s;
    }
  }
}

std::vector<PartSet> ValidationRun::Unsettled() const {
  if (lattice_) return validator_->Unsettled(*lattice_);
  std::vector<std::vector<Vertex>> sequences;
  for (const SelectedSequence& s : selected_) sequences.push_back(s.parts);
  sequences.push_back(TaughtOrder(validator_->part_count()));
  return validator_->Unsettled(sequences);
}

void ValidationRun::Settle(const std::vector<PartSet>& sets) {
  const auto start = std::chrono::steady_clock::now();
  validator_->Settle(sets);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Several calls (the chunks of a distributed run) add up to one phase.
  for (sim::PlanPhase& phase : timings_) {
    if (phase.name == "settling") {
      phase.wall_s += seconds;
      return;
    }
  }
  timings_.push_back({"settling", seconds});
}

void ValidationRun::Adopt(const PartSet& parts, sim::StabilityResult result) {
  if (journal_) journal_->Append(report::SubassemblyJson(parts, result, plan_->parts));
  validator_->Adopt(parts, std::make_shared<const sim::StabilityResult>(std::move(result)));
}

Json ValidationRun::SettleRecord(const PartSet& parts) const {
  const std::shared_ptr<const sim::StabilityResult> result = validator_->Settled(parts);
  if (!result)
    throw Error("SettleRecord: a subassembly of " + std::to_string(parts.count()) +
                " parts is not settled yet");
  return report::SubassemblyJson(parts, *result, plan_->parts);
}

std::pair<PartSet, sim::StabilityResult> ValidationRun::ReadSettleRecord(
    const Json& record, const std::string& where) const {
  return report::SubassemblyFromJson(record, plan_->parts, where);
}

std::vector<Json> ValidationRun::PlacementRecords(const PartSet& after) {
  std::vector<int> parts;
  if (lattice_) {
    for (Vertex p : after.Members()) {
      PartSet before = after;
      before.erase(p);
      if (lattice_->Find(before)) parts.push_back(p.value());
    }
  } else if (const auto it = placements_into_.find(after.words()); it != placements_into_.end()) {
    parts = it->second;
  }
  std::vector<Json> records;
  for (int part : parts) {
    PartSet before = after;
    before.erase(Vertex(part));
    const sim::PlacementCheck& check = validator_->Check(before, Vertex(part));
    Json record = report::PlacementJson(before, Vertex(part), check, plan_->parts);
    record["placement"]["evidence"] = check.contact ? report::EvidenceJson(check) : Json();
    records.push_back(std::move(record));
  }
  return records;
}

void ValidationRun::AdoptPlacementRecord(const Json& record, const std::string& where) {
  if (!record.is_object() || !record.contains("placement") || !record["placement"].is_object()) {
    throw Error(where + ": not a placement record");
  }
  const Json& row = record["placement"];
  const int n = validator_->part_count();
  const auto vertex = [&](const Json& id) {
    const auto it = id.is_string() ? part_index_.find(id.get<std::string>()) : part_index_.end();
    if (it == part_index_.end())
      throw Error(where + ": " + id.dump() + " is not a part of the scene");
    return Vertex(it->second);
  };
  if (!row.contains("onto") || !row["onto"].is_array() || !row.contains("part") ||
      !row.contains("verdict")) {
    throw Error(where + ": a placement record needs onto, part and verdict");
  }
  PartSet before(n);
  for (const Json& id : row["onto"]) before.insert(vertex(id));
  const Vertex part = vertex(row["part"]);
  sim::PlacementCheck check;
  if (row["verdict"] != sim::VerdictName(sim::Verdict::kValid)) {
    check = report::FailingCheckFromRow(row, where);
  }
  PartSet after = before;
  after.insert(part);
  if (check.verdict == sim::Verdict::kUnreachable) {
    check.unreachable = plan_->replay.tasks[part.value()].unreachable;
  } else if (check.verdict == sim::Verdict::kUnstable || check.verdict == sim::Verdict::kDiverged ||
             check.verdict == sim::Verdict::kValid) {
    // A placement judged stable or not says so of a settle this run has too.
    check.stability = validator_->Settled(after);
    if (!check.stability) {
      throw Error(where + ": the placement of " + plan_->parts[part.value()] +
                  " onto a subassembly that is not settled here");
    }
    if (check.verdict == sim::Verdict::kValid) check.stability = nullptr;
  }
  validator_->AdoptCheck(before, part, std::move(check));
}

ValidationOutputs ValidationRun::Finish() {
  sim::PhaseClock phases(timings_);
  const std::vector<std::string>& part_ids = plan_->parts;
  const int n = validator_->part_count();
  const bool candidates = request_.selection.kind == SequenceSelection::Kind::kSequence ||
                          request_.selection.kind == SequenceSelection::Kind::kSequences;
  std::optional<planner::FirstFailureCounts> all_counts;
  if (lattice_) {
    all_counts = planner::CountByFirstFailure(*lattice_, validator_->Outcomes(*lattice_),
                                              sim::kFailureVerdicts);
  }
  ValidationOutputs outputs;
  std::vector<long> checked(sim::kFailureVerdicts + 1, 0);
  for (const SelectedSequence& s : selected_) {
    const sim::SequenceVerdict verdict = validator_->Judge(s.parts);
    std::optional<std::vector<std::string>> violates;
    if (candidates) {
      violates.emplace();
      for (const planner::Edge& e : verdict.violates) {
        violates->push_back(part_ids[e.first.value()] + " before " + part_ids[e.second.value()]);
      }
    }
    outputs.rows.push_back(report::SequenceRowJson(
        s.rank ? std::optional<std::string>(s.rank->get_str()) : std::nullopt, s.parts, verdict,
        part_ids, violates));
    ++checked[static_cast<int>(verdict.verdict)];
  }
  const std::vector<Vertex> taught = TaughtOrder(n);
  const sim::SequenceVerdict taught_verdict = validator_->Judge(taught);
  phases.Done("judging");

  // summary.json: deterministic (the same bytes for any --jobs, and after --resume).
  const planner::SequenceIndex& index = *index_;
  const planner::AssemblyTree& tree = *tree_;
  Json& summary = outputs.summary;
  summary["scene"] = plan_->scene->path;
  summary["selection"] = SelectionName(request_.selection.kind);
  summary["sequences_checked"] = selected_.size();
  Json counts = Json::object();
  for (int v = 0; v <= sim::kFailureVerdicts; ++v) {
    counts[sim::VerdictName(static_cast<sim::Verdict>(v))] = std::to_string(checked[v]);
  }
  summary["counts"] = counts;
  summary["feasible_sequences"] = index.total().get_str();
  if (!listed_) {
    summary["list_limit"] = request_.list_limit;
    summary["not_listed"] =
        index.total().get_str() + " feasible sequences are more than the list limit of " +
        std::to_string(request_.list_limit) +
        ": no rows in sequences.jsonl; all_feasible_counts are exact over all " +
        index.total().get_str();
  }
  if (all_counts) {
    Json all = Json::object();
    all["valid"] = all_counts->succeeded.get_str();
    for (int v = 1; v <= sim::kFailureVerdicts; ++v) {
      all[sim::VerdictName(static_cast<sim::Verdict>(v))] = all_counts->failed[v - 1].get_str();
    }
    summary["all_feasible_counts"] = all;
    summary["lattice_subassemblies"] = lattice_->size();
    summary["lattice_transitions"] = lattice_->transition_count();
  }
  // The taught order is always in the tree: the deduction only puts parts after earlier ones.
  summary["taught"] = report::SequenceRowJson(tree.Rank(index, taught)->get_str(), taught,
                                              taught_verdict, part_ids, std::nullopt);
  std::int64_t steps = 0;
  double simulated = 0;
  for (const auto& [words, result] : validator_->settled()) {
    steps += result->steps;
    simulated += result->simulated_time_s;
  }
  summary["subassemblies_settled"] = validator_->settled().size();
  summary["physics_steps"] = steps;
  summary["simulated_s"] = simulated;
  const sim::PhysicsSettings& physics = plan_->scene->physics;
  summary["settings"] = {{"time_step_s", physics.time_step_s},
                         {"settle_time_s", physics.settle_time_s},
                         {"stable_drift_m", physics.stable_drift_m},
                         {"stable_tilt_deg", physics.stable_tilt_rad * kDegPerRad}};

  for (const auto& [words, result] : validator_->settled()) {
    outputs.lattice_rows.push_back(report::SubassemblyJson(SetOfWords(words, n), *result, part_ids));
  }
  for (const auto& [key, check] : validator_->checks()) {
    outputs.lattice_rows.push_back(
        report::PlacementJson(SetOfWords(key.first, n), Vertex(key.second), check, part_ids));
  }

  Json& run = outputs.run;
  run["timings_s"] = report::TimingsJson(timings_);
  run["jobs"] = request_.jobs;
  run["resumed_subassemblies"] = resumed_;
  run["settled_this_run"] = validator_->stats().subassemblies_settled;
  run["placements_judged"] = validator_->stats().placements_judged;
  run["sweeps"] = validator_->stats().sweeps;
  run["casts"] = validator_->stats().casts;
  return outputs;
}

void RemoveValidationOutputs(const std::string& out_dir) {
  std::error_code ignored;
  for (const char* name : kResultFiles) fs::remove(fs::path(out_dir) / name, ignored);
  fs::remove(fs::path(out_dir) / kSettleJournalName, ignored);
}

void WriteValidationOutputs(const std::string& out_dir, const ValidationOutputs& outputs) {
  const fs::path dir(out_dir);
  WriteFilesAtomically({{(dir / "sequences.jsonl").string(), JsonLines(outputs.rows)},
                        {(dir / "lattice.jsonl").string(), JsonLines(outputs.lattice_rows)},
                        {(dir / "run.json").string(), outputs.run.dump(2) + "\n"},
                        {(dir / "summary.json").string(), outputs.summary.dump(2) + "\n"}});
  SettleJournal(dir / kSettleJournalName).Remove();
}

}  // namespace asmv::run
