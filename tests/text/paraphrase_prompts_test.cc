// The paraphrase list (tests/text/paraphrase-prompts.tsv) that `smd eval motion --prompts`
// scores a model's open-vocabulary prompts with (docs/EVAL.md): it must be a fair test, so
// none of its prompts is a sentence the procedural caption generator writes, every action
// has its share, and every prompt means something to the bundled model once WordNet has
// mapped its words (the server would serve each one).
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "core/model/model_bundle.h"
#include "core/motion/captions.h"
#include "core/motion/procedural_motion.h"
#include "tests/testing/wordnet.h"

namespace smd {
namespace {

struct Paraphrase {
  std::string action, prompt;
};

std::vector<Paraphrase> ReadList() {
  std::ifstream in(std::string(SMD_SOURCE_DIR) + "/tests/text/paraphrase-prompts.tsv");
  std::vector<Paraphrase> out;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> parts = absl::StrSplit(line, '\t');
    if (parts.size() != 2) {
      ADD_FAILURE() << "not ACTION<TAB>PROMPT: " << line;
      continue;
    }
    out.push_back({parts[0], parts[1]});
  }
  return out;
}

// Many of the generator's captions for every action: all voices, many variations.
std::set<std::string> ProceduralCaptions() {
  std::set<std::string> out;
  for (const std::string& name : ActionNames()) {
    const Action action = *ParseAction(name);
    for (uint32_t seed = 0; seed < 200; ++seed) {
      for (float sex : {-1.0f, 0.0f, 1.0f}) {
        CaptionFacts facts{action, SampleVariation(action, seed)};
        facts.has_sex = sex != 0;
        facts.sex = sex;
        for (std::string& c : GenerateCaptions(facts, seed, 64)) out.insert(std::move(c));
      }
    }
  }
  return out;
}

TEST(ParaphrasePrompts, AtLeastSixtyForTheTenActionsAndNoneIsAProceduralCaption) {
  const std::vector<Paraphrase> list = ReadList();
  EXPECT_GE(list.size(), 60u);
  std::map<std::string, int> per_action;
  for (const Paraphrase& p : list) ++per_action[p.action];
  for (const std::string& name : ActionNames()) EXPECT_GE(per_action[name], 6) << name;
  EXPECT_EQ(per_action.size(), ActionNames().size()) << "an action name that is not the generator's";

  const std::set<std::string> captions = ProceduralCaptions();
  ASSERT_GT(captions.size(), 1000u);
  std::set<std::string> seen;
  for (const Paraphrase& p : list) {
    EXPECT_EQ(captions.count(p.prompt), 0u) << "a procedural caption: " << p.prompt;
    EXPECT_TRUE(seen.insert(p.prompt).second) << "twice: " << p.prompt;
  }
}

TEST(ParaphrasePrompts, EveryPromptMeansSomethingToTheBundledModelThroughWordNet) {
  SMD_WORDNET_OR_SKIP(wordnet);
  absl::StatusOr<ModelBundle> bundle =
      LoadModelBundle(std::string(SMD_SOURCE_DIR) + "/models/smd-default.smdmodel", torch::kCPU);
  ASSERT_TRUE(bundle.ok()) << bundle.status();
  ASSERT_NE(bundle->prompt_mapper, nullptr);
  int mapped_prompts = 0;
  for (const Paraphrase& p : ReadList()) {
    const MappedPrompt m = bundle->prompt_mapper->Map(p.prompt);
    EXPECT_GT(m.known_words, 0) << p.prompt;
    mapped_prompts += !m.mapped.empty();
    // The mapping, for reading beside the evaluator's report (docs/EVAL.md).
    std::printf("%-18s %-62s -> %s%s%s\n", p.action.c_str(), p.prompt.c_str(), m.text.c_str(),
                m.unmapped.empty() ? "" : "   unknown: ", absl::StrJoin(m.unmapped, ", ").c_str());
  }
  // Most prompts need WordNet: the list is about words the captions do not use.
  EXPECT_GT(mapped_prompts, 40);
}

}  // namespace
}  // namespace smd
