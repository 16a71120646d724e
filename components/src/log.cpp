#include "cairn/components/log.h"

#include <chrono>
#include <ctime>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace cairn::components {

const char* toString(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug:
      return "debug";
    case LogLevel::kInfo:
      return "info";
    case LogLevel::kWarn:
      return "warn";
    case LogLevel::kError:
      return "error";
  }
  return "info";
}

std::string utcTimestamp() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::ostringstream s;
  s << std::put_time(&tm, "%Y-%m-%dT%H:%M:%S") << '.' << std::setw(3) << std::setfill('0') << ms
    << 'Z';
  return s.str();
}

Logger::Logger(std::string component, std::ostream* stream, LogLevel min_level)
    : component_(std::move(component)), stream_(stream), min_level_(min_level) {}

std::mutex& Logger::mutex() {
  static std::mutex m;
  return m;
}

void Logger::setSink(Sink sink) {
  std::lock_guard<std::mutex> lock(mutex());
  sink_ = std::move(sink);
}

void Logger::log(LogLevel level, const std::string& event, const nlohmann::json& fields) const {
  if (level < min_level_) return;
  nlohmann::json line = {{"time", utcTimestamp()},
                         {"level", toString(level)},
                         {"component", component_},
                         {"event", event}};
  if (fields.is_object()) {
    for (auto it = fields.begin(); it != fields.end(); ++it) line[it.key()] = it.value();
  }
  // One writer at a time across every logger of the process, so lines never interleave.
  std::lock_guard<std::mutex> lock(mutex());
  if (stream_) {
    *stream_ << line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << '\n';
    stream_->flush();
  }
  if (sink_) sink_(line);
}

}  // namespace cairn::components
