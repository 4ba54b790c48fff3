#pragma once
// The settle journal of a validation run (settled.journal.jsonl in its output folder): one
// subassembly line (report::SubassemblyJson) per finished settle, each written whole with
// one write and flushed, so a run killed at any moment leaves every finished settle on disk
// and at most one last line cut short.

#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "planner/part_set.h"
#include "sim/stability.h"
#include "tools/report/validation_json.h"

namespace asmv::run {

/// The journal's file name in a run's output folder.
inline constexpr const char* kSettleJournalName = "settled.journal.jsonl";

/// The settles recorded in `path` (a journal, or a finished run's lattice.jsonl, whose
/// placement rows are skipped), for the scene's `part_ids`. A missing file holds none; a
/// last line without its newline (cut short by a kill) is ignored. Throws asmv::Error with
/// the file and line for a line that is not a settle record.
std::vector<std::pair<planner::PartSet, sim::StabilityResult>> ReadSettles(
    const std::string& path, const std::vector<std::string>& part_ids);

/// Appends settle records to a journal file (created on the first append).
class SettleJournal {
 public:
  explicit SettleJournal(std::string path) : path_(std::move(path)) {}
  ~SettleJournal();
  SettleJournal(const SettleJournal&) = delete;
  SettleJournal& operator=(const SettleJournal&) = delete;

  const std::string& path() const { return path_; }
  /// Appends one record as one line (the first append first cuts off a last line left
  /// unfinished by a kill). Throws asmv::Error naming the file when it cannot.
  void Append(const report::Json& record);
  /// Closes and deletes the file (a finished run's results replace it).
  void Remove();

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

}  // namespace asmv::run
