#include "core/log.h"

#include <atomic>
#include <memory>
#include <mutex>
#include <ostream>

#include <spdlog/logger.h>
#include <spdlog/sinks/ostream_sink.h>

namespace vsplan {

namespace {

// The logger is replaced only by SetLogSink (the application, before and after its work); Log takes a copy
// of the pointer under the mutex, so a message in flight keeps its logger alive.
std::mutex g_mutex;
std::shared_ptr<spdlog::logger> g_logger;
std::atomic<int> g_level{static_cast<int>(LogLevel::kOff)};
// Set once by ForwardLogTo (in a module, before its first message), then only read.
LogHost g_host;
std::atomic<bool> g_forwarded{false};

spdlog::level::level_enum SpdLevel(LogLevel l) {
  switch (l) {
    case LogLevel::kTrace: return spdlog::level::trace;
    case LogLevel::kDebug: return spdlog::level::debug;
    case LogLevel::kInfo: return spdlog::level::info;
    case LogLevel::kWarn: return spdlog::level::warn;
    case LogLevel::kError: return spdlog::level::err;
    case LogLevel::kOff: return spdlog::level::off;
  }
  return spdlog::level::off;
}

// The word after "vsplan: " (none for info, the progress lines).
const char* Prefix(LogLevel l) {
  switch (l) {
    case LogLevel::kTrace: return "vsplan: trace: ";
    case LogLevel::kDebug: return "vsplan: debug: ";
    case LogLevel::kInfo: return "vsplan: ";
    case LogLevel::kWarn: return "vsplan: warning: ";
    case LogLevel::kError: return "vsplan: error: ";
    case LogLevel::kOff: return "vsplan: ";
  }
  return "vsplan: ";
}

}  // namespace

const char* ToString(LogLevel level) {
  switch (level) {
    case LogLevel::kTrace: return "trace";
    case LogLevel::kDebug: return "debug";
    case LogLevel::kInfo: return "info";
    case LogLevel::kWarn: return "warn";
    case LogLevel::kError: return "error";
    case LogLevel::kOff: return "off";
  }
  return "off";
}

bool LogLevelFromString(const std::string& text, LogLevel* level) {
  for (LogLevel l : {LogLevel::kTrace, LogLevel::kDebug, LogLevel::kInfo, LogLevel::kWarn, LogLevel::kError,
                     LogLevel::kOff}) {
    if (text == ToString(l)) {
      *level = l;
      return true;
    }
  }
  return false;
}

void SetLogSink(std::ostream* os, LogLevel level) {
  std::shared_ptr<spdlog::logger> logger;
  if (os != nullptr && level != LogLevel::kOff) {
    // flush each line: progress must show while the work goes on
    auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(*os, /*force_flush=*/true);
    sink->set_pattern("%v");
    logger = std::make_shared<spdlog::logger>("vsplan", std::move(sink));
    logger->set_level(SpdLevel(level));
  } else {
    level = LogLevel::kOff;
  }
  std::lock_guard<std::mutex> lock(g_mutex);
  g_logger = std::move(logger);
  g_level = static_cast<int>(level);
}

LogLevel CurrentLogLevel() {
  if (g_forwarded.load(std::memory_order_acquire)) return g_host.current_level();
  return static_cast<LogLevel>(g_level.load(std::memory_order_relaxed));
}

bool LogEnabled(LogLevel level) {
  return level != LogLevel::kOff && static_cast<int>(level) >= static_cast<int>(CurrentLogLevel());
}

void Log(LogLevel level, const std::string& message) {
  if (!LogEnabled(level)) return;
  if (g_forwarded.load(std::memory_order_acquire)) {
    g_host.log(level, message);
    return;
  }
  std::shared_ptr<spdlog::logger> logger;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    logger = g_logger;
  }
  if (!logger) return;
  std::string line = Prefix(level);
  line.reserve(line.size() + message.size());
  for (char c : message) line += (c == '\n' || c == '\r') ? ' ' : c;
  while (!line.empty() && line.back() == ' ') line.pop_back();
  logger->log(spdlog::source_loc{}, SpdLevel(level), spdlog::string_view_t(line.data(), line.size()));
}

LogHost ThisLogHost() {
  LogHost h;
  h.current_level = &CurrentLogLevel;
  h.log = &Log;
  return h;
}

void ForwardLogTo(const LogHost& host) {
  if (host.current_level == nullptr || host.log == nullptr || g_forwarded.load(std::memory_order_acquire)) return;
  g_host = host;
  g_forwarded.store(true, std::memory_order_release);
}

}  // namespace vsplan
