#include "tools/base/log.h"

#include <mutex>
#include <utility>

namespace asmv::log {
namespace {

// One lock for the sink and its level: messages from worker threads (sweeps, validation)
// reach the sink one at a time and never interleave inside a line.
std::mutex& SinkMutex() {
  static std::mutex mutex;
  return mutex;
}
Sink& CurrentSink() {
  static Sink sink;
  return sink;
}
Level g_min_level = Level::kInfo;  // guarded by SinkMutex()

void Emit(Level level, std::string_view message) {
  std::lock_guard lock(SinkMutex());
  const Sink& sink = CurrentSink();
  if (sink && level >= g_min_level) sink(level, message);
}

}  // namespace

void SetSink(Sink sink, Level min_level) {
  std::lock_guard lock(SinkMutex());
  CurrentSink() = std::move(sink);
  g_min_level = min_level;
}

void Debug(std::string_view message) { Emit(Level::kDebug, message); }
void Info(std::string_view message) { Emit(Level::kInfo, message); }
void Warning(std::string_view message) { Emit(Level::kWarning, message); }

}  // namespace asmv::log
