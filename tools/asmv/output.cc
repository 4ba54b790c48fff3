#include "tools/asmv/output.h"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "planner/error.h"

namespace asmv::cli {

void WriteFileAtomically(const std::string& path, const std::string& text) {
  const std::string temporary = path + ".partial";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot write file");
    out << text;
    out.close();
    if (!out) {
      std::remove(temporary.c_str());
      throw Error(path + ": write failed");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::remove(temporary.c_str());
    throw Error(path + ": cannot write file: " + error.message());
  }
}

}  // namespace asmv::cli
