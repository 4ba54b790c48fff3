// The settle journal: records written whole, a line cut short by a kill ignored on reading
// and cut off before the next append, so a run interrupted twice still resumes.

#include "tools/validation_run/settle_journal.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/test_support.h"

namespace asmv::run {
namespace {

const std::vector<std::string> kParts = {"a", "b", "c"};

report::Json Record(std::initializer_list<int> members, double drift_m) {
  planner::PartSet parts(3);
  for (int k : members) parts.insert(planner::Vertex(k));
  sim::StabilityResult result;
  result.bodies.push_back({});
  result.bodies.back().name = "a";
  result.bodies.back().drift_m = drift_m;
  result.steps = 7;
  return report::SubassemblyJson(parts, result, kParts);
}

TEST(SettleJournalTest, MissingFileHoldsNoSettles) {
  EXPECT_TRUE(ReadSettles(testing::MakeTempDir() + "/none.jsonl", kParts).empty());
}

TEST(SettleJournalTest, AppendedRecordsReadBackExactly) {
  const std::string path = testing::MakeTempDir() + "/journal.jsonl";
  {
    SettleJournal journal(path);
    journal.Append(Record({0}, 1e-4));
    journal.Append(Record({0, 2}, 0.1 + 0.2));  // not a short decimal: must round-trip
  }
  const auto settles = ReadSettles(path, kParts);
  ASSERT_EQ(settles.size(), 2u);
  EXPECT_EQ(settles[1].first.count(), 2);
  EXPECT_EQ(settles[1].second.bodies[0].drift_m, 0.1 + 0.2);
  EXPECT_EQ(settles[1].second.steps, 7);
}

TEST(SettleJournalTest, LineCutShortIsIgnoredThenCutOffBeforeTheNextAppend) {
  const std::string path = testing::MakeTempDir() + "/journal.jsonl";
  const std::string whole = Record({0}, 1e-4).dump() + "\n";
  const std::string cut = Record({0, 1}, 2e-4).dump().substr(0, 20);
  testing::WriteFile(path, whole + cut);  // killed while writing the second record
  EXPECT_EQ(ReadSettles(path, kParts).size(), 1u);
  {
    SettleJournal journal(path);  // the resumed run
    journal.Append(Record({0, 1}, 2e-4));
  }
  EXPECT_EQ(testing::ReadFile(path), whole + Record({0, 1}, 2e-4).dump() + "\n");
  EXPECT_EQ(ReadSettles(path, kParts).size(), 2u);
}

TEST(SettleJournalTest, BrokenLineNamesTheFileAndLine) {
  const std::string path = testing::WriteFile(testing::MakeTempDir() + "/journal.jsonl",
                                              Record({0}, 0).dump() + "\n{not json\n");
  testing::ExpectError([&] { ReadSettles(path, kParts); },
                       {path + ":2", "not a result record"});
}

TEST(SettleJournalTest, RemoveDeletesTheFile) {
  const std::string path = testing::MakeTempDir() + "/journal.jsonl";
  SettleJournal journal(path);
  journal.Append(Record({1}, 0));
  journal.Remove();
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace asmv::run
