#include "tools/asmv/cache_dir.h"

#include <cstdlib>

namespace asmv::cli {

std::string CacheDirectory() {
  auto variable = [](const char* name) -> std::string {
    const char* value = std::getenv(name);
    return value != nullptr ? value : "";
  };
  if (std::string dir = variable("ASMV_CACHE_DIR"); !dir.empty()) return dir;
  if (std::string dir = variable("XDG_CACHE_HOME"); !dir.empty()) return dir + "/asmv";
  if (std::string home = variable("HOME"); !home.empty()) return home + "/.cache/asmv";
  return "";
}

}  // namespace asmv::cli
