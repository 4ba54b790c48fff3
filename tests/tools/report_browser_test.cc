// The die-set's report opened by a real browser (headless Chromium, from file://, no
// network): the page's DOM after its scripts ran, and a screenshot of its first screen.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <string>

#include "tests/sim/paper_tables.h"
#include "tests/test_support.h"

namespace asmv::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

// Chromium runs the page's timers and loads for this much virtual time before it dumps.
constexpr const char* kVirtualTimeBudgetMs = "5000";

TEST(ReportBrowser, DieSetReportLoadsWithTable1EveryImageAndNoScriptError) {
  ASMV_REQUIRE_PROGRAM(chromium, "chromium");
  // Kept under the build folder for people to look at.
  const fs::path artifacts = fs::read_symlink("/proc/self/exe").parent_path() / "report_browser";
  fs::remove_all(artifacts);
  const std::string run = (artifacts / "die-set").string();
  const CommandResult made = RunAsmv({"run", SourceDir() + "/scenes/die-set", "-o", run});
  ASSERT_EQ(made.exit_code, 0) << made.err;
  const std::string url = "file://" + run + "/index.html";
  const std::vector<std::string> common = {
      "--headless",    "--no-sandbox",
      "--disable-gpu", "--enable-logging=stderr",
      "--v=0",         std::string("--virtual-time-budget=") + kVirtualTimeBudgetMs};

  std::vector<std::string> args = common;
  args.insert(args.end(), {"--dump-dom", url});
  const CommandResult dom = RunProgram(chromium, args);
  ASSERT_EQ(dom.exit_code, 0) << dom.err;
  const std::string& page = dom.out;
  EXPECT_THAT(page, HasSubstr("data-loaded=\"yes\"")) << "the page's load handler did not run";
  EXPECT_THAT(page, Not(HasSubstr("data-errors=\""))) << "script errors recorded by the page";
  EXPECT_THAT(dom.err, Not(HasSubstr("Uncaught")));
  EXPECT_THAT(dom.err, Not(HasSubstr("ERROR:CONSOLE")));

  // The deduction matrix: every cell as the paper's Table 1 prints it (blank below the
  // diagonal, where nothing is processed).
  const PaperTable& table = PaperTable1();
  for (size_t i = 0; i < table.cells.size(); ++i) {
    for (size_t j = 1; j <= table.cells[i].size(); ++j) {
      const int v = table.cells[i][j - 1];
      const std::string cell("<td data-i=\"" + std::to_string(i) + "\" data-j=\"" +
                             std::to_string(j) + "\"[^>]*>" +
                             (v == planner::kUnset ? "" : std::to_string(v)) + "</td>");
      EXPECT_EQ(CountMatches(page, cell), 1) << "m(" << i << ", " << j << ") should read " << v;
    }
  }
  // One table row per feasible sequence.
  EXPECT_EQ(CountMatches(page, "<tr class=\"sequence\""), static_cast<int>(table.sequences));
  // Every image loaded, with a non-zero natural size: the graph, the one constraint found by
  // a sweep (guidepost_b's path through the punch holder) and 3 filmstrips of 6 steps.
  const int images = CountMatches(page, "<img ");
  EXPECT_EQ(images, 1 + 1 + 3 * 6);
  EXPECT_EQ(CountMatches(page, "<img [^>]*data-natural-size=\"[1-9][0-9]*x[1-9][0-9]*\""), images);

  const std::string screenshot = (artifacts / "report.png").string();
  args = common;
  args.insert(args.end(),
              {"--window-size=1280,900", "--hide-scrollbars", "--screenshot=" + screenshot, url});
  const CommandResult shot = RunProgram(chromium, args);
  ASSERT_EQ(shot.exit_code, 0) << shot.err;
  EXPECT_GT(fs::file_size(screenshot), 0u);
  std::cout << "screenshot of the report: " << screenshot << '\n';
}

}  // namespace
}  // namespace asmv::testing
