#include "core/text/wordnet.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/testing/wordnet.h"

namespace smd {
namespace {

bool Has(const std::vector<std::string>& v, const std::string& w) { return std::find(v.begin(), v.end(), w) != v.end(); }

const RelatedWord* Find(const std::vector<RelatedWord>& v, const std::string& w) {
  auto it = std::find_if(v.begin(), v.end(), [&](const RelatedWord& r) { return r.word == w; });
  return it == v.end() ? nullptr : &*it;
}

TEST(WordNet, AFolderWithoutADatabaseIsNotFoundNamingIt) {
  absl::StatusOr<const WordNet*> wn = WordNet::Open("/nonexistent/wordnet");
  ASSERT_FALSE(wn.ok());
  EXPECT_EQ(wn.status().code(), absl::StatusCode::kNotFound);
  EXPECT_NE(wn.status().message().find("/nonexistent/wordnet"), std::string::npos) << wn.status();
}

TEST(WordNet, BaseFormsUndoInflection) {
  SMD_WORDNET_OR_SKIP(wn);
  EXPECT_TRUE(Has(wn->BaseForms("jumped"), "jump"));
  EXPECT_TRUE(Has(wn->BaseForms("strolling"), "stroll"));
  EXPECT_TRUE(Has(wn->BaseForms("Hops"), "hop"));
  const std::vector<std::string> running = wn->BaseForms("running");
  ASSERT_FALSE(running.empty());
  EXPECT_EQ(running.front(), "running");  // a dictionary word itself comes first
  EXPECT_TRUE(Has(running, "run"));
  EXPECT_TRUE(wn->BaseForms("xqzvv").empty());
}

TEST(WordNet, NeighbourhoodReachesHypernymsAndDerivedForms) {
  SMD_WORDNET_OR_SKIP(wn);
  const std::vector<RelatedWord> sprint = wn->Neighbourhood("sprints", 2);
  const RelatedWord* run = Find(sprint, "run");
  ASSERT_NE(run, nullptr);
  EXPECT_EQ(run->pos, WordNetPos::kVerb);
  EXPECT_GE(run->hops, 1);
  const RelatedWord* base = Find(sprint, "sprint");
  ASSERT_NE(base, nullptr);
  EXPECT_EQ(base->hops, 0);
  EXPECT_EQ(sprint.front().word, "sprint");  // nearest first

  EXPECT_NE(Find(wn->Neighbourhood("saunters", 2), "walk"), nullptr);
  // "runner" is a noun whose derived verb is "run".
  const std::vector<RelatedWord> runner = wn->Neighbourhood("runner", 1);
  auto run_verb = std::find_if(runner.begin(), runner.end(),
                               [](const RelatedWord& r) { return r.word == "run" && r.pos == WordNetPos::kVerb; });
  ASSERT_NE(run_verb, runner.end());
  EXPECT_EQ(run_verb->relation, "derived form");
  EXPECT_EQ(run_verb->from, WordNetPos::kNoun);
  // Fewer hops reach fewer words.
  EXPECT_LT(wn->Neighbourhood("sprints", 1).size(), sprint.size());
  EXPECT_TRUE(wn->Neighbourhood("xqzvv", 2).empty());
}

TEST(WordNet, OneDatabasePerProcess) {
  SMD_WORDNET_OR_SKIP(wn);
  absl::StatusOr<const WordNet*> again = WordNet::Open(wn->dir());
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ(*again, wn);
  // Another folder with a database in it cannot be opened beside the first.
  const std::filesystem::path copy = std::filesystem::temp_directory_path() / "smd-wordnet-copy";
  std::filesystem::create_directories(copy);
  for (const char* f : {"index.verb", "data.verb"}) {
    std::filesystem::copy_file(std::filesystem::path(wn->dir()) / f, copy / f,
                               std::filesystem::copy_options::overwrite_existing);
  }
  absl::StatusOr<const WordNet*> other = WordNet::Open(copy.string());
  EXPECT_EQ(other.status().code(), absl::StatusCode::kFailedPrecondition) << other.status();
  std::filesystem::remove_all(copy);
}

}  // namespace
}  // namespace smd
