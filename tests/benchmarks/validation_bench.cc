// The cost of a validation run's two kinds of work on the pendulum's lattice (the paper's
// Table 2: 840 sequences), for sizing distributed runs (docs/cli.md, "On many ranks").
//
// The s_per_* counters are the process's CPU seconds per unit of work.
//
// BM_SettleLattice: every subassembly of the lattice settled once, one thread, as
//   `asmv validate` settles them. s_per_settle: CPU time per subassembly.
// BM_JudgeLattice: every transition of the lattice judged (SequenceValidator::Outcomes on a
//   validator whose subassemblies are all settled, so no settle is timed).
//   s_per_transition: CPU time per placement judged.
// BM_PlacementRecords: what a rank other than 0 adds per transition under mpirun: the
//   judgement and its record (ValidationRun::PlacementRecords). s_per_transition.
// BM_AdoptPlacementRecords: what rank 0 spends per transition another rank judged: parsing
//   the record's text and keeping it (ValidationRun::AdoptPlacementRecord). s_per_transition.
// BM_Finish: rank 0's own work once everything is settled and judged, for --all past the
//   list limit: counting by first failure, summary.json and the rows of lattice.jsonl
//   (ValidationRun::Finish).
//   s_per_transition: its CPU time over the transitions.

#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "planner/subassembly_lattice.h"
#include "sim/plan_pipeline.h"
#include "sim/validation.h"
#include "tools/validation_run/validation_run.h"

namespace {

using asmv::planner::PartSet;
using asmv::planner::SubassemblyLattice;

std::string Pendulum() { return std::string(ASMV_SOURCE_DIR) + "/scenes/pendulum"; }

// One validation run of the pendulum with every subassembly settled, made once.
asmv::run::ValidationRun& SettledRun() {
  static asmv::run::ValidationRun* run = [] {
    asmv::run::ValidationRequest request;
    request.scene_path = Pendulum();
    request.jobs = 2;  // the same settles for any number of threads
    request.list_limit = 0;  // no row per sequence: Finish() is the lattice's work alone
    auto* made = new asmv::run::ValidationRun(request);
    made->Settle(made->Unsettled());
    return made;
  }();
  return *run;
}

const SubassemblyLattice& Lattice() {
  static const SubassemblyLattice lattice = *SubassemblyLattice::Build(SettledRun().plan().graph);
  return lattice;
}

std::vector<PartSet> Nodes() {
  std::vector<PartSet> nodes;
  for (SubassemblyLattice::NodeId node = 1; node < Lattice().size(); ++node) {
    nodes.push_back(Lattice().Parts(node));
  }
  return nodes;
}

void BM_SettleLattice(benchmark::State& state) {
  const asmv::sim::PlanResult& plan = SettledRun().plan();
  const std::shared_ptr<const asmv::sim::ReplayResult> replay(
      std::shared_ptr<const asmv::sim::PlanResult>(), &plan.replay);
  const std::vector<PartSet> nodes = Nodes();
  for (auto _ : state) {
    state.PauseTiming();  // the sweeps of construction are not settles
    asmv::sim::SequenceValidator validator(plan.scene, replay, plan.graph);
    state.ResumeTiming();
    validator.Settle(nodes);
  }
  state.counters["s_per_settle"] = benchmark::Counter(
      static_cast<double>(nodes.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["settles"] = static_cast<double>(nodes.size());
}

void BM_JudgeLattice(benchmark::State& state) {
  const asmv::sim::PlanResult& plan = SettledRun().plan();
  const std::shared_ptr<const asmv::sim::ReplayResult> replay(
      std::shared_ptr<const asmv::sim::PlanResult>(), &plan.replay);
  asmv::sim::SequenceValidator settled(plan.scene, replay, plan.graph);
  for (const PartSet& node : Nodes()) {
    auto [parts, result] =
        SettledRun().ReadSettleRecord(SettledRun().SettleRecord(node), "benchmark");
    settled.Adopt(parts, std::make_shared<const asmv::sim::StabilityResult>(std::move(result)));
  }
  for (auto _ : state) {
    state.PauseTiming();
    asmv::sim::SequenceValidator validator = settled;  // nothing judged yet
    state.ResumeTiming();
    benchmark::DoNotOptimize(validator.Outcomes(Lattice()));
  }
  state.counters["s_per_transition"] = benchmark::Counter(
      static_cast<double>(Lattice().transition_count()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["transitions"] = static_cast<double>(Lattice().transition_count());
}

// Every placement record of the lattice, judged in `run`.
std::vector<asmv::run::Json> AllRecords(asmv::run::ValidationRun& run) {
  std::vector<asmv::run::Json> records;
  for (const PartSet& after : Nodes()) {
    for (asmv::run::Json& record : run.PlacementRecords(after))
      records.push_back(std::move(record));
  }
  return records;
}

void BM_PlacementRecords(benchmark::State& state) {
  size_t count = 0;
  for (auto _ : state) {
    // The run keeps its judgements: after the first pass this times the records alone, so
    // the figure is the judgement's (BM_JudgeLattice) plus this.
    count = AllRecords(SettledRun()).size();
  }
  state.counters["s_per_transition"] = benchmark::Counter(
      static_cast<double>(count),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_AdoptPlacementRecords(benchmark::State& state) {
  std::vector<std::string> records;  // as they cross the wire
  for (const asmv::run::Json& record : AllRecords(SettledRun())) records.push_back(record.dump());
  for (auto _ : state) {
    for (const std::string& record : records) {
      SettledRun().AdoptPlacementRecord(asmv::run::Json::parse(record), "benchmark");
    }
  }
  state.counters["s_per_transition"] = benchmark::Counter(
      static_cast<double>(records.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_Finish(benchmark::State& state) {
  SettledRun().Finish();  // judges everything once
  for (auto _ : state) benchmark::DoNotOptimize(SettledRun().Finish());
  state.counters["s_per_transition"] = benchmark::Counter(
      static_cast<double>(Lattice().transition_count()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// Settles run on a worker thread: CPU time is the process's, so that the figures hold on a
// loaded machine too.
BENCHMARK(BM_SettleLattice)->Unit(benchmark::kMillisecond)->Iterations(1)->MeasureProcessCPUTime();
BENCHMARK(BM_JudgeLattice)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_PlacementRecords)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_AdoptPlacementRecords)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_Finish)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
