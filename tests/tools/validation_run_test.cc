// ValidationRun's selection: every sequence, or a seeded sample past a count, or none past
// the list limit; placements judged in one run and adopted by another.

#include "tools/validation_run/validation_run.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "tests/test_support.h"
#include "tools/base/error.h"

namespace asmv::run {
namespace {

// The die-set has 10 feasible sequences (the paper's Fig. 3).
ValidationRequest DieSetRequest(size_t sample_above) {
  ValidationRequest request;
  request.scene_path = testing::SourceDir() + "/scenes/die-set";
  request.cache_dir = testing::CommandCacheDir();
  request.sample_above = sample_above;
  request.selection.seed = 7;
  return request;
}

TEST(ValidationRun, AllSequencesUpToSampleAboveASampleOfThatManyPastIt) {
  const ValidationRun all(DieSetRequest(10));
  EXPECT_EQ(all.selected().size(), 10u);
  for (size_t k = 0; k < all.selected().size(); ++k) EXPECT_EQ(*all.selected()[k].rank, k);

  const ValidationRun sample(DieSetRequest(4));
  ASSERT_EQ(sample.selected().size(), 4u);
  for (const SelectedSequence& selected : sample.selected()) {
    ASSERT_TRUE(selected.rank.has_value());
    EXPECT_LT(*selected.rank, 10);
    // Each drawn sequence is the one at its rank in tree order.
    EXPECT_EQ(selected.parts, all.selected()[selected.rank->get_ui()].parts);
  }
}

// Past the list limit nothing is selected, yet the lattice is: the counts are the listed
// run's (the paper's Table 1: all 10 die-set sequences stand).
TEST(ValidationRun, PastTheListLimitNoSequenceIsListedAndTheCountsStay) {
  ValidationRequest request = DieSetRequest(0);
  request.list_limit = 9;
  ValidationRun run(request);
  EXPECT_FALSE(run.listed());
  EXPECT_TRUE(run.selected().empty());
  run.Settle(run.Unsettled());
  const ValidationOutputs outputs = run.Finish();
  EXPECT_TRUE(outputs.rows.empty());
  EXPECT_EQ(outputs.summary["all_feasible_counts"]["valid"], "10");
  EXPECT_EQ(outputs.summary["list_limit"], 9);
  EXPECT_THAT(outputs.summary["not_listed"].get<std::string>(),
              ::testing::HasSubstr("10 feasible sequences are more than the list limit of 9"));
  request.list_limit = 10;
  EXPECT_TRUE(ValidationRun(request).listed());
}

// The bridge (blocked, unstable and valid placements, scenes/bridge/README.md): a run that
// adopts another's settles and placement records, as rank 0 does under mpirun, judges no
// placement itself and gives the same outputs as the run that judged them.
TEST(ValidationRun, AdoptedPlacementsGiveTheOutputsOfTheRunThatJudgedThem) {
  ValidationRequest request;
  request.scene_path = testing::SourceDir() + "/scenes/bridge";
  request.cache_dir = testing::CommandCacheDir();
  ValidationRun judged(request);
  ValidationRun adopting(request);
  const std::vector<planner::PartSet> sets = judged.Unsettled();
  judged.Settle(sets);
  size_t records = 0;
  for (const planner::PartSet& parts : sets) {
    auto [adopted_parts, result] = adopting.ReadSettleRecord(judged.SettleRecord(parts), "test");
    adopting.Adopt(adopted_parts, std::move(result));
    for (const Json& record : judged.PlacementRecords(parts)) {
      adopting.AdoptPlacementRecord(Json::parse(record.dump()), "test");
      ++records;
    }
  }
  const ValidationOutputs expected = judged.Finish();
  const ValidationOutputs outputs = adopting.Finish();
  EXPECT_EQ(records, expected.summary["lattice_transitions"].get<size_t>());
  EXPECT_EQ(outputs.run["placements_judged"], 0);
  EXPECT_EQ(outputs.summary.dump(), expected.summary.dump());
  ASSERT_EQ(outputs.rows.size(), 12u);
  for (size_t k = 0; k < outputs.rows.size(); ++k) {
    EXPECT_EQ(outputs.rows[k].dump(), expected.rows[k].dump()) << k;
  }
  ASSERT_EQ(outputs.lattice_rows.size(), expected.lattice_rows.size());
  for (size_t k = 0; k < outputs.lattice_rows.size(); ++k) {
    EXPECT_EQ(outputs.lattice_rows[k].dump(), expected.lattice_rows[k].dump()) << k;
  }
  // A record naming a part the scene does not have says where it came from.
  Json record = judged.PlacementRecords(sets.back()).front();
  record["placement"]["part"] = "post_c";
  try {
    adopting.AdoptPlacementRecord(record, "the result of rank 3");
    ADD_FAILURE() << "a record with an unknown part was adopted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("the result of rank 3: \"post_c\" is not a part"));
  }
}

}  // namespace
}  // namespace asmv::run
