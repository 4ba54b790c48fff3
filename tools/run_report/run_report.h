#pragma once
// The report of a run folder (`asmv run`, `asmv report`; docs/formats.md, "Run folder"):
// pictures of the sequences and of the constraints found by sweeps, the precedence graph
// drawn by Graphviz, and index.html (tools/report/html_report.h), written last so that a
// folder with index.html holds a finished report.

#include <functional>
#include <string>
#include <vector>

#include "sim/plan_pipeline.h"
#include "sim/render/render.h"
#include "tools/report/html_report.h"
#include "tools/validation_run/validation_run.h"

namespace asmv::run_report {

/// Names inside a run folder.
inline constexpr char kPlanFile[] = "plan.json";
inline constexpr char kValidationDir[] = "validation";
inline constexpr char kImagesDir[] = "images";
inline constexpr char kPrecedenceDot[] = "precedence.dot";
inline constexpr char kPrecedenceSvg[] = "precedence.svg";
inline constexpr char kIndexFile[] = "index.html";

/// `asmv run` checks every feasible sequence up to this many, a seeded sample of this many
/// past it.
inline constexpr size_t kMaxSequencesChecked = 10000;

/// The results a report is made from: plan.json and the validation files.
struct RunData {
  report::Json plan;
  report::Json summary;
  std::vector<report::Json> rows;
  report::Json run;
};

/// The validation outputs of `asmv run` with the plan they came from.
RunData MakeRunData(const sim::PlanResult& plan, const run::ValidationOutputs& outputs);

/// Reads plan.json and validation/{summary.json, sequences.jsonl, run.json} of `run_dir`.
/// Throws asmv::Error naming the folder or the file when one is missing or is not the JSON
/// `asmv run` writes.
RunData ReadRunData(const std::string& run_dir);

struct ReportOptions {
  render::ImageSize frame_size{480, 360};  ///< pixels of every picture
  int failed_filmstrips = 20;  ///< filmstrips of the first failed sequences, in row order
  int valid_filmstrips = 3;    ///< and of the first valid ones
  std::string dot = "dot";     ///< the Graphviz program, found on PATH
  /// A line per stage, for progress on a terminal.
  std::function<void(const std::string&)> progress;
};

/// Writes the report of `data` into `run_dir`: images/ (made anew), precedence.dot and
/// precedence.svg, then index.html. Pictures are drawn from `plan` (its scene, the replay's
/// final poses and its sweeps' samples), which must be the plan of `data`. Without Graphviz
/// the graph is left out with a warning in the log. index.html is removed first and written
/// last. Throws asmv::Error when a file cannot be written, a picture cannot be drawn, or dot
/// fails on the graph.
void WriteReport(const sim::PlanResult& plan, const RunData& data, const std::string& run_dir,
                 const ReportOptions& options = {});

}  // namespace asmv::run_report
