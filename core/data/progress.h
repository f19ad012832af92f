// A progress bar for long work (dataset builds, imports), drawn on stderr:
//
//   building [#########.........]  412/1000 clips  38.2 clips/s  ETA 0:15
//
//   ProgressBar bar({.total = clips.size(), .unit = "clips", .label = "building"});
//   for (...) { ...; bar.Add(1); }
//   bar.Finish();   // final line with the elapsed time
//
// Redraws at most every `min_interval_s` (and when done), in place with a carriage return when stderr
// is a terminal, as occasional full lines otherwise (logs, CI). Thread-safe: Add may be
// called from worker threads. A disabled bar (enabled = false) draws nothing.
#ifndef SMD_CORE_DATA_PROGRESS_H_
#define SMD_CORE_DATA_PROGRESS_H_

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

namespace smd {

struct ProgressOptions {
  int64_t total = 0;           // 0: unknown (no bar, no ETA)
  std::string unit = "items";
  std::string label = "progress";
  bool enabled = true;
  double min_interval_s = 0.25;  // on a terminal; 40x this when not a terminal
  std::FILE* stream = nullptr;   // default stderr
  int64_t start = 0;             // already done before this run (a resumed job): not in the rate
};

class ProgressBar {
 public:
  explicit ProgressBar(ProgressOptions options);
  ~ProgressBar();  // Finish() if not yet called
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void Add(int64_t count = 1);
  // Text drawn after the counts, e.g. the current loss terms of a training run.
  void SetDetail(std::string detail);
  // Draws the final state and a newline. Idempotent.
  void Finish();

  int64_t done() const;
  double elapsed_seconds() const;
  // The line that would be drawn now, for tests.
  std::string Line() const;

 private:
  std::string LineLocked(double elapsed) const;

  // Constant after construction.
  const ProgressOptions options_;
  const std::chrono::steady_clock::time_point start_;
  const bool terminal_;

  mutable std::mutex mu_;
  int64_t done_ = 0;            // guarded by mu_
  double last_draw_ = -1e9;     // guarded by mu_
  bool finished_ = false;       // guarded by mu_
  std::string detail_;          // guarded by mu_
};

// "1:02:03" or "2:03" for a duration in seconds; "?" if negative or not finite.
std::string FormatDuration(double seconds);

}  // namespace smd

#endif  // SMD_CORE_DATA_PROGRESS_H_
