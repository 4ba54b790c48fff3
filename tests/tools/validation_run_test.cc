// ValidationRun's selection: every sequence, or a seeded sample past a count.

#include "tools/validation_run/validation_run.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "tests/test_support.h"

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

}  // namespace
}  // namespace asmv::run
