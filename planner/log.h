#pragma once
// The logger the libraries write to. Libraries never print; the tools install a sink.

#include <functional>
#include <string_view>

namespace asmv::log {

enum class Level { kDebug, kInfo, kWarning };

/// Receives every message at or above the sink's level. The default sink drops everything.
using Sink = std::function<void(Level, std::string_view)>;

/// Installs `sink` for messages at `min_level` and above (not thread-safe; call at start-up).
void SetSink(Sink sink, Level min_level = Level::kInfo);

void Debug(std::string_view message);
void Info(std::string_view message);
void Warning(std::string_view message);

}  // namespace asmv::log
