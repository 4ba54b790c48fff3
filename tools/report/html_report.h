#pragma once
// The report of a run (`asmv run`, `asmv report`) as one self-contained HTML page: inline CSS
// and JavaScript, no network, pictures referred to by paths relative to the page. Built from
// the contents of the run folder's JSON files (docs/formats.md, "Run folder"), so the same
// results give the same bytes.

#include <string>
#include <string_view>
#include <vector>

#include "tools/report/planner_report.h"

namespace asmv::report {

/// `text` with `&`, `<`, `>`, `"` and `'` replaced by their character references, for HTML
/// text and attribute values (quoted with either quote).
std::string HtmlEscape(std::string_view text);

/// The pictures of one sequence's steps.
struct HtmlFilmstrip {
  size_t row = 0;  ///< index into HtmlReportInput::rows
  /// One PNG per step shown, steps 0, 1, ..., relative to the page.
  std::vector<std::string> images;
  /// Per image, one sentence on what it shows and what each colour marks (may be empty).
  std::vector<std::string> captions;
};

/// What the page shows.
struct HtmlReportInput {
  Json plan;               ///< plan.json (PlanJson)
  Json summary;            ///< validation/summary.json
  std::vector<Json> rows;  ///< validation/sequences.jsonl
  Json run;                ///< validation/run.json: the only part of the page that varies per run
  /// The precedence graph (SVG) relative to the page; empty: none drawn.
  std::string precedence_svg;
  /// Per entry of plan["constraints"], a picture of the colliding pair relative to the page,
  /// or "" (no picture). Empty: no pictures.
  std::vector<std::string> constraint_images;
  std::vector<HtmlFilmstrip> filmstrips;
  /// Links to the run's data files, relative to the page.
  std::vector<std::string> data_files;
};

/// Rows of the sequence table per page.
inline constexpr int kHtmlRowsPerPage = 100;

/// The precedence graph in Graphviz's DOT language: P0 (the workstation) and the parts as
/// nodes, each direct constraint an edge coloured by its reason (the colours of
/// PrecedenceLegend), implied constraints dashed and grey.
std::string PrecedenceDot(const Json& plan);

/// The page: summary (counts by verdict, lattice, timings from `run`), the deduction matrix
/// in the paper's layout, the precedence graph with its legend, the constraints with their
/// evidence and pictures, the sequence table (sortable, paged by kHtmlRowsPerPage), the
/// filmstrips and the links. Every name from the scene is escaped. The page records script
/// errors in the `data-errors` attribute of <html> and, once loaded, each image's natural
/// size in its `data-natural-size` attribute.
std::string HtmlReport(const HtmlReportInput& input);

}  // namespace asmv::report
