#include "server/logging.h"

#include <chrono>
#include <ctime>
#include <iterator>
#include <memory>
#include <string_view>

#include "spdlog/pattern_formatter.h"
#include "spdlog/sinks/stdout_sinks.h"

namespace smd::server {
namespace {

void Put(std::string_view s, spdlog::memory_buf_t& out) { out.append(s.data(), s.data() + s.size()); }

void AppendJsonString(std::string_view s, spdlog::memory_buf_t& out) {
  out.push_back('"');
  for (char c : s) {
    switch (c) {
      case '"': Put("\\\"", out); break;
      case '\\': Put("\\\\", out); break;
      case '\n': Put("\\n", out); break;
      case '\r': Put("\\r", out); break;
      case '\t': Put("\\t", out); break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          fmt::format_to(std::back_inserter(out), "\\u{:04x}", static_cast<int>(c));
        } else {
          out.push_back(c);
        }
    }
  }
  out.push_back('"');
}

// One JSON object per line: time (UTC, ms), level, request_id when the message starts
// with "[id] ", msg.
class JsonFormatter final : public spdlog::formatter {
 public:
  void format(const spdlog::details::log_msg& msg, spdlog::memory_buf_t& dest) override {
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(msg.time.time_since_epoch());
    const std::time_t seconds = static_cast<std::time_t>(ms.count() / 1000);
    std::tm utc{};
    gmtime_r(&seconds, &utc);
    fmt::format_to(std::back_inserter(dest), "{{\"time\":\"{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z\",\"level\":",
                   utc.tm_year + 1900, utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec,
                   static_cast<int>(ms.count() % 1000));
    const spdlog::string_view_t level = spdlog::level::to_string_view(msg.level);
    AppendJsonString(std::string_view(level.data(), level.size()), dest);
    std::string_view payload(msg.payload.data(), msg.payload.size());
    if (payload.size() > 2 && payload.front() == '[') {
      const size_t close = payload.find("] ");
      if (close != std::string_view::npos && payload.find(' ') > close) {
        Put(",\"request_id\":", dest);
        AppendJsonString(payload.substr(1, close - 1), dest);
        payload.remove_prefix(close + 2);
      }
    }
    Put(",\"msg\":", dest);
    AppendJsonString(payload, dest);
    Put("}\n", dest);
  }
  std::unique_ptr<spdlog::formatter> clone() const override { return std::make_unique<JsonFormatter>(); }
};

}  // namespace

absl::Status ConfigureLogging(const std::string& level, const std::string& format) {
  const spdlog::level::level_enum parsed = spdlog::level::from_str(level);
  // from_str maps anything unknown to "off"; only the word "off" may mean that.
  if (parsed == spdlog::level::off && level != "off") {
    return absl::InvalidArgumentError("--log_level: \"" + level +
                                      "\" is not one of trace, debug, info, warn, error, off");
  }
  if (format != "text" && format != "json") {
    return absl::InvalidArgumentError("--log_format: \"" + format + "\" is not text or json");
  }
  spdlog::drop("smd-server");
  auto logger = spdlog::stderr_logger_mt("smd-server");
  logger->set_level(parsed);
  if (format == "json") {
    logger->set_formatter(std::make_unique<JsonFormatter>());
  } else {
    logger->set_pattern("%Y-%m-%d %H:%M:%S.%e %l %v");
  }
  spdlog::set_default_logger(logger);
  return absl::OkStatus();
}

}  // namespace smd::server
