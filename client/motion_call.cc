#include "client/motion_call.h"

#include <chrono>
#include <algorithm>
#include <cstring>
#include <mutex>
#include <random>
#include <thread>

#include "absl/strings/str_cat.h"
#include "client/call_status.h"

namespace smd::client {
namespace {

void Append(const std::string& bytes, std::vector<float>* out) {
  const size_t at = out->size();
  out->resize(at + bytes.size() / sizeof(float));
  std::memcpy(out->data() + at, bytes.data(), bytes.size() / sizeof(float) * sizeof(float));
}

// One attempt.
absl::StatusOr<StreamedMotion> RunOnce(const Connection& connection, const v1::GenerateMotionRequest& request,
                                       const std::function<void(const v1::Progress&)>& on_progress) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const auto since_start = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  auto stub = v1::MotionService::NewStub(connection.channel());
  grpc::ClientContext context;
  connection.Prepare(&context);
  std::unique_ptr<grpc::ClientReader<v1::GenerateMotionResponse>> reader =
      stub->GenerateMotion(&context, request);
  StreamedMotion m;
  bool done = false;
  std::string broken;  // the first contract violation seen, if any
  v1::GenerateMotionResponse response;
  while (reader->Read(&response)) {
    switch (response.event_case()) {
      case v1::GenerateMotionResponse::kAccepted:
        m.accepted = response.accepted();
        m.accepted_seconds = since_start();
        break;
      case v1::GenerateMotionResponse::kProgress:
        if (on_progress) on_progress(response.progress());
        break;
      case v1::GenerateMotionResponse::kChunk: {
        const v1::MotionChunk& c = response.chunk();
        if (m.frames == 0) m.first_chunk_seconds = since_start();
        if (c.first_frame() != m.frames && broken.empty()) {
          broken = absl::StrCat("chunk starts at frame ", c.first_frame(), ", expected ", m.frames);
        }
        if (!c.vertices().empty() && c.vertex_format() != v1::VERTEX_FORMAT_FLOAT32 && broken.empty()) {
          broken = "vertices arrived in a format other than float32";
        }
        m.frames += c.frame_count();
        Append(c.root_rotation(), &m.root_rotation);
        Append(c.root_translation(), &m.root_translation);
        Append(c.vertices(), &m.vertices);
        Append(c.joints(), &m.joints);
        break;
      }
      case v1::GenerateMotionResponse::kDone:
        m.done = response.done();
        done = true;
        break;
      default:
        break;
    }
  }
  const grpc::Status status = reader->Finish();
  m.total_seconds = since_start();
  if (!status.ok()) return FromCall(status, "GenerateMotion", connection.options().server);
  if (!broken.empty()) return absl::InternalError(absl::StrCat("GenerateMotion stream: ", broken));
  if (!done) return absl::InternalError("GenerateMotion stream ended without Done");
  if (m.done.frames() != m.frames) {
    return absl::InternalError(absl::StrCat("GenerateMotion: Done says ", m.done.frames(), " frames, ",
                                            m.frames, " arrived"));
  }
  return m;
}

}  // namespace

absl::StatusOr<StreamedMotion> RunGenerateMotion(
    const Connection& connection, const v1::GenerateMotionRequest& request,
    const std::function<void(const v1::Progress&)>& on_progress) {
  v1::GenerateMotionRequest seeded = request;
  if (!seeded.has_seed()) {
    // A retry must ask for the same motion: fix the seed the server would have drawn.
    static std::mutex mu;
    static std::mt19937_64 rng(std::random_device{}());
    std::lock_guard<std::mutex> lock(mu);
    seeded.set_seed(rng());
  }
  const int attempts = 1 + std::max(connection.options().retries, 0);
  std::chrono::milliseconds backoff(100);
  for (int attempt = 1;; ++attempt) {
    absl::StatusOr<StreamedMotion> m = RunOnce(connection, seeded, on_progress);
    if (m.ok()) m->attempts = attempt;
    if (m.ok() || m.status().code() != absl::StatusCode::kUnavailable || attempt == attempts) return m;
    std::this_thread::sleep_for(backoff);
    backoff = std::min(2 * backoff, std::chrono::milliseconds(1000));
  }
}

}  // namespace smd::client
