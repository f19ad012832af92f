// Strict number parsing for the text mesh formats: the whole token must be a number.
#ifndef SMD_CORE_GEOMETRY_INTERNAL_NUMBER_PARSE_H_
#define SMD_CORE_GEOMETRY_INTERNAL_NUMBER_PARSE_H_

#include <charconv>
#include <cstdint>
#include "absl/strings/string_view.h"

namespace smd::internal {

// True if `token` is entirely a decimal floating-point number (including nan/inf, which
// callers reject separately with a clearer message).
inline bool ParseFloat(absl::string_view token, float* out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), *out);
  return ec == std::errc() && end == token.data() + token.size();
}

inline bool ParseDouble(absl::string_view token, double* out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), *out);
  return ec == std::errc() && end == token.data() + token.size();
}

inline bool ParseInt64(absl::string_view token, int64_t* out) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return false;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), *out);
  return ec == std::errc() && end == token.data() + token.size();
}

}  // namespace smd::internal

#endif  // SMD_CORE_GEOMETRY_INTERNAL_NUMBER_PARSE_H_
