// What a training run writes besides weights: per-step seeds that make a run exactly
// resumable, and the metrics.jsonl log.
#ifndef SMD_CORE_TRAIN_RUN_LOG_H_
#define SMD_CORE_TRAIN_RUN_LOG_H_

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace smd {

// A seed for step `step` of a run seeded `seed` (SplitMix64 of both): each step's batch,
// noise and dropout come from generators seeded with it, so resuming at step s draws
// exactly what an uninterrupted run would have.
uint64_t StepSeed(uint64_t seed, int64_t step);

// Appends JSON lines to a metrics file. Opening for a run resumed at `resume_step` first
// drops the lines of steps after it (they were logged after the checkpoint, and will be
// logged again). Lines are flushed as written, so `tail -f` follows a run.
class MetricsLog {
 public:
  static absl::StatusOr<MetricsLog> Open(const std::string& path, int64_t resume_step);
  MetricsLog(MetricsLog&& other) noexcept;
  ~MetricsLog();
  void Write(const std::string& json_line);
  // The last value of a numeric field among the lines kept at Open (0 if none): what a
  // run resumed at its end reports as its final losses without training again.
  double KeptValue(const std::string& key) const;

 private:
  MetricsLog() = default;
  std::FILE* file_ = nullptr;
  std::map<std::string, double> kept_values_;
};

}  // namespace smd

#endif  // SMD_CORE_TRAIN_RUN_LOG_H_
