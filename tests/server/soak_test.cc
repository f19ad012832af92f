// Soak test (issue 19, deliverable 8): a real smd-server process on loopback under a few
// minutes of mixed traffic from several client threads — valid generations, calls the
// client cancels at a random point, calls with deadlines of 50-500 ms, requests with bad
// fields, and request bytes that are not a GenerateMotionRequest at all. It checks that
// every call ends with a status, that the server is alive and SERVING afterwards, that its
// resident memory after the run is within 10 % of what it was after a warm-up with the
// same mix, and that smd_requests_total accounts for every call by the code the client saw.
//
// The traffic mix is drawn from fixed seeds (one generator per client thread and phase), so
// each thread sends the same sequence of calls every run; how many calls fit in the
// phase's time and how they interleave on the server depend on the machine.
//
// Printed for the notes: "soak: ..." lines with the calls, the codes on both sides and the
// memory.
#include <signal.h>
#include <sys/types.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "smd/v1/smd.grpc.pb.h"
#include "tests/server/metrics_scrape.h"
#include "tests/server/motion_call.h"
#include "tests/server/server_process.h"

namespace smd {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using std::chrono::seconds;

// How long the client threads send traffic in each phase. The whole test (server start,
// both phases, settling) takes about 2.5 minutes on a 2-core machine. The warm-up brings
// the server to its steady working set (allocator caches, embedding caches, the largest
// batches this mix makes); the main run is three times longer, so that memory kept per call
// would show as growth past the 10 % bound rather than hide in the warm-up's noise.
constexpr seconds kWarmUpDuration{30};
constexpr seconds kMainRunDuration{90};
// A bound on the calls per thread and phase, whatever the machine's speed (invalid calls
// take about a millisecond each).
constexpr int kMaxCallsPerThreadAndPhase = 4000;
constexpr int kClientThreads = 6;
constexpr uint64_t kTrafficSeed = 19;
// Resident memory after the run may exceed that after the warm-up by at most this fraction.
constexpr double kMemoryGrowthBound = 0.10;
// Calls that should end by themselves get this deadline, so that a hang ends as a counted
// DEADLINE_EXCEEDED ("hit the safety deadline") instead of blocking the test.
constexpr seconds kSafetyDeadline{60};

// The server's limits: a few requests' rows per step and a short queue, so that six client
// threads make it queue and refuse (RESOURCE_EXHAUSTED) as well as serve.
const std::vector<std::string> kServerFlags = {"--max_rows", "6", "--max_queue", "3", "--log_level", "warn"};

const std::vector<std::string> kTexts = {"a person walks forward", "a person runs steadily",
                                         "a person walks slowly", "someone jogs lightly"};

// What a client thread does in one call; the weights are the mix.
enum class CallKind { kValid, kCancelled, kShortDeadline, kBadField, kUnparseable };
constexpr int kKindWeights[] = {30, 20, 20, 20, 10};
const char* KindName(CallKind k) {
  switch (k) {
    case CallKind::kValid: return "valid";
    case CallKind::kCancelled: return "cancelled by the client";
    case CallKind::kShortDeadline: return "50-500 ms deadline";
    case CallKind::kBadField: return "bad field";
    case CallKind::kUnparseable: return "bytes that do not parse";
  }
  return "?";
}

// gRPC and absl share the canonical code numbers; the server labels smd_requests_total with
// absl's names.
std::string CodeName(grpc::StatusCode code) {
  return absl::StatusCodeToString(static_cast<absl::StatusCode>(code));
}

std::string Join(const std::map<std::string, int64_t>& counts) {
  std::vector<std::string> parts;
  for (const auto& [code, n] : counts) parts.push_back(absl::StrCat(code, " ", n));
  return parts.empty() ? "none" : absl::StrJoin(parts, ", ");
}

int64_t Sum(const std::map<std::string, int64_t>& counts) {
  int64_t total = 0;
  for (const auto& [code, n] : counts) total += n;
  return total;
}

int64_t CountOf(const std::map<std::string, int64_t>& counts, const std::string& code) {
  const auto it = counts.find(code);
  return it == counts.end() ? 0 : it->second;
}

// VmRSS of process `pid` in KiB, from /proc/<pid>/status; -1 if it cannot be read.
int64_t ResidentKiB(pid_t pid) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stoll(line.substr(6));
  }
  return -1;
}

