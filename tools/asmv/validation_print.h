#pragma once
// What `asmv validate`, `asmv merge` and `asmv batch` share: progress on stderr and the
// results as people (or --json) read them.

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>

#include "tools/validation_run/validation_run.h"

namespace asmv::cli {

/// Progress on stderr: a bar rewritten in place on a terminal, a line per tenth otherwise.
class Progress {
 public:
  explicit Progress(const std::string& what) : what_(what), terminal_(isatty(STDERR_FILENO)) {}
  void operator()(size_t done, size_t total) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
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
      std::fprintf(stderr, "asmv: %s %zu/%zu (%.1f/s, ETA %.0f s)\n", what_.c_str(), done, total,
                   rate, eta);
    }
  }

 private:
  std::string what_;
  bool terminal_;
  size_t last_tenth_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/// How PrintValidation prints.
struct PrintOptions {
  bool json = false;    ///< the summary and every row as JSON
  int show = 20;        ///< rows of the table (0: all)
  std::string out_dir;  ///< where the files went ("" when none)
};

/// Prints a run's results on stdout: the taught sequence's verdict, the counts and a table
/// of the first rows (or, with `json`, the summary and every row as JSON).
void PrintValidation(const run::ValidationOutputs& outputs, const PrintOptions& options);

}  // namespace asmv::cli
