#include "client/progress_bar.h"

#include <unistd.h>

#include <algorithm>

namespace smd::client {

ProgressBar::ProgressBar(std::FILE* out, std::string label)
    : out_(out), label_(std::move(label)), interactive_(isatty(fileno(out)) != 0) {}

void ProgressBar::Update(int done, int total) {
  if (total <= 0) return;
  done = std::clamp(done, 0, total);
  if (interactive_) {
    constexpr int kWidth = 30;
    const int filled = done * kWidth / total;
    std::fprintf(out_, "\r%s [%s%s] %d/%d", label_.c_str(), std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, '.').c_str(), done, total);
    std::fflush(out_);
    drawn_ = true;
    return;
  }
  const int quarter = done * 4 / total;
  if (quarter == last_quarter_) return;
  last_quarter_ = quarter;
  std::fprintf(out_, "%s: step %d/%d\n", label_.c_str(), done, total);
}

void ProgressBar::Finish() {
  if (interactive_ && drawn_) std::fprintf(out_, "\n");
  drawn_ = false;
}

}  // namespace smd::client
