#include "core/text/inflection.h"

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"

namespace smd {
namespace {

bool IsVowel(char c) { return c == 'a' || c == 'e' || c == 'i' || c == 'o' || c == 'u'; }

// A short word ending consonant-vowel-consonant doubles it: jog -> jogging, hop -> hopped
// (not w, x or y: bow -> bowing, box -> boxing, play -> playing). Longer words mostly
// stress the first syllable and do not (visit -> visiting), so only up to four letters.
bool DoublesFinalConsonant(absl::string_view w) {
  if (w.size() < 3 || w.size() > 4) return false;
  const char a = w[w.size() - 3], b = w[w.size() - 2], c = w[w.size() - 1];
  return !IsVowel(a) && IsVowel(b) && !IsVowel(c) && c != 'w' && c != 'x' && c != 'y';
}

bool EndsConsonantY(absl::string_view w) { return w.size() >= 2 && w.back() == 'y' && !IsVowel(w[w.size() - 2]); }

// A final e that is not sounded on its own: wave -> waving (but see -> seeing, hoe -> hoeing).
bool SilentE(absl::string_view w) {
  return w.size() >= 3 && w.back() == 'e' && !absl::EndsWith(w, "ee") && !absl::EndsWith(w, "oe") &&
         !absl::EndsWith(w, "ye");
}

// The irregular verbs of movement and everyday prompts, whose regular forms ("gos",
// "haves", "runned") would otherwise enter the vocabulary through paraphrases.
struct Irregular {
  const char *lemma, *third_person, *past;
};
constexpr Irregular kIrregular[] = {
    {"be", "is", "was"},         {"have", "has", "had"},       {"do", "does", "did"},
    {"go", "goes", "went"},      {"run", "runs", "ran"},       {"sit", "sits", "sat"},
    {"stand", "stands", "stood"}, {"get", "gets", "got"},       {"throw", "throws", "threw"},
    {"make", "makes", "made"},   {"take", "takes", "took"},    {"come", "comes", "came"},
    {"fall", "falls", "fell"},   {"rise", "rises", "rose"},    {"arise", "arises", "arose"},
    {"leap", "leaps", "leapt"},  {"spring", "springs", "sprang"}, {"fling", "flings", "flung"},
    {"swing", "swings", "swung"}, {"lie", "lies", "lay"},      {"creep", "creeps", "crept"},
    {"stride", "strides", "strode"}, {"shake", "shakes", "shook"}, {"strike", "strikes", "struck"},
    {"hold", "holds", "held"},   {"bend", "bends", "bent"},    {"lead", "leads", "led"},
    {"set", "sets", "set"},      {"put", "puts", "put"},       {"hit", "hits", "hit"},
};

const Irregular* FindIrregular(absl::string_view lemma) {
  for (const Irregular& v : kIrregular) {
    if (lemma == v.lemma) return &v;
  }
  return nullptr;
}

}  // namespace

std::string Inflect(absl::string_view lemma, Inflection how) {
  const std::string w(lemma);
  const Irregular* irregular = FindIrregular(w);
  switch (how) {
    case Inflection::kThirdPerson:
      if (irregular != nullptr) return irregular->third_person;
      // go -> goes, echo -> echoes
      if ((absl::EndsWith(w, "o") && w.size() >= 2 && !IsVowel(w[w.size() - 2])) || absl::EndsWith(w, "s") || absl::EndsWith(w, "x") || absl::EndsWith(w, "z") || absl::EndsWith(w, "ch") ||
          absl::EndsWith(w, "sh")) {
        return w + "es";
      }
      if (EndsConsonantY(w)) return w.substr(0, w.size() - 1) + "ies";
      return w + "s";
    case Inflection::kGerund:
      if (absl::EndsWith(w, "ie")) return w.substr(0, w.size() - 2) + "ying";
      if (SilentE(w)) return w.substr(0, w.size() - 1) + "ing";
      if (DoublesFinalConsonant(w)) return absl::StrCat(w, std::string(1, w.back()), "ing");
      return w + "ing";
    case Inflection::kPast:
      if (irregular != nullptr) return irregular->past;
      if (absl::EndsWith(w, "e")) return w + "d";
      if (EndsConsonantY(w)) return w.substr(0, w.size() - 1) + "ied";
      if (DoublesFinalConsonant(w)) return absl::StrCat(w, std::string(1, w.back()), "ed");
      return w + "ed";
    case Inflection::kNone:
    case Inflection::kOther:
      return w;
  }
  return w;
}

Inflection InflectionOf(absl::string_view word, absl::string_view lemma) {
  if (word == lemma) return Inflection::kNone;
  for (Inflection how : {Inflection::kThirdPerson, Inflection::kGerund, Inflection::kPast}) {
    if (Inflect(lemma, how) == word) return how;
  }
  return Inflection::kOther;
}

}  // namespace smd
