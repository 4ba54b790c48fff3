#pragma once
// What `asmv validate`, `asmv merge` and `asmv batch` share: the results as people (or
// --json) read them, their --list-limit option, and progress on stderr (progress.h).

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>

#include "tools/asmv/progress.h"
#include "tools/validation_run/validation_run.h"

namespace asmv::cli {

/// How PrintValidation prints.
struct PrintOptions {
  bool json = false;    ///< the summary and every row as JSON
  int show = 20;        ///< rows of the table (0: all)
  std::string out_dir;  ///< where the files went ("" when none)
};

/// Prints a run's results on stdout: the taught sequence's verdict, the counts and a table
/// of the first rows (or, with `json`, the summary and every row as JSON).
void PrintValidation(const run::ValidationOutputs& outputs, const PrintOptions& options);

/// Adds `--list-limit N` to `command` (ValidationRequest::list_limit, 0 or more, default
/// run::kDefaultListLimit) with the given help text.
void AddListLimitOption(CLI::App* command, uint64_t& list_limit, const std::string& help);

}  // namespace asmv::cli
