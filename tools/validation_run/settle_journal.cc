#include "tools/validation_run/settle_journal.h"

#include <filesystem>

#include "tools/base/error.h"
#include "tools/base/file_read.h"

namespace asmv::run {

std::vector<std::pair<planner::PartSet, sim::StabilityResult>> ReadSettles(
    const std::string& path, const std::vector<std::string>& part_ids) {
  std::vector<std::pair<planner::PartSet, sim::StabilityResult>> settles;
  const std::string text = ReadFileBytes(path).value_or("");  // no journal: nothing settled
  int line = 0;
  for (size_t begin = 0, end; (end = text.find('\n', begin)) != std::string::npos; begin = end + 1) {
    const std::string where = path + ":" + std::to_string(++line);
    report::Json record;
    try {
      record = report::Json::parse(text.substr(begin, end - begin));
    } catch (const nlohmann::json::parse_error&) {
      throw Error(where + ": not a result record (remove the file to start over)");
    }
    if (!record.contains("placement")) {
      settles.push_back(report::SubassemblyFromJson(record, part_ids, where));
    }
  }
  return settles;
}

SettleJournal::~SettleJournal() {
  if (file_) std::fclose(file_);
}

void SettleJournal::Append(const report::Json& record) {
  if (!file_) {
    // A line cut short by a kill would run into the next record: cut it off first.
    std::error_code missing;
    if (std::filesystem::file_size(path_, missing) > 0 && !missing) {
      const std::string text = ReadFileBytes(path_).value_or("");
      const size_t whole = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
      std::error_code error;
      if (whole < text.size()) std::filesystem::resize_file(path_, whole, error);
      if (error) throw Error(path_ + ": cannot cut the settle journal's last line: " + error.message());
    }
    file_ = std::fopen(path_.c_str(), "ab");
  }
  const std::string line = record.dump() + "\n";
  if (!file_ || std::fwrite(line.data(), 1, line.size(), file_) != line.size() ||
      std::fflush(file_) != 0) {
    throw Error(path_ + ": cannot write the settle journal");
  }
}

void SettleJournal::Remove() {
  if (file_) std::fclose(file_);
  file_ = nullptr;
  std::error_code ignored;
  std::filesystem::remove(path_, ignored);
}

}  // namespace asmv::run
