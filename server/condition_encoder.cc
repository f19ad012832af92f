#include "server/condition_encoder.h"

#include <map>
#include <optional>
#include <functional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/model/motion_generator.h"
#include "core/util/torch_status.h"
#include "spdlog/spdlog.h"

namespace smd::server {
namespace {

// The distinct keys of one encoder's missing inputs, in first-seen order, and where each
// request's embedding will come from.
template <typename Input>
struct Missing {
  std::vector<std::string> keys;
  std::vector<Input> inputs;
  std::map<std::string, size_t> index;

  void Add(const std::string& key, const Input& input) {
    if (index.count(key) != 0) return;
    index[key] = keys.size();
    keys.push_back(key);
    inputs.push_back(input);
  }
};

// Embeds `missing` in one batched call; if that fails (one bad input), one at a time, so
// that only the requests with the bad input fail. Returns per key its embedding or error.
template <typename Input>
std::map<std::string, absl::StatusOr<torch::Tensor>> EmbedAll(
    const Missing<Input>& missing,
    const std::function<absl::StatusOr<torch::Tensor>(const std::vector<Input>&)>& embed) {
  std::map<std::string, absl::StatusOr<torch::Tensor>> out;
  if (missing.keys.empty()) return out;
  absl::StatusOr<torch::Tensor> batched = embed(missing.inputs);
  if (batched.ok() && batched->size(0) == static_cast<int64_t>(missing.keys.size())) {
    for (size_t i = 0; i < missing.keys.size(); ++i) out.emplace(missing.keys[i], (*batched)[static_cast<int64_t>(i)]);
    return out;
  }
  for (size_t i = 0; i < missing.keys.size(); ++i) {
    absl::StatusOr<torch::Tensor> alone = missing.keys.size() == 1 ? batched : embed({missing.inputs[i]});
    if (alone.ok()) {
      out.emplace(missing.keys[i], (*alone)[0]);
    } else {
      out.emplace(missing.keys[i], alone.status());
    }
  }
  return out;
}

}  // namespace

ConditionEncoder::ConditionEncoder(ModelBundle* bundle) : bundle_(bundle), thread_([this] { Loop(); }) {}

ConditionEncoder::~ConditionEncoder() {
  {
    absl::MutexLock lock(&mu_);
    stopping_ = true;
  }
  posted_.Signal();
  thread_.join();
}

void ConditionEncoder::Post(ConditionRequest request) {
  {
    absl::MutexLock lock(&mu_);
    pending_.push_back(std::move(request));
  }
  posted_.Signal();
}

void ConditionEncoder::Loop() {
  for (;;) {
    std::vector<ConditionRequest> batch;
    {
      absl::MutexLock lock(&mu_);
      while (pending_.empty() && !stopping_) posted_.Wait(&mu_);
      if (pending_.empty()) return;  // stopping, nothing left
      batch.swap(pending_);
    }
    // Encode never throws by contract; should LibTorch find a way, the requests it had not
    // answered yet end with INTERNAL instead of hanging.
    absl::Status s = TorchCall("condition encoding", [&] { Encode(batch); });
    if (s.ok()) continue;
    spdlog::error("condition encoder: {}", s.ToString());
    for (ConditionRequest& r : batch) {
      if (r.done) std::exchange(r.done, nullptr)(s);
    }
  }
}

void ConditionEncoder::Encode(std::vector<ConditionRequest>& batch) {
  MotionGenerator generator(bundle_);
  // Cache hits are taken first, so that the batch's own new entries cannot evict them.
  std::map<std::string, absl::StatusOr<torch::Tensor>> shape_z, dynamic_z;
  Missing<Vertices> shapes;
  Missing<std::string> texts, actions;
  for (const ConditionRequest& r : batch) {
    if (std::optional<torch::Tensor> hit = shapes_.Get(r.shape_key)) {
      shape_z.emplace(r.shape_key, *hit);
    } else {
      shapes.Add(r.shape_key, r.target);
    }
    if (std::optional<torch::Tensor> hit = conditions_.Get(r.dynamic_key)) {
      dynamic_z.emplace(r.dynamic_key, *hit);
    } else if (r.text.empty()) {
      actions.Add(r.dynamic_key, r.action);
    } else {
      texts.Add(r.dynamic_key, r.text);
    }
  }
  for (auto& [key, z] : EmbedAll<Vertices>(shapes, [&](const std::vector<Vertices>& v) { return generator.ShapeEmbeddings(v); })) {
    if (z.ok()) shapes_.Put(key, *z);
    shape_z.emplace(key, std::move(z));
  }
  for (auto* missing : {&texts, &actions}) {
    auto embed = [&](const std::vector<std::string>& inputs) {
      return missing == &texts ? generator.TextEmbeddings(inputs) : generator.ActionEmbeddings(inputs);
    };
    for (auto& [key, z] : EmbedAll<std::string>(*missing, embed)) {
      if (z.ok()) conditions_.Put(key, *z);
      dynamic_z.emplace(key, std::move(z));
    }
  }
  for (ConditionRequest& r : batch) {
    const absl::StatusOr<torch::Tensor>& shape = shape_z.at(r.shape_key);
    const absl::StatusOr<torch::Tensor>& dynamic = dynamic_z.at(r.dynamic_key);
    absl::StatusOr<ConditionEmbeddings> result = ConditionEmbeddings{};
    if (!shape.ok()) {
      result = shape.status();
    } else if (!dynamic.ok()) {
      result = dynamic.status();
    } else {
      result = ConditionEmbeddings{*shape, *dynamic};
    }
    auto done = std::exchange(r.done, nullptr);
    if (absl::Status s = TorchCall("condition callback", [&] { done(std::move(result)); }); !s.ok()) {
      spdlog::error("condition encoder: {}", s.ToString());
    }
  }
}

}  // namespace smd::server
