#include "core/train/run_log.h"

#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "absl/strings/str_cat.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"

namespace smd {

uint64_t StepSeed(uint64_t seed, int64_t step) {
  uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(step) + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

absl::StatusOr<MetricsLog> MetricsLog::Open(const std::string& path, int64_t resume_step) {
  std::string kept;
  MetricsLog log;
  if (resume_step > 0) {
    absl::StatusOr<std::string> old = ReadFileToString(path);
    if (old.ok()) {
      std::istringstream lines(*old);
      for (std::string line; std::getline(lines, line);) {
        nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
        if (!j.is_object() || j.value("step", int64_t{0}) > resume_step) continue;
        kept += line + "\n";
        for (const auto& [key, value] : j.items()) {
          if (value.is_number()) log.kept_values_[key] = value.get<double>();
        }
      }
    }
  }
  SMD_RETURN_IF_ERROR(WriteFileAtomically(path, kept));
  log.file_ = std::fopen(path.c_str(), "a");
  if (log.file_ == nullptr) {
    return absl::PermissionDeniedError(absl::StrCat(path, ": cannot open for appending"));
  }
  return log;
}

MetricsLog::MetricsLog(MetricsLog&& other) noexcept
    : file_(other.file_), kept_values_(std::move(other.kept_values_)) {
  other.file_ = nullptr;
}

double MetricsLog::KeptValue(const std::string& key) const {
  const auto it = kept_values_.find(key);
  return it == kept_values_.end() ? 0 : it->second;
}

MetricsLog::~MetricsLog() {
  if (file_ != nullptr) std::fclose(file_);
}

void MetricsLog::Write(const std::string& json_line) {
  std::fprintf(file_, "%s\n", json_line.c_str());
  std::fflush(file_);
}

}  // namespace smd
