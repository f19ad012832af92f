// Regular English inflection, enough to put a paraphrase's word in its original's form:
// "walks" is walk + kThirdPerson, so "saunter" becomes "saunters"; "walking" gives
// "sauntering", "jogged" gives "hiked". Irregular forms ("ran") are recognised as kOther,
// and a paraphraser leaves such words alone.
//
//   Inflection how = InflectionOf("walking", "walk");   // kGerund
//   Inflect("jog", how)                                 // "jogging"
#ifndef SMD_CORE_TEXT_INFLECTION_H_
#define SMD_CORE_TEXT_INFLECTION_H_

#include <string>

#include "absl/strings/string_view.h"

namespace smd {

enum class Inflection {
  kNone,         // the dictionary form itself
  kThirdPerson,  // walks, pushes, carries (also a noun's plural: arms, boxes)
  kGerund,       // walking, jogging, waving
  kPast,         // walked, jogged, waved
  kOther,        // anything else (irregular: ran, sat)
};

// How `word` is formed from its dictionary form `lemma`.
Inflection InflectionOf(absl::string_view word, absl::string_view lemma);

// `lemma` in that form by the regular rules (doubling a short word's final consonant,
// dropping a silent e, y -> ie). kNone and kOther give the lemma unchanged.
std::string Inflect(absl::string_view lemma, Inflection how);

}  // namespace smd

#endif  // SMD_CORE_TEXT_INFLECTION_H_
