// Test motion for the data tests: a seeded sinusoidal pose sequence on any BodyModel
// skeleton, with captions and an action label, and the small bodies and bases the tests
// share (the procedural body at its smallest resolution).
//
//   MotionClip clip = smd::testing::MakeSineClip(body, /*subject=*/3, /*action=*/1, 40, 20);
#ifndef SMD_TESTS_DATA_SINE_MOTION_H_
#define SMD_TESTS_DATA_SINE_MOTION_H_

#include <cmath>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/body/body_model.h"
#include "core/motion/motion_clip.h"

namespace smd::testing {

inline const char* SineActionName(int action) {
  static const char* kNames[] = {"wave", "sway", "turn"};
  return kNames[action % 3];
}

// Joint j, axis c swings with amplitude 0.25 rad at 0.7 + 0.1 (j % 5) Hz; the root turns
// about +Y at 0.4 rad/s (action 2: 1.2 rad/s) while translating along +Z at 0.6 m/s; the
// subject's shape is a fixed function of its index inside [-1, 1].
inline MotionClip MakeSineClip(const BodyModel& body, int subject, int action, int frames,
                               double fps) {
  MotionClip clip;
  clip.id = absl::StrCat("sine/s", subject, "/", SineActionName(action), "/", action);
  clip.subject = absl::StrCat("sine/s", subject);
  clip.body_model_id = body.id;
  clip.fps = fps;
  clip.action = SineActionName(action);
  clip.captions = {absl::StrCat("a person does a ", clip.action, " with the left arm"),
                   "someone moves to the right"};
  const int s = body.num_shape_components();
  for (int i = 0; i < s; ++i) {
    clip.shape.push_back(static_cast<float>(std::sin(1.7 * subject + 0.9 * i)));
  }
  const int j = body.num_joints();
  clip.root_translation.resize(frames, 3);
  clip.joint_rotations.resize(frames, 3 * j);
  const double turn = action == 2 ? 1.2 : 0.4;
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps;
    clip.root_translation.row(f) << static_cast<float>(0.1 * std::sin(t)), 0.0f,
        static_cast<float>(0.6 * t + 0.3 * subject);
    for (int k = 0; k < j; ++k) {
      for (int c = 0; c < 3; ++c) {
        const double hz = 0.7 + 0.1 * (k % 5);
        clip.joint_rotations(f, 3 * k + c) = static_cast<float>(
            0.25 * std::sin(2 * M_PI * hz * t + 0.5 * k + 1.3 * c + 0.2 * subject + action));
      }
    }
    // The root: a turn about +Y plus a small sway.
    clip.joint_rotations(f, 0) = static_cast<float>(0.1 * std::sin(3 * t));
    clip.joint_rotations(f, 1) = static_cast<float>(turn * t);
    clip.joint_rotations(f, 2) = static_cast<float>(0.05 * std::cos(2 * t));
  }
  return clip;
}

}  // namespace smd::testing

#endif  // SMD_TESTS_DATA_SINE_MOTION_H_
