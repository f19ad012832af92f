// A least-recently-used cache of condition embeddings keyed by content: game backends send
// the same characters and prompts again and again, and a shape embedding costs a spectral
// transform and an encoder forward per request. Thread-compatible: the ConditionEncoder
// uses it from its own thread only.
#ifndef SMD_SERVER_EMBEDDING_CACHE_H_
#define SMD_SERVER_EMBEDDING_CACHE_H_

#include <cstddef>
#include <list>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>

#include <torch/torch.h>

#include "absl/strings/string_view.h"

namespace smd::server {

class EmbeddingCache {
 public:
  explicit EmbeddingCache(size_t capacity) : capacity_(capacity) {}

  // A key for arbitrary content: kind + two independent 64- and 32-bit hashes of the
  // bytes + their length, so equal keys mean equal content in practice.
  static std::string Key(absl::string_view kind, absl::string_view bytes);

  std::optional<torch::Tensor> Get(const std::string& key);
  void Put(const std::string& key, torch::Tensor value);
  size_t size() const { return map_.size(); }
  size_t hits() const { return hits_; }
  size_t misses() const { return misses_; }

 private:
  using Entry = std::pair<std::string, torch::Tensor>;
  size_t capacity_;
  std::list<Entry> order_;  // most recent first
  std::unordered_map<std::string, std::list<Entry>::iterator> map_;
  size_t hits_ = 0, misses_ = 0;
};

}  // namespace smd::server

#endif  // SMD_SERVER_EMBEDDING_CACHE_H_
