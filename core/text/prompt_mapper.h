// Open-vocabulary prompts for a model that knows only the words of its training captions:
// each word of a prompt that the model does not know is replaced by the nearest word it
// does know in WordNet (core/text/wordnet.h): a dictionary form ("jumped" -> "jumps"), a
// synonym, a derived form, a hypernym ("saunters" -> "walks", "bolts" -> "runs",
// "tosses" -> "throws"), in the same part of speech: a verb within two relations, other
// words within one, and an agent noun onto its verb ("runner" -> "runs"). Words that are
// only grammar (articles, pronouns, auxiliaries, prepositions) are never mapped and never
// mapped onto.
//
//   PromptMapper mapper(bundle.vocabulary, wordnet);
//   MappedPrompt m = mapper.Map("a woman strolls");
//   m.text        // "a woman walks"  (if the model knows "walks" but not "strolls")
//   m.mapped      // {{"strolls", "walks", "hypernym"}}
//   m.unmapped    // words that map onto nothing ("woman" if no relative is known)
//
// Thread-safe (WordNet serialises its own calls); the vocabulary is copied.
#ifndef SMD_CORE_TEXT_PROMPT_MAPPER_H_
#define SMD_CORE_TEXT_PROMPT_MAPPER_H_

#include <map>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "absl/strings/string_view.h"
#include "core/model/text_vocabulary.h"
#include "core/text/wordnet.h"

namespace smd {

struct WordMapping {
  std::string word;      // as the prompt has it (lower case)
  std::string known;     // the vocabulary's word it stands for
  std::string relation;  // WordNet's: "base form", "synonym", "hypernym", ...
};

struct MappedPrompt {
  std::string text;                    // the prompt's words, unknown ones replaced, space-separated
  std::vector<WordMapping> mapped;     // distinct, in order of first use
  std::vector<std::string> unmapped;   // unknown words that map onto nothing, distinct, in order;
                                       // grammar words are not listed
  int known_words = 0;                 // words of `text` the vocabulary knows (mapped ones included)
};

class PromptMapper {
 public:
  // How far a word may be from the one it is mapped onto, in WordNet relations. Two
  // reaches "sprints" -> sprint -> run and "pacing" -> pace -> walk; three starts to
  // wander ("old" -> ... -> "then").
  static constexpr int kMaxHops = 2;  // verbs; nouns, adjectives and adverbs 1

  // "lemma/part of speech" -> the vocabulary word that stands for it ("walk/verb" ->
  // "walks"): what the mapper maps onto.
  using LemmaIndex = std::map<std::string, std::string>;

  // Indexes the vocabulary through WordNet: a dictionary-form look-up per word and part of
  // speech, about 0.8 ms a word (1.2 s for a 1,500-word vocabulary). `wordnet` must outlive
  // the mapper; nullptr maps nothing (every unknown word stays).
  PromptMapper(const TextVocabulary& vocabulary, const WordNet* wordnet);
  // The same mapper from the index an earlier one built (lemma_index()) over the same
  // vocabulary and WordNet database, without the look-ups: a model bundle stores it, so
  // that loading one does not grow with its vocabulary. REQUIRES: every value of `index`
  // is a word of `vocabulary` (the bundle loader checks).
  PromptMapper(const TextVocabulary& vocabulary, const WordNet* wordnet, LemmaIndex index);

  const LemmaIndex& lemma_index() const { return by_lemma_; }

  MappedPrompt Map(absl::string_view text) const;

  // "\"strolls\" -> \"walks\" (hypernym), ..." for a warning; empty if nothing was mapped.
  static std::string DescribeMappings(const std::vector<WordMapping>& mapped);

  // True for the grammar words that are never mapped ("the", "is", "he", "with", ...).
  static bool IsFunctionWord(absl::string_view word);

 private:
  // The vocabulary's word for an unknown word, if WordNet leads to one.
  std::optional<WordMapping> Find(const std::string& word) const;

  const WordNet* wordnet_;
  std::unordered_set<std::string> known_;
  LemmaIndex by_lemma_;
};

}  // namespace smd

#endif  // SMD_CORE_TEXT_PROMPT_MAPPER_H_
