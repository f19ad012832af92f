// The scheduler on its own, with a predictor the tests script (server/denoiser.h): which
// request's row fails, when a forward is held, what each forward held. A forward predicts
// x0 = x_t / 2, so every request's motion is known without a model.
#include "server/scheduler.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>

#include "absl/synchronization/mutex.h"
#include "absl/synchronization/notification.h"

namespace smd::server {
namespace {

using std::chrono::milliseconds;

constexpr float kFailingRow = 666;   // a request whose forward returns an error
constexpr float kThrowingRow = 777;  // a request whose forward throws

// Requests are told apart by the first value of their dynamic embedding (their id).
float IdOf(const DenoiseItem& item) { return item.dynamic[0].item<float>(); }

class ScriptedDenoiser final : public Denoiser {
 public:
  absl::StatusOr<std::vector<torch::Tensor>> Predict(const std::vector<DenoiseItem>& items) override {
    std::vector<float> ids;
    int rows = 0;
    for (const DenoiseItem& item : items) {
      ids.push_back(IdOf(item));
      rows += static_cast<int>(GuidanceRows(item.guidance).size());
    }
    {
      absl::MutexLock lock(&mu_);
      calls_.push_back(ids);
      rows_.push_back(rows);
      ++waiting_;
      mu_.Await(absl::Condition(+[](bool* held) { return !*held; }, &held_));
      --waiting_;
    }
    std::vector<torch::Tensor> out;
    for (const DenoiseItem& item : items) {
      // Like a real batched forward: one bad row fails the whole call.
      if (IdOf(item) == kFailingRow) return absl::InternalError("the forward failed on a poisoned row");
      if (IdOf(item) == kThrowingRow) throw std::runtime_error("the forward threw on a poisoned row");
      out.push_back(item.x_t * 0.5);
    }
    return out;
  }
  absl::StatusOr<torch::Tensor> Decode(const torch::Tensor& x_n) override { return x_n.clone(); }
  int64_t rows_per_frame() const override { return 4; }
  const NoiseSchedule& schedule() const override { return schedule_; }
  torch::Device device() const override { return torch::kCPU; }

  // Forwards wait from Hold() until Release(); WaitUntilHeld() returns once one waits.
  void Hold() {
    absl::MutexLock lock(&mu_);
    held_ = true;
  }
  void WaitUntilHeld() {
    absl::MutexLock lock(&mu_);
    ASSERT_TRUE(mu_.AwaitWithTimeout(absl::Condition(+[](int* waiting) { return *waiting > 0; }, &waiting_),
                                     absl::Seconds(30)))
        << "no forward started";
  }
  void Release() {
    absl::MutexLock lock(&mu_);
    held_ = false;
  }
  std::vector<std::vector<float>> calls() {
    absl::MutexLock lock(&mu_);
    return calls_;
  }
  std::vector<int> rows() {
    absl::MutexLock lock(&mu_);
    return rows_;
  }
  // Whether any forward held request `id`.
  bool Saw(float id) {
    for (const auto& call : calls()) {
      for (float i : call) {
        if (i == id) return true;
      }
    }
    return false;
  }

 private:
  const NoiseSchedule schedule_ = *NoiseSchedule::Cosine(100);
  absl::Mutex mu_;
  bool held_ ABSL_GUARDED_BY(mu_) = false;
  int waiting_ ABSL_GUARDED_BY(mu_) = 0;  // forwards waiting for Release
  std::vector<std::vector<float>> calls_ ABSL_GUARDED_BY(mu_);
  std::vector<int> rows_ ABSL_GUARDED_BY(mu_);
};

// A job and what the scheduler told it.
struct Tracked {
  std::shared_ptr<GenerationJob> job = std::make_shared<GenerationJob>();
  absl::Notification done;
  absl::StatusOr<torch::Tensor> result = absl::UnknownError("not done");
  std::thread::id done_on;

