// The condition embeddings of GenerateMotion requests (the target body's shape embedding
// and the text's or action's), computed on a thread of their own so that a gRPC handler
// only validates and posts. Requests that arrive together are encoded together: each pass
// takes every request waiting, looks their bodies and conditions up in the caches, and
// embeds the distinct missing ones in one batched call per encoder (shape, text, action).
//
//   ConditionEncoder encoder(&bundle);
//   encoder.Post({.shape_key = ..., .target = spec.target, .text = spec.text,
//                 .done = [](absl::StatusOr<ConditionEmbeddings> z) { ... }});
//
// Threads: Post from any thread; `done` runs on the encoder's thread, exactly once per
// request, and must return quickly (it submits to the Scheduler).
#ifndef SMD_SERVER_CONDITION_ENCODER_H_
#define SMD_SERVER_CONDITION_ENCODER_H_

#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <torch/torch.h>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "core/geometry/mesh.h"
#include "core/model/model_bundle.h"
#include "server/embedding_cache.h"

namespace smd::server {

struct ConditionEmbeddings {
  torch::Tensor shape;    // z_s [shape_dim] on the model's device
  torch::Tensor dynamic;  // z_d [latent]
};

struct ConditionRequest {
  // Cache keys (EmbeddingCache::Key) of the body and of the text or action: equal keys
  // are embedded once.
  std::string shape_key, dynamic_key;
  Vertices target;           // [N, 3], validated
  std::string text, action;  // exactly one is set
  std::function<void(absl::StatusOr<ConditionEmbeddings>)> done;
};

class ConditionEncoder {
 public:
  // `bundle` must outlive the encoder. Starts its thread.
  explicit ConditionEncoder(ModelBundle* bundle);
  ~ConditionEncoder();  // encodes what was posted, then joins
  ConditionEncoder(const ConditionEncoder&) = delete;
  ConditionEncoder& operator=(const ConditionEncoder&) = delete;

  void Post(ConditionRequest request);

 private:
  void Loop();
  // Embeds a batch of requests and calls their `done`, clearing each once called.
  void Encode(std::vector<ConditionRequest>& batch);

  ModelBundle* const bundle_;

  absl::Mutex mu_;
  absl::CondVar posted_;
  std::vector<ConditionRequest> pending_ ABSL_GUARDED_BY(mu_);
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;

  // Confined to the encoder's thread.
  EmbeddingCache shapes_{256}, conditions_{1024};
  std::thread thread_;
};

}  // namespace smd::server

#endif  // SMD_SERVER_CONDITION_ENCODER_H_
