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

// "PATH.KIND-PID-THREAD-N": unique per process, thread and call, so concurrent writers of
// the same path never share a temporary.
std::string TemporaryName(const std::string& path, const char* kind) {
  static std::atomic<unsigned long> counter{0};
  std::string name = path;  // appended step by step: GCC 12 warns falsely on a + b + c
  name += '.';
  name += kind;
  name += '-';
  name += std::to_string(::getpid());
  name += '-';
  name += std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()) % 100000);
  name += '-';
  name += std::to_string(counter.fetch_add(1));
  return name;
}

// Writes `bytes` to a fresh temporary beside `path` and returns its name; removes it and
// throws naming `path` when the write fails.
std::string WriteTemporary(const std::string& path, const std::string& bytes) {
  const std::string temporary = TemporaryName(path, "tmp");
  std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
  if (!out) throw Error(path + ": cannot write file: " + std::strerror(errno));
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw Error(path + ": cannot write file: write failed");
  }
  return temporary;
}

}  // namespace

void WriteFileAtomically(const std::string& path, const std::string& bytes) {
  const std::string temporary = WriteTemporary(path, bytes);
  std::error_code error;
  std::filesystem::rename(temporary, path, error);
  if (error) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw Error(path + ": cannot write file: " + error.message());
  }
}

void WriteFilesAtomically(const std::vector<std::pair<std::string, std::string>>& files) {
  namespace fs = std::filesystem;
  std::error_code ignored;
  std::vector<std::string> temporaries;
  try {
    for (const auto& [path, bytes] : files) temporaries.push_back(WriteTemporary(path, bytes));
  } catch (const Error&) {
    for (const std::string& temporary : temporaries) fs::remove(temporary, ignored);
    throw;
  }
  // Every new file is on disk: swap them in, keeping what they replace until all are in.
  std::vector<std::string> kept(files.size());  // the replaced file's name aside, or ""
  size_t placed = 0;
  std::error_code error;
  for (; placed < files.size(); ++placed) {
    const std::string& path = files[placed].first;
    if (fs::exists(path, ignored)) {
      kept[placed] = TemporaryName(path, "old");
      fs::rename(path, kept[placed], error);
      if (error) {
        kept[placed].clear();
        break;
      }
    }
    fs::rename(temporaries[placed], path, error);
    if (error) break;
  }
  if (error) {
    const std::string failed = files[placed].first;
    for (size_t k = 0; k < files.size(); ++k) {
      if (k < placed) fs::remove(files[k].first, ignored);
      if (k >= placed) fs::remove(temporaries[k], ignored);
      if (k <= placed && !kept[k].empty()) fs::rename(kept[k], files[k].first, ignored);
    }
    throw Error(failed + ": cannot write file: " + error.message());
  }
  for (const std::string& old : kept) {
    if (!old.empty()) fs::remove(old, ignored);
  }
}

}  // namespace asmv