  // Waits for on_done (bounded) and returns its status.
  absl::Status Wait() {
    if (!done.WaitForNotificationWithTimeout(absl::Seconds(60))) return absl::UnknownError("on_done never came");
    return result.status();
  }
};

// Scales (1, 0) cost 1 row, (0.5, 0) 2 rows and (0.85, 0.7) 3 rows.
std::unique_ptr<Tracked> MakeJob(float id, int steps = 3, GuidanceScales guidance = {1, 0},
                                 SamplerKind kind = SamplerKind::kDdim) {
  auto t = std::make_unique<Tracked>();
  Tracked* raw = t.get();
  t->job->id = "job-" + std::to_string(static_cast<int>(id));
  t->job->dynamic = torch::full({2}, id);
  t->job->shape = torch::zeros({2});
  t->job->frames = 5;
  t->job->sampler = {kind, steps};
  t->job->guidance = guidance;
  t->job->seed = static_cast<uint64_t>(id);
  t->job->on_done = [raw](absl::StatusOr<torch::Tensor> x0) {
    raw->result = std::move(x0);
    raw->done_on = std::this_thread::get_id();
    raw->done.Notify();
  };
  return t;
}

// What the scripted predictor makes of a job run alone: the same sampler over x_T drawn
// from the job's seed, as the scheduler draws it.
torch::Tensor Expected(const GenerationJob& job) {
  SamplingPlan plan = *SamplingPlan::Create(*NoiseSchedule::Cosine(100), job.sampler);
  at::Generator g = at::make_generator<at::CPUGeneratorImpl>(job.seed);
  torch::Tensor x = torch::randn({1, job.frames, 4, 3}, g, torch::kFloat32)[0];
  for (int i = 0; i < plan.num_steps(); ++i) {
    torch::Tensor noise;
    if (plan.NeedsNoise(i)) noise = torch::randn({1, job.frames, 4, 3}, g, torch::kFloat32)[0];
    x = plan.Step(i, x, x * 0.5, noise);
  }
  return x;
}

// Holds the denoiser's forwards and submits `held`; returns once its first forward waits,
// so that what the test submits next queues behind it.
void StartHeld(Scheduler& scheduler, ScriptedDenoiser& denoiser, Tracked& held) {
  denoiser.Hold();
  ASSERT_TRUE(scheduler.Submit(held.job).ok());
  denoiser.WaitUntilHeld();
}

TEST(Scheduler, AFailingRowFailsOnlyItsRequest) {
  for (float poison : {kFailingRow, kThrowingRow}) {
    ScriptedDenoiser denoiser;
    Scheduler scheduler(&denoiser, {.max_rows = 48, .max_queue = 8});
    // The first job is held in its first forward, so that the others queue and then all
    // share the next one.
    auto first = MakeJob(1);
    StartHeld(scheduler, denoiser, *first);
    auto good = MakeJob(2, 3, {1, 0}, SamplerKind::kDdpm);
    auto bad = MakeJob(poison);
    auto other = MakeJob(3, 4, {0.85f, 0.7f});
    for (Tracked* t : {good.get(), bad.get(), other.get()}) ASSERT_TRUE(scheduler.Submit(t->job).ok());
    denoiser.Release();

    EXPECT_EQ(bad->Wait().code(), absl::StatusCode::kInternal) << poison;
    EXPECT_NE(bad->result.status().message().find("poisoned row"), std::string::npos)
        << bad->result.status().message();
    for (Tracked* t : {first.get(), good.get(), other.get()}) {
      ASSERT_TRUE(t->Wait().ok()) << t->job->id << ": " << t->result.status();
      // Its batch-mate's failure changed nothing: the motion is what it alone gives.
      EXPECT_TRUE(torch::allclose(*t->result, Expected(*t->job), 1e-5, 1e-6)) << t->job->id;
    }
    // The failed batch was retried one request at a time, and the bad one was dropped
    // after its own failure.
    const std::vector<std::vector<float>> calls = denoiser.calls();
    ASSERT_GE(calls.size(), 2u);
    EXPECT_EQ(calls[1].size(), 4u);
    int alone = 0;
    for (const auto& c : calls) alone += c.size() == 1 && c[0] == poison;
    EXPECT_EQ(alone, 1) << "the bad request is retried once, alone";
    for (size_t i = 6; i < calls.size(); ++i) {
      for (float id : calls[i]) EXPECT_NE(id, poison) << "forward " << i << " still held the failed request";
    }
  }
}

TEST(Scheduler, AThrowingCallbackEndsOnlyItsOwnRequest) {
  ScriptedDenoiser denoiser;
  Scheduler scheduler(&denoiser, {.max_rows = 48, .max_queue = 8});
  auto first = MakeJob(1);
  StartHeld(scheduler, denoiser, *first);
  auto throwing = MakeJob(2);
  throwing->job->on_progress = [](int, int, const torch::Tensor&) { throw std::runtime_error("client bug"); };
  ASSERT_TRUE(scheduler.Submit(throwing->job).ok());
  denoiser.Release();
  EXPECT_EQ(throwing->Wait().code(), absl::StatusCode::kInternal);
  EXPECT_NE(throwing->result.status().message().find("client bug"), std::string::npos);
  EXPECT_TRUE(first->Wait().ok()) << first->result.status();
}

TEST(Scheduler, CancellingAQueuedRequestFreesItsPlaceAtOnce) {
  ScriptedDenoiser denoiser;
  // One 3-row job at a time, one waiting.
  Scheduler scheduler(&denoiser, {.max_rows = 3, .max_queue = 1});
  auto running = MakeJob(1, 5, {0.85f, 0.7f});
  StartHeld(scheduler, denoiser, *running);
  auto queued = MakeJob(2, 7, {0.85f, 0.7f});
  ASSERT_EQ(*scheduler.Submit(queued->job), 0);
  auto refused = MakeJob(3, 5, {0.85f, 0.7f});
  EXPECT_EQ(scheduler.Submit(refused->job).status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_EQ(scheduler.Load().queued, 1);
  const int64_t pending = scheduler.Load().pending_steps;

  // The denoising thread is still held in its forward: the queued job ends here and now.
  scheduler.Cancel(queued->job);
  ASSERT_TRUE(queued->done.HasBeenNotified());
  EXPECT_EQ(queued->result.status().code(), absl::StatusCode::kCancelled);
  EXPECT_EQ(queued->done_on, std::this_thread::get_id());
  EXPECT_EQ(scheduler.Load().queued, 0);
  EXPECT_EQ(scheduler.Load().pending_steps, pending - 7);
  auto next = MakeJob(4, 5, {0.85f, 0.7f});
  EXPECT_TRUE(scheduler.Submit(next->job).ok()) << "the cancelled job still held its place";

  denoiser.Release();
  EXPECT_TRUE(running->Wait().ok());
  EXPECT_TRUE(next->Wait().ok());
  EXPECT_FALSE(denoiser.Saw(2)) << "a cancelled queued job reached a forward";
  scheduler.Cancel(next->job);  // already done: nothing happens
}

TEST(Scheduler, CancellingARunningRequestEndsItBeforeTheNextForward) {
  ScriptedDenoiser denoiser;
  Scheduler scheduler(&denoiser, {.max_rows = 48, .max_queue = 8});
  auto running = MakeJob(1, 50);
  StartHeld(scheduler, denoiser, *running);
  scheduler.Cancel(running->job);
  EXPECT_FALSE(running->done.HasBeenNotified()) << "an active job ends on the scheduler's thread";
  denoiser.Release();
  EXPECT_EQ(running->Wait().code(), absl::StatusCode::kCancelled);
  EXPECT_EQ(denoiser.calls().size(), 1u);
}

TEST(Scheduler, DeadlinesEndQueuedAndRunningRequests) {
  ScriptedDenoiser denoiser;
  Scheduler scheduler(&denoiser, {.max_rows = 3, .max_queue = 8});
  auto running = MakeJob(1, 20, {0.85f, 0.7f});
  running->job->deadline = Clock::now() + milliseconds(200);
  StartHeld(scheduler, denoiser, *running);
  auto queued = MakeJob(2, 5, {0.85f, 0.7f});
  queued->job->deadline = Clock::now() + milliseconds(100);
  ASSERT_TRUE(scheduler.Submit(queued->job).ok());
  auto patient = MakeJob(3, 5, {0.85f, 0.7f});
  ASSERT_TRUE(scheduler.Submit(patient->job).ok());
  std::this_thread::sleep_for(milliseconds(300));  // both deadlines pass during the forward
  denoiser.Release();

  EXPECT_EQ(running->Wait().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_NE(running->result.status().message().find("step 2 of 20"), std::string::npos)
      << running->result.status().message();
  EXPECT_EQ(queued->Wait().code(), absl::StatusCode::kDeadlineExceeded);
  EXPECT_TRUE(patient->Wait().ok());
  EXPECT_FALSE(denoiser.Saw(2));
}

TEST(Scheduler, AdmitsInOrderWithinTheRowLimit) {
  ScriptedDenoiser denoiser;
  Scheduler scheduler(&denoiser, {.max_rows = 4, .max_queue = 16});
  auto first = MakeJob(1, 2, {0.85f, 0.7f});  // 3 rows
  StartHeld(scheduler, denoiser, *first);
  // 3 rows, 1 row, 2 rows, 3 rows: the 1-row job fits beside the first job, but admission
  // is in order, so it waits behind the 3-row job ahead of it.
  std::vector<std::unique_ptr<Tracked>> jobs;
  jobs.push_back(MakeJob(2, 2, {0.85f, 0.7f}));
  jobs.push_back(MakeJob(3, 2, {1, 0}));
  jobs.push_back(MakeJob(4, 2, {0.5f, 0}));
  jobs.push_back(MakeJob(5, 2, {0.85f, 0.7f}));
  for (size_t i = 0; i < jobs.size(); ++i) EXPECT_EQ(*scheduler.Submit(jobs[i]->job), static_cast<int>(i));
  denoiser.Release();
  ASSERT_TRUE(first->Wait().ok());
  for (auto& j : jobs) ASSERT_TRUE(j->Wait().ok()) << j->job->id;

  std::vector<float> order;
  for (const auto& call : denoiser.calls()) {
    for (float id : call) {
      if (std::find(order.begin(), order.end(), id) == order.end()) order.push_back(id);
    }
  }
  EXPECT_EQ(order, (std::vector<float>{1, 2, 3, 4, 5}));
  for (int rows : denoiser.rows()) EXPECT_LE(rows, 4);
  // Jobs 2 (3 rows) and 3 (1 row) shared their forwards: 4 rows.
  const std::vector<int> rows = denoiser.rows();
  EXPECT_NE(std::find(rows.begin(), rows.end(), 4), rows.end());

  auto too_wide = MakeJob(6, 2, {0.85f, 0.7f});
  Scheduler narrow(&denoiser, {.max_rows = 2, .max_queue = 16});
  absl::StatusOr<int> refused = narrow.Submit(too_wide->job);
  EXPECT_EQ(refused.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(refused.status().message().rfind("guidance:", 0), 0u) << refused.status().message();
  EXPECT_FALSE(too_wide->done.HasBeenNotified());
}

TEST(Scheduler, EstimatesCountRowsNotRequests) {
  ScriptedDenoiser denoiser;
  Scheduler scheduler(&denoiser, {.max_rows = 4, .max_queue = 16});
  auto running = MakeJob(1, 10, {0.85f, 0.7f});  // 3 of the 4 rows, 10 steps
  StartHeld(scheduler, denoiser, *running);

  // A 1-row job fits beside it and starts at once; a 3-row job waits for its 10 steps.
  auto narrow = MakeJob(2, 5, {1, 0});
  auto wide = MakeJob(3, 5, {0.85f, 0.7f});
  const SchedulerEstimate now = scheduler.Estimate(*narrow->job);
  EXPECT_EQ(now.start_seconds, 0);
  EXPECT_GT(now.finish_seconds, 0);
  const SchedulerEstimate later = scheduler.Estimate(*wide->job);
  ASSERT_GT(later.finish_seconds, later.start_seconds);
  EXPECT_NEAR(later.start_seconds / (later.finish_seconds - later.start_seconds), 10.0 / 5.0, 1e-9);

  // Behind a queued 3-row job the 1-row job waits too (admission is in order).
  ASSERT_TRUE(scheduler.Submit(wide->job).ok());
  const SchedulerEstimate behind = scheduler.Estimate(*narrow->job);
  EXPECT_NEAR(behind.start_seconds / (behind.finish_seconds - behind.start_seconds), 10.0 / 5.0, 1e-9);
  denoiser.Release();
  EXPECT_TRUE(running->Wait().ok());
  EXPECT_TRUE(wide->Wait().ok());
  // After timed steps the estimate rests on them.
  EXPECT_TRUE(scheduler.Estimate(*narrow->job).measured);
}

TEST(Scheduler, ShutdownFinishesQueuedWorkThenRefuses) {
  ScriptedDenoiser denoiser;
  Scheduler scheduler(&denoiser, {.max_rows = 3, .max_queue = 8});
  std::vector<std::unique_ptr<Tracked>> jobs;
  for (int i = 1; i <= 3; ++i) {
    jobs.push_back(MakeJob(static_cast<float>(i), 3, {0.85f, 0.7f}));
    ASSERT_TRUE(scheduler.Submit(jobs.back()->job).ok());
  }
  scheduler.Shutdown();
  for (auto& j : jobs) EXPECT_TRUE(j->done.HasBeenNotified() && j->result.ok()) << j->job->id;
  auto late = MakeJob(9);
  EXPECT_EQ(scheduler.Submit(late->job).status().code(), absl::StatusCode::kUnavailable);
}

}  // namespace
}  // namespace smd::server
