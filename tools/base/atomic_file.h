#pragma once
// Files that appear whole or not at all.

#include <string>
#include <utility>
#include <vector>

namespace asmv {

/// Writes `bytes` to `path` through a temporary file beside it and a rename, so an
/// interrupted or failed write never leaves a partial file at `path`, and the temporary is
/// removed on every failure. Safe from several threads and processes at once: each writer
/// has its own temporary (process id, thread and a counter in its name), and the last rename
/// wins. Throws asmv::Error "PATH: cannot write file: REASON".
void WriteFileAtomically(const std::string& path, const std::string& bytes);

/// Writes a set of files that belong together (path, bytes), all or nothing: every file is
/// first written to a temporary beside it; only when all are written are they renamed into
/// place, in the order given, each file it replaces kept aside until the last rename
/// succeeded. On any failure every file that was there is restored, none of the new ones is
/// left, and asmv::Error names the file that failed. Put last the file that refers to the
/// others (a trace's YAML after its CSVs), so that it never points at files of another run.
void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files);

}  // namespace asmv
