// Step-level continuous batching of generation requests (issue "smd-server"), in the
// style of llama.cpp's server: a fixed set of slots, and one visible loop that between
// denoising steps retires finished, failed, cancelled and expired requests, admits queued
// ones while their guidance rows fit, and runs one STAE forward over every active row.
//
//   BundleDenoiser denoiser(&bundle);
//   Scheduler scheduler(&denoiser, {.max_rows = 48, .max_queue = 64});
//   auto job = std::make_shared<GenerationJob>();   // conditions, sampler, seed, callbacks
//   SMD_ASSIGN_OR_RETURN(int position, scheduler.Submit(job));
//   ...                                              // job->on_done is called exactly once
//   scheduler.Cancel(job);                           // the client went away
//   scheduler.Shutdown();                            // finishes in-flight work, then stops
//
// Requests with different samplers, step counts, lengths and guidance share a step. Each
// request draws its noise from its own CPU generator seeded with its seed, in the same order
// as MotionGenerator::Generate, so a motion never depends on its batch-mates and equals
// the offline `smd generate` result for the same seed (up to float rounding).
//
// Failures stay with the request they belong to: when a batched forward fails, the step is
// retried one request at a time, and only the requests whose forward fails again end with
// INTERNAL; an exception anywhere in a request's step (noise, sampler update, preview,
// decoding, its callbacks) ends that request alone. The loop itself never throws.
//
// Threads: Submit, Cancel, Estimate, Load and Shutdown are called from any thread (gRPC
// handlers, the condition encoder, main). The callbacks run on the scheduler's own thread,
// except on_accepted (on Submit's caller, before Submit returns) and the on_done of a job
// cancelled while still queued (on Cancel's caller). No callback, tensor allocation, noise
// draw or device copy runs while mu_ is held.
#ifndef SMD_SERVER_SCHEDULER_H_
#define SMD_SERVER_SCHEDULER_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <torch/torch.h>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/synchronization/mutex.h"
#include "core/diffusion/guidance.h"
#include "core/diffusion/noise_schedule.h"
#include "core/diffusion/sampler.h"
#include "server/denoiser.h"
#include "server/server_metrics.h"

namespace smd::server {

using Clock = std::chrono::steady_clock;

// One generation as the scheduler sees it. The callbacks must return quickly (hand work
// off; never block on the network); one that throws ends its own request with INTERNAL.
struct GenerationJob {
  std::string id;
  torch::Tensor dynamic;  // [latent] on the model's device
  torch::Tensor shape;    // [shape_dim]
  int frames = 60;
  SamplerSpec sampler;
  GuidanceScales guidance;
  uint64_t seed = 0;
  int preview_every = 0;  // steps; 0: no previews
  Clock::time_point deadline = Clock::time_point::max();
  std::atomic<bool> cancelled{false};  // set by Cancel
  // Set before Cancel when gRPC cancelled the call because its deadline passed (its clock
  // and this one differ by a few ms): the job then ends with DEADLINE_EXCEEDED.
  std::atomic<bool> expired{false};

  // From Submit, before the job can start (so it precedes every progress report): the
  // queue position.
  std::function<void(int position)> on_accepted;
  // After each step: steps done (1..steps) and, every preview_every steps, the current x0
  // estimate in world rows [F, k + 2, 3] on the CPU (else undefined).
  std::function<void(int step, int steps, const torch::Tensor& preview)> on_progress;
  // Exactly once: x0 in world rows [F, k + 2, 3] on the CPU, or why there is none
  // (CANCELLED, DEADLINE_EXCEEDED, UNAVAILABLE on shutdown, INTERNAL).
  std::function<void(absl::StatusOr<torch::Tensor> x0)> on_done;

