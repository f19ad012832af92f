// smd-server's log lines, on stderr: human text or one JSON object per line for log
// collectors. Lines about one request start with "[request-id] " (see RequestLog); the
// JSON format lifts that prefix into a "request_id" field, so every line of a request can
// be found by its id in either format. JSON lines are written by nlohmann-json; bytes in a
// message that are not UTF-8 are replaced by U+FFFD, so every line parses.
//
//   text: 2026-12-15 01:02:03.456 info [r42] accepted: 60 frames, ddim-50, queue position 0
//   json: {"time":"2026-12-15T01:02:03.456Z","level":"info","request_id":"r42","msg":"accepted: ..."}
#ifndef SMD_SERVER_LOGGING_H_
#define SMD_SERVER_LOGGING_H_

#include <string>
#include <utility>

#include "absl/status/status.h"
#include "spdlog/spdlog.h"

namespace smd::server {

// level: trace|debug|info|warn|error|off; format: text|json. INVALID_ARGUMENT naming the
// flag otherwise. Replaces the default logger.
absl::Status ConfigureLogging(const std::string& level, const std::string& format);

// Logs `fmt` with the request's id as the line's prefix.
template <typename... Args>
void RequestLog(spdlog::level::level_enum level, const std::string& request_id,
                spdlog::format_string_t<Args...> fmt, Args&&... args) {
  spdlog::log(level, "[{}] {}", request_id, fmt::format(fmt, std::forward<Args>(args)...));
}

}  // namespace smd::server

#endif  // SMD_SERVER_LOGGING_H_
