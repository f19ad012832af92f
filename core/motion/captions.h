// Natural-language captions for procedural clips, HumanML3D-style ("a person walks
// forward slowly, then turns left"), from a small grammar: subject nouns (with the sex
// from the body's "sex" shape component when it has one), verb synonyms, adverbs from
// the pace, turn and direction phrases, repetition counts, handedness, starts and stops.
// Every phrase is true of the clip's variation.
//
//   CaptionFacts facts{Action::kWalk, variation};
//   std::vector<std::string> c = GenerateCaptions(facts, /*seed=*/3, /*count=*/4);
#ifndef SMD_CORE_MOTION_CAPTIONS_H_
#define SMD_CORE_MOTION_CAPTIONS_H_

#include <cstdint>
#include <string>
#include <vector>

#include "core/motion/procedural_motion.h"

namespace smd {

struct CaptionFacts {
  Action action = Action::kWalk;
  MotionVariation variation;
  double duration_seconds = 4;
  bool has_sex = false;  // the body has a "sex" shape component
  float sex = 0;         // its value: <= -0.4 masculine, >= 0.5 feminine, else neutral
};

// `count` distinct captions (fewer only if the grammar has fewer; it has at least 6 for
// every action), lower case without a final period, deterministic per (facts, seed).
// Turning clips mention "left" or "right" as the turn goes (positive turn = left), clips
// with a handed action the side used, and none mentions the other side.
std::vector<std::string> GenerateCaptions(const CaptionFacts& facts, uint32_t seed,
                                          int count = 4);

// Captions that name the action and nothing else -- no pace, path, count, side or sex --
// so that they are true of any clip of it: for clips whose variation is unknown, such as
// real capture whose description says "walk" (core/data/capture_mix.h). `count` distinct
// ones (at most 12: the grammar has 12 for every action), lower case without a final
// period, deterministic per (action, seed); each contains one of ActionVerbStems(action).
std::vector<std::string> GenerateActionCaptions(Action action, uint32_t seed, int count = 3);

// The words a caption of `action` uses for it (e.g. walk: "walk", "stroll", "pace"),
// for tests and search: every caption contains at least one of them.
const std::vector<std::string>& ActionVerbStems(Action action);

}  // namespace smd

#endif  // SMD_CORE_MOTION_CAPTIONS_H_
