// GenerateMotion as the server tests call it: a request, and a call run to its end with
// the stream reassembled.
#ifndef SMD_TESTS_SERVER_MOTION_CALL_H_
#define SMD_TESTS_SERVER_MOTION_CALL_H_

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <grpcpp/generic/generic_stub.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include "smd/v1/smd.grpc.pb.h"

namespace smd::testing {

// The bundled default model, or $SMD_TEST_MODEL (any bundle of the procedural body).
inline std::string BundledModel() {
  const char* model = std::getenv("SMD_TEST_MODEL");
  return model != nullptr ? model : std::string(SMD_SOURCE_DIR) + "/models/smd-default.smdmodel";
}

// "a person walks forward", DDIM with 10 steps, every output kind, for the packed body.
inline v1::GenerateMotionRequest WalkRequest(const std::string& body_vertices, uint64_t seed, int frames = 24) {
  v1::GenerateMotionRequest r;
  r.mutable_body()->set_vertices(body_vertices);
  r.set_text("a person walks forward");
  r.set_frames(frames);
  r.set_sampler(v1::SAMPLER_DDIM);
  r.set_steps(10);
  r.set_seed(seed);
  r.mutable_outputs()->set_coefficients(true);
  r.mutable_outputs()->set_vertices(true);
  r.mutable_outputs()->set_joints(true);
  return r;
}

struct Result {
  grpc::Status status;
  std::vector<v1::GenerateMotionResponse> responses;
  int accepted = 0, progress = 0, done = 0;
  std::vector<float> root_rotation, root_translation, coefficients, vertices, joints;
  int frames = 0;
};

inline void Append(const std::string& bytes, std::vector<float>* out) {
  const size_t n = bytes.size() / sizeof(float);
  const size_t at = out->size();
  out->resize(at + n);
  std::memcpy(out->data() + at, bytes.data(), n * sizeof(float));
}

// Runs one GenerateMotion call to its end, checking the stream's order and reassembling
// the chunks. `token`, if given, is sent as a bearer token.
inline Result Call(v1::MotionService::Stub& stub, const v1::GenerateMotionRequest& request,
                   std::chrono::milliseconds deadline = std::chrono::milliseconds(0),
                   const std::string& token = "") {
  grpc::ClientContext context;
  if (!token.empty()) context.AddMetadata("authorization", "Bearer " + token);
  if (deadline.count() > 0) context.set_deadline(std::chrono::system_clock::now() + deadline);
  Result r;
  std::unique_ptr<grpc::ClientReader<v1::GenerateMotionResponse>> reader = stub.GenerateMotion(&context, request);
  v1::GenerateMotionResponse response;
  int expected_first = 0;
  while (reader->Read(&response)) {
    switch (response.event_case()) {
      case v1::GenerateMotionResponse::kAccepted:
        ++r.accepted;
        EXPECT_EQ(r.progress, 0) << "Accepted must come first";
        break;
      case v1::GenerateMotionResponse::kProgress: ++r.progress; break;
      case v1::GenerateMotionResponse::kChunk: {
        const v1::MotionChunk& c = response.chunk();
        EXPECT_EQ(c.first_frame(), expected_first) << "chunks arrive in frame order";
        expected_first += c.frame_count();
        Append(c.root_rotation(), &r.root_rotation);
        Append(c.root_translation(), &r.root_translation);
        Append(c.coefficients(), &r.coefficients);
        Append(c.vertices(), &r.vertices);
        Append(c.joints(), &r.joints);
        break;
      }
      case v1::GenerateMotionResponse::kDone: ++r.done; break;
      default: ADD_FAILURE() << "empty response";
    }
    r.responses.push_back(response);
  }
  r.frames = expected_first;
  r.status = reader->Finish();
  return r;
}

// GenerateMotion with raw bytes as the request, through the generic stub: what a client
// with a broken serializer, or none, sends. Returns the status; counts the responses.
inline grpc::Status CallWithBytes(const std::shared_ptr<grpc::Channel>& channel, const std::string& bytes,
                           int* responses) {
  grpc::GenericStub stub(channel);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  grpc::CompletionQueue cq;
  void* tag = nullptr;
  bool ok = false;
  std::unique_ptr<grpc::GenericClientAsyncReaderWriter> call =
      stub.PrepareCall(&context, "/smd.v1.MotionService/GenerateMotion", &cq);
  call->StartCall(reinterpret_cast<void*>(1));
  cq.Next(&tag, &ok);
  grpc::Slice slice(bytes);
  grpc::ByteBuffer request(&slice, 1);
  call->WriteLast(request, grpc::WriteOptions(), reinterpret_cast<void*>(2));
  cq.Next(&tag, &ok);
  for (*responses = 0;; ++*responses) {
    grpc::ByteBuffer response;
    call->Read(&response, reinterpret_cast<void*>(3));
    if (!cq.Next(&tag, &ok) || !ok) break;
  }
  grpc::Status status;
  call->Finish(&status, reinterpret_cast<void*>(4));
  cq.Next(&tag, &ok);
  return status;
}

}  // namespace smd::testing

#endif  // SMD_TESTS_SERVER_MOTION_CALL_H_
