// The HTML report page and its escaping, on hand-made run data with hostile part names.

#include "tools/report/html_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "tests/test_support.h"

namespace asmv::report {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(HtmlEscape, ReplacesEveryCharacterThatCanEndTextOrAnAttribute) {
  EXPECT_EQ(HtmlEscape("<script>alert(1)</script>"), "&lt;script&gt;alert(1)&lt;/script&gt;");
  EXPECT_EQ(HtmlEscape("&\"'"), "&amp;&quot;&#39;");
  // Already escaped text is escaped again: the page shows what the scene file says.
  EXPECT_EQ(HtmlEscape("&amp;"), "&amp;amp;");
  EXPECT_EQ(HtmlEscape("plain_part-1 é"), "plain_part-1 é");
  EXPECT_EQ(HtmlEscape(""), "");
}

constexpr const char* kHostile = "<script>alert(\"x\")</script>";
constexpr const char* kQuotes = "a&b\"c'd";

// Two parts, P1 = kHostile on the workstation, P2 = kQuotes placed onto it by a mate; two
// sequences checked (the second made up, failing).
HtmlReportInput HostileInput() {
  HtmlReportInput in;
  in.plan = Json::parse(R"({"parts": [], "matrix": [[1, -1], [-9, 1]], "geometric_checks": 2,
    "inferred": 1, "constraints": []})");
  in.plan["parts"] = {kHostile, kQuotes};
  in.plan["constraints"] = Json::array();
  in.plan["constraints"].push_back({{"before", "workstation"},
                                    {"after", kHostile},
                                    {"kind", "direct"},
                                    {"reason", "workstation"},
                                    {"evidence", Json::object()}});
  in.plan["constraints"].push_back({{"before", "workstation"},
                                    {"after", kQuotes},
                                    {"kind", "implied"},
                                    {"reason", "transitive"},
                                    {"via", kHostile}});
  in.plan["constraints"].push_back(
      {{"before", kHostile},
       {"after", kQuotes},
       {"kind", "direct"},
       {"reason", "mate"},
       {"evidence", {{"detail", std::string(kQuotes) + ".seat -> x"}}}});
  in.summary = Json::parse(R"({"selection": "all", "sequences_checked": 2,
    "counts": {"valid": "1", "blocked": "1"}, "feasible_sequences": "1",
    "subassemblies_settled": 2, "physics_steps": 100})");
  in.summary["scene"] = std::string("/scenes/") + kHostile;
  in.summary["taught"] = {{"verdict", "valid"}};
  in.rows.push_back({{"rank", "0"},
                     {"sequence", {kHostile, kQuotes}},
                     {"verdict", "valid"},
                     {"step", nullptr},
                     {"part", nullptr},
                     {"cause", nullptr}});
  in.rows.push_back({{"rank", nullptr},
                     {"sequence", {kQuotes, kHostile}},
                     {"verdict", "blocked"},
                     {"step", 1},
                     {"part", kHostile},
                     {"cause", std::string("blocked by ") + kQuotes}});
  in.run = Json::parse(R"({"timings_s": {"plan": 1.25}, "jobs": 1})");
  in.precedence_svg = "precedence.svg";
  in.filmstrips.push_back({1, {"images/a.png", "images/b.png"}, {"", "step 1: the beam tips"}});
  in.data_files = {"plan.json"};
  return in;
}

TEST(HtmlReport, NoNameFromTheSceneReachesThePageUnescaped) {
  const std::string page = HtmlReport(HostileInput());
  EXPECT_THAT(page, Not(HasSubstr(kHostile)));
  EXPECT_THAT(page, Not(HasSubstr("<script>alert")));
  EXPECT_THAT(page, Not(HasSubstr(kQuotes)));
  EXPECT_THAT(page, HasSubstr("&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt;"));
  EXPECT_THAT(page, HasSubstr("a&amp;b&quot;c&#39;d"));
  // The page's own scripts: the error recorder in the head, sorting and paging at the end.
  EXPECT_EQ(testing::CountMatches(page, "<script>"), 2);
}

TEST(HtmlReport, MatrixInThePapersLayoutAndOneRowPerSequence) {
  const std::string page = HtmlReport(HostileInput());
  // Rows P0, P1; columns P1, P2; the cell below the diagonal (-9, not processed) blank.
  EXPECT_THAT(page, HasSubstr("<td data-i=\"0\" data-j=\"1\" class=\"direct\">1</td>"));
  EXPECT_THAT(page, HasSubstr("<td data-i=\"0\" data-j=\"2\" class=\"implied\">-1</td>"));
  EXPECT_THAT(page, HasSubstr("<td data-i=\"1\" data-j=\"1\"></td>"));
  EXPECT_THAT(page, HasSubstr("<td data-i=\"1\" data-j=\"2\" class=\"direct\">1</td>"));
  EXPECT_EQ(testing::CountMatches(page, "<tr class=\"sequence\">"), 2);
  // The failing step of the filmstrip is marked.
  EXPECT_THAT(page, HasSubstr("<figure class=\"fail\"><img src=\"images/b.png\""));
}

TEST(HtmlReport, OnlyTheRunSectionDependsOnRunJson) {
  HtmlReportInput a = HostileInput();
  HtmlReportInput b = HostileInput();
  b.run = Json::parse(R"({"timings_s": {"plan": 9.5}, "jobs": 2})");
  const std::string page_a = HtmlReport(a);
  const std::string page_b = HtmlReport(b);
  EXPECT_NE(page_a, page_b);
  const std::regex run_section("<!-- run.json -->[\\s\\S]*<!-- /run.json -->");
  EXPECT_EQ(std::regex_replace(page_a, run_section, ""),
            std::regex_replace(page_b, run_section, ""));
  EXPECT_EQ(HtmlReport(a), page_a);
}

TEST(PrecedenceDot, EdgesColouredByReasonImpliedDashedNamesQuoted) {
  const std::string dot = PrecedenceDot(HostileInput().plan);
  // The quote inside the name escaped for DOT (Graphviz then escapes for SVG).
  EXPECT_THAT(dot, HasSubstr("p1 [label=\"P1 <script>alert(\\\"x\\\")</script>\"];"));
  EXPECT_THAT(dot, HasSubstr("p2 [label=\"P2 a&b\\\"c'd\"];"));
  EXPECT_THAT(dot, HasSubstr("p0 -> p1 [color=\"#7f7f7f\"];"));
  EXPECT_THAT(dot, HasSubstr("p0 -> p2 [style=dashed"));
  EXPECT_THAT(dot, HasSubstr("p1 -> p2 [color=\"#1f77b4\"];"));
}

}  // namespace
}  // namespace asmv::report
