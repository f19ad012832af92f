#include "server/motion_service.h"

#include <chrono>
#include <optional>
#include <cstring>
#include <random>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/model/motion_generator.h"
#include "server/logging.h"
#include "spdlog/spdlog.h"

namespace smd::server {
namespace {

grpc::Status ToGrpc(const absl::Status& s) {
  return grpc::Status(static_cast<grpc::StatusCode>(s.code()), std::string(s.message()));
}

std::string TensorBytes(const torch::Tensor& t) {
  torch::Tensor c = t.contiguous();
  return std::string(static_cast<const char*>(c.data_ptr()), c.numel() * c.element_size());
}

// A server-streaming reactor that accepts messages from any thread and writes them one
// at a time, in order; Close() finishes the call after the queued messages. gRPC allows
// one outstanding write per stream, so everything else waits in the queue. StartWrite and
// Finish are called outside the lock, because gRPC may run reactions (and OnDone, which
// deletes the reactor) on other threads as soon as they are issued.
template <typename T>
class QueuedWriter : public grpc::ServerWriteReactor<T> {
 public:
  // `on_close`, if given, sees the call's final status once (for metrics).
  explicit QueuedWriter(std::function<void(const grpc::Status&)> on_close = nullptr)
      : on_close_(std::move(on_close)) {}

  void Send(T message) {
    std::unique_lock<std::mutex> lock(mu_);
    if (closed_ || broken_) return;
    queue_.push_back(std::move(message));
    if (!writing_) StartNextLocked(lock);
  }

  void Close(const grpc::Status& status) {
    std::unique_lock<std::mutex> lock(mu_);
    if (closed_) return;
    closed_ = true;
    status_ = status;
    if (on_close_) on_close_(status);
    if (!writing_) {
      lock.unlock();
      this->Finish(status);
    }
  }

  void SetOnCancel(std::function<void()> f) {
    std::lock_guard<std::mutex> lock(mu_);
    on_cancel_ = std::move(f);
  }

  void OnWriteDone(bool ok) override {
    std::unique_lock<std::mutex> lock(mu_);
    writing_ = false;
    if (!ok) {  // the client is gone: drop what is queued; Close still finishes the call
      broken_ = true;
      queue_.clear();
    }
    if (!queue_.empty()) {
      StartNextLocked(lock);
    } else if (closed_) {
      const grpc::Status status = status_;
      lock.unlock();
      this->Finish(status);
    }
  }

  void OnCancel() override {
    std::function<void()> f;
    {
      std::lock_guard<std::mutex> lock(mu_);
      f = on_cancel_;
    }
    if (f) f();
  }

  void OnDone() override { delete this; }

 private:
  void StartNextLocked(std::unique_lock<std::mutex>& lock) {
    writing_ = true;
    current_ = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    this->StartWrite(&current_);
  }

