// Fuzzes what smd-server does with the bytes of a GenerateMotion call before any model
// work: protobuf parsing of GenerateMotionRequest, then ValidateGenerateRequest
// (server/request_validation.h) against the bundled default model and the server's
// default limits. Any bytes either fail to parse, are refused with INVALID_ARGUMENT, or
// give a GenerationSpec inside the model's and the limits' bounds.
//
// The model is models/smd-default.smdmodel (SMD_FUZZ_MODEL overrides), loaded once.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <google/protobuf/stubs/logging.h>

#include "core/model/model_bundle.h"
#include "fuzz/fuzz_util.h"
#include "server/request_validation.h"
#include "smd/v1/smd.pb.h"

namespace {

const smd::ModelBundle* bundle = nullptr;
const smd::server::ServerLimits limits;

void CheckSpec(const smd::server::GenerationSpec& spec, const smd::v1::GenerateMotionRequest& request) {
  SMD_FUZZ_CHECK(spec.request_id.size() <= 128, "request_id length");
  for (char c : spec.request_id) SMD_FUZZ_CHECK(c >= 0x20 && c <= 0x7e, "request_id printable");
  SMD_FUZZ_CHECK(spec.target.rows() == bundle->body.num_vertices(), "target has the model's N");
  SMD_FUZZ_CHECK(spec.target.allFinite(), "finite target");
  SMD_FUZZ_CHECK(spec.text.empty() != spec.action.empty(), "exactly one of text and action");
  SMD_FUZZ_CHECK(spec.frames >= 1 && spec.frames <= bundle->config.max_frames, "frames in range");
  SMD_FUZZ_CHECK(spec.sampler.steps >= 1 && spec.sampler.steps <= bundle->diffusion_steps &&
                     spec.sampler.steps <= limits.max_steps,
                 "steps in range");
  SMD_FUZZ_CHECK(std::isfinite(spec.guidance.dynamic) && std::isfinite(spec.guidance.shape),
                 "finite guidance");
  SMD_FUZZ_CHECK(spec.coefficient_count >= 1 && spec.coefficient_count <= bundle->config.k,
                 "coefficient_count in [1, k]");
  SMD_FUZZ_CHECK(spec.frames_per_chunk >= 1, "frames_per_chunk >= 1");
  SMD_FUZZ_CHECK(spec.preview_every >= 0, "preview_every >= 0");
  SMD_FUZZ_CHECK(request.has_seed() == spec.seed.has_value(), "seed as asked");
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) {
  // Protobuf logs every string field with invalid UTF-8 it refuses; millions of lines.
  google::protobuf::SetLogHandler(nullptr);
  const char* env = std::getenv("SMD_FUZZ_MODEL");
  const std::string path = env != nullptr ? env : SMD_SOURCE_DIR "/models/smd-default.smdmodel";
  absl::StatusOr<smd::ModelBundle> loaded = smd::LoadModelBundle(path, c10::Device(c10::kCPU));
  if (!loaded.ok()) {
    std::fprintf(stderr, "generate_request_fuzzer: %s\n", std::string(loaded.status().message()).c_str());
    std::exit(1);
  }
  bundle = new smd::ModelBundle(*std::move(loaded));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  smd::v1::GenerateMotionRequest request;
  if (!request.ParseFromArray(data, static_cast<int>(size))) return 0;
  absl::StatusOr<smd::server::GenerationSpec> spec =
      smd::server::ValidateGenerateRequest(request, *bundle, limits);
  if (spec.ok()) {
    CheckSpec(*spec, request);
  } else {
    SMD_FUZZ_CHECK(spec.status().code() == absl::StatusCode::kInvalidArgument,
                   "refusals are INVALID_ARGUMENT");
  }
  return 0;
}