// Whether `pid` is a running process (not gone, not a zombie). Reads /proc rather than
// calling waitpid, which would reap the child behind ServerProcess's back.
bool Running(pid_t pid) {
  if (pid <= 0) return false;
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("State:", 0) != 0) continue;
    const size_t at = line.find_first_not_of(" \t", 6);  // "State:\tS (sleeping)"
    return at != std::string::npos && line[at] != 'Z' && line[at] != 'X';
  }
  return false;
}

// The scraped smd_requests_total by its code label. Matched by name and label only, so
// the exposition's other details (label order, value formatting) do not matter.
std::map<std::string, int64_t> ServerCodes(const std::map<std::string, double>& scrape) {
  std::map<std::string, int64_t> codes;
  const std::string name = "smd_requests_total{", label = "code=\"";
  for (const auto& [key, value] : scrape) {
    if (key.rfind(name, 0) != 0) continue;
    const size_t at = key.find(label);
    if (at == std::string::npos) continue;
    const size_t from = at + label.size();
    const std::string code = key.substr(from, key.find('"', from) - from);
    if (value != 0) codes[code] += static_cast<int64_t>(std::llround(value));
  }
  return codes;
}

// The value of an unlabelled metric, or NaN when it is missing.
double Value(const std::map<std::string, double>& scrape, const std::string& name) {
  const auto it = scrape.find(name);
  return it == scrape.end() ? std::nan("") : it->second;
}

// What the client threads saw, merged under a lock.
struct Tally {
  std::mutex mu;
  int64_t started = 0, ended = 0;
  int64_t safety_deadline_hits = 0;
  std::map<std::string, int64_t> by_code;                             // every call
  std::map<CallKind, std::map<std::string, int64_t>> by_kind;         // kind -> code -> calls
  std::map<CallKind, double> longest_seconds;                         // kind -> longest call
  std::vector<std::string> surprises;  // outcomes outside what each kind allows (the first 30)
  int64_t surprise_count = 0;

  void Record(CallKind kind, const std::string& variant, const grpc::Status& status, double seconds,
              bool allowed, const std::string& why = "") {
    std::lock_guard<std::mutex> lock(mu);
    ++ended;
    const std::string code = CodeName(status.error_code());
    ++by_code[code];
    ++by_kind[kind][code];
    longest_seconds[kind] = std::max(longest_seconds[kind], seconds);
    if (allowed) return;
    ++surprise_count;
    if (surprises.size() < 30) {
      surprises.push_back(absl::StrCat(KindName(kind), " (", variant, "): ", code, " \"",
                                       status.error_message(), "\"", why.empty() ? "" : " — ", why));
    }
  }
};

// A body the traffic uses: the template's vertices or shape parameters. A few fixed ones,
// so the server's embedding cache (256 shapes) holds them all after the warm-up.
struct BodyChoice {
  bool by_vertices = true;
  std::vector<float> shape;
};

// Everything the client threads share; constant once the test has set it up.
struct Traffic {
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::MotionService::Stub> stub;
  v1::ModelInfo info;
  std::string template_vertices;  // packed float32
  std::vector<BodyChoice> bodies;
};

