#pragma once
// The logger the libraries write to. Libraries never print; the tools install a sink.

#include <functional>
#include <string_view>

namespace asmv::log {

enum class Level { kDebug, kInfo, kWarning };

/// Receives every message at or above the sink's level. The default sink drops everything.
/// Calls are serialised: a sink is never entered by two threads at once, so it may write to
/// a stream without locking of its own.
using Sink = std::function<void(Level, std::string_view)>;

/// Installs `sink` for messages at `min_level` and above. Safe to call from any thread: it
/// waits for a message being delivered to finish.
void SetSink(Sink sink, Level min_level = Level::kInfo);

/// Log from any thread; each message reaches the sink whole.
void Debug(std::string_view message);
void Info(std::string_view message);
void Warning(std::string_view message);

}  // namespace asmv::log