  std::mutex mu_;
  std::deque<T> queue_;
  T current_;
  bool writing_ = false, closed_ = false, broken_ = false;
  grpc::Status status_;
  std::function<void()> on_cancel_;
  std::function<void(const grpc::Status&)> on_close_;
};

// The client's deadline on the scheduler's clock.
Clock::time_point SteadyDeadline(const grpc::CallbackServerContext& context) {
  const auto deadline = context.deadline();
  if (deadline >= std::chrono::system_clock::time_point::max() - std::chrono::hours(24 * 365)) {
    return Clock::time_point::max();
  }
  const auto left = deadline - std::chrono::system_clock::now();
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(left);
}

// Splits a finished motion into MotionChunks and streams them, then Done.
void StreamMotion(ModelBundle& bundle, const GenerationSpec& spec, const GenerationJob& job,
                  const torch::Tensor& x0_cpu, Clock::time_point received, ServerMetrics* metrics,
                  QueuedWriter<v1::GenerateMotionResponse>* writer) {
  torch::NoGradGuard no_grad;
  const int k = bundle.config.k;
  const int F = static_cast<int>(x0_cpu.size(0));
  // The finished motion, as smd generate writes it: feet grounded and held still by
  // bending the legs. Decoded at full k so the correction does not depend on the k' asked
  // for; its rows (coefficients of the finished meshes, root) are what is streamed, so
  // that clients decoding coefficients get the same meshes.
  absl::StatusOr<MeshMotion> finished = FinishedMeshMotion(bundle, x0_cpu.to(bundle.basis.device()));
  if (!finished.ok()) {
    writer->Close(ToGrpc(finished.status()));
    return;
  }
  const torch::Tensor finished_rows = MotionRows(bundle, *finished).to(torch::kCPU);
  torch::Tensor vertices, joints;
  if (spec.want_vertices) {
    if (spec.coefficient_count < k) {
      // Level of detail: the truncated decode of the finished motion.
      vertices = WorldVertices(bundle, finished_rows.to(bundle.basis.device()), spec.coefficient_count)
                     .to(torch::kCPU);
    } else {
      vertices = torch::from_blob(finished->vertices.data(), {F, finished->num_vertices(), 3}, torch::kFloat32);
    }
    if (spec.float16_vertices) vertices = vertices.to(torch::kHalf);
  }
  if (spec.want_joints) {
    joints = torch::from_blob(finished->joints.data(), {F, finished->num_joints(), 3}, torch::kFloat32);
  }
  for (int first = 0; first < F; first += spec.frames_per_chunk) {
    const int count = std::min(spec.frames_per_chunk, F - first);
    torch::Tensor rows = finished_rows.slice(0, first, first + count);
    v1::GenerateMotionResponse response;
    v1::MotionChunk* chunk = response.mutable_chunk();
    chunk->set_first_frame(first);
    chunk->set_frame_count(count);
    chunk->set_root_rotation(TensorBytes(rows.select(1, k)));
    chunk->set_root_translation(TensorBytes(rows.select(1, k + 1)));
    if (spec.want_coefficients) {
      chunk->set_coefficient_count(spec.coefficient_count);
      chunk->set_coefficients(TensorBytes(rows.slice(1, 0, spec.coefficient_count)));
    }
    if (spec.want_vertices) {
      chunk->set_vertex_format(spec.float16_vertices ? v1::VERTEX_FORMAT_FLOAT16 : v1::VERTEX_FORMAT_FLOAT32);
      chunk->set_vertices(TensorBytes(vertices.slice(0, first, first + count)));
    }
    if (spec.want_joints) chunk->set_joints(TensorBytes(joints.slice(0, first, first + count)));
    if (first == 0 && metrics != nullptr) {
      metrics->time_to_first_chunk.Observe(std::chrono::duration<double>(Clock::now() - received).count());
    }
    writer->Send(std::move(response));
  }
  const Clock::time_point now = Clock::now();
  v1::GenerateMotionResponse response;
  v1::Done* done = response.mutable_done();
  done->set_queue_seconds(std::chrono::duration<double>(job.started - job.submitted).count());
  done->set_compute_seconds(std::chrono::duration<double>(now - job.started).count());
  done->set_total_seconds(std::chrono::duration<double>(now - received).count());
  done->set_steps(job.sampler.steps);
  done->set_seed(job.seed);
  done->set_frames(F);
  if (metrics != nullptr) metrics->generated_frames.Increment(F);
  writer->Send(std::move(response));
  writer->Close(grpc::Status::OK);
}

}  // namespace

TaskThread::TaskThread() : thread_([this] {
  for (;;) {
    std::function<void()> task;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return stopping_ || !tasks_.empty(); });
      if (tasks_.empty()) return;
      task = std::move(tasks_.front());
      tasks_.pop_front();
    }
    task();
  }
}) {}

TaskThread::~TaskThread() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  cv_.notify_one();
  thread_.join();
}

void TaskThread::Post(std::function<void()> task) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    tasks_.push_back(std::move(task));
  }
  cv_.notify_one();
}

MotionService::MotionService(ModelBundle* bundle, Scheduler* scheduler, ServiceOptions options)
    : bundle_(bundle), scheduler_(scheduler), options_(std::move(options)) {}

