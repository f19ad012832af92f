// Step-level continuous batching of generation requests (issue "smd-server"), in the
// style of llama.cpp's server: a fixed set of slots, and one visible loop that between
// denoising steps retires finished or cancelled requests, admits queued ones while their
// guidance rows fit, and runs one STAE forward over every active row.
//
//   Scheduler scheduler(&bundle, {.max_rows = 48, .max_queue = 64});
//   auto job = std::make_shared<GenerationJob>();   // conditions, sampler, seed, callbacks
//   SMD_ASSIGN_OR_RETURN(int position, scheduler.Submit(job));
//   ...                                              // job->on_done is called exactly once
//   scheduler.Shutdown();                            // finishes in-flight work, then stops
//
// Requests with different samplers, step counts, lengths and guidance share a step. Each
// request draws its noise from its own CPU generator seeded with its seed, in the same order
// as MotionGenerator::Generate, so a motion never depends on its batch-mates and equals
// the offline `smd generate` result for the same seed (up to float rounding).
#ifndef SMD_SERVER_SCHEDULER_H_
#define SMD_SERVER_SCHEDULER_H_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <torch/torch.h>

#include "absl/status/statusor.h"
#include "core/diffusion/guidance.h"
#include "core/diffusion/sampler.h"
#include "core/model/model_bundle.h"
#include "server/server_metrics.h"

namespace smd::server {

using Clock = std::chrono::steady_clock;

// One generation as the scheduler sees it. The callbacks run on the scheduler's thread and
// must return quickly (hand work off; never block on the network).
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
  std::atomic<bool> cancelled{false};  // set by the RPC when the client goes away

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

struct SchedulerOptions {
  int max_rows = 48;   // STAE rows per forward (requests x their guidance rows)
  int max_queue = 64;  // waiting requests; Submit refuses beyond this
  ServerMetrics* metrics = nullptr;  // step duration, batch rows, steps done; may be null
};

struct SchedulerLoad {
  int active = 0, queued = 0;
  int64_t pending_steps = 0;  // request-steps left over active and queued jobs
};

class Scheduler {
 public:
  // `bundle` must outlive the scheduler. Starts the denoising thread.
  Scheduler(ModelBundle* bundle, SchedulerOptions options);
  ~Scheduler();  // Shutdown()
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  // Queues `job` and returns its queue position (0: it starts at the next step).
  // RESOURCE_EXHAUSTED when the queue is full, UNAVAILABLE after Shutdown began,
  // INVALID_ARGUMENT when the job alone needs more rows than max_rows.
  absl::StatusOr<int> Submit(std::shared_ptr<GenerationJob> job);

  // Stops admission, lets active and queued jobs finish, joins the thread. Idempotent.
  void Shutdown();

  // Seconds until a job submitted now would start and finish, from the current load.
  std::pair<double, double> Estimate(const GenerationJob& job) const;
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

  void Loop();
  // Under mu_: moves queued jobs into slots while their rows fit.
  void AdmitLocked();
  // One batched denoising step over every slot; retires finished slots. False when no
  // forward ran (every slot was cancelled or expired, or the forward failed).
  bool StepAll();
  void Retire(size_t slot_index, absl::StatusOr<torch::Tensor> result);
  absl::StatusOr<Slot> MakeSlot(std::shared_ptr<GenerationJob> job) const;
  int64_t StepsLeftLocked() const;

  ModelBundle* bundle_;
  SchedulerOptions options_;
  NoiseSchedule schedule_;

  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::shared_ptr<GenerationJob>> queue_;  // guarded by mu_
  std::vector<Slot> slots_;  // owned by the loop thread; sizes mirrored below
  int active_ = 0;           // guarded by mu_
  int64_t active_steps_left_ = 0;  // guarded by mu_
  double mean_step_seconds_ = 0;   // guarded by mu_
  bool stopping_ = false;          // guarded by mu_
  std::thread thread_;
};

}  // namespace smd::server

#endif  // SMD_SERVER_SCHEDULER_H_
