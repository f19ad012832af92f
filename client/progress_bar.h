// A one-line progress bar on a terminal, or a few plain lines when output is a log:
//
//   ProgressBar bar(stderr);
//   bar.Update(12, 50);   // "denoising [#####.............]  12/50"
//   bar.Finish();
#ifndef SMD_CLIENT_PROGRESS_BAR_H_
#define SMD_CLIENT_PROGRESS_BAR_H_

#include <cstdio>
#include <string>

namespace smd::client {

class ProgressBar {
 public:
  // Redraws in place when `out` is a terminal; otherwise prints a line at every quarter.
  explicit ProgressBar(std::FILE* out, std::string label = "denoising");
  void Update(int done, int total);
  // Ends the line (a terminal's bar stays visible).
  void Finish();

 private:
  std::FILE* out_;
  std::string label_;
  bool interactive_;
  int last_quarter_ = -1;
  bool drawn_ = false;
};

}  // namespace smd::client

#endif  // SMD_CLIENT_PROGRESS_BAR_H_
