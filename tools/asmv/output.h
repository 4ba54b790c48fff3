#pragma once
// Writing results: files appear whole or not at all.

#include <string>

namespace asmv::cli {

/// Writes `text` to `path` through a temporary file in the same directory and a rename, so
/// that an interrupted or failed run never leaves a partial file behind. Throws asmv::Error
/// naming the path when it cannot be written.
void WriteFileAtomically(const std::string& path, const std::string& text);

}  // namespace asmv::cli
