// asmv validate: every feasible sequence of a scene (or the given candidates) checked by
// physics: clear paths, a robot that can make each task, every intermediate subassembly
// stable under gravity.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "planner/assembly_tree.h"
#include "planner/first_failure.h"
#include "planner/sequence_count.h"
#include "planner/subassembly_lattice.h"
#include "sim/plan_pipeline.h"
#include "sim/validation.h"
#include "tools/asmv/cache_dir.h"
#include "tools/asmv/commands.h"
#include "tools/base/atomic_file.h"
#include "tools/base/error.h"
#include "tools/base/number_format.h"
#include "tools/report/plan_report.h"
#include "tools/report/sequence_file.h"
#include "tools/report/validation_json.h"

namespace asmv::cli {
namespace {

namespace fs = std::filesystem;
using report::Json;

// --all lists every sequence; past this many, use --range or --sample (the counts by verdict
// stay exact either way).
constexpr double kMaxListed = 1e7;

struct ValidateArguments {
  std::string scene;
  bool all = false;
  std::string sequence;
  std::string sequences_file;
  std::string range;
  int sample = 0;
  long long seed = 1;
  int jobs = 1;
  std::string out;
  bool resume = false;
  bool json = false;
  int show = 20;
};

// One sequence to validate: its rank in tree order (absent for a candidate outside the
// tree) and its parts.
struct Selected {
  std::optional<mpz_class> rank;
  std::vector<planner::Vertex> parts;
};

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

// Progress on stderr: a bar rewritten in place on a terminal, a line per tenth otherwise.
class Progress {
 public:
  explicit Progress(const std::string& what) : what_(what), terminal_(isatty(STDERR_FILENO)) {}
  void operator()(size_t done, size_t total) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = elapsed > 0 ? done / elapsed : 0;
    const double eta = rate > 0 ? (total - done) / rate : 0;
    if (terminal_) {
      const int width = 30;
      const int filled = static_cast<int>(width * done / std::max<size_t>(total, 1));
      std::fprintf(stderr, "\r%s [%s%s] %zu/%zu  %.1f/s  ETA %.0f s ", what_.c_str(),
                   std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done,
                   total, rate, eta);
      if (done == total) std::fprintf(stderr, "\n");
    } else if (done == total || done * 10 / std::max<size_t>(total, 1) > last_tenth_) {
      last_tenth_ = done * 10 / std::max<size_t>(total, 1);
      std::fprintf(stderr, "asmv: %s %zu/%zu (%.1f/s, ETA %.0f s)\n", what_.c_str(), done, total, rate, eta);
    }
  }

 private:
  std::string what_;
  bool terminal_;
  size_t last_tenth_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// The settle journal of an interrupted run: one SubassemblyJson line per finished settle,
// each written whole with one write and flushed.
class Journal {
 public:
  explicit Journal(const std::string& path) : path_(path) {}
  const std::string& path() const { return path_; }

