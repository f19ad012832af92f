// Princeton WordNet 3.0 (Debian's wordnet-base database, read through wordnet-dev's
// libwordnet): the dictionary forms of a word and the words near it in meaning, which
// PromptMapper (core/text/prompt_mapper.h) uses to map a prompt's unknown words onto a
// model's vocabulary.
//
//   SMD_ASSIGN_OR_RETURN(const WordNet* wn, WordNet::Open());
//   wn->BaseForms("strolling");          // {"stroll"}
//   wn->Neighbourhood("sprints", 2);     // sprint (hops 0), dash (0), run (1), ...
//
// libwordnet keeps its open files and search buffers in globals, so there is one database
// per process and every call into it holds one process-wide lock: calls are safe from any
// thread, one at a time.
#ifndef SMD_CORE_TEXT_WORDNET_H_
#define SMD_CORE_TEXT_WORDNET_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace smd {

enum class WordNetPos { kNoun = 1, kVerb = 2, kAdjective = 3, kAdverb = 4 };

// "noun", "verb", "adjective", "adverb".
const char* WordNetPosName(WordNetPos pos);

// A word reached from another through WordNet's relations.
struct RelatedWord {
  std::string word;  // lower case; a phrasal verb gives its verb ("run away": "run")
  WordNetPos pos;
  WordNetPos from;       // the part of speech of the word's sense it was reached from
  int hops = 0;          // 0: a synonym (the same sense); each relation followed adds 1
  std::string relation;  // how it was reached: "synonym", "hypernym", "derived form", ...
};

class WordNet {
 public:
  // The database in `dir` (its index.* and data.* files). Empty: $WNSEARCHDIR, else
  // Debian's /usr/share/wordnet. NOT_FOUND naming the folder when it holds no database.
  // The first successful call fixes the folder for the process: a later call with another
  // folder is FAILED_PRECONDITION (libwordnet cannot hold two).
  static absl::StatusOr<const WordNet*> Open(const std::string& dir = "");

  // The folder the database was read from.
  const std::string& dir() const { return dir_; }

  // The word's dictionary forms in every part of speech that has it, the word itself
  // first where WordNet lists it ("jumped" -> "jump"; "running" -> "running", "run").
  // Lower case; empty for a word WordNet does not know.
  std::vector<std::string> BaseForms(absl::string_view word) const;
  // The same in one part of speech ("walks": walk as a verb, and as a noun's plural).
  std::vector<std::string> BaseForms(absl::string_view word, WordNetPos pos) const;

  // The words within `max_hops` relations of the word's common senses (its first, and
  // those its sense-tagged corpus has seen) in its common parts of speech (used at least a
  // quarter as much as the most used, a verb's use counted four times), nearest first; at
  // the same distance, the most used part of speech and the most frequent senses first.
  // The relations followed are the ones that keep the
  // meaning: hypernym (and instance-of), similar-to, verb group, and the lexical links
  // derived form, pertainym and participle. Each word is listed once per part of speech,
  // at its first reach.
  std::vector<RelatedWord> Neighbourhood(absl::string_view word, int max_hops) const;

  // Single words that can stand for the dictionary form `lemma` in a sentence, for
  // paraphrasing captions: the synonyms of its `senses` most frequent senses in its most
  // used part of speech, then the words one step more specific (hyponyms: "walk" ->
  // "stroll", "march", "hike", ...). Dictionary forms, lower case, without `lemma`; empty
  // for a word WordNet does not know.
  std::vector<std::string> Alternatives(absl::string_view lemma, int senses) const;

 private:
  explicit WordNet(std::string dir) : dir_(std::move(dir)) {}
  std::string dir_;
};

}  // namespace smd

#endif  // SMD_CORE_TEXT_WORDNET_H_
