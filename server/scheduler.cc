#include "server/scheduler.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/model/motion_generator.h"
#include "spdlog/spdlog.h"

namespace smd::server {
namespace {

int RowsOf(const GuidanceScales& g) { return static_cast<int>(GuidanceRows(g).size()); }

}  // namespace

Scheduler::Scheduler(ModelBundle* bundle, SchedulerOptions options)
    : bundle_(bundle),
      options_(options),
      schedule_(*NoiseSchedule::Cosine(bundle->diffusion_steps)),
      thread_([this] { Loop(); }) {}

Scheduler::~Scheduler() { Shutdown(); }

absl::StatusOr<int> Scheduler::Submit(std::shared_ptr<GenerationJob> job) {
  if (RowsOf(job->guidance) > options_.max_rows) {
    return absl::InvalidArgumentError(absl::StrCat(
        "guidance: needs ", RowsOf(job->guidance), " model rows, the server allows ",
        options_.max_rows));
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (stopping_) return absl::UnavailableError("the server is shutting down");
  if (static_cast<int>(queue_.size()) >= options_.max_queue) {
    return absl::ResourceExhaustedError(
        absl::StrCat("the queue is full (", options_.max_queue, " requests waiting)"));
  }
  job->submitted = Clock::now();
  const int position = static_cast<int>(queue_.size());
  if (job->on_accepted) job->on_accepted(position);
  queue_.push_back(std::move(job));
  cv_.notify_one();
  return position;
}

void Scheduler::Shutdown() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
    cv_.notify_one();
  }
  if (thread_.joinable()) thread_.join();
}

int64_t Scheduler::StepsLeftLocked() const {
  int64_t steps = active_steps_left_;
  for (const auto& job : queue_) steps += job->sampler.steps;
  return steps;
}

std::pair<double, double> Scheduler::Estimate(const GenerationJob& job) const {
  std::lock_guard<std::mutex> lock(mu_);
  // A crude model: batched steps cost about the same whatever their rows, so a job waits
  // for the work ahead of it spread over the slots, then runs its own steps.
  const double step = mean_step_seconds_ > 0 ? mean_step_seconds_ : 0.02;
  const double ahead = queue_.empty() && active_ < options_.max_rows ? 0.0
                                                                     : step * StepsLeftLocked() /
                                                                           std::max(1, active_);
  return {ahead, ahead + step * job.sampler.steps};
}

SchedulerLoad Scheduler::Load() const {
  std::lock_guard<std::mutex> lock(mu_);
  return {active_, static_cast<int>(queue_.size()), StepsLeftLocked()};
}

absl::StatusOr<Scheduler::Slot> Scheduler::MakeSlot(std::shared_ptr<GenerationJob> job) const {
  absl::StatusOr<SamplingPlan> plan = SamplingPlan::Create(schedule_, job->sampler);
  if (!plan.ok()) return plan.status();
  Slot slot{std::move(job), *std::move(plan), at::make_generator<at::CPUGeneratorImpl>(0),
            torch::Tensor(), 0, 0};
  slot.generator = at::make_generator<at::CPUGeneratorImpl>(slot.job->seed);
  const int64_t rows = bundle_->config.k + 2;
  // The same draw as MotionGenerator::Generate: x_T first, then one draw per noisy step.
  slot.x = torch::randn({1, slot.job->frames, rows, 3}, slot.generator, torch::kFloat32)[0]
               .to(bundle_->basis.device());
  slot.rows = RowsOf(slot.job->guidance);
  return slot;
}

void Scheduler::AdmitLocked() {
  int rows = 0;
  for (const Slot& s : slots_) rows += s.rows;
  while (!queue_.empty() && rows + RowsOf(queue_.front()->guidance) <= options_.max_rows) {
    std::shared_ptr<GenerationJob> job = std::move(queue_.front());
    queue_.pop_front();
    absl::StatusOr<Slot> slot = MakeSlot(job);
    if (!slot.ok()) {
      job->on_done(slot.status());
      continue;
    }
    job->started = Clock::now();
    if (options_.metrics != nullptr) {
      options_.metrics->queue_duration.Observe(
          std::chrono::duration<double>(job->started - job->submitted).count());
    }
    rows += slot->rows;
    active_steps_left_ += slot->plan.num_steps();
    slots_.push_back(*std::move(slot));
    ++active_;
  }
}