  // Reads the results an earlier run left; a last line cut short by a kill is ignored.
  std::vector<std::pair<planner::PartSet, sim::StabilityResult>> Read(
      const std::vector<std::string>& part_ids) const {
    std::vector<std::pair<planner::PartSet, sim::StabilityResult>> rows;
    std::ifstream in(path_, std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    size_t begin = 0;
    int line = 0;
    while (begin < text.size()) {
      const size_t end = text.find('\n', begin);
      if (end == std::string::npos) break;  // cut short
      ++line;
      Json json;
      try {
        json = Json::parse(text.substr(begin, end - begin));
      } catch (const nlohmann::json::parse_error&) {
        throw Error(path_ + ":" + std::to_string(line) + ": not a result record (remove the file to start over)");
      }
      // lattice.jsonl of a finished run also lists placements; only settles are read back.
      if (!json.contains("placement")) {
        rows.push_back(report::SubassemblyFromJson(json, part_ids, path_ + ":" + std::to_string(line)));
      }
      begin = end + 1;
    }
    return rows;
  }
  void Append(const Json& row) {
    if (!file_) {
      file_ = std::fopen(path_.c_str(), "ab");
      if (!file_) throw Error(path_ + ": cannot write the settle journal");
    }
    const std::string line = row.dump() + "\n";
    if (std::fwrite(line.data(), 1, line.size(), file_) != line.size() || std::fflush(file_) != 0) {
      throw Error(path_ + ": cannot write the settle journal");
    }
  }
  void Remove() {
    if (file_) std::fclose(file_), file_ = nullptr;
    std::error_code ignored;
    fs::remove(path_, ignored);
  }
  ~Journal() {
    if (file_) std::fclose(file_);
  }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

std::string JsonLines(const std::vector<Json>& rows) {
  std::string text;
  for (const Json& row : rows) text += row.dump() + "\n";
  return text;
}

void RunValidate(const ValidateArguments& args) {
  const int modes = args.all + !args.sequence.empty() + !args.sequences_file.empty() +
                    !args.range.empty() + (args.sample > 0);
  if (modes > 1) throw Error("choose one of --all, --sequence, --sequences, --range, --sample");
  if (args.resume && args.out.empty()) throw Error("--resume needs --out DIR (where the interrupted run wrote)");
  std::vector<sim::PlanPhase> timings;
  sim::PhaseClock phases(timings);
  sim::PlanRequest request;
  request.scene_path = args.scene;
  request.options.threads = args.jobs;
  request.options.sequence_limit = 1;
  request.options.decomposition.cache_dir = CacheDirectory();
  const auto planned = std::make_shared<const sim::PlanResult>(sim::RunPlanPipeline(request));
  const sim::PlanResult& plan = *planned;
  const std::shared_ptr<const sim::ReplayResult> replay(planned, &planned->replay);
  const std::vector<std::string>& part_ids = plan.parts;
  const int n = static_cast<int>(part_ids.size());
  phases.Done("plan");

  // The selection.
  const planner::SequenceIndex index(plan.graph);
  const planner::AssemblyTree tree(plan.graph);
  std::vector<Selected> selected;
  std::string selection;
  if (!args.sequence.empty() || !args.sequences_file.empty()) {
    selection = args.sequence.empty() ? "sequences" : "sequence";
    const auto candidates = args.sequence.empty()
                                ? report::ReadCandidateSequences(args.sequences_file, part_ids)
                                : report::ParseCandidateSequences(args.sequence, "--sequence", part_ids);
    for (const report::CandidateSequence& c : candidates) {
      std::vector<planner::Vertex> parts;
      for (int k : c.parts) parts.push_back(planner::Vertex(k));
      selected.push_back({tree.Rank(index, parts), parts});
    }
  } else if (!args.range.empty()) {
    selection = "range";
    const auto [from, to] = ParseRange(args.range, index.total());
    auto cursor = tree.At(index, from);
    for (mpz_class rank = from; rank < to && !cursor.done(); ++rank) {
      selected.push_back({rank, {cursor.sequence().begin(), cursor.sequence().end()}});
      cursor.Next();
    }
  } else if (args.sample > 0) {
    selection = "sample";
    for (std::vector<planner::Vertex>& parts : tree.Sample(index, args.sample, static_cast<uint64_t>(args.seed))) {
      selected.push_back({tree.Rank(index, parts), std::move(parts)});
    }
  } else {
    selection = "all";
    if (index.total() > kMaxListed) {
      throw Error(plan.scene->path + ": " + index.total().get_str() +
                  " feasible sequences are too many to list one by one; use --range K:M or --sample N");
    }
    auto cursor = tree.Begin();
    for (mpz_class rank = 0; !cursor.done(); ++rank) {
      selected.push_back({rank, {cursor.sequence().begin(), cursor.sequence().end()}});
      if (!cursor.Next()) break;
    }
  }
  phases.Done("selection");

  // The validator, fed by an earlier run's journal when resuming.
  std::optional<Journal> journal;
  if (!args.out.empty()) {
    std::error_code error;
    fs::create_directories(args.out, error);
    if (error) throw Error(args.out + ": cannot create the output folder: " + error.message());
    journal.emplace((fs::path(args.out) / "settled.journal.jsonl").string());
    if (!args.resume) journal->Remove();
  }
  Progress progress("settling subassemblies");
  sim::ValidationOptions options;
  options.jobs = args.jobs;
  options.progress = [&progress](size_t done, size_t total) { progress(done, total); };
  if (journal) {
    options.on_settled = [&](const planner::PartSet& parts, const sim::StabilityResult& result) {
      journal->Append(report::SubassemblyJson(parts, result, part_ids));
    };
  }
  sim::SequenceValidator validator(plan.scene, replay, plan.graph, options);
  size_t resumed = 0;
  if (journal && args.resume) {
    // The settles of a finished earlier run (lattice.jsonl), then those of an interrupted one.
    for (const std::string& path : {(fs::path(args.out) / "lattice.jsonl").string(), journal->path()}) {
      for (auto& [parts, result] : Journal(path).Read(part_ids)) {
        if (validator.Settled(parts)) continue;
        validator.Adopt(parts, std::make_shared<const sim::StabilityResult>(std::move(result)));
        ++resumed;
      }
    }
  }
  phases.Done("sweeps");

  // Exact counts over every feasible sequence from the lattice, with --all; the selected
  // sequences are judged placement by placement either way.
  std::optional<planner::FirstFailureCounts> all_counts;
  std::optional<planner::SubassemblyLattice> lattice;
  std::vector<std::vector<planner::Vertex>> sequences;
  for (const Selected& s : selected) sequences.push_back(s.parts);
  std::vector<planner::Vertex> taught(n);
  for (int k = 0; k < n; ++k) taught[k] = planner::Vertex(k);
  sequences.push_back(taught);
  if (selection == "all") {
    lattice = planner::SubassemblyLattice::Build(plan.graph);
    if (!lattice) throw Error(plan.scene->path + ": the lattice of subassemblies does not fit in memory");
    all_counts = planner::CountByFirstFailure(*lattice, validator.Outcomes(*lattice), sim::kFailureVerdicts);
  } else {
    validator.Prepare(sequences);
  }
  phases.Done("settling");

  std::vector<Json> rows;
  std::vector<long> checked(sim::kFailureVerdicts + 1, 0);
  for (const Selected& s : selected) {
    const sim::SequenceVerdict verdict = validator.Judge(s.parts);
    std::optional<std::vector<std::string>> violates;
    if (selection == "sequence" || selection == "sequences") {
      violates.emplace();
      for (const planner::Edge& e : verdict.violates) {
        violates->push_back(part_ids[e.first.value()] + " before " + part_ids[e.second.value()]);
      }
    }
    rows.push_back(report::SequenceRowJson(s.rank ? std::optional<std::string>(s.rank->get_str()) : std::nullopt,
                                           s.parts, verdict, part_ids, violates));
    ++checked[static_cast<int>(verdict.verdict)];
  }
  const sim::SequenceVerdict taught_verdict = validator.Judge(taught);
  phases.Done("judging");

  // summary.json: deterministic (the same bytes for any --jobs, and after --resume).
  Json summary;
  summary["scene"] = plan.scene->path;
  summary["selection"] = selection;
  summary["sequences_checked"] = selected.size();
  Json counts = Json::object();
  for (int v = 0; v <= sim::kFailureVerdicts; ++v) counts[sim::VerdictName(static_cast<sim::Verdict>(v))] = std::to_string(checked[v]);
  summary["counts"] = counts;
  summary["feasible_sequences"] = index.total().get_str();
  if (all_counts) {
    Json all = Json::object();
    all["valid"] = all_counts->succeeded.get_str();
    for (int v = 1; v <= sim::kFailureVerdicts; ++v) all[sim::VerdictName(static_cast<sim::Verdict>(v))] = all_counts->failed[v - 1].get_str();
    summary["all_feasible_counts"] = all;
    summary["lattice_subassemblies"] = lattice->size();
    summary["lattice_transitions"] = lattice->transition_count();
  }
  // The taught order is always in the tree: the deduction only puts parts after earlier ones.
  summary["taught"] = report::SequenceRowJson(tree.Rank(index, taught)->get_str(), taught, taught_verdict,
                                              part_ids, std::nullopt);
  std::int64_t steps = 0;
  double simulated = 0;
  for (const auto& [words, result] : validator.settled()) steps += result->steps, simulated += result->simulated_time_s;
  summary["subassemblies_settled"] = validator.settled().size();
  summary["physics_steps"] = steps;
  summary["simulated_s"] = simulated;
  summary["settings"] = {{"time_step_s", plan.scene->physics.time_step_s},
                         {"settle_time_s", plan.scene->physics.settle_time_s},
                         {"stable_drift_m", plan.scene->physics.stable_drift_m},
                         {"stable_tilt_deg", plan.scene->physics.stable_tilt_rad * kDegPerRad}};

  if (!args.out.empty()) {
    std::vector<Json> lattice_rows;
    const auto set_of = [n](const std::vector<uint64_t>& words) {
      planner::PartSet parts(n);
      for (int k = 0; k < n; ++k) {
        if ((words[k >> 6] >> (k & 63)) & 1u) parts.insert(planner::Vertex(k));
      }
      return parts;
    };
    for (const auto& [words, result] : validator.settled()) {
      lattice_rows.push_back(report::SubassemblyJson(set_of(words), *result, part_ids));
    }
    for (const auto& [key, check] : validator.checks()) {
      Json ids = Json::array();
      for (planner::Vertex v : set_of(key.first).Members()) ids.push_back(part_ids[v.value()]);
      Json row;
      row["placement"] = {{"onto", ids}, {"part", part_ids[key.second]}, {"verdict", sim::VerdictName(check.verdict)},
                          {"cause", check.verdict == sim::Verdict::kValid ? Json() : Json(check.cause)}};
      lattice_rows.push_back(std::move(row));
    }
    Json run;
    run["timings_s"] = report::TimingsJson(timings);
    run["jobs"] = args.jobs;
    run["resumed_subassemblies"] = resumed;
    run["settled_this_run"] = validator.stats().subassemblies_settled;
    run["sweeps"] = validator.stats().sweeps;
    run["casts"] = validator.stats().casts;
    WriteFileAtomically((fs::path(args.out) / "sequences.jsonl").string(), JsonLines(rows));
    WriteFileAtomically((fs::path(args.out) / "lattice.jsonl").string(), JsonLines(lattice_rows));
    WriteFileAtomically((fs::path(args.out) / "run.json").string(), run.dump(2) + "\n");
    WriteFileAtomically((fs::path(args.out) / "summary.json").string(), summary.dump(2) + "\n");
    journal->Remove();
  }

  if (args.json) {
    Json out = summary;
    out["sequences"] = rows;
    std::cout << out.dump(2) << '\n';
    return;
  }
  // For people: the taught sequence first, then the counts, then a table.
  if (taught_verdict.verdict != sim::Verdict::kValid) {
    std::cout << "finding: the taught sequence fails at step " << taught_verdict.step << " ("
              << part_ids[taught_verdict.part] << "): " << sim::VerdictName(taught_verdict.verdict) << ", "
              << taught_verdict.check->cause << "\n\n";
  } else {
    std::cout << "taught sequence: valid\n\n";
  }
  std::cout << "scene " << plan.scene->path << ": " << index.total().get_str() << " feasible sequences\n";
  if (all_counts) {
    std::cout << "all feasible sequences: " << all_counts->succeeded.get_str() << " valid";
    for (int v = 1; v <= sim::kFailureVerdicts; ++v) {
      std::cout << ", " << all_counts->failed[v - 1].get_str() << " " << sim::VerdictName(static_cast<sim::Verdict>(v));
    }
    std::cout << "  (" << lattice->size() << " subassemblies, " << lattice->transition_count() << " placements)\n";
  }
  std::cout << "checked " << selected.size() << ":";
  for (int v = 0; v <= sim::kFailureVerdicts; ++v) {
    if (checked[v]) std::cout << " " << checked[v] << " " << sim::VerdictName(static_cast<sim::Verdict>(v));
  }
  std::cout << "\n\n";
  std::cout << "rank      verdict      step part              cause\n";
  const size_t shown = args.show == 0 ? rows.size() : std::min<size_t>(rows.size(), args.show);
  for (size_t k = 0; k < shown; ++k) {
    const Json& row = rows[k];
    std::string rank = row["rank"].is_null() ? "-" : row["rank"].get<std::string>();
    std::string step = row["step"].is_null() ? "-" : std::to_string(row["step"].get<int>());
    std::string part = row["part"].is_null() ? "-" : row["part"].get<std::string>();
    std::string cause = row["cause"].is_null() ? "" : row["cause"].get<std::string>();
    rank.resize(std::max<size_t>(rank.size(), 9), ' ');
    std::string verdict = row["verdict"].get<std::string>();
    verdict.resize(12, ' ');
    step.resize(std::max<size_t>(step.size(), 4), ' ');
    part.resize(std::max<size_t>(part.size(), 17), ' ');
    std::cout << rank << " " << verdict << " " << step << " " << part << " " << cause << '\n';
  }
  if (shown < rows.size()) {
    std::cout << "... " << rows.size() - shown << " more" << (args.out.empty() ? " (--show 0 lists all)" : " in " + (fs::path(args.out) / "sequences.jsonl").string()) << '\n';
  }
  if (!args.out.empty()) std::cout << "\nresults in " << args.out << "/ (sequences.jsonl, summary.json, lattice.jsonl, run.json)\n";
}

}  // namespace

void AddValidateCommand(CLI::App& app) {
  auto args = std::make_shared<ValidateArguments>();
  CLI::App* validate = app.add_subcommand(
      "validate",
      "Check sequences by physics: each part's path clear, the robot able to make each task,\n"
      "every intermediate subassembly stable under gravity; verdict and evidence per sequence");
  validate->add_option("SCENE", args->scene, "Scene folder or scene.yaml")->required()->check(CLI::ExistingPath);
  validate->add_flag("--all", args->all, "Every feasible sequence, in tree order (the default), with exact counts");
  validate->add_option("--sequence", args->sequence, "One sequence: part ids separated by spaces");
  validate->add_option("--sequences", args->sequences_file,
                       "Candidate sequences, one per line (part ids) or JSON Lines with a \"sequence\" array")
      ->check(CLI::ExistingFile);
  validate->add_option("--range", args->range, "Ranks K to M-1 in tree order (K:M, any number of digits)");
  validate->add_option("--sample", args->sample, "N sequences drawn uniformly at random")->check(CLI::PositiveNumber);
  validate->add_option("--seed", args->seed, "Seed of --sample")->capture_default_str()->check(CLI::NonNegativeNumber);
  validate->add_option("--jobs", args->jobs, "Worker threads; results do not depend on it")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  validate->add_option("--out", args->out, "Write sequences.jsonl, summary.json, lattice.jsonl and run.json here");
  validate->add_flag("--resume", args->resume, "Carry on an interrupted run in --out, reusing every finished settle");
  validate->add_flag("--json", args->json, "Print the summary and every row as JSON");
  validate->add_option("--show", args->show, "Rows of the terminal table (0: all)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  validate->callback([args] { RunValidate(*args); });
}

}  // namespace asmv::cli
