#include "server/embedding_cache.h"

#include <functional>
#include <string_view>

#include "absl/strings/str_cat.h"
#include "core/util/checksum.h"

namespace smd::server {

std::string EmbeddingCache::Key(absl::string_view kind, absl::string_view bytes) {
  const uint64_t hash = std::hash<std::string_view>{}(std::string_view(bytes.data(), bytes.size()));
  return absl::StrCat(kind, ":", hash, ":",
                      Crc32(bytes.data(), bytes.size()), ":", bytes.size());
}

std::optional<torch::Tensor> EmbeddingCache::Get(const std::string& key) {
  auto it = map_.find(key);
  if (it == map_.end()) {
    ++misses_;
    return std::nullopt;
  }
  ++hits_;
  order_.splice(order_.begin(), order_, it->second);
  return it->second->second;
}

void EmbeddingCache::Put(const std::string& key, torch::Tensor value) {
  if (capacity_ == 0) return;
  auto it = map_.find(key);
  if (it != map_.end()) {
    it->second->second = std::move(value);
    order_.splice(order_.begin(), order_, it->second);
    return;
  }
  order_.emplace_front(key, std::move(value));
  map_[key] = order_.begin();
  if (map_.size() > capacity_) {
    map_.erase(order_.back().first);
    order_.pop_back();
  }
}

}  // namespace smd::server