void Scheduler::Retire(size_t i, absl::StatusOr<torch::Tensor> result) {
  Slot slot = std::move(slots_[i]);
  slots_.erase(slots_.begin() + static_cast<std::ptrdiff_t>(i));
  {
    std::lock_guard<std::mutex> lock(mu_);
    --active_;
    active_steps_left_ -= slot.plan.num_steps() - slot.step;
  }
  slot.job->on_done(std::move(result));
}

bool Scheduler::StepAll() {
  torch::NoGradGuard no_grad;
  // Retire cancelled and expired requests before spending a forward on them.
  const Clock::time_point now = Clock::now();
  for (size_t i = slots_.size(); i-- > 0;) {
    const GenerationJob& job = *slots_[i].job;
    if (job.cancelled.load()) {
      Retire(i, absl::CancelledError("cancelled by the client"));
    } else if (now > job.deadline) {
      Retire(i, absl::DeadlineExceededError(absl::StrCat(
                    "deadline passed at step ", slots_[i].step, " of ", slots_[i].plan.num_steps())));
    }
  }
  if (slots_.empty()) return false;

  std::vector<DenoiseItem> items;
  items.reserve(slots_.size());
  int rows = 0;
  for (const Slot& s : slots_) {
    items.push_back({s.x, s.plan.timestep(s.step), s.job->dynamic, s.job->shape, s.job->guidance});
    rows += s.rows;
  }
  if (options_.metrics != nullptr) {
    options_.metrics->batch_rows.Observe(rows);
    options_.metrics->denoise_steps.Increment(static_cast<double>(slots_.size()));
  }
  std::vector<torch::Tensor> x0_hat;
  try {
    x0_hat = GuidedPredictions(*bundle_, items);
  } catch (const std::exception& e) {
    // A failed forward fails this step's requests, never the server.
    spdlog::error("denoising step failed for {} requests: {}", slots_.size(), e.what());
    while (!slots_.empty()) Retire(slots_.size() - 1, absl::InternalError(e.what()));
    return false;
  }
  for (size_t i = 0; i < slots_.size(); ++i) {
    Slot& s = slots_[i];
    torch::Tensor noise;
    if (s.plan.NeedsNoise(s.step)) {
      noise = torch::randn({1, s.job->frames, s.x.size(1), 3}, s.generator, torch::kFloat32)[0]
                  .to(s.x.device());
    }
    s.x = s.plan.Step(s.step, s.x, x0_hat[i], noise);
    ++s.step;
    {
      std::lock_guard<std::mutex> lock(mu_);
      --active_steps_left_;
    }
    torch::Tensor preview;
    if (s.job->preview_every > 0 && s.step % s.job->preview_every == 0 && s.step < s.plan.num_steps()) {
      preview = DecodeSample(*bundle_, x0_hat[i]).to(torch::kCPU);
    }
    if (s.job->on_progress) s.job->on_progress(s.step, s.plan.num_steps(), preview);
  }
  for (size_t i = slots_.size(); i-- > 0;) {
    Slot& s = slots_[i];
    if (s.step < s.plan.num_steps()) continue;
    torch::Tensor x0 = DecodeSample(*bundle_, s.x).to(torch::kCPU);
    Retire(i, std::move(x0));
  }
  return true;
}

void Scheduler::Loop() {
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return stopping_ || !queue_.empty() || !slots_.empty(); });
      if (stopping_ && queue_.empty() && slots_.empty()) return;
      AdmitLocked();
    }
    const Clock::time_point start = Clock::now();
    if (!StepAll()) continue;
    const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
    if (options_.metrics != nullptr) options_.metrics->step_duration.Observe(seconds);
    std::lock_guard<std::mutex> lock(mu_);
    mean_step_seconds_ = mean_step_seconds_ == 0 ? seconds : 0.9 * mean_step_seconds_ + 0.1 * seconds;
  }
}

}  // namespace smd::server
