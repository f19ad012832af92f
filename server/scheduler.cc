#include "server/scheduler.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <utility>

#include "absl/strings/str_cat.h"
#include "core/util/status_macros.h"
#include "core/util/torch_status.h"
#include "spdlog/spdlog.h"

namespace smd::server {
namespace {

int RowsOf(const GuidanceScales& g) { return static_cast<int>(GuidanceRows(g).size()); }

// Steps until a job behind `queued` (its last entry is the job itself) gets its rows:
// slots free up as `active` work finishes, and the queue is admitted in order, as the loop
// does (a large job at the head holds back smaller ones behind it).
int64_t StepsUntilAdmitted(std::vector<std::pair<int, int64_t>> active,
                           const std::vector<std::pair<int, int64_t>>& queued, int max_rows) {
  int used = 0;
  for (const auto& a : active) used += a.first;
  size_t next = 0;
  int64_t elapsed = 0;
  for (;;) {
    while (next < queued.size() && used + queued[next].first <= max_rows) {
      active.push_back(queued[next]);
      used += queued[next].first;
      ++next;
    }
    if (next == queued.size()) return elapsed;
    if (active.empty()) return elapsed;  // cannot happen: every job fits max_rows alone
    int64_t soonest = active.front().second;
    for (const auto& a : active) soonest = std::min(soonest, a.second);
    elapsed += soonest;
    for (auto& a : active) a.second -= soonest;
    for (auto it = active.begin(); it != active.end();) {
      if (it->second <= 0) {
        used -= it->first;
        it = active.erase(it);
      } else {
        ++it;
      }
    }
  }
}

}  // namespace

absl::Status EndedBefore(const GenerationJob& job, Clock::time_point now, absl::string_view when) {
  if (job.expired.load() || now > job.deadline) {
    return absl::DeadlineExceededError(absl::StrCat("deadline passed before ", when));
  }
  if (job.cancelled.load()) return absl::CancelledError(absl::StrCat("cancelled by the client before ", when));
  return absl::OkStatus();
}

Scheduler::Scheduler(Denoiser* denoiser, SchedulerOptions options)
    : denoiser_(denoiser),
      options_(options),
      schedule_(denoiser->schedule()) {
  active_work_.reserve(static_cast<size_t>(std::max(1, options_.max_rows)));
  thread_ = std::thread([this] { Loop(); });
}

Scheduler::~Scheduler() { Shutdown(); }

absl::StatusOr<int> Scheduler::Submit(std::shared_ptr<GenerationJob> job) {
  if (RowsOf(job->guidance) > options_.max_rows) {
    return absl::InvalidArgumentError(absl::StrCat(
        "guidance: needs ", RowsOf(job->guidance), " model rows, the server allows ",
        options_.max_rows));
  }
  // The list node is allocated here and spliced in under the lock.
  JobList node;
  node.push_back(job);
  int position = 0;
  {
    absl::MutexLock lock(&mu_);
    if (stopping_) return absl::UnavailableError("the server is shutting down");
    const int waiting = static_cast<int>(queue_.size()) + reserved_;
    if (waiting >= options_.max_queue) {
      return absl::ResourceExhaustedError(
          absl::StrCat("the queue is full (", options_.max_queue, " requests waiting)"));
    }
    position = waiting;
    ++reserved_;  // holds the place while on_accepted runs without the lock
  }
  job->submitted = Clock::now();
  if (job->on_accepted) {
    if (absl::Status s = TorchCall("on_accepted", [&] { job->on_accepted(position); }); !s.ok()) {
      spdlog::error("[{}] {}", job->id, s.ToString());
    }
  }
  {
    absl::MutexLock lock(&mu_);
    --reserved_;
    queue_.splice(queue_.end(), node);
  }
  wake_.Signal();
  return position;
}

void Scheduler::Cancel(const std::shared_ptr<GenerationJob>& job) {
  job->cancelled = true;
  JobList removed;
  {
    absl::MutexLock lock(&mu_);
    for (auto it = queue_.begin(); it != queue_.end(); ++it) {
      if (it->get() == job.get()) {
        removed.splice(removed.end(), queue_, it);
        break;
      }
    }
  }
  // Not queued: it is active (the loop retires it before the next forward), being
  // admitted (Start skips it), being submitted (the loop finds it cancelled), or done.
  if (!removed.empty()) Finish(*job, EndedBefore(*job, Clock::now(), "it started"));
}

void Scheduler::Shutdown() {
  {
    absl::MutexLock lock(&mu_);
    stopping_ = true;
  }
  wake_.Signal();
  if (thread_.joinable()) thread_.join();
}

SchedulerEstimate Scheduler::Estimate(const GenerationJob& job) const {
  std::vector<std::pair<int, int64_t>> active, queued;
  active.reserve(static_cast<size_t>(options_.max_rows));
  queued.reserve(static_cast<size_t>(options_.max_queue) + 1);
  double step = 0;
  {
    absl::MutexLock lock(&mu_);
    for (const Work& w : active_work_) active.emplace_back(w.rows, w.steps);
    for (const auto& j : queue_) {
      if (queued.size() + 1 >= queued.capacity()) break;  // cannot happen: at most max_queue
      queued.emplace_back(RowsOf(j->guidance), j->sampler.steps);
    }
    step = mean_step_seconds_;
  }
  queued.emplace_back(RowsOf(job.guidance), job.sampler.steps);
  SchedulerEstimate e;
  e.measured = step > 0;
  if (!e.measured) step = 0.02;  // a guess until the first timed step
  const int64_t wait = StepsUntilAdmitted(std::move(active), queued, options_.max_rows);
  e.start_seconds = step * static_cast<double>(wait);
  e.finish_seconds = e.start_seconds + step * job.sampler.steps;
  return e;
}

SchedulerLoad Scheduler::Load() const {
  absl::MutexLock lock(&mu_);
  SchedulerLoad load;
  load.active = static_cast<int>(active_work_.size());
  load.queued = static_cast<int>(queue_.size()) + reserved_;
  load.pending_steps = active_steps_left_;
  for (const auto& job : queue_) load.pending_steps += job->sampler.steps;
  return load;
}

void Scheduler::Finish(GenerationJob& job, absl::StatusOr<torch::Tensor> result) {
  if (!job.on_done) return;
  if (absl::Status s = TorchCall("on_done", [&] { job.on_done(std::move(result)); }); !s.ok()) {
    spdlog::error("[{}] {}", job.id, s.ToString());
  }
}

absl::StatusOr<Scheduler::Slot> Scheduler::MakeSlot(std::shared_ptr<GenerationJob> job) const {
  absl::StatusOr<SamplingPlan> plan = SamplingPlan::Create(schedule_, job->sampler);
  if (!plan.ok()) return plan.status();
  const int frames = job->frames;
  const uint64_t seed = job->seed;
  Slot slot{std::move(job), *std::move(plan), at::make_generator<at::CPUGeneratorImpl>(seed),
            torch::Tensor(), 0, 0};
  slot.rows = RowsOf(slot.job->guidance);
  // The same draw as MotionGenerator::Generate: x_T first, then one draw per noisy step.
  SMD_RETURN_IF_ERROR(TorchCall("drawing x_T", [&] {
    slot.x = torch::randn({1, frames, denoiser_->rows_per_frame(), 3}, slot.generator, torch::kFloat32)[0]
                 .to(denoiser_->device());
  }));
  return slot;
}

void Scheduler::TakeQueuedLocked(JobList* admitted, JobList* ended) {
  const Clock::time_point now = Clock::now();
  for (auto it = queue_.begin(); it != queue_.end();) {
    const GenerationJob& job = **it;
    auto next = std::next(it);
    // (No message built here: nothing allocates under the lock.)
    if (job.cancelled.load() || job.expired.load() || now > job.deadline) ended->splice(ended->end(), queue_, it);
    it = next;
  }
  int rows = 0;
  for (const Slot& s : slots_) rows += s.rows;
  while (!queue_.empty() && rows + RowsOf(queue_.front()->guidance) <= options_.max_rows) {
    const GenerationJob& job = *queue_.front();
    rows += RowsOf(job.guidance);
    // Counted as active from here, so that Load never loses it between queue and slot.
    if (active_work_.size() < active_work_.capacity()) {
      active_work_.push_back({RowsOf(job.guidance), job.sampler.steps});
    }
    active_steps_left_ += job.sampler.steps;
    admitted->splice(admitted->end(), queue_, queue_.begin());
  }
}

void Scheduler::Start(JobList admitted) {
  for (std::shared_ptr<GenerationJob>& job : admitted) {
    if (absl::Status ended = EndedBefore(*job, Clock::now(), "it started"); !ended.ok()) {
      Finish(*job, ended);
      continue;
    }
    absl::StatusOr<Slot> slot = MakeSlot(job);
    if (!slot.ok()) {
      spdlog::error("[{}] could not start: {}", job->id, slot.status().ToString());
      Finish(*job, absl::InternalError(absl::StrCat("could not start: ", slot.status().message())));
      continue;
    }
    job->started = Clock::now();
    if (options_.metrics != nullptr) {
      options_.metrics->queue_duration.Observe(
          std::chrono::duration<double>(job->started - job->submitted).count());
    }
    slots_.push_back(*std::move(slot));
  }
}

void Scheduler::PublishLocked() {
  active_work_.clear();
  active_steps_left_ = 0;
  for (const Slot& s : slots_) {
    const int64_t left = s.plan.num_steps() - s.step;
    if (active_work_.size() < active_work_.capacity()) active_work_.push_back({s.rows, left});
    active_steps_left_ += left;
  }
}

void Scheduler::Retire(size_t i, absl::StatusOr<torch::Tensor> result) {
  Slot slot = std::move(slots_[i]);
  slots_.erase(slots_.begin() + static_cast<std::ptrdiff_t>(i));
  Finish(*slot.job, std::move(result));
}

std::vector<absl::StatusOr<torch::Tensor>> Scheduler::PredictEach(const std::vector<DenoiseItem>& items) {
  std::vector<absl::StatusOr<torch::Tensor>> results;
  absl::StatusOr<std::vector<torch::Tensor>> batched = absl::InternalError("no forward ran");
  absl::Status call = TorchCall("denoising forward", [&] { batched = denoiser_->Predict(items); });
  if (!call.ok()) batched = call;
  if (batched.ok() && batched->size() == items.size()) {
    for (torch::Tensor& x0 : *batched) results.emplace_back(std::move(x0));
    return results;
  }
  if (batched.ok()) {
    batched = absl::InternalError(absl::StrCat("the denoiser returned ", batched->size(),
                                               " predictions for ", items.size(), " requests"));
  }
  if (items.size() == 1) {
    results.emplace_back(batched.status());
    return results;
  }
  // One bad request (a tensor the model cannot take, a device error it triggers) must not
  // fail its batch-mates: each is retried alone, and only those that fail again fail.
  spdlog::warn("batched forward over {} requests failed ({}); retrying each alone", items.size(),
               batched.status().ToString());
  for (const DenoiseItem& item : items) {
    absl::StatusOr<std::vector<torch::Tensor>> alone = absl::InternalError("no forward ran");
    call = TorchCall("denoising forward", [&] { alone = denoiser_->Predict({item}); });
    if (!call.ok()) alone = call;
    if (alone.ok() && alone->size() != 1) alone = absl::InternalError("the denoiser returned no prediction");
    if (alone.ok()) {
      results.emplace_back(std::move(alone->front()));
    } else {
      results.emplace_back(alone.status());
    }
  }
  return results;
}

void Scheduler::StepAll() {
  torch::NoGradGuard no_grad;
  // Retire cancelled and expired requests before spending a forward on them.
  const Clock::time_point now = Clock::now();
  for (size_t i = slots_.size(); i-- > 0;) {
    const Slot& s = slots_[i];
    absl::Status ended = EndedBefore(*s.job, now, absl::StrCat("step ", s.step + 1, " of ", s.plan.num_steps()));
    if (!ended.ok()) Retire(i, ended);
  }
  if (slots_.empty()) {
    absl::MutexLock lock(&mu_);
    PublishLocked();
    return;
  }

  const Clock::time_point start = Clock::now();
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
  std::vector<absl::StatusOr<torch::Tensor>> x0_hat = PredictEach(items);

  // Each request's own update: an exception here ends that request alone.
  std::vector<absl::Status> failed(slots_.size());
  for (size_t i = 0; i < slots_.size(); ++i) {
    Slot& s = slots_[i];
    if (!x0_hat[i].ok()) {
      failed[i] = x0_hat[i].status();
      continue;
    }
    torch::Tensor preview;
    failed[i] = TorchCall("denoising step", [&] {
      torch::Tensor noise;
      if (s.plan.NeedsNoise(s.step)) {
        noise = torch::randn({1, s.job->frames, s.x.size(1), 3}, s.generator, torch::kFloat32)[0]
                    .to(s.x.device());
      }
      s.x = s.plan.Step(s.step, s.x, *x0_hat[i], noise);
      ++s.step;
    });
    if (!failed[i].ok()) continue;
    if (s.job->preview_every > 0 && s.step % s.job->preview_every == 0 && s.step < s.plan.num_steps()) {
      absl::StatusOr<torch::Tensor> decoded = denoiser_->Decode(*x0_hat[i]);
      if (!decoded.ok()) {
        failed[i] = decoded.status();
        continue;
      }
      preview = *std::move(decoded);
    }
    if (s.job->on_progress) {
      failed[i] = TorchCall("on_progress", [&] { s.job->on_progress(s.step, s.plan.num_steps(), preview); });
    }
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (options_.metrics != nullptr) options_.metrics->step_duration.Observe(seconds);
  {
    absl::MutexLock lock(&mu_);
    mean_step_seconds_ = mean_step_seconds_ == 0 ? seconds : 0.9 * mean_step_seconds_ + 0.1 * seconds;
  }

  for (size_t i = slots_.size(); i-- > 0;) {
    Slot& s = slots_[i];
    if (!failed[i].ok()) {
      spdlog::error("[{}] failed at step {} of {}: {}", s.job->id, s.step, s.plan.num_steps(),
                    failed[i].ToString());
      Retire(i, absl::InternalError(absl::StrCat("generation failed at step ", s.step, ": ", failed[i].message())));
      continue;
    }
    if (s.step < s.plan.num_steps()) continue;
    absl::StatusOr<torch::Tensor> x0 = denoiser_->Decode(s.x);
    if (!x0.ok()) x0 = absl::InternalError(absl::StrCat("decoding failed: ", x0.status().message()));
    Retire(i, std::move(x0));
  }
  absl::MutexLock lock(&mu_);
  PublishLocked();
}

void Scheduler::Loop() {
  for (;;) {
    JobList admitted, ended;
    {
      absl::MutexLock lock(&mu_);
      while (queue_.empty() && slots_.empty() && !(stopping_ && reserved_ == 0)) wake_.Wait(&mu_);
      if (stopping_ && reserved_ == 0 && queue_.empty() && slots_.empty()) return;
      TakeQueuedLocked(&admitted, &ended);
    }
    const Clock::time_point now = Clock::now();
    for (std::shared_ptr<GenerationJob>& job : ended) Finish(*job, EndedBefore(*job, now, "it started"));
    Start(std::move(admitted));
    {
      absl::MutexLock lock(&mu_);
      PublishLocked();
    }
    if (!slots_.empty()) StepAll();
  }
}

}  // namespace smd::server
