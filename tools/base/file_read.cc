#include "tools/base/file_read.h"

#include <filesystem>
#include <fstream>

namespace asmv {

std::optional<std::string> ReadFileBytes(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string bytes;
  char buffer[1 << 16];
  // read() sets failbit (with eofbit) at the end of the file and badbit on a read error.
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    bytes.append(buffer, static_cast<size_t>(in.gcount()));
    if (in.eof() || in.bad()) break;
  }
  if (in.bad()) return std::nullopt;
  return bytes;
}

}  // namespace asmv
