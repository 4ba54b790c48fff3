#pragma once
// Candidate sequences from elsewhere (another planner, an engineer's list), for validation.

#include <string>
#include <string_view>
#include <vector>

namespace asmv::report {

/// One candidate: part indices in the order given (k stands for P(k+1)), and its line.
struct CandidateSequence {
  int line = 0;  ///< 1-based line in the file
  std::vector<int> parts;
};

/// Reads candidate sequences, one per line: part ids separated by spaces (or commas), or a
/// JSON object with a `sequence` array of part ids (JSON Lines). Blank lines and lines
/// starting with '#' are skipped. `part_ids` are the scene's parts in taught order. Throws
/// asmv::Error "path:line: ..." for an unknown part (with the nearest id), a part named
/// twice, a part missing, malformed JSON, or a file with no sequence at all.
std::vector<CandidateSequence> ReadCandidateSequences(const std::string& path,
                                                      const std::vector<std::string>& part_ids);

/// The same from text, reported as file `name` (for tests and `--sequence "..."`).
std::vector<CandidateSequence> ParseCandidateSequences(std::string_view text,
                                                       const std::string& name,
                                                       const std::vector<std::string>& part_ids);

}  // namespace asmv::report
