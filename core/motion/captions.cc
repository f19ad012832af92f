#include "core/motion/captions.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "absl/strings/str_cat.h"

namespace smd {
namespace {

// Deterministic picks from mt19937's raw output (see procedural_motion.cc).
class Picker {
 public:
  explicit Picker(uint32_t seed) : rng_(seed) {}
  template <typename T>
  const T& One(const std::vector<T>& items) { return items[rng_() % items.size()]; }
  uint32_t Next() { return rng_(); }

 private:
  std::mt19937 rng_;
};

struct Voice {
  std::vector<std::string> nouns;  // "a person", ...
  std::string possessive;          // "his", "her", "their"
};

Voice MakeVoice(const CaptionFacts& f) {
  if (f.has_sex && f.sex >= 0.5f) return {{"a woman", "a person", "someone", "the woman"}, "her"};
  if (f.has_sex && f.sex <= -0.4f) return {{"a man", "a person", "someone", "the man"}, "his"};
  return {{"a person", "someone", "the person", "a human"}, "their"};
}

std::string Times(int n) {
  switch (n) {
    case 1: return "once";
    case 2: return "twice";
    case 3: return "three times";
    default: return absl::StrCat(n, " times");
  }
}

std::string Number(int n) {
  static const char* kWords[] = {"zero", "one", "two", "three", "four", "five", "six",
                                 "seven", "eight", "nine", "ten"};
  return n >= 0 && n <= 10 ? kWords[n] : absl::StrCat(n);
}

std::string SideWord(Side s) { return s == Side::kLeft ? "left" : "right"; }

// Turn phrases: empty if the path is straight.
struct TurnPhrases {
  bool straight = true, circle = false;
  std::string dir;  // "left" / "right"
};

TurnPhrases Turn(const MotionVariation& v) {
  TurnPhrases t;
  if (std::abs(v.turn) < 0.5f) return t;
  t.straight = false;
  t.circle = std::abs(v.turn) > 4.0f;
  t.dir = v.turn > 0 ? "left" : "right";
  return t;
}

void Locomotion(const CaptionFacts& f, const Voice& voice, std::vector<std::string>* out) {
  const MotionVariation& v = f.variation;
  const bool run = f.action == Action::kRun;
  const bool crawl = f.action == Action::kCrawl;
  std::vector<std::string> verbs;  // third person singular
  std::string adverb;
  if (crawl) {
    verbs = {"crawls", "crawls on hands and knees", "moves on all fours"};
    adverb = v.speed < 0.85f ? "slowly" : (v.speed > 1.15f ? "quickly" : "");
  } else if (run) {
    if (v.speed < 0.85f) {
      verbs = {"jogs", "runs at an easy pace", "jogs lightly"};
    } else if (v.speed > 1.3f) {
      verbs = {"sprints", "runs fast", "dashes"};
    } else {
      verbs = {"runs", "jogs", "runs steadily"};
    }
  } else {
    if (v.speed < 0.75f) {
      verbs = {"walks slowly", "strolls", "walks leisurely", "ambles"};
    } else if (v.speed > 1.2f) {
      verbs = {"walks quickly", "walks briskly", "strides", "paces quickly"};
    } else {
      verbs = {"walks", "walks at a normal pace", "steps"};
    }
  }
  const TurnPhrases turn = Turn(v);
  std::vector<std::string> paths;
  if (turn.straight) {
    paths = {"forward", "straight ahead", "in a straight line", "forwards"};
  } else if (turn.circle) {
    paths = {absl::StrCat("in a circle to the ", turn.dir),
             absl::StrCat("around in a circle, turning ", turn.dir),
             absl::StrCat("in a circle towards the ", turn.dir)};
  } else {
    paths = {absl::StrCat("forward, then turns ", turn.dir),
             absl::StrCat("forward and turns to the ", turn.dir),
             absl::StrCat("and curves to the ", turn.dir),
             absl::StrCat("ahead before veering ", turn.dir)};
  }
  std::string start, stop;
  if (v.start_from_rest) start = run ? "starts running from a standstill and " : "starts from standing and ";
  if (v.stop_at_end) stop = ", then comes to a stop";
  for (const std::string& noun : voice.nouns) {
    for (size_t i = 0; i < verbs.size(); ++i) {
      for (size_t j = 0; j < paths.size(); ++j) {
        std::string verb = verbs[i];
        if (!adverb.empty() && (i + j) % 2 == 0) verb = absl::StrCat(verb, " ", adverb);
        std::string s = absl::StrCat(noun, " ", (i + j) % 2 == 0 ? start : "", verb, " ",
                                     paths[j], stop);
        if (!v.start_from_rest || (i + j) % 2 == 0) {
          out->push_back(s);
        } else {
          out->push_back(absl::StrCat(noun, " ", verb, " ", paths[j],
                                      v.start_from_rest ? " after standing still" : "", stop));
        }
      }
    }
  }
}

void InPlace(const CaptionFacts& f, const Voice& voice, std::vector<std::string>* out) {
  const MotionVariation& v = f.variation;
  const std::string& his = voice.possessive;
  const std::string side = SideWord(v.side);
  const int n = std::max(1, v.repetitions);
  std::vector<std::string> preds;
  switch (f.action) {
    case Action::kJump: {
      const std::string where = v.travel > 0.05f ? "forward" : "in place";
      preds = {absl::StrCat("jumps ", where, " ", Times(n)),
               absl::StrCat("jumps ", Times(n), " ", where),
               absl::StrCat("hops ", where, " ", Times(n), " with both feet"),
               absl::StrCat("crouches and jumps ", where, n > 1 ? " repeatedly" : ""),
               absl::StrCat("leaps ", v.travel > 0.05f ? "forward " : "up ", Times(n))};
      break;
    }
    case Action::kSitDownStandUp:
      if (v.return_to_start) {
        preds = {"sits down and stands back up", "sits down on a chair, then gets up again",
                 "takes a seat and then stands up", "lowers into a chair and rises again",
                 "sits down for a moment before standing up"};
      } else {
        preds = {"sits down", "sits down on a chair", "takes a seat",
                 "lowers into a chair and stays seated", "sits down slowly"};
      }
      break;
    case Action::kStretch:
      preds = {absl::StrCat("stretches ", his, " arms above ", his, " head"),
               absl::StrCat("raises ", his, " arms overhead and stretches"),
               absl::StrCat("stretches ", n > 1 ? Times(n) : "", n > 1 ? ", " : "",
                            "reaching up high"),
               "does an overhead stretch, leaning from side to side",
               absl::StrCat("reaches up and stretches ", his, " body")};
      break;
    case Action::kThrow:
      preds = {absl::StrCat("throws a ball with ", his, " ", side, " hand"),
               absl::StrCat("throws something overhand with the ", side, " arm"),
               absl::StrCat("winds up and throws with ", his, " ", side, " hand",
                            n > 1 ? absl::StrCat(", ", Times(n)) : ""),
               absl::StrCat("throws an object forward using ", his, " ", side, " arm"),
               absl::StrCat("pitches a ball ", Times(n), " with the ", side, " hand")};
      break;
    case Action::kKick:
      preds = {absl::StrCat("kicks with ", his, " ", side, " leg"),
               absl::StrCat("kicks forward with the ", side, " foot ", Times(n)),
               absl::StrCat("does ", Number(n), " kick", n > 1 ? "s" : "", " with ", his, " ",
                            side, " leg"),
               absl::StrCat("swings ", his, " ", side, " leg forward in a kick"),
               absl::StrCat("kicks the air with the ", side, " foot")};
      break;
    case Action::kWave:
      if (v.both_sides) {
        preds = {"waves with both hands", "waves both arms above the head",
                 absl::StrCat("raises both hands and waves ", his, " greeting"),
                 "waves hello using both hands", "greets someone, waving with both arms"};
      } else {
        preds = {absl::StrCat("waves with ", his, " ", side, " hand"),
                 absl::StrCat("raises the ", side, " hand and waves"),
                 absl::StrCat("waves hello using ", his, " ", side, " arm"),
                 absl::StrCat("greets someone by waving the ", side, " hand"),
                 absl::StrCat("lifts ", his, " ", side, " arm and waves")};
      }
      break;
    case Action::kJumpingJacks:
      preds = {absl::StrCat("does ", Number(n), " jumping jacks"),
               "does jumping jacks", absl::StrCat("performs ", Number(n), " jumping jacks"),
               "does jumping jacks, spreading arms and legs and bringing them back together",
               absl::StrCat("does jumping jacks, ", Times(n))};
      break;
    default:
      break;
  }
  for (const std::string& noun : voice.nouns) {
    for (const std::string& p : preds) out->push_back(absl::StrCat(noun, " ", p));
  }
}

}  // namespace

const std::vector<std::string>& ActionVerbStems(Action action) {
  static const std::vector<std::vector<std::string>>* stems =
      new std::vector<std::vector<std::string>>{
          {"walk", "stroll", "ambl", "stride", "pace", "step"},
          {"run", "jog", "sprint", "dash"},
          {"jump", "hop", "leap"},
          {"sit", "seat", "chair"},
          {"stretch"},
          {"throw", "pitch"},
          {"kick"},
          {"wav"},
          {"crawl", "all fours"},
          {"jumping jack"}};
  return (*stems)[static_cast<int>(action)];
}

std::vector<std::string> GenerateActionCaptions(Action action, uint32_t seed, int count) {
  // Predicates true of every clip of the action, with the neutral voice's nouns.
  static const std::vector<std::vector<std::string>>* predicates =
      new std::vector<std::vector<std::string>>{
          {"walks", "is walking", "takes some steps"},
          {"runs", "jogs", "is running"},
          {"jumps", "hops", "leaps"},
          {"sits down", "sits", "takes a seat"},
          {"stretches", "does a stretch", "stretches out"},
          {"throws", "throws something", "makes a throw"},
          {"kicks", "does a kick", "kicks out with a leg"},
          {"waves", "waves a hand", "makes a waving gesture"},
          {"crawls", "crawls on the ground", "moves on all fours"},
          {"does jumping jacks", "performs jumping jacks", "does some jumping jacks"}};
  const Voice voice = MakeVoice(CaptionFacts{});
  std::vector<std::string> pool;
  for (const std::string& noun : voice.nouns) {
    for (const std::string& p : (*predicates)[static_cast<int>(action)]) {
      pool.push_back(absl::StrCat(noun, " ", p));
    }
  }
  // The same shuffle as GenerateCaptions'.
  Picker pick(seed * 747796405u + 2891336453u);
  for (size_t i = pool.size(); i > 1; --i) std::swap(pool[i - 1], pool[pick.Next() % i]);
  if (static_cast<int>(pool.size()) > count) pool.resize(static_cast<size_t>(std::max(count, 0)));
  return pool;
}

std::vector<std::string> GenerateCaptions(const CaptionFacts& facts, uint32_t seed, int count) {
  const Voice voice = MakeVoice(facts);
  std::vector<std::string> pool;
  if (facts.action == Action::kWalk || facts.action == Action::kRun ||
      facts.action == Action::kCrawl) {
    Locomotion(facts, voice, &pool);
  } else {
    InPlace(facts, voice, &pool);
  }
  // Deterministic Fisher-Yates on raw mt19937 output, then the first `count` distinct
  // captions, preferring different opening nouns for variety.
  Picker pick(seed * 747796405u + 2891336453u);
  for (size_t i = pool.size(); i > 1; --i) std::swap(pool[i - 1], pool[pick.Next() % i]);
  std::vector<std::string> out;
  for (const std::string& s : pool) {
    if (static_cast<int>(out.size()) >= count) break;
    if (std::find(out.begin(), out.end(), s) == out.end()) out.push_back(s);
  }
  return out;
}

}  // namespace smd
