#include "server/embedding_cache.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

namespace smd::server {
namespace {

TEST(EmbeddingCache, EvictsTheLeastRecentlyUsed) {
  EmbeddingCache cache(2);
  cache.Put("a", torch::ones({2}));
  cache.Put("b", torch::zeros({2}));
  ASSERT_TRUE(cache.Get("a").has_value());  // a is now the most recent
  cache.Put("c", torch::full({2}, 3.0f));   // evicts b
  EXPECT_FALSE(cache.Get("b").has_value());
  EXPECT_TRUE(torch::equal(*cache.Get("a"), torch::ones({2})));
  EXPECT_TRUE(cache.Get("c").has_value());
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_EQ(cache.hits(), 3u);
  EXPECT_EQ(cache.misses(), 1u);
}

TEST(EmbeddingCache, KeysFollowContentAndKind) {
  EXPECT_EQ(EmbeddingCache::Key("text", "walk"), EmbeddingCache::Key("text", "walk"));
  EXPECT_NE(EmbeddingCache::Key("text", "walk"), EmbeddingCache::Key("text", "walks"));
  EXPECT_NE(EmbeddingCache::Key("text", "walk"), EmbeddingCache::Key("action", "walk"));
}

}  // namespace
}  // namespace smd::server
