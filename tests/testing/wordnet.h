// WordNet's database in tests: it is a package (wordnet-base), installed by
// scripts/install-deps.sh. Missing in CI (CI=true) fails the test; elsewhere it is skipped.
//
//   TEST(PromptMapper, Maps) {
//     SMD_WORDNET_OR_SKIP(wordnet);   // const WordNet* wordnet
//     ...
//   }
#ifndef SMD_TESTS_TESTING_WORDNET_H_
#define SMD_TESTS_TESTING_WORDNET_H_

#include <gtest/gtest.h>

#include "core/text/wordnet.h"
#include "tests/testing/shared_data.h"

#define SMD_WORDNET_OR_SKIP(var)                                                      \
  absl::StatusOr<const ::smd::WordNet*> var##_or = ::smd::WordNet::Open();            \
  if (!var##_or.ok()) {                                                               \
    if (::smd::testing::InCi()) FAIL() << var##_or.status();                          \
    GTEST_SKIP() << "WordNet is not installed (skipping): " << var##_or.status();     \
  }                                                                                   \
  [[maybe_unused]] const ::smd::WordNet* var = *var##_or

#endif  // SMD_TESTS_TESTING_WORDNET_H_