int Uniform(std::mt19937_64& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
bool Chance(std::mt19937_64& rng, double p) { return std::bernoulli_distribution(p)(rng); }

// A valid request from the mix: short motions and few steps, so that many calls finish.
// `expected_frames` is the motion's length.
v1::GenerateMotionRequest ValidRequest(const Traffic& t, std::mt19937_64& rng, const std::string& id,
                                       int* expected_frames) {
  v1::GenerateMotionRequest r;
  r.set_request_id(id);
  const BodyChoice& body = t.bodies[Uniform(rng, 0, static_cast<int>(t.bodies.size()) - 1)];
  if (body.by_vertices) {
    r.mutable_body()->set_vertices(t.template_vertices);
  } else {
    for (float v : body.shape) r.mutable_body()->mutable_shape()->add_values(v);
  }
  if (Chance(rng, 0.5)) {
    r.set_text(kTexts[Uniform(rng, 0, static_cast<int>(kTexts.size()) - 1)]);
  } else {
    r.set_action(t.info.actions(Uniform(rng, 0, t.info.actions_size() - 1)));
  }
  if (Chance(rng, 0.2)) {
    const float s = Chance(rng, 0.5) ? 0.5f : 1.0f;  // whole frames at any integer fps
    r.set_seconds(s);
    *expected_frames = static_cast<int>(std::lround(s * t.info.fps()));
  } else {
    *expected_frames = Uniform(rng, 8, 24);
    r.set_frames(*expected_frames);
  }
  r.set_sampler(Chance(rng, 0.5) ? v1::SAMPLER_DDIM : v1::SAMPLER_DDPM);
  r.set_steps(Uniform(rng, 2, 8));
  switch (Uniform(rng, 0, 3)) {  // 3, 1, 2 or 1 guidance rows
    case 0: break;  // the defaults
    case 1: r.set_guidance_dynamic(1); r.set_guidance_shape(0); break;
    case 2: r.set_guidance_dynamic(0.5f); r.set_guidance_shape(0.5f); break;
    case 3: r.set_guidance_dynamic(0); r.set_guidance_shape(0); break;
  }
  r.set_seed(rng());
  r.mutable_outputs()->set_coefficients(Chance(rng, 0.8));
  r.mutable_outputs()->set_joints(Chance(rng, 0.5) || !r.outputs().coefficients());
  if (Chance(rng, 0.2)) {
    r.mutable_outputs()->set_vertices(true);
    if (Chance(rng, 0.5)) r.mutable_outputs()->set_vertex_format(v1::VERTEX_FORMAT_FLOAT16);
  }
  if (Chance(rng, 0.3)) r.set_coefficient_count(Uniform(rng, 1, t.info.k()));
  if (Chance(rng, 0.3)) r.set_frames_per_chunk(Uniform(rng, 1, 8));
  if (Chance(rng, 0.2)) r.set_preview_every(2);
  return r;
}

// A request with one wrong field (or none at all), which validation refuses. `variant`
// names it for the report.
v1::GenerateMotionRequest BadFieldRequest(const Traffic& t, std::mt19937_64& rng, const std::string& id,
                                          std::string* variant) {
  int unused = 0;
  v1::GenerateMotionRequest r = ValidRequest(t, rng, id, &unused);
  switch (Uniform(rng, 0, 11)) {
    case 0: *variant = "frames 0"; r.set_frames(0); break;
    case 1: *variant = "frames past max_frames"; r.set_frames(t.info.max_frames() + 1); break;
    case 2: *variant = "unknown action"; r.set_action("moonwalk_backwards"); break;
    case 3: *variant = "guidance_dynamic -1"; r.set_guidance_dynamic(-1); break;
    case 4: *variant = "guidance_shape NaN"; r.set_guidance_shape(std::nanf("")); break;
    case 5: *variant = "guidance_dynamic 11"; r.set_guidance_dynamic(11); break;
    case 6: *variant = "no body"; r.clear_body(); break;
    case 7: *variant = "empty request"; r.Clear(); break;
    case 8: *variant = "steps past the model's"; r.set_steps(1 << 20); break;
    case 9:
      *variant = "body.vertices one vertex short";
      r.mutable_body()->set_vertices(t.template_vertices.substr(12));
      break;
    case 10: *variant = "no outputs"; r.clear_outputs(); break;
    case 11: *variant = "fps NaN"; r.set_fps(std::nanf("")); break;  // issue 19: must be refused
  }
  return r;
}

// Bytes sent as a GenerateMotionRequest that protobuf cannot parse (or, once, an empty
// message). `variant` names them for the report.
std::string UnparseableBytes(const Traffic& t, std::mt19937_64& rng, std::string* variant) {
  int unused = 0;
  const std::string valid = ValidRequest(t, rng, "soak-bytes", &unused).SerializeAsString();
  switch (Uniform(rng, 0, 3)) {
    case 0: {
      // Field number 0 does not exist, so the first tag already fails.
      *variant = "random bytes";
      std::string bytes(static_cast<size_t>(Uniform(rng, 1, 200)), '\0');
      for (char& c : bytes) c = static_cast<char>(rng());
      bytes[0] = '\x07';
      return bytes;
    }
    case 1: {
      // text (field 3, length-delimited) holding invalid UTF-8, which proto3 strings refuse.
      *variant = "text with invalid UTF-8";
      static_assert(v1::GenerateMotionRequest::kTextFieldNumber == 3);
      return valid + std::string("\x1a\x04\xff\xfe\xc3\x28", 6);
    }
    case 2: {
      // Cut inside the body's vertices: a length-delimited field runs past the end.
      *variant = "truncated request";
      return valid.substr(0, valid.size() / 2);
    }
    default:
      // Zero bytes are a valid, empty message: validation refuses it (no body).
      *variant = "zero bytes";
      return "";
  }
}

// One GenerateMotion call through the generated stub. `cancel_after` >= 0: once Accepted
// has arrived (so the server has the call and will count it), TryCancel after that many
// ms. Returns the final status; `*frames` and `*done` describe the stream.
grpc::Status RunGenerate(v1::MotionService::Stub& stub, const v1::GenerateMotionRequest& request,
                         milliseconds deadline, int cancel_after_ms, int* frames, int* done,
                         std::string* stream_error) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + deadline);
  std::unique_ptr<grpc::ClientReader<v1::GenerateMotionResponse>> reader = stub.GenerateMotion(&context, request);
  std::mutex mu;
  std::condition_variable finished_cv;
  bool finished = false;
  std::thread canceller;
  v1::GenerateMotionResponse response;
  int accepted = 0, progress = 0;
  *frames = 0;
  *done = 0;
  while (reader->Read(&response)) {
    switch (response.event_case()) {
      case v1::GenerateMotionResponse::kAccepted:
        if (accepted++ > 0 || progress > 0 || *frames > 0) *stream_error = "Accepted out of order";
        if (cancel_after_ms >= 0 && !canceller.joinable()) {
          canceller = std::thread([&, cancel_after_ms] {
            std::unique_lock<std::mutex> lock(mu);
            if (!finished_cv.wait_for(lock, milliseconds(cancel_after_ms), [&] { return finished; })) {
              context.TryCancel();
            }
          });
        }
        break;
      case v1::GenerateMotionResponse::kProgress: ++progress; break;
      case v1::GenerateMotionResponse::kChunk:
        if (response.chunk().first_frame() != *frames) *stream_error = "chunks out of frame order";
        *frames += response.chunk().frame_count();
        break;
      case v1::GenerateMotionResponse::kDone: ++*done; break;
      default: *stream_error = "an empty response"; break;
    }
  }
  grpc::Status status = reader->Finish();
  {
    std::lock_guard<std::mutex> lock(mu);
    finished = true;
  }
  finished_cv.notify_one();
  if (canceller.joinable()) canceller.join();
  if (status.ok() && accepted != 1) *stream_error = "an OK call without exactly one Accepted";
  return status;
}

