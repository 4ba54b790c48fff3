#pragma once
// Files that appear whole or not at all.

#include <string>

namespace asmv {

/// Writes `bytes` to `path` through a temporary file beside it and a rename, so an
/// interrupted or failed write never leaves a partial file at `path`, and the temporary is
/// removed on every failure. Safe from several threads and processes at once: each writer
/// has its own temporary (process id, thread and a counter in its name), and the last rename
/// wins. Throws asmv::Error "PATH: cannot write file: REASON".
void WriteFileAtomically(const std::string& path, const std::string& bytes);

}  // namespace asmv
