#include "core/data/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "absl/strings/str_format.h"

namespace smd {
namespace {

constexpr int kBarWidth = 24;

}  // namespace

std::string FormatDuration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const int64_t s = static_cast<int64_t>(std::llround(seconds));
  if (s >= 3600) return absl::StrFormat("%d:%02d:%02d", s / 3600, (s / 60) % 60, s % 60);
  return absl::StrFormat("%d:%02d", s / 60, s % 60);
}

ProgressBar::ProgressBar(ProgressOptions options)
    : options_(std::move(options)),
      start_(std::chrono::steady_clock::now()),
      terminal_(isatty(fileno(options_.stream != nullptr ? options_.stream : stderr)) != 0),
      done_(options_.start) {}

ProgressBar::~ProgressBar() { Finish(); }

double ProgressBar::elapsed_seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

int64_t ProgressBar::done() const {
  std::lock_guard<std::mutex> lock(mu_);
  return done_;
}

std::string ProgressBar::Line() const {
  std::lock_guard<std::mutex> lock(mu_);
  return LineLocked(elapsed_seconds());
}

std::string ProgressBar::LineLocked(double elapsed) const {
  const double rate = elapsed > 0 ? (done_ - options_.start) / elapsed : 0.0;
  std::string line = options_.label + " ";
  if (options_.total > 0) {
    const double fraction = std::clamp(static_cast<double>(done_) / options_.total, 0.0, 1.0);
    const int filled = static_cast<int>(fraction * kBarWidth);
    line += "[" + std::string(filled, '#') + std::string(kBarWidth - filled, '.') + "] ";
    line += absl::StrFormat("%d/%d %s  %.1f %s/s", done_, options_.total, options_.unit, rate,
                            options_.unit);
    if (finished_ || done_ >= options_.total) {
      line += "  in " + FormatDuration(elapsed);
    } else {
      const double eta = rate > 0 ? (options_.total - done_) / rate : -1.0;
      line += "  ETA " + FormatDuration(eta);
    }
  } else {
    line += absl::StrFormat("%d %s  %.1f %s/s  %s", done_, options_.unit, rate, options_.unit,
                            FormatDuration(elapsed));
  }
  if (!detail_.empty()) line += "  " + detail_;
  return line;
}

void ProgressBar::SetDetail(std::string detail) {
  std::lock_guard<std::mutex> lock(mu_);
  detail_ = std::move(detail);
}

void ProgressBar::Add(int64_t count) {
  std::lock_guard<std::mutex> lock(mu_);
  done_ += count;
  if (!options_.enabled || finished_) return;
  const double now = elapsed_seconds();
  const double interval = options_.min_interval_s * (terminal_ ? 1.0 : 40.0);
  if (now - last_draw_ < interval) return;
  last_draw_ = now;
  std::FILE* out = options_.stream != nullptr ? options_.stream : stderr;
  std::fprintf(out, terminal_ ? "\r%s\033[K" : "%s\n", LineLocked(now).c_str());
  std::fflush(out);
}

void ProgressBar::Finish() {
  std::lock_guard<std::mutex> lock(mu_);
  if (finished_) return;
  finished_ = true;
  if (!options_.enabled) return;
  std::FILE* out = options_.stream != nullptr ? options_.stream : stderr;
  std::fprintf(out, terminal_ ? "\r%s\033[K\n" : "%s\n", LineLocked(elapsed_seconds()).c_str());
  std::fflush(out);
}

}  // namespace smd
