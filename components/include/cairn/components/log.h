#pragma once
/// @file
/// Structured log lines: one JSON object per line, e.g.
/// `{"time":"2024-05-01T12:00:00.123Z","level":"info","component":"reasoning",
///   "event":"plan_published","scene_seq":17,"steps":3}`.
/// Lines go to a stream (stderr by default) and, optionally, to a callback (bringup prints them,
/// tests inspect them). Thread-safe.

#include <functional>
#include <iosfwd>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>

namespace cairn::components {

/// Severity of a line.
enum class LogLevel { kDebug, kInfo, kWarn, kError };
/// "debug", "info", "warn", "error".
const char* toString(LogLevel level);

/// Writes structured lines for one component.
class Logger {
 public:
  /// Receives every line as a JSON object (after the stream write).
  using Sink = std::function<void(const nlohmann::json& line)>;

  /// @param component the "component" field of every line
  /// @param stream where lines go; nullptr: nowhere (only the sink)
  explicit Logger(std::string component, std::ostream* stream = nullptr,
                  LogLevel min_level = LogLevel::kInfo);

  /// Logs `event` with `fields` (an object; its keys are added to the line).
  void log(LogLevel level, const std::string& event, const nlohmann::json& fields = {}) const;
  void info(const std::string& event, const nlohmann::json& fields = {}) const {
    log(LogLevel::kInfo, event, fields);
  }
  void warn(const std::string& event, const nlohmann::json& fields = {}) const {
    log(LogLevel::kWarn, event, fields);
  }
  void error(const std::string& event, const nlohmann::json& fields = {}) const {
    log(LogLevel::kError, event, fields);
  }

  /// Sets the callback that also receives every line.
  void setSink(Sink sink);
  const std::string& component() const { return component_; }

 private:
  std::string component_;
  std::ostream* stream_;
  LogLevel min_level_;
  Sink sink_;
  static std::mutex& mutex();
};

/// The current UTC time as ISO 8601 with milliseconds ("2024-05-01T12:00:00.123Z").
std::string utcTimestamp();

}  // namespace cairn::components
