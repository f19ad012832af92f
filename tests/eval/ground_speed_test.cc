// GroundSpeed (core/eval/ground_speed.h): the root's horizontal speed, whatever the path's
// shape, without counting height changes or sway.
#include "core/eval/ground_speed.h"

#include <cmath>

#include <gtest/gtest.h>

namespace smd {
namespace {

using Rows = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// `frames` frames at 20 fps of a root moving at `speed` m/s on a circle of `radius` m
// (a straight line when radius is 0), bobbing by `bob` m vertically and swaying by `sway`
// m sideways at 2 Hz (a step rate).
Rows Path(int frames, double speed, double radius, double bob, double sway) {
  Rows r(frames, 3);
  for (int f = 0; f < frames; ++f) {
    const double t = f / 20.0, s = speed * t, wiggle = std::sin(2 * M_PI * 2 * t);
    if (radius == 0) {
      r.row(f) << static_cast<float>(sway * wiggle), static_cast<float>(0.9 + bob * wiggle), static_cast<float>(s);
    } else {
      r.row(f) << static_cast<float>(radius * std::cos(s / radius)), 0.9f,
          static_cast<float>(radius * std::sin(s / radius));
    }
  }
  return r;
}

TEST(GroundSpeed, IsTheHorizontalSpeedOfStraightAndCurvedPaths) {
  EXPECT_NEAR(GroundSpeed(Path(81, 1.2, 0, 0, 0), 20), 1.2, 1e-4);
  // Height changes are not travel.
  EXPECT_NEAR(GroundSpeed(Path(81, 1.2, 0, 0.05, 0), 20), 1.2, 1e-4);
  // A 4 s circle of 1.5 m radius at 1.2 m/s ends 1.9 m from its start; its speed is still
  // nearly 1.2 (chords of 0.6 m on the 1.5 m circle are 0.3 % short).
  EXPECT_NEAR(GroundSpeed(Path(81, 1.2, 1.5, 0, 0), 20), 1.2, 0.01);
  // Sway at the step rate falls between the half-second samples.
  EXPECT_NEAR(GroundSpeed(Path(81, 1.2, 0, 0, 0.04), 20), 1.2, 1e-3);
}

TEST(GroundSpeed, StandingStillIsZeroAndTooShortIsZero) {
  EXPECT_NEAR(GroundSpeed(Path(81, 0, 0, 0.05, 0), 20), 0, 1e-6);
  EXPECT_EQ(GroundSpeed(Path(5, 1.2, 0, 0, 0), 20), 0);
  // Frames after the last whole sample step are left out: 0.5 s samples of 25 frames
  // at 20 fps use frames 0 and 10, 20.
  EXPECT_NEAR(GroundSpeed(Path(25, 1.0, 0, 0, 0), 20), 1.0, 1e-4);
}

}  // namespace
}  // namespace smd
