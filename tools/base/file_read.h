#pragma once
// Reading a whole file. Callers word their own message (which file it was meant to be, what
// to do about it), so a failure is an empty optional, not an exception.

#include <optional>
#include <string>

namespace asmv {

/// The bytes of the file at `path`; nothing when it does not exist, is a directory, cannot
/// be opened or fails while being read.
std::optional<std::string> ReadFileBytes(const std::string& path);

}  // namespace asmv