  Clock::time_point submitted, started;  // set by the scheduler
};

// OK while `job` should go on; else why it ends now: DEADLINE_EXCEEDED once its deadline
// passed (or `expired` is set), CANCELLED once `cancelled` is set; `when` ends the message
// ("deadline passed before <when>").
absl::Status EndedBefore(const GenerationJob& job, Clock::time_point now, absl::string_view when);

struct SchedulerOptions {
  int max_rows = 48;   // STAE rows per forward (requests x their guidance rows)
  int max_queue = 64;  // waiting requests; Submit refuses beyond this
  ServerMetrics* metrics = nullptr;  // step duration, batch rows, steps done; may be null
};

struct SchedulerLoad {
  int active = 0, queued = 0;
  int64_t pending_steps = 0;  // request-steps left over active and queued jobs
};

// When a job submitted now would start and finish, in seconds from now.
struct SchedulerEstimate {
  double start_seconds = 0, finish_seconds = 0;
  // False until a step has been timed: the figures then rest on a guessed step time, and
  // nothing should be refused on them.
  bool measured = false;
};

class Scheduler {
 public:
  // `denoiser` must outlive the scheduler. Starts the denoising thread.
  Scheduler(Denoiser* denoiser, SchedulerOptions options);
  ~Scheduler();  // Shutdown()
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  // Queues `job` and returns its queue position (0: it starts at the next step).
  // RESOURCE_EXHAUSTED when the queue is full, UNAVAILABLE after Shutdown began,
  // INVALID_ARGUMENT when the job alone needs more rows than max_rows. On error nothing
  // of the job's is called.
  absl::StatusOr<int> Submit(std::shared_ptr<GenerationJob> job);

  // Ends `job` with CANCELLED. A queued job leaves the queue at once (it no longer counts
  // against max_queue or pending steps, and never draws noise) and its on_done runs here;
  // an active one ends before the next forward. Nothing if the job already ended.
  void Cancel(const std::shared_ptr<GenerationJob>& job);

  // Stops admission, lets active and queued jobs finish, joins the thread. Idempotent.
  void Shutdown();

  // From the rows of the active and queued jobs: the steps until `job`'s rows would fit,
  // then its own steps, at the recent mean step time.
  SchedulerEstimate Estimate(const GenerationJob& job) const;
  SchedulerLoad Load() const;
  const SchedulerOptions& options() const { return options_; }

 private:
  struct Slot {
    std::shared_ptr<GenerationJob> job;
    SamplingPlan plan;
    at::Generator generator;
    torch::Tensor x;  // [F, k + 2, 3] normalised, current x_t
    int step = 0;
    int rows = 0;     // guidance rows this job adds to a forward
  };
  // A job's claim on future steps, for estimates: its rows for `steps` more steps.
  struct Work {
    int rows = 0;
    int64_t steps = 0;
  };
  using JobList = std::list<std::shared_ptr<GenerationJob>>;

  void Loop();
  // Moves cancelled and expired jobs out of the queue into `ended`, then queued jobs into
  // `admitted` (in order) while their rows fit beside the active slots.
  void TakeQueuedLocked(JobList* admitted, JobList* ended) ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  // Gives each admitted job a slot (its plan and x_T); a job that cannot start ends.
  void Start(JobList admitted);
  // One batched denoising step over every slot; retires finished and failed slots.
  void StepAll();
  // The x0 predictions of `items`, batched, or one at a time after a batched failure.
  std::vector<absl::StatusOr<torch::Tensor>> PredictEach(const std::vector<DenoiseItem>& items);
  // Copies the slots' remaining work into the guarded summary that Estimate and Load read.
  void PublishLocked() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_);
  void Retire(size_t slot_index, absl::StatusOr<torch::Tensor> result);
  absl::StatusOr<Slot> MakeSlot(std::shared_ptr<GenerationJob> job) const;
  // Calls job.on_done, catching what it throws.
  static void Finish(GenerationJob& job, absl::StatusOr<torch::Tensor> result);

  // Constant after construction.
  Denoiser* const denoiser_;
  const SchedulerOptions options_;
  const NoiseSchedule schedule_;

  mutable absl::Mutex mu_;
  absl::CondVar wake_;  // work queued, or Shutdown began
  JobList queue_ ABSL_GUARDED_BY(mu_);
  int reserved_ ABSL_GUARDED_BY(mu_) = 0;  // Submits between their check and their push
  // What the active slots still have to do; reserved to max_rows entries, so that
  // publishing never allocates under the lock.
  std::vector<Work> active_work_ ABSL_GUARDED_BY(mu_);
  int64_t active_steps_left_ ABSL_GUARDED_BY(mu_) = 0;
  double mean_step_seconds_ ABSL_GUARDED_BY(mu_) = 0;
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;

  // Confined to the loop thread.
  std::vector<Slot> slots_;
  std::thread thread_;
};

}  // namespace smd::server

#endif  // SMD_SERVER_SCHEDULER_H_
