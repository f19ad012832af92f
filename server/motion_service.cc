#include "server/motion_service.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/model/motion_generator.h"
#include "core/util/torch_status.h"
#include "server/logging.h"
#include "server/queued_writer.h"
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

using ResponseWriter = QueuedWriter<grpc::ByteBuffer>;

// One GenerateMotionResponse, serialized for the raw GenerateMotion stream.
void SendResponse(ResponseWriter* writer, const v1::GenerateMotionResponse& response) {
  grpc::Slice slice(response.SerializeAsString());
  writer->Send(grpc::ByteBuffer(&slice, 1));
}

// The request's bytes, parsed. INVALID_ARGUMENT when they are not a GenerateMotionRequest
// (truncated, garbage, or a string field that is not valid UTF-8, which protobuf refuses).
absl::StatusOr<v1::GenerateMotionRequest> ParseRequest(const grpc::ByteBuffer& bytes) {
  std::vector<grpc::Slice> slices;
  if (!bytes.Dump(&slices).ok()) return absl::InvalidArgumentError("request: could not be read");
  std::string data;
  data.reserve(bytes.Length());
  for (const grpc::Slice& slice : slices) data.append(reinterpret_cast<const char*>(slice.begin()), slice.size());
  v1::GenerateMotionRequest request;
  if (!request.ParseFromString(data)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "request: its ", data.size(), " bytes are not a valid smd.v1.GenerateMotionRequest (truncated or "
        "corrupt, or a string field such as text is not valid UTF-8)"));
  }
  return request;
}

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
                  ResponseWriter* writer) {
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
    SendResponse(writer, response);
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
  SendResponse(writer, response);
  writer->Close(grpc::Status::OK);
}

}  // namespace

MotionService::MotionService(ModelBundle* bundle, Scheduler* scheduler, ServiceOptions options)
    : bundle_(bundle),
      scheduler_(scheduler),
      options_(std::move(options)),
      encoder_(bundle),
      // Two finishing threads: a long motion's foot locking does not hold back a short
      // one's stream, and on 2-core machines the denoising thread keeps a core.
      finishing_(/*threads=*/2) {}

grpc::ServerWriteReactor<grpc::ByteBuffer>* MotionService::GenerateMotion(grpc::CallbackServerContext* context,
                                                                          const grpc::ByteBuffer* bytes) {
  const Clock::time_point received = Clock::now();
  ServerMetrics* metrics = options_.metrics;
  auto* writer = new ResponseWriter([metrics, received](const grpc::Status& status) {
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
  absl::StatusOr<v1::GenerateMotionRequest> request = ParseRequest(*bytes);
  if (!request.ok()) {
    writer->Close(ToGrpc(request.status()));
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
  job->frames = spec->frames;
  job->sampler = spec->sampler;
  job->guidance = spec->guidance;
  job->seed = spec->seed.has_value() ? *spec->seed : (static_cast<uint64_t>(std::random_device{}()) << 32 | std::random_device{}());
  job->preview_every = spec->preview_every;
  job->deadline = SteadyDeadline(*context);

  // A deadline the queue's rows cannot meet is refused now, not after waiting for it.
  const SchedulerEstimate estimate = scheduler_->Estimate(*job);
  if (estimate.measured && job->deadline != Clock::time_point::max() &&
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(estimate.finish_seconds)) >
          job->deadline) {
    writer->Close(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                               absl::StrFormat("the server is busy: estimated finish in %.1f s is past "
                                               "the deadline; retry in %.1f s or with a longer deadline",
                                               estimate.finish_seconds, estimate.start_seconds)));
    return writer;
  }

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
    SendResponse(writer, response);
  };
  // The job's callbacks hold it weakly: the job must not own itself.
  std::weak_ptr<GenerationJob> weak_job = job;
  job->on_done = [this, writer, spec, weak_job, received](absl::StatusOr<torch::Tensor> x0) {
    std::shared_ptr<GenerationJob> job = weak_job.lock();
    if (!x0.ok() || job == nullptr) {
      RequestLog(spdlog::level::info, spec->request_id, "ended: {}", x0.status().ToString());
      writer->Close(ToGrpc(x0.status()));
      return;
    }
    finishing_.Post([this, writer, spec, job, received, x0 = *std::move(x0)] {
      absl::Status streamed = TorchCall("finishing", [&] {
        StreamMotion(*bundle_, *spec, *job, x0, received, options_.metrics, writer);
      });
      if (streamed.ok()) {
        RequestLog(spdlog::level::info, spec->request_id, "done: {} frames, {} steps", x0.size(0),
                   job->sampler.steps);
      } else {
        RequestLog(spdlog::level::err, spec->request_id, "finishing failed: {}", streamed.ToString());
        writer->Close(grpc::Status(grpc::StatusCode::INTERNAL, std::string(streamed.message())));
      }
    });
  };
  job->on_accepted = [writer, spec, estimate](int position) {
    v1::GenerateMotionResponse response;
    v1::Accepted* a = response.mutable_accepted();
    a->set_request_id(spec->request_id);
    a->set_queue_position(position);
    a->set_estimated_start_seconds(estimate.start_seconds);
    a->set_estimated_finish_seconds(estimate.finish_seconds);
    for (const std::string& w : spec->warnings) a->add_warnings(w);
    SendResponse(writer, response);
  };
  writer->SetOnCancel([this, weak_job] {
    std::shared_ptr<GenerationJob> job = weak_job.lock();
    if (job == nullptr) return;
    // gRPC cancels a call whose deadline passed: counted as DEADLINE_EXCEEDED, as the
    // client sees it, not as CANCELLED. (The two clocks differ by a few ms.)
    if (job->deadline != Clock::time_point::max() &&
        Clock::now() + std::chrono::milliseconds(50) >= job->deadline) {
      job->expired = true;
    }
    scheduler_->Cancel(job);
  });

  ConditionRequest conditions;
  conditions.shape_key = request->body().has_shape()
                             ? EmbeddingCache::Key("shape", request->body().shape().SerializeAsString())
                             : EmbeddingCache::Key("body", request->body().vertices());
  conditions.dynamic_key = spec->text.empty() ? EmbeddingCache::Key("action", spec->action)
                                              : EmbeddingCache::Key("text", spec->text);
  conditions.target = spec->target;
  conditions.text = spec->text;
  conditions.action = spec->action;
  conditions.done = [this, writer, spec, job](absl::StatusOr<ConditionEmbeddings> z) {
    if (!z.ok()) {
      writer->Close(ToGrpc(z.status()));
      return;
    }
    if (absl::Status ended = EndedBefore(*job, Clock::now(), "it started"); !ended.ok()) {
      writer->Close(ToGrpc(ended));
      return;
    }
    job->shape = z->shape;
    job->dynamic = z->dynamic;
    absl::StatusOr<int> position = scheduler_->Submit(job);
    if (!position.ok()) {
      writer->Close(ToGrpc(position.status()));
      return;
    }
    RequestLog(spdlog::level::info, spec->request_id, "accepted: {} frames, {}-{}, queue position {}",
               job->frames, SamplerKindName(job->sampler.kind), job->sampler.steps, *position);
  };
  encoder_.Post(std::move(conditions));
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
  const GenerationDefaults& defaults = bundle_->defaults;
  reply->set_default_sampler(defaults.sampler.kind == SamplerKind::kDdpm ? v1::SAMPLER_DDPM : v1::SAMPLER_DDIM);
  reply->set_default_steps(defaults.sampler.steps);
  reply->set_default_guidance_dynamic(defaults.guidance.dynamic);
  reply->set_default_guidance_shape(defaults.guidance.shape);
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
