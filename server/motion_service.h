// The smd.v1.MotionService implementation on gRPC's callback API: one reactor per
// streaming call (as in gRPC's route_guide callback example). GenerateMotion parses and
// validates the request on the gRPC thread, hands its conditions to the ConditionEncoder
// (batched embeddings, off the gRPC threads), then the job to the Scheduler, and streams
// what the scheduler reports; finishing the motion (grounding, foot locking, projection,
// chunking) runs on a small WorkerPool, never on the denoising or gRPC threads.
//
// GenerateMotion is registered as a raw method (its request arrives as bytes): a request
// that does not parse, invalid UTF-8 in a string field included, is answered
// INVALID_ARGUMENT naming the request, not gRPC's generic error.
//
// Thread-safe: gRPC calls the handlers from its own threads.
#ifndef SMD_SERVER_MOTION_SERVICE_H_
#define SMD_SERVER_MOTION_SERVICE_H_

#include <atomic>
#include <string>

#include <grpcpp/grpcpp.h>

#include "core/model/model_bundle.h"
#include "server/auth.h"
#include "server/condition_encoder.h"
#include "server/request_validation.h"
#include "server/scheduler.h"
#include "server/server_metrics.h"
#include "server/worker_pool.h"
#include "smd/v1/smd.grpc.pb.h"

namespace smd::server {

struct ServiceOptions {
  ServerLimits limits;
  std::string model_name;          // reported by GetModelInfo
  TokenAuth auth;                  // no token: every call is allowed
  ServerMetrics* metrics = nullptr;  // may be null
};

// GenerateMotion raw (bytes in, bytes out), the other methods typed.
using MotionServiceBase = v1::MotionService::WithRawCallbackMethod_GenerateMotion<
    v1::MotionService::WithCallbackMethod_GetModelInfo<v1::MotionService::WithCallbackMethod_GetSpectralBasis<
        v1::MotionService::WithCallbackMethod_GetBody<v1::MotionService::Service>>>>;

class MotionService final : public MotionServiceBase {
 public:
  // `bundle` and `scheduler` (and options.metrics) must outlive the service.
  MotionService(ModelBundle* bundle, Scheduler* scheduler, ServiceOptions options);

  // While draining, new GenerateMotion calls get UNAVAILABLE.
  void StopAccepting() { accepting_ = false; }

  // Streams serialized GenerateMotionResponse messages.
  grpc::ServerWriteReactor<grpc::ByteBuffer>* GenerateMotion(grpc::CallbackServerContext* context,
                                                             const grpc::ByteBuffer* request) override;
  grpc::ServerUnaryReactor* GetModelInfo(grpc::CallbackServerContext* context,
                                         const v1::GetModelInfoRequest* request,
                                         v1::ModelInfo* reply) override;
  grpc::ServerWriteReactor<v1::SpectralBasisChunk>* GetSpectralBasis(
      grpc::CallbackServerContext* context, const v1::GetSpectralBasisRequest* request) override;
  grpc::ServerUnaryReactor* GetBody(grpc::CallbackServerContext* context,
                                    const v1::GetBodyRequest* request, v1::Body* reply) override;

 private:
  // Constant after construction.
  ModelBundle* const bundle_;
  Scheduler* const scheduler_;
  const ServiceOptions options_;
  const ServerLimits& limits_ = options_.limits;

  std::atomic<bool> accepting_{true};
  ConditionEncoder encoder_;
  WorkerPool finishing_;
};

}  // namespace smd::server

#endif  // SMD_SERVER_MOTION_SERVICE_H_
