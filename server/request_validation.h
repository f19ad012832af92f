// Checks a GenerateMotionRequest against the model and the server's limits, and turns it
// into plain values. Every refusal is INVALID_ARGUMENT naming the field and the reason, so
// a client developer can fix the call from the message alone. What a request leaves unset
// (sampler, steps, guidance) takes the bundle's defaults (ModelBundle::defaults).
//
// Thread-safe: a pure function of its arguments.
#ifndef SMD_SERVER_REQUEST_VALIDATION_H_
#define SMD_SERVER_REQUEST_VALIDATION_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/diffusion/guidance.h"
#include "core/diffusion/sampler.h"
#include "core/geometry/mesh.h"
#include "core/model/model_bundle.h"
#include "smd/v1/smd.pb.h"

namespace smd::server {

struct ServerLimits {
  int max_text_bytes = 1000;
  int max_steps = 1000;       // also bounded by the model's T
  int64_t max_chunk_bytes = 3 << 20;  // a MotionChunk's payload, under the message limit
  float max_coordinate = 10.0f;       // metres: farther vertices are refused
};

struct GenerationSpec {
  std::string request_id;
  Vertices target;  // [N, 3]
  std::string text, action;  // exactly one is set
  int frames = 0;
  SamplerSpec sampler;
  GuidanceScales guidance;
  std::optional<uint64_t> seed;
  bool want_coefficients = false, want_vertices = false, want_joints = false;
  bool float16_vertices = false;
  int coefficient_count = 0;  // k' in [1, k]
  int frames_per_chunk = 0;   // >= 1, fitted to max_chunk_bytes
  int preview_every = 0;
  int preview_coefficients = 16;
  // For Accepted.warnings: what was served other than asked (unknown words of the text).
  std::vector<std::string> warnings;
};

absl::StatusOr<GenerationSpec> ValidateGenerateRequest(const v1::GenerateMotionRequest& request,
                                                       const ModelBundle& bundle,
                                                       const ServerLimits& limits);

}  // namespace smd::server

#endif  // SMD_SERVER_REQUEST_VALIDATION_H_