// One client thread's calls for one phase, until `until` (or the call bound).
void ClientLoop(const Traffic& t, int thread, int phase, Clock::time_point until, Tally* tally) {
  std::mt19937_64 rng(kTrafficSeed * 1000003 + static_cast<uint64_t>(phase) * 1009 + static_cast<uint64_t>(thread));
  std::discrete_distribution<int> pick_kind(std::begin(kKindWeights), std::end(kKindWeights));
  for (int n = 0; n < kMaxCallsPerThreadAndPhase && Clock::now() < until; ++n) {
    const CallKind kind = static_cast<CallKind>(pick_kind(rng));
    const std::string id = absl::StrCat("soak-p", phase, "-t", thread, "-", n);
    {
      std::lock_guard<std::mutex> lock(tally->mu);
      ++tally->started;
    }
    const Clock::time_point start = Clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
    std::string variant, stream_error;
    int frames = 0, done = 0, expected_frames = 0;
    switch (kind) {
      case CallKind::kValid:
      case CallKind::kCancelled:
      case CallKind::kShortDeadline: {
        const v1::GenerateMotionRequest r = ValidRequest(t, rng, id, &expected_frames);
        const milliseconds deadline = kind == CallKind::kShortDeadline ? milliseconds(Uniform(rng, 50, 500))
                                                                       : milliseconds(kSafetyDeadline);
        const int cancel_after = kind == CallKind::kCancelled ? Uniform(rng, 0, 600) : -1;
        variant = kind == CallKind::kCancelled       ? absl::StrCat("cancel ", cancel_after, " ms after Accepted")
                  : kind == CallKind::kShortDeadline ? absl::StrCat("deadline ", deadline.count(), " ms")
                                                     : "";
        absl::StrAppend(&variant, variant.empty() ? "" : ", ", expected_frames, " frames, ", r.steps(), " steps");
        const grpc::Status st = RunGenerate(*t.stub, r, deadline, cancel_after, &frames, &done, &stream_error);
        const double s = elapsed();
        const grpc::StatusCode code = st.error_code();
        // RESOURCE_EXHAUSTED: the queue was full, or the deadline could not be met.
        bool allowed = code == grpc::StatusCode::OK || code == grpc::StatusCode::RESOURCE_EXHAUSTED;
        if (kind == CallKind::kCancelled) allowed |= code == grpc::StatusCode::CANCELLED;
        if (kind == CallKind::kShortDeadline) allowed |= code == grpc::StatusCode::DEADLINE_EXCEEDED;
        std::string why = stream_error;
        if (st.ok() && (frames != expected_frames || done != 1)) {
          why = absl::StrCat("OK with ", frames, " of ", expected_frames, " frames and ", done, " Done");
        }
        if (kind != CallKind::kShortDeadline && code == grpc::StatusCode::DEADLINE_EXCEEDED) {
          std::lock_guard<std::mutex> lock(tally->mu);
          ++tally->safety_deadline_hits;
        }
        tally->Record(kind, variant, st, s, allowed && why.empty(), why);
        break;
      }
      case CallKind::kBadField: {
        const v1::GenerateMotionRequest r = BadFieldRequest(t, rng, id, &variant);
        const grpc::Status st = RunGenerate(*t.stub, r, milliseconds(kSafetyDeadline), -1, &frames, &done, &stream_error);
        const bool refused = st.error_code() == grpc::StatusCode::INVALID_ARGUMENT && frames == 0 && done == 0;
        if (st.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) {
          std::lock_guard<std::mutex> lock(tally->mu);
          ++tally->safety_deadline_hits;
        }
        tally->Record(kind, variant, st, elapsed(), refused, stream_error);
        break;
      }
      case CallKind::kUnparseable: {
        const std::string bytes = UnparseableBytes(t, rng, &variant);
        int responses = 0;
        const grpc::Status st = testing::CallWithBytes(t.channel, bytes, &responses);
        if (st.error_code() == grpc::StatusCode::DEADLINE_EXCEEDED) {
          std::lock_guard<std::mutex> lock(tally->mu);
          ++tally->safety_deadline_hits;
        }
        // Issue 19: bytes that do not parse are INVALID_ARGUMENT. Before that fix gRPC itself
        // answers UNIMPLEMENTED (its fallback when deserialisation fails; smd's handler never
        // runs, so smd_requests_total does not count the call either).
        tally->Record(kind, variant, st, elapsed(), st.error_code() == grpc::StatusCode::INVALID_ARGUMENT);
        break;
      }
    }
    // A little think time, so that the cheap refusals do not crowd out the generations.
    std::this_thread::sleep_for(milliseconds(Uniform(rng, 0, 20)));
  }
}

