// smd-server as a client sees it: a real server process on loopback with the bundled
// default model, called through the generated smd.v1 stubs.
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "core/body/body_forward.h"
#include "core/model/model_bundle.h"
#include "core/model/motion_generator.h"
#include "smd/v1/smd.grpc.pb.h"
#include "tests/server/motion_call.h"
#include "tests/server/server_process.h"

namespace smd {
namespace {

using testing::Append;
using testing::BundledModel;
using testing::Call;
using testing::Result;

// One server and the model for the whole binary: loading takes a second, and the tests
// below do not change server state except where they start their own.
struct Shared {
  testing::ServerProcess server{{"--model", BundledModel(), "--max_queue", "32", "--max_rows", "48"}};
  ModelBundle bundle;
  std::unique_ptr<v1::MotionService::Stub> stub;
  std::string body_vertices;  // the template, packed
};

Shared* Get() {
  static Shared* shared = [] {
    auto* s = new Shared;
    EXPECT_TRUE(s->server.Start()) << s->server.error();
    s->bundle = *LoadModelBundle(BundledModel(), torch::kCPU);
    s->stub = v1::MotionService::NewStub(s->server.Channel());
    torch::Tensor v = s->bundle.body.template_vertices.contiguous();
    s->body_vertices.assign(static_cast<const char*>(v.data_ptr()), v.numel() * 4);
    return s;
  }();
  return shared;
}

v1::GenerateMotionRequest WalkRequest(const Shared& s, uint64_t seed, int frames = 24) {
  return testing::WalkRequest(s.body_vertices, seed, frames);
}

float MaxDifference(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return 1e9f;
  float m = 0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

TEST(Server, ModelInfoDescribesTheLoadedBundle) {
  Shared* s = Get();
  grpc::ClientContext context;
  v1::ModelInfo info;
  ASSERT_TRUE(s->stub->GetModelInfo(&context, {}, &info).ok());
  EXPECT_EQ(info.k(), s->bundle.config.k);
  EXPECT_EQ(info.num_vertices(), s->bundle.body.num_vertices());
  EXPECT_FLOAT_EQ(info.fps(), s->bundle.fps);
  ASSERT_EQ(info.actions_size(), static_cast<int>(s->bundle.action_names.size()));
  EXPECT_EQ(info.actions(0), s->bundle.action_names[0]);
  EXPECT_EQ(info.max_queue(), 32);
  // The defaults a request leaves unset are the bundle's own.
  EXPECT_EQ(info.default_steps(), s->bundle.defaults.sampler.steps);
  EXPECT_EQ(info.default_sampler() == v1::SAMPLER_DDPM, s->bundle.defaults.sampler.kind == SamplerKind::kDdpm);
  EXPECT_FLOAT_EQ(info.default_guidance_dynamic(), s->bundle.defaults.guidance.dynamic);
  EXPECT_FLOAT_EQ(info.default_guidance_shape(), s->bundle.defaults.guidance.shape);
}

TEST(Server, GeneratesAllOutputsInChunksThatDecodeWithTheBasis) {
  Shared* s = Get();
  v1::GenerateMotionRequest request = WalkRequest(*s, 7);
  request.set_frames_per_chunk(5);  // 24 frames -> 5 chunks
  request.set_preview_every(5);
  Result r = Call(*s->stub, request);
  ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  EXPECT_EQ(r.accepted, 1);
  EXPECT_EQ(r.progress, 10);
  EXPECT_EQ(r.done, 1);
  ASSERT_EQ(r.frames, 24);
  const int k = s->bundle.config.k, N = s->bundle.body.num_vertices();
  const int J = static_cast<int>(s->bundle.body.parents.size());
  ASSERT_EQ(r.coefficients.size(), size_t(24) * k * 3);
  ASSERT_EQ(r.vertices.size(), size_t(24) * N * 3);
  ASSERT_EQ(r.joints.size(), size_t(24) * J * 3);
  EXPECT_EQ(r.responses.back().done().frames(), 24);
  EXPECT_EQ(r.responses.back().done().seed(), 7u);

  // Client-side decoding: V = R (U C) + p with the streamed basis equals the vertex output.
  grpc::ClientContext context;
  auto reader = s->stub->GetSpectralBasis(&context, {});
  std::vector<float> basis;
  v1::SpectralBasisChunk chunk;
  while (reader->Read(&chunk)) {
    EXPECT_EQ(chunk.first_vertex() * k, static_cast<int>(basis.size()));
    Append(chunk.values(), &basis);
  }
  ASSERT_TRUE(reader->Finish().ok());
  ASSERT_EQ(basis.size(), size_t(N) * k);
  torch::Tensor U = torch::from_blob(basis.data(), {N, k});
  torch::Tensor C = torch::from_blob(r.coefficients.data(), {24, k, 3});
  torch::Tensor rot = *AxisAngleToMatrix(torch::from_blob(r.root_rotation.data(), {24, 3}));
  torch::Tensor p = torch::from_blob(r.root_translation.data(), {24, 1, 3});
  torch::Tensor decoded = U.matmul(C).matmul(rot.transpose(1, 2)) + p;
  torch::Tensor streamed = torch::from_blob(r.vertices.data(), {24, N, 3});
  EXPECT_LT((decoded - streamed).abs().max().item<float>(), 1e-4f);
}

TEST(Server, SameSeedSameMotionAloneAmongOthersAndOffline) {
  Shared* s = Get();
  const v1::GenerateMotionRequest request = WalkRequest(*s, 42);
  Result alone = Call(*s->stub, request);
  ASSERT_TRUE(alone.status.ok()) << alone.status.error_message();

  // The same request among 7 different ones (other seeds, lengths, samplers, guidance).
  std::vector<Result> results(8);
  std::vector<std::thread> threads;
  for (int i = 0; i < 8; ++i) {
    threads.emplace_back([&, i] {
      v1::GenerateMotionRequest r = i == 3 ? request : WalkRequest(*s, 100 + i, 12 + 4 * i);
      if (i % 2 == 1 && i != 3) r.set_sampler(v1::SAMPLER_DDPM);
      if (i == 5) r.set_action(s->bundle.action_names[1]);
      if (i == 6) r.set_guidance_shape(0);
      results[i] = Call(*s->stub, r);
    });
  }
  for (std::thread& t : threads) t.join();
  for (const Result& r : results) ASSERT_TRUE(r.status.ok()) << r.status.error_message();
  EXPECT_LT(MaxDifference(results[3].coefficients, alone.coefficients), 1e-4f);
  EXPECT_LT(MaxDifference(results[3].root_translation, alone.root_translation), 1e-4f);

  // And the offline generator (smd generate's path) gives the same motion.
  MotionGenerator gen(&s->bundle);
  Vertices v = s->bundle.body.TemplateMesh().vertices;
  // smd generate starts from the bundle's defaults (its guidance scales), as the server does.
  GenerateOptions o = DefaultGenerateOptions(s->bundle);
  o.frames = 24;
  o.seed = 42;
  o.sampler = {SamplerKind::kDdim, 10};
  torch::Tensor x0 = *gen.Generate(*gen.TextEmbedding("a person walks forward"), *gen.ShapeEmbedding(v), o);
  // As smd generate finishes it (feet grounded and held still): the served coefficients
  // are those of the finished meshes, and the root trajectory is the same.
  const int k = s->bundle.config.k;
  MeshMotion finished = *FinishedMeshMotion(s->bundle, x0);
  torch::Tensor served = torch::from_blob(alone.coefficients.data(), {24, k, 3});
  EXPECT_LT((MotionRows(s->bundle, finished).slice(1, 0, k) - served).abs().max().item<float>(), 1e-4f);
  std::vector<float> offline(finished.root_translation.data(), finished.root_translation.data() + 24 * 3);
  EXPECT_LT(MaxDifference(alone.root_translation, offline), 1e-3f);
}

TEST(Server, SixteenConcurrentRequestsAllSucceed) {
  Shared* s = Get();
  std::vector<Result> results(16);
  std::vector<std::thread> threads;
  for (int i = 0; i < 16; ++i) {
    threads.emplace_back([&, i] {
      v1::GenerateMotionRequest r = WalkRequest(*s, 300 + i, 10 + i);
      r.set_action(s->bundle.action_names[i % s->bundle.action_names.size()]);
      r.mutable_outputs()->set_vertex_format(i % 2 ? v1::VERTEX_FORMAT_FLOAT16 : v1::VERTEX_FORMAT_FLOAT32);
      results[i] = Call(*s->stub, r);
    });
  }
  for (std::thread& t : threads) t.join();
  const int N = s->bundle.body.num_vertices();
  for (int i = 0; i < 16; ++i) {
    ASSERT_TRUE(results[i].status.ok()) << i << ": " << results[i].status.error_message();
    EXPECT_EQ(results[i].frames, 10 + i);
    EXPECT_EQ(results[i].done, 1);
    // float16 vertices are half the bytes (read here as float32 pairs).
    EXPECT_EQ(results[i].vertices.size(), size_t(10 + i) * N * 3 / (i % 2 ? 2 : 1));
  }
}

TEST(Server, RefusesBadRequestsNamingTheField) {
  Shared* s = Get();
  struct Case {
    std::string field;
    std::function<void(v1::GenerateMotionRequest*)> change;
  };
  std::vector<Case> cases = {
      {"body.vertices", [](auto* r) { r->mutable_body()->set_vertices(std::string(120, '\0')); }},
      {"body.vertices", [](auto* r) {
         std::string v = r->body().vertices();
         const float nan = std::nanf("");
         std::memcpy(v.data() + 40, &nan, 4);
         r->mutable_body()->set_vertices(v);
       }},
      {"body.vertices", [](auto* r) {
         std::string v = r->body().vertices();
         const float far = 25.0f;
         std::memcpy(v.data(), &far, 4);
         r->mutable_body()->set_vertices(v);
       }},
      {"body", [](auto* r) { r->clear_body(); }},
      {"body.shape.values", [](auto* r) {
         for (int i = 0; i < 100; ++i) r->mutable_body()->mutable_shape()->add_values(0);
       }},
      {"body.shape.values[1]", [](auto* r) {
         r->mutable_body()->mutable_shape()->add_values(0);
         r->mutable_body()->mutable_shape()->add_values(50);
       }},
      {"action", [](auto* r) { r->set_action("moonwalk"); }},
      {"text", [](auto* r) { r->set_text("  "); }},
      {"text", [](auto* r) { r->set_text(std::string(5000, 'a')); }},
      {"frames", [](auto* r) { r->set_frames(0); }},
      {"frames", [](auto* r) { r->set_frames(100000); }},
      {"steps", [](auto* r) { r->set_steps(100000); }},
      {"guidance_dynamic", [](auto* r) { r->set_guidance_dynamic(-1); }},
      {"coefficient_count", [](auto* r) { r->set_coefficient_count(100000); }},
      {"outputs", [](auto* r) { r->clear_outputs(); }},
      {"fps", [](auto* r) { r->set_fps(33); }},
      {"fps", [](auto* r) { r->set_fps(std::nanf("")); }},
      {"request_id", [](auto* r) { r->set_request_id("two\nlines"); }},
      {"text", [](auto* r) { r->set_text("zorblax quuxly"); }},
  };
  for (const Case& c : cases) {
    v1::GenerateMotionRequest r = WalkRequest(*s, 1);
    c.change(&r);
    Result result = Call(*s->stub, r);
    EXPECT_EQ(result.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.field;
    EXPECT_EQ(result.status.error_message().rfind(c.field + ":", 0), 0u)
        << "message should start with the field: " << result.status.error_message();
    EXPECT_TRUE(result.responses.empty());
  }
}

TEST(Server, BodiesCanBeGivenAsShapeParameters) {
  Shared* s = Get();
  grpc::ClientContext info_context;
  v1::ModelInfo info;
  ASSERT_TRUE(s->stub->GetModelInfo(&info_context, {}, &info).ok());
  ASSERT_GT(info.num_shape_components(), 0);
  ASSERT_EQ(info.shape_components_size(), info.num_shape_components());
  EXPECT_FALSE(info.shape_components(0).name().empty());
  EXPECT_LT(info.shape_components(0).min(), info.shape_components(0).max());

  // All-zero parameters are the template body: the same motion as sending its vertices.
  const Result by_vertices = Call(*s->stub, WalkRequest(*s, 21));
  v1::GenerateMotionRequest zero = WalkRequest(*s, 21);
  zero.mutable_body()->mutable_shape()->add_values(0);
  const Result by_zero = Call(*s->stub, zero);
  ASSERT_TRUE(by_vertices.status.ok() && by_zero.status.ok()) << by_zero.status.error_message();
  EXPECT_LT(MaxDifference(by_vertices.vertices, by_zero.vertices), 1e-4f);

  v1::GenerateMotionRequest tall = WalkRequest(*s, 21);
  tall.mutable_body()->mutable_shape()->add_values(info.shape_components(0).max());
  const Result by_tall = Call(*s->stub, tall);
  ASSERT_TRUE(by_tall.status.ok()) << by_tall.status.error_message();
  EXPECT_EQ(by_tall.frames, 24);
  EXPECT_GT(MaxDifference(by_vertices.vertices, by_tall.vertices), 0.01f);  // another body
}

TEST(Server, ADeadlineTheQueueCannotMeetIsRefusedAtOnce) {
  Shared* s = Get();
  ASSERT_TRUE(Call(*s->stub, WalkRequest(*s, 2, 8)).status.ok());  // the step time is measured
  v1::GenerateMotionRequest r = WalkRequest(*s, 3, 120);
  r.set_sampler(v1::SAMPLER_DDPM);
  r.set_steps(1000);
  Result result = Call(*s->stub, r, std::chrono::milliseconds(2000));
  EXPECT_EQ(result.status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << result.status.error_message();
  EXPECT_NE(result.status.error_message().find("past the deadline"), std::string::npos);
  EXPECT_EQ(result.accepted, 0) << "refused before it was queued";
  // The server is still serving.
  Result after = Call(*s->stub, WalkRequest(*s, 4, 8));
  EXPECT_TRUE(after.status.ok()) << after.status.error_message();
}

TEST(Server, RequestBytesThatDoNotParseAreInvalidArgument) {
  Shared* s = Get();
  std::string valid = WalkRequest(*s, 7, 8).SerializeAsString();
  // Field 3 (text) once more, last wins, with bytes that are not UTF-8.
  std::string bad_text = valid + std::string("\x1a\x02\xc3\x28", 4);
  std::string truncated = valid.substr(0, valid.size() / 2);
  for (const std::string& bytes : {std::string("\xff\xff\xff\xff garbage", 12), bad_text, truncated}) {
    int responses = -1;
    grpc::Status status = testing::CallWithBytes(s->server.Channel(), bytes, &responses);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
    EXPECT_EQ(status.error_message().rfind("request:", 0), 0u) << status.error_message();
    EXPECT_EQ(responses, 0);
  }
  int responses = 0;
  EXPECT_TRUE(testing::CallWithBytes(s->server.Channel(), valid, &responses).ok()) << "the same path serves valid bytes";
  EXPECT_GT(responses, 2);
}

TEST(Server, UnknownWordsAreNamedInWarningsOrRefused) {
  Shared* s = Get();
  v1::GenerateMotionRequest partly = WalkRequest(*s, 8, 8);
  partly.set_text("a person walks forward zorblax");
  Result served = Call(*s->stub, partly);
  ASSERT_TRUE(served.status.ok()) << served.status.error_message();
  ASSERT_FALSE(served.responses.empty());
  const v1::Accepted& accepted = served.responses.front().accepted();
  ASSERT_EQ(accepted.warnings_size(), 1);
  EXPECT_NE(accepted.warnings(0).find("\"zorblax\""), std::string::npos) << accepted.warnings(0);

  Result known = Call(*s->stub, WalkRequest(*s, 8, 8));
  ASSERT_TRUE(known.status.ok());
  EXPECT_EQ(known.responses.front().accepted().warnings_size(), 0);

  v1::GenerateMotionRequest none = WalkRequest(*s, 8, 8);
  none.set_text("zorblax quuxly");
  Result refused = Call(*s->stub, none);
  EXPECT_EQ(refused.status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(refused.status.error_message().find("\"zorblax\", \"quuxly\""), std::string::npos)
      << refused.status.error_message();
}

TEST(Server, CancelledCallFreesItsPlaceAndOthersStillFinish) {
  Shared* s = Get();
  v1::GenerateMotionRequest slow = WalkRequest(*s, 5, 120);
  slow.set_sampler(v1::SAMPLER_DDPM);
  slow.set_steps(1000);
  grpc::ClientContext context;
  auto reader = s->stub->GenerateMotion(&context, slow);
  v1::GenerateMotionResponse response;
  ASSERT_TRUE(reader->Read(&response));  // Accepted
  ASSERT_TRUE(reader->Read(&response));  // first Progress: it is running
  context.TryCancel();
  while (reader->Read(&response)) {
  }
  EXPECT_EQ(reader->Finish().error_code(), grpc::StatusCode::CANCELLED);
  const auto start = std::chrono::steady_clock::now();
  Result after = Call(*s->stub, WalkRequest(*s, 6, 8));
  EXPECT_TRUE(after.status.ok()) << after.status.error_message();
  // Not a timing assertion on speed: the cancelled DDPM-1000 alone would take ~20 s more.
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(15));
}

TEST(Server, OverloadIsResourceExhaustedAndHealthStaysServing) {
  Shared* s = Get();
  // 100 slow requests at once, more than the rows (16 requests) and the queue (32) hold.
  std::vector<std::unique_ptr<grpc::ClientContext>> contexts;
  std::vector<std::unique_ptr<grpc::ClientReader<v1::GenerateMotionResponse>>> readers;
  for (int i = 0; i < 100; ++i) {
    v1::GenerateMotionRequest r = WalkRequest(*s, 200 + i, 60);
    r.set_steps(200);
    contexts.push_back(std::make_unique<grpc::ClientContext>());
    readers.push_back(s->stub->GenerateMotion(contexts.back().get(), r));
  }
  int exhausted = 0;
  for (size_t i = 0; i < readers.size(); ++i) {
    v1::GenerateMotionResponse response;
    if (!readers[i]->Read(&response)) {
      grpc::Status st = readers[i]->Finish();
      if (st.error_code() == grpc::StatusCode::RESOURCE_EXHAUSTED) ++exhausted;
      readers[i].reset();
    }
  }
  EXPECT_GT(exhausted, 0);
  EXPECT_EQ(testing::HealthOf(s->server.Channel()), grpc::health::v1::HealthCheckResponse::SERVING);
  for (auto& c : contexts) c->TryCancel();
  for (auto& r : readers) {
    if (r == nullptr) continue;
    v1::GenerateMotionResponse response;
    while (r->Read(&response)) {
    }
    r->Finish();
  }
}

TEST(ServerProcessLifecycle, SigtermDrainsRunningWorkAndExitsZero) {
  testing::ServerProcess server({"--model", BundledModel()});
  ASSERT_TRUE(server.Start()) << server.error();
  auto stub = v1::MotionService::NewStub(server.Channel());
  Shared* s = Get();
  Result result;
  std::thread call([&] { result = Call(*stub, WalkRequest(*s, 9, 40)); });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(server.Terminate(), 0);
  call.join();
  // Started before the signal, so it finished (or, if it had not reached the server yet,
  // was refused as UNAVAILABLE): never cut off half-way.
  if (result.status.ok()) {
    EXPECT_EQ(result.frames, 40);
  } else {
    EXPECT_EQ(result.status.error_code(), grpc::StatusCode::UNAVAILABLE) << result.status.error_message();
  }
}

}  // namespace
}  // namespace smd
