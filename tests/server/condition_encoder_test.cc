// The condition encoder with the bundled model: requests posted together from several
// threads, with repeated and distinct bodies, texts and actions, each get the embeddings a
// single call gives; a bad one fails alone.
#include "server/condition_encoder.h"

#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "absl/synchronization/notification.h"
#include "core/model/motion_generator.h"
#include "tests/server/motion_call.h"

namespace smd::server {
namespace {

// max |a - b| / max |b|.
double RelativeDifference(const torch::Tensor& a, const torch::Tensor& b) {
  return ((a - b).abs().max() / b.abs().max().clamp_min(1e-12)).item<double>();
}

struct Outcome {
  absl::Notification done;
  absl::StatusOr<ConditionEmbeddings> z = absl::UnknownError("not done");
};

TEST(ConditionEncoder, BatchedRequestsGetTheirOwnEmbeddings) {
  absl::StatusOr<ModelBundle> bundle = LoadModelBundle(smd::testing::BundledModel(), torch::kCPU);
  ASSERT_TRUE(bundle.ok()) << bundle.status();
  MotionGenerator generator(&*bundle);
  const Vertices tall = bundle->body.ShapedVertices({1.5f}, "shape").value();
  const Vertices base = bundle->body.TemplateMesh().vertices;
  const std::vector<std::string> texts = {"a person walks forward", "a person jumps", "a person runs in a circle"};

  const int kRequests = 24;
  std::vector<std::unique_ptr<Outcome>> outcomes;
  std::vector<ConditionRequest> requests;
  for (int i = 0; i < kRequests; ++i) {
    outcomes.push_back(std::make_unique<Outcome>());
    Outcome* out = outcomes.back().get();
    ConditionRequest r;
    const bool is_tall = i % 2 == 0;
    r.shape_key = is_tall ? "tall" : "base";
    r.target = is_tall ? tall : base;
    if (i % 4 == 3) {
      r.action = i == 23 ? "moonwalk" : bundle->action_names[i % bundle->action_names.size()];
      r.dynamic_key = "action:" + r.action;
    } else {
      r.text = texts[i % texts.size()];
      r.dynamic_key = "text:" + r.text;
    }
    r.done = [out](absl::StatusOr<ConditionEmbeddings> z) {
      out->z = std::move(z);
      out->done.Notify();
    };
    requests.push_back(std::move(r));
  }
  std::vector<ConditionRequest> expected_inputs = requests;
  {
    ConditionEncoder encoder(&*bundle);
    std::vector<std::thread> posters;
    for (int t = 0; t < 4; ++t) {
      posters.emplace_back([&, t] {
        for (int i = t; i < kRequests; i += 4) encoder.Post(requests[i]);
      });
    }
    for (std::thread& t : posters) t.join();
    for (auto& o : outcomes) ASSERT_TRUE(o->done.WaitForNotificationWithTimeout(absl::Seconds(60)));
  }
  for (int i = 0; i < kRequests; ++i) {
    const ConditionRequest& r = expected_inputs[i];
    const absl::StatusOr<ConditionEmbeddings>& z = outcomes[i]->z;
    if (r.action == "moonwalk") {
      EXPECT_EQ(z.status().code(), absl::StatusCode::kInvalidArgument) << "request " << i;
      continue;
    }
    ASSERT_TRUE(z.ok()) << "request " << i << ": " << z.status();
    // Batched and single forwards differ only by float rounding (the BLAS kernels differ).
    const torch::Tensor shape = *generator.ShapeEmbedding(r.target);
    EXPECT_LT(RelativeDifference(z->shape, shape), 1e-4) << i;
    const torch::Tensor dynamic = r.text.empty() ? *generator.ActionEmbedding(r.action) : *generator.TextEmbedding(r.text);
    EXPECT_LT(RelativeDifference(z->dynamic, dynamic), 1e-4) << i;
  }
}

}  // namespace
}  // namespace smd::server