grpc::ServerWriteReactor<v1::GenerateMotionResponse>* MotionService::GenerateMotion(
    grpc::CallbackServerContext* context, const v1::GenerateMotionRequest* request) {
  const Clock::time_point received = Clock::now();
  ServerMetrics* metrics = options_.metrics;
  auto* writer = new QueuedWriter<v1::GenerateMotionResponse>([metrics, received](const grpc::Status& status) {
    if (metrics == nullptr) return;
    metrics->requests.WithLabel(absl::StatusCodeToString(static_cast<absl::StatusCode>(status.error_code())))
        .Increment();
    metrics->request_duration.Observe(std::chrono::duration<double>(Clock::now() - received).count());
  });
  if (grpc::Status auth = options_.auth.Check(*context); !auth.ok()) {
    writer->Close(auth);
    return writer;
  }
  if (!accepting_) {
    writer->Close(grpc::Status(grpc::StatusCode::UNAVAILABLE, "the server is shutting down"));
    return writer;
  }
  absl::StatusOr<GenerationSpec> validated = ValidateGenerateRequest(*request, *bundle_, limits_);
  if (!validated.ok()) {
    writer->Close(ToGrpc(validated.status()));
    return writer;
  }
  auto spec = std::make_shared<GenerationSpec>(*std::move(validated));
  if (spec->request_id.empty()) spec->request_id = absl::StrCat("r", std::random_device{}());

  auto job = std::make_shared<GenerationJob>();
  job->id = spec->request_id;
  {
    // Embeddings are computed once per distinct body and condition (EmbeddingCache).
    std::lock_guard<std::mutex> lock(embed_mu_);
    MotionGenerator generator(bundle_);
    const std::string shape_key =
        request->body().has_shape() ? EmbeddingCache::Key("shape", request->body().shape().SerializeAsString())
                                    : EmbeddingCache::Key("body", request->body().vertices());
    const std::string dynamic_key = spec->text.empty() ? EmbeddingCache::Key("action", spec->action)
                                                       : EmbeddingCache::Key("text", spec->text);
    auto cached = [](EmbeddingCache& cache, const std::string& key,
                     const std::function<absl::StatusOr<torch::Tensor>()>& compute)
        -> absl::StatusOr<torch::Tensor> {
      if (std::optional<torch::Tensor> hit = cache.Get(key)) return *hit;
      absl::StatusOr<torch::Tensor> z = compute();
      if (z.ok()) cache.Put(key, *z);
      return z;
    };
    absl::StatusOr<torch::Tensor> shape =
        cached(shapes_, shape_key, [&] { return generator.ShapeEmbedding(spec->target); });
    absl::StatusOr<torch::Tensor> dynamic = cached(conditions_, dynamic_key, [&] {
      return spec->text.empty() ? generator.ActionEmbedding(spec->action) : generator.TextEmbedding(spec->text);
    });
    for (const absl::Status& st : {shape.status(), dynamic.status()}) {
      if (!st.ok()) {
        writer->Close(ToGrpc(st));
        return writer;
      }
    }
    job->shape = *shape;
    job->dynamic = *dynamic;
  }
  job->frames = spec->frames;
  job->sampler = spec->sampler;
  job->guidance = spec->guidance;
  job->seed = spec->seed.has_value() ? *spec->seed : (static_cast<uint64_t>(std::random_device{}()) << 32 | std::random_device{}());
  job->preview_every = spec->preview_every;
  job->deadline = SteadyDeadline(*context);
  const int k = bundle_->config.k;
  job->on_progress = [writer, spec, k](int step, int steps, const torch::Tensor& preview) {
    v1::GenerateMotionResponse response;
    v1::Progress* p = response.mutable_progress();
    p->set_step(step);
    p->set_steps(steps);
    if (preview.defined()) {
      torch::Tensor rows = torch::cat({preview.slice(1, 0, spec->preview_coefficients), preview.slice(1, k)}, 1);
      p->set_preview_coefficients(spec->preview_coefficients);
      p->set_preview_rows(TensorBytes(rows));
    }
    writer->Send(std::move(response));
  };
  std::weak_ptr<GenerationJob> weak_job = job;
  job->on_done = [this, writer, spec, weak_job, received](absl::StatusOr<torch::Tensor> x0) {
    std::shared_ptr<GenerationJob> job = weak_job.lock();
    if (!x0.ok() || job == nullptr) {
      RequestLog(spdlog::level::info, spec->request_id, "ended: {}", x0.status().ToString());
      writer->Close(ToGrpc(x0.status()));
      return;
    }
    output_.Post([this, writer, spec, job, received, x0 = *std::move(x0)] {
      try {
        StreamMotion(*bundle_, *spec, *job, x0, received, options_.metrics, writer);
        RequestLog(spdlog::level::info, spec->request_id, "done: {} frames, {} steps", x0.size(0),
                   job->sampler.steps);
      } catch (const std::exception& e) {
        RequestLog(spdlog::level::err, spec->request_id, "decoding failed: {}", e.what());
        writer->Close(grpc::Status(grpc::StatusCode::INTERNAL, e.what()));
      }
    });
  };
  writer->SetOnCancel([weak_job] {
    if (auto j = weak_job.lock()) j->cancelled = true;
  });

  const auto [start_s, finish_s] = scheduler_->Estimate(*job);
  if (start_s > 0 && job->deadline != Clock::time_point::max() &&
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(finish_s)) >
          job->deadline) {
    writer->Close(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                               absl::StrFormat("the server is busy: estimated finish in %.1f s is past "
                                               "the deadline; retry in %.1f s or with a longer deadline",
                                               finish_s, start_s)));
    return writer;
  }
  job->on_accepted = [writer, spec, start_s = start_s, finish_s = finish_s](int position) {
    v1::GenerateMotionResponse response;
    v1::Accepted* a = response.mutable_accepted();
    a->set_request_id(spec->request_id);
    a->set_queue_position(position);
    a->set_estimated_start_seconds(start_s);
    a->set_estimated_finish_seconds(finish_s);
    writer->Send(std::move(response));
  };
  absl::StatusOr<int> position = scheduler_->Submit(job);
  if (!position.ok()) {
    writer->Close(ToGrpc(position.status()));
    return writer;
  }
  RequestLog(spdlog::level::info, spec->request_id, "accepted: {} frames, {}-{}, queue position {}",
             job->frames, SamplerKindName(job->sampler.kind), job->sampler.steps, *position);
  return writer;
}

