#include "core/text/wordnet.h"

#include <wn.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>
#include <tuple>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace smd {
namespace {

// libwordnet's globals (open files, static result buffers) are guarded by this one lock.
std::mutex& WordNetLock() {
  static std::mutex lock;
  return lock;
}

// libwordnet reports errors by printing them; Open() says what went wrong instead.
int QuietMessage(char*) { return 0; }

constexpr std::array<WordNetPos, 4> kAllPos = {WordNetPos::kNoun, WordNetPos::kVerb, WordNetPos::kAdjective,
                                               WordNetPos::kAdverb};

struct SynsetDeleter {
  void operator()(Synset* s) const { free_synset(s); }
};
using SynsetHandle = std::unique_ptr<Synset, SynsetDeleter>;
struct IndexDeleter {
  void operator()(Index* i) const { free_index(i); }
};
using IndexHandle = std::unique_ptr<Index, IndexDeleter>;

// libwordnet takes mutable C strings; it never keeps them.
IndexHandle LookUp(const std::string& form, WordNetPos pos) {
  std::string buffer = form;
  return IndexHandle(index_lookup(buffer.data(), static_cast<int>(pos)));
}

// A synset word as a plain lower-case word: a phrasal verb ("run_away", "sit_down") gives
// its verb, adjective markers ("(p)") are dropped, and other collocations ("step_on_it",
// "jumping_jack") and words that are not letters (hyphens, digits) give nothing: their
// head word alone means something else.
std::string HeadWord(const char* raw, WordNetPos pos) {
  static const auto* particles = new std::set<std::string>{"up", "down", "away", "off", "out", "back",
                                                          "over", "around", "about", "along", "on", "in"};
  std::string word(raw);
  if (size_t paren = word.find('('); paren != std::string::npos) word.resize(paren);
  std::vector<std::string> parts = absl::StrSplit(word, '_', absl::SkipEmpty());
  if (parts.empty()) return "";
  if (parts.size() > 1 && (pos != WordNetPos::kVerb || parts.size() > 2 || particles->count(parts[1]) == 0)) {
    return "";
  }
  std::string head = parts.front();
  for (char& c : head) {
    if (!std::isalpha(static_cast<unsigned char>(c))) return "";
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return head;
}

// The dictionary forms of `word` in `pos`: the word itself if listed, then morphstr's.
std::vector<std::string> FormsIn(const std::string& word, WordNetPos pos) {
  std::vector<std::string> forms;
  if (LookUp(word, pos) != nullptr) forms.push_back(word);
  std::string buffer = word;
  for (char* form = morphstr(buffer.data(), static_cast<int>(pos)); form != nullptr;
       form = morphstr(nullptr, static_cast<int>(pos))) {
    std::string f(form);
    if (std::find(forms.begin(), forms.end(), f) == forms.end()) forms.push_back(f);
  }
  return forms;
}

// A multi-word or non-letter synset word gives nothing here (paraphrases stay single words).
std::string SingleWord(const char* raw) {
  std::string word(raw);
  if (size_t paren = word.find('('); paren != std::string::npos) word.resize(paren);
  for (char& c : word) {
    if (!std::isalpha(static_cast<unsigned char>(c))) return "";
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return word;
}

// How much the word is used in `pos`: the sense-tagged counts of its senses there.
int Usage(const std::string& word, WordNetPos pos) {
  int usage = 0;
  for (const std::string& form : FormsIn(word, pos)) {
    IndexHandle index = LookUp(form, pos);
    if (index == nullptr) continue;
    usage += 1;
    for (int sense = 1; sense <= index->off_cnt; ++sense) usage += GetTagcnt(index.get(), sense);
  }
  return usage;
}

// The senses a word is read in: its first, and the others that the tagged corpus has seen
// at least once. Rare senses lead astray ("rock" as a ship's sway, "boot" as starting a
// computer).
bool CommonSense(Index* index, int sense) { return sense == 0 || GetTagcnt(index, sense + 1) > 0; }

// The parts of speech the word is read in, most used first: those used at least a quarter
// as much as the most used one, a verb's use counted four times (prompts and captions
// describe actions: "boots" and "bolts" are verbs there, "floor" is not).
std::vector<std::pair<int, WordNetPos>> PartsOfSpeechByUse(const std::string& word) {
  std::vector<std::pair<int, WordNetPos>> by_use;
  for (WordNetPos pos : kAllPos) {
    const int usage = Usage(word, pos) * (pos == WordNetPos::kVerb ? 4 : 1);
    if (usage > 0) by_use.push_back({usage, pos});
  }
  std::stable_sort(by_use.begin(), by_use.end(), [](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first > b.first;
    return a.second == WordNetPos::kVerb && b.second != WordNetPos::kVerb;
  });
  while (!by_use.empty() && 4 * by_use.back().first < by_use.front().first) by_use.pop_back();
  return by_use;
}

const char* RelationName(int pointer) {
  switch (pointer) {
    case HYPERPTR: return "hypernym";
    case INSTANCE: return "instance of";
    case SIMPTR: return "similar";
    case VERBGROUP: return "verb group";
    case DERIVATION: return "derived form";
    case PERTPTR: return "pertainym";
    case PPLPTR: return "participle";
    default: return nullptr;  // not followed
  }
}

// A synset reached by the walk, and the word of it that was reached (-1: all of them,
// after a semantic relation). Lexical relations leave from that word only.
struct Node {
  WordNetPos from;  // the part of speech of the word's sense the walk started from
  WordNetPos pos;
  long offset;
  int word;
  const char* relation;
  bool lexical = false;  // reached by a lexical link: `word` is the one word reached
  std::string form;      // at hop 0: the word's dictionary form, whose index becomes `word`
};

}  // namespace

const char* WordNetPosName(WordNetPos pos) {
  switch (pos) {
    case WordNetPos::kNoun: return "noun";
    case WordNetPos::kVerb: return "verb";
    case WordNetPos::kAdjective: return "adjective";
    case WordNetPos::kAdverb: return "adverb";
  }
  return "?";
}

absl::StatusOr<const WordNet*> WordNet::Open(const std::string& dir) {
  std::string folder = dir;
  if (folder.empty()) {
    const char* env = std::getenv("WNSEARCHDIR");
    folder = env != nullptr && *env != '\0' ? env : "/usr/share/wordnet";
  }
  std::error_code ec;
  if (!std::filesystem::exists(std::filesystem::path(folder) / "index.verb", ec) ||
      !std::filesystem::exists(std::filesystem::path(folder) / "data.verb", ec)) {
    return absl::NotFoundError(absl::StrCat("WordNet: ", folder,
                                            " holds no WordNet database (index.verb, data.verb); install "
                                            "Debian's wordnet-base or set WNSEARCHDIR"));
  }
  std::lock_guard<std::mutex> hold(WordNetLock());
  static WordNet* opened = nullptr;
  if (opened != nullptr) {
    if (opened->dir_ == folder) return opened;
    return absl::FailedPreconditionError(absl::StrCat("WordNet: ", opened->dir_,
                                                      " is already open; one database per process, not also ", folder));
  }
  display_message = QuietMessage;
  // libwordnet reads its folder from WNSEARCHDIR only.
  setenv("WNSEARCHDIR", folder.c_str(), 1);
  if (wninit() != 0) return absl::NotFoundError(absl::StrCat("WordNet: cannot open the database in ", folder));
  opened = new WordNet(folder);  // process lifetime, as libwordnet's own state
  return opened;
}

std::vector<std::string> WordNet::BaseForms(absl::string_view word) const {
  const std::string w = absl::AsciiStrToLower(word);
  std::lock_guard<std::mutex> hold(WordNetLock());
  std::vector<std::string> forms;
  for (WordNetPos pos : kAllPos) {
    for (std::string& f : FormsIn(w, pos)) {
      if (std::find(forms.begin(), forms.end(), f) == forms.end()) forms.push_back(std::move(f));
    }
  }
  // The word itself first when it is a dictionary form in any part of speech.
  if (auto self = std::find(forms.begin(), forms.end(), w); self != forms.end()) std::rotate(forms.begin(), self, self + 1);
  return forms;
}

std::vector<std::string> WordNet::BaseForms(absl::string_view word, WordNetPos pos) const {
  const std::string w = absl::AsciiStrToLower(word);
  std::lock_guard<std::mutex> hold(WordNetLock());
  return FormsIn(w, pos);
}

std::vector<RelatedWord> WordNet::Neighbourhood(absl::string_view word, int max_hops) const {
  const std::string w = absl::AsciiStrToLower(word);
  std::lock_guard<std::mutex> hold(WordNetLock());

  const std::vector<std::pair<int, WordNetPos>> by_use = PartsOfSpeechByUse(w);

  std::vector<RelatedWord> out;
  std::set<std::string> listed;
  auto add = [&](const std::string& candidate, WordNetPos from, WordNetPos pos, int hops, const char* relation) {
    if (candidate.empty() || !listed.insert(absl::StrCat(candidate, "/", static_cast<int>(pos))).second) return;
    out.push_back({candidate, pos, from, hops, relation});
  };

  // Hop 0: the word's senses, most used part of speech and most frequent sense first.
  std::vector<Node> level;
  for (const auto& [usage, pos] : by_use) {
    for (const std::string& form : FormsIn(w, pos)) {
      add(form, pos, pos, 0, "base form");
      IndexHandle index = LookUp(form, pos);
      if (index == nullptr) continue;
      for (int sense = 0; sense < index->off_cnt; ++sense) {
        if (CommonSense(index.get(), sense)) {
          level.push_back({pos, pos, static_cast<long>(index->offset[sense]), -1, "synonym", false, form});
        }
      }
    }
  }

  std::set<std::tuple<int, int, long>> visited;
  for (int hops = 0; hops <= max_hops && !level.empty(); ++hops) {
    std::vector<Node> next;
    for (const Node& node : level) {
      if (!visited.insert({static_cast<int>(node.from), static_cast<int>(node.pos), node.offset}).second) continue;
      SynsetHandle s(read_synset(static_cast<int>(node.pos), node.offset, nullptr));
      if (s == nullptr) continue;
      // At hop 0, which word of the synset the form is, for its lexical links.
      int word = node.word;
      for (int i = 0; i < s->wcount && !node.form.empty(); ++i) {
        if (std::string(s->words[i]).find('_') == std::string::npos && HeadWord(s->words[i], node.pos) == node.form) {
          word = i;
        }
      }
      // A lexical link reaches one word, not its synonyms ("floor" is derived from the verb
      // floor, not from its synonym "ball over").
      for (int i = 0; i < s->wcount; ++i) {
        if (!node.lexical || i == word) add(HeadWord(s->words[i], node.pos), node.from, node.pos, hops, node.relation);
      }
      if (hops == max_hops) continue;
      for (int p = 0; p < s->ptrcount; ++p) {
        const char* relation = RelationName(s->ptrtyp[p]);
        if (relation == nullptr) continue;
        const bool lexical = s->pfrm[p] != 0;
        // A lexical link leaves from one word: follow it from the word reached.
        if (lexical && word >= 0 && s->pfrm[p] - 1 != word) continue;
        const int ppos = s->ppos[p];
        if (ppos < 1 || ppos > 4) continue;
        next.push_back({node.from, static_cast<WordNetPos>(ppos), s->ptroff[p], lexical ? s->pto[p] - 1 : -1, relation,
                        lexical});
      }
    }
    level = std::move(next);
  }
  return out;
}

std::vector<std::string> WordNet::Alternatives(absl::string_view lemma, int senses) const {
  const std::string w = absl::AsciiStrToLower(lemma);
  std::lock_guard<std::mutex> hold(WordNetLock());
  const std::vector<std::pair<int, WordNetPos>> by_use = PartsOfSpeechByUse(w);
  std::vector<std::string> out;
  if (by_use.empty()) return out;
  const WordNetPos pos = by_use.front().second;
  IndexHandle index = LookUp(w, pos);
  if (index == nullptr) return out;
  auto add = [&](const char* raw) {
    std::string word = SingleWord(raw);
    if (!word.empty() && word != w && std::find(out.begin(), out.end(), word) == out.end()) out.push_back(word);
  };
  std::vector<long> hyponyms;
  for (int sense = 0; sense < std::min(senses, index->off_cnt); ++sense) {
    SynsetHandle s(read_synset(static_cast<int>(pos), static_cast<long>(index->offset[sense]), nullptr));
    if (s == nullptr) continue;
    for (int i = 0; i < s->wcount; ++i) add(s->words[i]);
    for (int p = 0; p < s->ptrcount; ++p) {
      if (s->ptrtyp[p] == HYPOPTR && s->pfrm[p] == 0 && s->ppos[p] == static_cast<int>(pos)) {
        hyponyms.push_back(s->ptroff[p]);
      }
    }
  }
  for (long offset : hyponyms) {
    SynsetHandle s(read_synset(static_cast<int>(pos), offset, nullptr));
    if (s == nullptr) continue;
    for (int i = 0; i < s->wcount; ++i) add(s->words[i]);
  }
  return out;
}

}  // namespace smd
