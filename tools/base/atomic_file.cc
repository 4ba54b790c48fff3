#include "tools/base/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <thread>

#include "tools/base/error.h"

namespace asmv {
namespace {

// "PATH.tmp-PID-THREAD-N": unique per process, thread and call, so concurrent writers of the
// same path never share a temporary.
std::string TemporaryName(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  std::string name = path;  // appended step by step: GCC 12 warns falsely on a + b + c
  name += ".tmp-";
  name += std::to_string(::getpid());
  name += '-';
  name += std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()) % 100000);
  name += '-';
  name += std::to_string(counter.fetch_add(1));
  return name;
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& bytes) {
  const std::string temporary = TemporaryName(path);
  std::error_code ignored;
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw Error(path + ": cannot write file: " + std::strerror(errno));
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::filesystem::remove(temporary, ignored);
      throw Error(path + ": cannot write file: write failed");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::filesystem::remove(temporary, ignored);
    throw Error(path + ": cannot write file: " + error.message());
  }
}

}  // namespace asmv
