#include "server/logging.h"

#include <chrono>
#include <ctime>
#include <memory>
#include <string>
#include <string_view>

#include "nlohmann/json.hpp"
#include "spdlog/pattern_formatter.h"
#include "spdlog/sinks/stdout_sinks.h"

namespace smd::server {
namespace {

// One JSON object per line: time (UTC, ms), level, request_id when the message starts
// with "[id] ", msg.
class JsonFormatter final : public spdlog::formatter {
 public:
  void format(const spdlog::details::log_msg& msg, spdlog::memory_buf_t& dest) override {
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(msg.time.time_since_epoch());
    const std::time_t seconds = static_cast<std::time_t>(ms.count() / 1000);
    std::tm utc{};
    gmtime_r(&seconds, &utc);
    // ordered_json keeps the fields in the order they are set.
    nlohmann::ordered_json line;
    line["time"] = fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", utc.tm_year + 1900,
                               utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec,
                               static_cast<int>(ms.count() % 1000));
    const spdlog::string_view_t level = spdlog::level::to_string_view(msg.level);
    line["level"] = std::string(level.data(), level.size());
    std::string_view payload(msg.payload.data(), msg.payload.size());
    if (payload.size() > 2 && payload.front() == '[') {
      const size_t close = payload.find("] ");
      if (close != std::string_view::npos && payload.find(' ') > close) {
        line["request_id"] = std::string(payload.substr(1, close - 1));
        payload.remove_prefix(close + 2);
      }
    }
    line["msg"] = std::string(payload);
    // Messages quote what clients sent (request ids, texts): bytes that are not UTF-8
    // become U+FFFD instead of dump() throwing, so every line stays valid JSON.
    const std::string text =
        line.dump(/*indent=*/-1, /*indent_char=*/' ', /*ensure_ascii=*/false,
                  nlohmann::ordered_json::error_handler_t::replace);
    dest.append(text.data(), text.data() + text.size());
    dest.push_back('\n');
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
