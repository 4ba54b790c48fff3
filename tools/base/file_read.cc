#include "tools/base/file_read.h"

#include <filesystem>
#include <fstream>
#include <sstream>

namespace asmv {

std::optional<std::string> ReadFileBytes(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) return std::nullopt;
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream bytes;
  bytes << in.rdbuf();  // an empty file sets failbit on `bytes`, not an error
  if (in.bad()) return std::nullopt;
  return std::move(bytes).str();
}

}  // namespace asmv