void RunPhase(const Traffic& t, int phase, seconds duration, Tally* tally) {
  const Clock::time_point until = Clock::now() + duration;
  std::vector<std::thread> threads;
  for (int i = 0; i < kClientThreads; ++i) threads.emplace_back(ClientLoop, std::cref(t), i, phase, until, tally);
  for (std::thread& th : threads) th.join();
}

// Scrapes until the server has closed every call it has: nothing active or queued and
// smd_requests_total summing to `expected`, or (if it never does) unchanged for 3 s while
// idle; at most 60 s. Returns the last scrape.
std::map<std::string, double> ScrapeWhenSettled(int port, int64_t expected) {
  const Clock::time_point give_up = Clock::now() + seconds(60);
  std::map<std::string, double> scrape;
  int64_t last_total = -1;
  Clock::time_point unchanged_since = Clock::now();
  for (;;) {
    scrape = testing::Scrape(port);
    const int64_t total = Sum(ServerCodes(scrape));
    const bool idle = Value(scrape, "smd_active_requests") == 0 && Value(scrape, "smd_queued_requests") == 0;
    if (total != last_total) {
      last_total = total;
      unchanged_since = Clock::now();
    }
    if (idle && (total == expected || Clock::now() - unchanged_since > seconds(3))) break;
    if (Clock::now() > give_up) break;
    std::this_thread::sleep_for(milliseconds(250));
  }
  return scrape;
}