grpc::ServerUnaryReactor* MotionService::GetModelInfo(grpc::CallbackServerContext* context,
                                                      const v1::GetModelInfoRequest*,
                                                      v1::ModelInfo* reply) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  if (grpc::Status auth = options_.auth.Check(*context); !auth.ok()) {
    reactor->Finish(auth);
    return reactor;
  }
  reply->set_model(options_.model_name);
  reply->set_body_model_id(bundle_->body.body_model_id);
  reply->set_topology_hash(absl::StrCat(absl::Hex(bundle_->body.topology_hash, absl::kZeroPad16)));
  reply->set_k(bundle_->config.k);
  reply->set_fps(static_cast<float>(bundle_->fps));
  reply->set_max_frames(bundle_->config.max_frames);
  reply->set_num_vertices(bundle_->body.num_vertices());
  reply->set_num_joints(static_cast<int>(bundle_->body.parents.size()));
  reply->set_num_shape_components(bundle_->body.num_shape_components());
  for (const ShapeComponent& c : bundle_->body.shape_components) {
    v1::ShapeComponent* out = reply->add_shape_components();
    out->set_name(c.name);
    out->set_description(c.description);
    out->set_min(c.min_value);
    out->set_max(c.max_value);
  }
  for (const std::string& a : bundle_->action_names) reply->add_actions(a);
  for (const std::string& j : bundle_->body.joint_names) reply->add_joint_names(j);
  reply->set_diffusion_steps(bundle_->diffusion_steps);
  reply->set_default_sampler(limits_.default_sampler == SamplerKind::kDdpm ? v1::SAMPLER_DDPM : v1::SAMPLER_DDIM);
  reply->set_default_steps(limits_.default_steps);
  reply->set_default_guidance_dynamic(0.85f);
  reply->set_default_guidance_shape(0.7f);
  reply->set_max_text_bytes(limits_.max_text_bytes);
  reply->set_max_queue(scheduler_->options().max_queue);
  reply->set_max_batch_rows(scheduler_->options().max_rows);
  reply->set_max_message_bytes(limits_.max_chunk_bytes);
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

grpc::ServerWriteReactor<v1::SpectralBasisChunk>* MotionService::GetSpectralBasis(
    grpc::CallbackServerContext* context, const v1::GetSpectralBasisRequest* request) {
  auto* writer = new QueuedWriter<v1::SpectralBasisChunk>();
  if (grpc::Status auth = options_.auth.Check(*context); !auth.ok()) {
    writer->Close(auth);
    return writer;
  }
  const int k = bundle_->config.k;
  const int kp = request->coefficient_count() == 0 ? k : request->coefficient_count();
  if (kp < 1 || kp > k) {
    writer->Close(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                               absl::StrCat("coefficient_count: ", kp, " is outside [1, ", k, "]")));
    return writer;
  }
  torch::Tensor basis = bundle_->basis.slice(1, 0, kp).to(torch::kCPU).contiguous();
  const int n = static_cast<int>(basis.size(0));
  const int per_chunk = static_cast<int>(std::max<int64_t>(1, limits_.max_chunk_bytes / (4 * kp)));
  for (int first = 0; first < n; first += per_chunk) {
    const int count = std::min(per_chunk, n - first);
    v1::SpectralBasisChunk chunk;
    chunk.set_first_vertex(first);
    chunk.set_vertex_count(count);
    chunk.set_coefficient_count(kp);
    chunk.set_values(TensorBytes(basis.slice(0, first, first + count)));
    writer->Send(std::move(chunk));
  }
  writer->Close(grpc::Status::OK);
  return writer;
}

grpc::ServerUnaryReactor* MotionService::GetBody(grpc::CallbackServerContext* context,
                                                 const v1::GetBodyRequest*, v1::Body* reply) {
  grpc::ServerUnaryReactor* reactor = context->DefaultReactor();
  if (grpc::Status auth = options_.auth.Check(*context); !auth.ok()) {
    reactor->Finish(auth);
    return reactor;
  }
  const BundleBody& body = bundle_->body;
  reply->set_num_vertices(body.num_vertices());
  reply->set_vertices(TensorBytes(body.template_vertices.to(torch::kCPU).to(torch::kFloat32)));
  reply->set_faces(TensorBytes(body.faces.to(torch::kCPU).to(torch::kInt32)));
  for (const std::string& j : body.joint_names) reply->add_joint_names(j);
  for (int p : body.parents) reply->add_parents(p);
  reply->set_rest_joints(TensorBytes(RestJoints(*bundle_).to(torch::kCPU).to(torch::kFloat32)));
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

}  // namespace smd::server
