// Leveled messages for the user: progress, warnings, and the messages of third-party libraries (OMPL). The
// library writes them here and never to the terminal itself; an application chooses where they go and from
// which level up (the `vsplan` command line: stderr, --log-level, -v, -q; docs/cli.md). Until then they go
// nowhere. Behind spdlog (core/log.cc), which no header includes.
#pragma once

#include <iosfwd>
#include <string>

namespace vsplan {

enum class LogLevel { kTrace, kDebug, kInfo, kWarn, kError, kOff };

const char* ToString(LogLevel level);  // "trace", "debug", "info", "warn", "error", "off"
// False (and *level unchanged) for any other text.
bool LogLevelFromString(const std::string& text, LogLevel* level);

// Messages of `level` and above go to `*os`, one line each ("vsplan: " then, above info, the level name:
// "vsplan: warning: ..."); nullptr, or kOff, sends them nowhere. `os` must outlive its use: call
// SetLogSink(nullptr, LogLevel::kOff) before it goes (LogSinkScope does).
void SetLogSink(std::ostream* os, LogLevel level);
LogLevel CurrentLogLevel();  // kOff while no sink is set
// Whether a message of `level` would be written (cheap: for a caller to skip building a message).
bool LogEnabled(LogLevel level);
// Thread-safe; a message holding newlines is written as one line (newlines as spaces).
void Log(LogLevel level, const std::string& message);

inline void LogInfo(const std::string& message) { Log(LogLevel::kInfo, message); }
inline void LogWarn(const std::string& message) { Log(LogLevel::kWarn, message); }
inline void LogDebug(const std::string& message) { Log(LogLevel::kDebug, message); }

// A module or plugin (core/plugin.h) holds a copy of this file of its own, whose sink nobody sets: the loader
// hands it the host's functions, and from then on its CurrentLogLevel, LogEnabled and Log go through them, so
// that its messages (OMPL's among them) land where the application's do, at the level the application set.
struct LogHost {
  LogLevel (*current_level)() = nullptr;
  void (*log)(LogLevel level, const std::string& message) = nullptr;
};
LogHost ThisLogHost();                   // this copy's own functions
void ForwardLogTo(const LogHost& host);  // call once, before the first message; ignored if a function is null

// Sets the sink for its lifetime, then sends messages nowhere again.
class LogSinkScope {
 public:
  LogSinkScope(std::ostream* os, LogLevel level) { SetLogSink(os, level); }
  ~LogSinkScope() { SetLogSink(nullptr, LogLevel::kOff); }
  LogSinkScope(const LogSinkScope&) = delete;
  LogSinkScope& operator=(const LogSinkScope&) = delete;
};

}  // namespace vsplan
