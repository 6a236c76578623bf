#include "planners/ompl/ompl_messages.h"

#include <mutex>
#include <string>

#include <ompl/util/Console.h>

#include "core/log.h"

namespace vsplan {

namespace {

// OMPL's levels on vsplan's: OMPL's "info" is per-solve detail ("RRTConnect: Created 5 states"), which is
// vsplan's debug (vsplan's info is a run's progress); warnings and errors keep their rank.
LogLevel MappedLevel(ompl::msg::LogLevel level) {
  switch (level) {
    case ompl::msg::LOG_DEV2:
    case ompl::msg::LOG_DEV1: return LogLevel::kTrace;
    case ompl::msg::LOG_DEBUG:
    case ompl::msg::LOG_INFO: return LogLevel::kDebug;
    case ompl::msg::LOG_WARN: return LogLevel::kWarn;
    case ompl::msg::LOG_ERROR: return LogLevel::kError;
    case ompl::msg::LOG_NONE: return LogLevel::kOff;
  }
  return LogLevel::kOff;
}

// The lowest OMPL level whose messages map to `level` or above.
ompl::msg::LogLevel OmplThreshold(LogLevel level) {
  switch (level) {
    case LogLevel::kTrace: return ompl::msg::LOG_DEV2;
    case LogLevel::kDebug: return ompl::msg::LOG_DEBUG;
    case LogLevel::kInfo:
    case LogLevel::kWarn: return ompl::msg::LOG_WARN;
    case LogLevel::kError: return ompl::msg::LOG_ERROR;
    case LogLevel::kOff: return ompl::msg::LOG_NONE;
  }
  return ompl::msg::LOG_NONE;
}

// OMPL reports every ompl::RNG::setSeed after the first sample as an error ("Random number generation already
// started..."): the planners re-seed before each solve on purpose, and OMPL's seed generator is re-seeded all
// the same (RandomNumbers.cpp, RNGSeedGenerator::setSeed), so the generators created afterwards, each solve's
// samplers, follow the new seed (only RNG::getSeed() keeps the first). For vsplan it is a debug message.
bool IsReseedNotice(const std::string& text) { return text.rfind("Random number generation already started", 0) == 0; }

class LogHandler : public ompl::msg::OutputHandler {
 public:
  void log(const std::string& text, ompl::msg::LogLevel level, const char* /*filename*/, int /*line*/) override {
    Log(IsReseedNotice(text) ? LogLevel::kDebug : MappedLevel(level), "ompl: " + text);
  }
};

}  // namespace

void RouteOmplMessages() {
  // Never destroyed: OMPL keeps a raw pointer to it until the process ends.
  static LogHandler* const handler = new LogHandler;
  static std::once_flag once;
  std::call_once(once, [] { ompl::msg::useOutputHandler(handler); });
  ompl::msg::setLogLevel(OmplThreshold(CurrentLogLevel()));
}

}  // namespace vsplan
