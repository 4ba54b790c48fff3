#include <cstdio>
#include <cstdlib>
#include <utility>

#include "planner/error.h"
#include "planner/log.h"

namespace asmv::internal {

void CheckFailed(const char* file, int line, const char* condition) {
  std::fprintf(stderr, "%s:%d: internal check failed: %s\n", file, line, condition);
  std::abort();
}

}  // namespace asmv::internal

namespace asmv::log {
namespace {
Sink g_sink;
Level g_min_level = Level::kInfo;

void Emit(Level level, std::string_view message) {
  if (g_sink && level >= g_min_level) g_sink(level, message);
}
}  // namespace

void SetSink(Sink sink, Level min_level) {
  g_sink = std::move(sink);
  g_min_level = min_level;
}

void Debug(std::string_view message) { Emit(Level::kDebug, message); }
void Info(std::string_view message) { Emit(Level::kInfo, message); }
void Warning(std::string_view message) { Emit(Level::kWarning, message); }

}  // namespace asmv::log
