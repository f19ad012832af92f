#include "core/eval/ground_speed.h"

#include <algorithm>
#include <cmath>

namespace smd {

double GroundSpeed(const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& root_translation,
                   double fps, double sample_seconds) {
  const int step = std::max(1, static_cast<int>(std::lround(sample_seconds * fps)));
  const int frames = static_cast<int>(root_translation.rows());
  double length = 0;
  int last = 0;
  for (int f = step; f < frames; f += step) {
    length += std::hypot(root_translation(f, 0) - root_translation(last, 0),
                         root_translation(f, 2) - root_translation(last, 2));
    last = f;
  }
  return last == 0 ? 0.0 : length * fps / last;
}

}  // namespace smd
