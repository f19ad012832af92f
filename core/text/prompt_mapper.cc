#include "core/text/prompt_mapper.h"

#include <algorithm>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/text/inflection.h"

namespace smd {
namespace {

// Grammar, not meaning: WordNet lists some of these as content words ("a": vitamin A,
// "he": helium, "then": that time), which would map them onto nonsense.
const std::unordered_set<std::string>& FunctionWords() {
  static const auto* words = new std::unordered_set<std::string>{
      "a", "an", "the", "this", "that", "these", "those", "some", "any", "each", "every", "no",
      "i", "me", "my", "you", "your", "he", "him", "his", "she", "her", "hers", "it", "its",
      "we", "us", "our", "they", "them", "their", "someone", "somebody", "one", "ones",
      "is", "are", "was", "were", "be", "been", "being", "am", "do", "does", "did", "has",
      "have", "had", "will", "would", "can", "could", "shall", "should", "may", "might", "must",
      "and", "or", "but", "nor", "so", "yet", "if", "then", "than", "as", "while", "when",
      "of", "to", "in", "on", "at", "by", "for", "from", "with", "into", "onto", "about",
      "there", "here", "not", "very", "just", "also", "too", "who", "which", "what", "s", "t"};
  return *words;
}

}  // namespace

bool PromptMapper::IsFunctionWord(absl::string_view word) { return FunctionWords().count(std::string(word)) > 0; }

namespace {

std::string Key(const std::string& lemma, WordNetPos pos) { return absl::StrCat(lemma, "/", WordNetPosName(pos)); }

// Whether a word reached in WordNet may stand for the prompt's word. Within the word's own
// part of speech: a verb within two relations ("bolts" -> run away -> run), a noun,
// adjective or adverb within one, since their hypernyms soon leave the meaning ("floor" ->
// surface -> ...). Across parts of speech only an agent noun's verb ("runner" -> run).
bool MayStandFor(const RelatedWord& r) {
  if (r.pos == r.from) return r.hops <= (r.from == WordNetPos::kVerb ? 2 : 1);
  return r.from == WordNetPos::kNoun && r.pos == WordNetPos::kVerb && r.hops == 1 && r.relation == "derived form";
}

}  // namespace

PromptMapper::PromptMapper(const TextVocabulary& vocabulary, const WordNet* wordnet, LemmaIndex index)
    : wordnet_(wordnet), known_(vocabulary.words().begin(), vocabulary.words().end()), by_lemma_(std::move(index)) {}

PromptMapper::PromptMapper(const TextVocabulary& vocabulary, const WordNet* wordnet) : wordnet_(wordnet) {
  // words() is in descending caption frequency, so the first word with a given dictionary
  // form is the one the captions use most; for a verb, its third person is preferred,
  // the form the captions' verbs take ("paces" over the noun-like "pace").
  std::unordered_set<std::string> third_person;
  for (const std::string& word : vocabulary.words()) {
    known_.insert(word);
    if (IsFunctionWord(word) || wordnet_ == nullptr) continue;
    for (WordNetPos pos : {WordNetPos::kNoun, WordNetPos::kVerb, WordNetPos::kAdjective, WordNetPos::kAdverb}) {
      for (const std::string& lemma : wordnet_->BaseForms(word, pos)) {
        const std::string key = Key(lemma, pos);
        const bool third = pos == WordNetPos::kVerb && InflectionOf(word, lemma) == Inflection::kThirdPerson;
        auto [it, inserted] = by_lemma_.emplace(key, word);
        if (!inserted && third && third_person.count(key) == 0) it->second = word;
        if (third) third_person.insert(key);
      }
    }
  }
}

std::optional<WordMapping> PromptMapper::Find(const std::string& word) const {
  if (wordnet_ == nullptr || IsFunctionWord(word)) return std::nullopt;
  for (const RelatedWord& related : wordnet_->Neighbourhood(word, kMaxHops)) {
    if (!MayStandFor(related)) continue;
    auto hit = by_lemma_.find(Key(related.word, related.pos));
    if (hit != by_lemma_.end()) return WordMapping{word, hit->second, related.relation};
  }
  return std::nullopt;
}

MappedPrompt PromptMapper::Map(absl::string_view text) const {
  MappedPrompt out;
  std::vector<std::string> words;
  for (std::string& token : TokenizeCaption(text)) {
    if (known_.count(token) > 0) {
      ++out.known_words;
      words.push_back(std::move(token));
      continue;
    }
    auto seen = std::find_if(out.mapped.begin(), out.mapped.end(), [&](const WordMapping& m) { return m.word == token; });
    if (seen != out.mapped.end()) {
      ++out.known_words;
      words.push_back(seen->known);
      continue;
    }
    const bool failed_before = std::find(out.unmapped.begin(), out.unmapped.end(), token) != out.unmapped.end();
    std::optional<WordMapping> mapping = failed_before ? std::nullopt : Find(token);
    if (mapping.has_value()) {
      ++out.known_words;
      words.push_back(mapping->known);
      out.mapped.push_back(*std::move(mapping));
    } else {
      // A grammar word the captions lack ("is", "he") means nothing to lose.
      if (!failed_before && !IsFunctionWord(token)) out.unmapped.push_back(token);
      words.push_back(std::move(token));
    }
  }
  out.text = absl::StrJoin(words, " ");
  return out;
}

std::string PromptMapper::DescribeMappings(const std::vector<WordMapping>& mapped) {
  std::string out;
  for (const WordMapping& m : mapped) {
    absl::StrAppend(&out, out.empty() ? "" : ", ", "\"", m.word, "\" -> \"", m.known, "\" (", m.relation, ")");
  }
  return out;
}

}  // namespace smd