// The resident memory of an idle server: after the allocator's caches have had a moment.
int64_t IdleResidentKiB(pid_t pid) {
  std::this_thread::sleep_for(seconds(2));
  return ResidentKiB(pid);
}

TEST(Soak, MixedTrafficKeepsTheServerServingAndBounded) {
  std::vector<std::string> flags = {"--model", testing::BundledModel()};
  flags.insert(flags.end(), kServerFlags.begin(), kServerFlags.end());
  testing::ServerProcess server(flags);
  ASSERT_TRUE(server.Start()) << server.error();
  ASSERT_GT(server.metrics_port(), 0);
  const pid_t pid = server.pid();

  Traffic t;
  t.channel = server.Channel();
  t.stub = v1::MotionService::NewStub(t.channel);
  {
    grpc::ClientContext context;
    ASSERT_TRUE(t.stub->GetModelInfo(&context, {}, &t.info).ok());
  }
  {
    grpc::ClientContext context;
    v1::Body body;
    ASSERT_TRUE(t.stub->GetBody(&context, {}, &body).ok());
    t.template_vertices = body.vertices();
  }
  ASSERT_GT(t.info.actions_size(), 0);
  // The template by its vertices, and four bodies by shape parameters within their ranges.
  t.bodies.push_back({});
  std::mt19937_64 body_rng(kTrafficSeed);
  for (int b = 0; b < 4; ++b) {
    BodyChoice choice{false, {}};
    for (const v1::ShapeComponent& c : t.info.shape_components()) {
      choice.shape.push_back(std::uniform_real_distribution<float>(c.min(), c.max())(body_rng));
    }
    t.bodies.push_back(choice);
  }

  const int64_t start_kib = ResidentKiB(pid);
  Tally tally;
  RunPhase(t, /*phase=*/0, kWarmUpDuration, &tally);
  int64_t warm_up_calls = 0;
  {
    std::lock_guard<std::mutex> lock(tally.mu);
    warm_up_calls = tally.ended;
  }
  ScrapeWhenSettled(server.metrics_port(), warm_up_calls);
  const int64_t warm_kib = IdleResidentKiB(pid);

  RunPhase(t, /*phase=*/1, kMainRunDuration, &tally);
  const std::map<std::string, double> scrape = ScrapeWhenSettled(server.metrics_port(), tally.ended);
  const int64_t end_kib = IdleResidentKiB(pid);
  const std::map<std::string, int64_t> server_codes = ServerCodes(scrape);
  const auto health = testing::HealthOf(t.channel);
  const bool running = Running(pid);

  // The figures, for the notes.
  std::printf("soak: %lld s warm-up + %lld s run, %d client threads, traffic seed %llu, server flags %s\n",
              static_cast<long long>(kWarmUpDuration.count()), static_cast<long long>(kMainRunDuration.count()),
              kClientThreads, static_cast<unsigned long long>(kTrafficSeed), absl::StrJoin(kServerFlags, " ").c_str());
  std::printf("soak: calls started %lld, ended with a status %lld (warm-up %lld, run %lld); %lld hit the %lld s "
              "safety deadline\n",
              static_cast<long long>(tally.started), static_cast<long long>(tally.ended),
              static_cast<long long>(warm_up_calls), static_cast<long long>(tally.ended - warm_up_calls),
              static_cast<long long>(tally.safety_deadline_hits), static_cast<long long>(kSafetyDeadline.count()));
  for (const auto& [kind, codes] : tally.by_kind) {
    std::printf("soak:   %-24s %6lld calls, longest %.2f s: %s\n", KindName(kind),
                static_cast<long long>(Sum(codes)), tally.longest_seconds[kind], Join(codes).c_str());
  }
  std::printf("soak: codes the clients saw:        %s (total %lld)\n", Join(tally.by_code).c_str(),
              static_cast<long long>(Sum(tally.by_code)));
  std::printf("soak: smd_requests_total by code:   %s (total %lld)\n", Join(server_codes).c_str(),
              static_cast<long long>(Sum(server_codes)));
  std::printf("soak: VmRSS at start %.1f MiB, after warm-up %.1f MiB, after the run %.1f MiB (%+.1f %%)\n",
              start_kib / 1024.0, warm_kib / 1024.0, end_kib / 1024.0, 100.0 * (end_kib - warm_kib) / warm_kib);
  std::printf("soak: health %s, process %s\n", grpc::health::v1::HealthCheckResponse::ServingStatus_Name(health).c_str(),
              running ? "running" : "gone");
  std::fflush(stdout);

  // Every call ended with a status, none by running into its safety deadline.
  EXPECT_EQ(tally.ended, tally.started);
  EXPECT_EQ(tally.safety_deadline_hits, 0);
  // Each kind of call ended as it may (the list says how others ended).
  EXPECT_EQ(tally.surprise_count, 0) << absl::StrJoin(tally.surprises, "\n");
  // The mix did exercise the server: generations finished and bad requests were refused.
  EXPECT_GT(CountOf(tally.by_code, "OK"), 0);
  EXPECT_GT(CountOf(tally.by_code, "INVALID_ARGUMENT"), 0);

  // Alive and serving.
  EXPECT_TRUE(running);
  EXPECT_EQ(health, grpc::health::v1::HealthCheckResponse::SERVING);

  // Memory: no growth past the bound between the warm-up and the end. (A drop is not a
  // failure: the allocator may give memory back.)
  ASSERT_GT(warm_kib, 0);
  ASSERT_GT(end_kib, 0);
  EXPECT_LE(end_kib, warm_kib * (1 + kMemoryGrowthBound))
      << "VmRSS grew from " << warm_kib << " KiB after the warm-up to " << end_kib << " KiB after the run";

  // smd_requests_total against the calls sent. Every call reaches smd's handler and is
  // counted once with the status the server finished it with: cancellations are sent only
  // after Accepted, so the server has the call (a client that cancels before its request
  // arrives is a call the server never saw). The client sees that same status, except for
  // the calls it ends itself — its own TryCancel (CANCELLED) and its own deadline
  // (DEADLINE_EXCEEDED) — where the server may have finished first or differently:
  //  - cancelled after Accepted: the server says CANCELLED, or OK when the motion was done
  //    and its end was on the way;
  //  - client deadline passed: the server says DEADLINE_EXCEEDED (its check between steps),
  //    CANCELLED (gRPC cancels the call at the deadline, and the request is retired as
  //    cancelled), OK (it finished as the deadline passed), or RESOURCE_EXHAUSTED (refused
  //    for the deadline, the refusal still on the way).
  // So the totals are equal; codes only the server produces are equal or, for OK and
  // RESOURCE_EXHAUSTED, the server has at most the calls the client ended itself more; and
  // the server has no more CANCELLED + DEADLINE_EXCEEDED than the client saw.
  const int64_t client_ended_itself = CountOf(tally.by_code, "CANCELLED") + CountOf(tally.by_code, "DEADLINE_EXCEEDED");
  EXPECT_EQ(Sum(server_codes), Sum(tally.by_code))
      << "smd_requests_total counts " << Sum(server_codes) << " calls; the clients sent " << Sum(tally.by_code)
      << "\nclients: " << Join(tally.by_code) << "\nserver:  " << Join(server_codes);
  std::map<std::string, int64_t> all_codes = tally.by_code;
  for (const auto& [code, n] : server_codes) all_codes[code] += 0;
  for (const auto& [code, unused] : all_codes) {
    const int64_t s = CountOf(server_codes, code), c = CountOf(tally.by_code, code);
    if (code == "OK" || code == "RESOURCE_EXHAUSTED") {
      EXPECT_GE(s, c) << code;
      EXPECT_LE(s - c, client_ended_itself) << code;
    } else if (code == "CANCELLED" || code == "DEADLINE_EXCEEDED") {
      // Checked together below.
    } else {
      EXPECT_EQ(s, c) << "smd_requests_total{code=\"" << code << "\"} vs the calls that ended with it";
    }
  }
  EXPECT_LE(CountOf(server_codes, "DEADLINE_EXCEEDED"), CountOf(tally.by_code, "DEADLINE_EXCEEDED"));
  EXPECT_LE(CountOf(server_codes, "CANCELLED") + CountOf(server_codes, "DEADLINE_EXCEEDED"), client_ended_itself);

  // And it still stops cleanly.
  EXPECT_EQ(server.Terminate(), 0);
}

}  // namespace
}  // namespace smd
