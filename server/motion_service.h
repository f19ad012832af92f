// The smd.v1.MotionService implementation on gRPC's callback API: one reactor per
// streaming call (as in gRPC's route_guide callback example). GenerateMotion validates
// the request, computes the conditions' embeddings, hands the job to the Scheduler and
// streams what the scheduler reports; decoding and chunking of the finished motion run on
// an output thread, never on the denoising thread.
#ifndef SMD_SERVER_MOTION_SERVICE_H_
#define SMD_SERVER_MOTION_SERVICE_H_

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include <grpcpp/grpcpp.h>

#include "core/model/model_bundle.h"
#include "server/auth.h"
#include "server/embedding_cache.h"
#include "server/request_validation.h"
#include "server/scheduler.h"
#include "server/server_metrics.h"
#include "smd/v1/smd.grpc.pb.h"

namespace smd::server {

// A single thread running tasks in order: the decode-and-stream side of generation.
class TaskThread {
 public:
  TaskThread();
  ~TaskThread();  // runs what is queued, then joins
  void Post(std::function<void()> task);

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::thread thread_;
};

struct ServiceOptions {
  ServerLimits limits;
  std::string model_name;          // reported by GetModelInfo
  TokenAuth auth;                  // no token: every call is allowed
  ServerMetrics* metrics = nullptr;  // may be null
};

class MotionService final : public v1::MotionService::CallbackService {
 public:
  // `bundle` and `scheduler` (and options.metrics) must outlive the service.
  MotionService(ModelBundle* bundle, Scheduler* scheduler, ServiceOptions options);

  // While draining, new GenerateMotion calls get UNAVAILABLE.
  void StopAccepting() { accepting_ = false; }

  grpc::ServerWriteReactor<v1::GenerateMotionResponse>* GenerateMotion(
      grpc::CallbackServerContext* context, const v1::GenerateMotionRequest* request) override;
  grpc::ServerUnaryReactor* GetModelInfo(grpc::CallbackServerContext* context,
                                         const v1::GetModelInfoRequest* request,
                                         v1::ModelInfo* reply) override;
  grpc::ServerWriteReactor<v1::SpectralBasisChunk>* GetSpectralBasis(
      grpc::CallbackServerContext* context, const v1::GetSpectralBasisRequest* request) override;
  grpc::ServerUnaryReactor* GetBody(grpc::CallbackServerContext* context,
                                    const v1::GetBodyRequest* request, v1::Body* reply) override;

 private:
  ModelBundle* bundle_;
  Scheduler* scheduler_;
  ServiceOptions options_;
  const ServerLimits& limits_ = options_.limits;
  std::atomic<bool> accepting_{true};
  std::mutex embed_mu_;  // the condition encoders and the cache, one request at a time
  EmbeddingCache shapes_{256}, conditions_{1024};  // guarded by embed_mu_
  TaskThread output_;
};

}  // namespace smd::server

#endif  // SMD_SERVER_MOTION_SERVICE_H_
