#include "server/request_validation.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "absl/strings/str_cat.h"
#include "core/model/text_vocabulary.h"
#include "core/text/prompt_check.h"

namespace smd::server {
namespace {

absl::Status Invalid(absl::string_view field, absl::string_view reason) {
  return absl::InvalidArgumentError(absl::StrCat(field, ": ", reason));
}

absl::StatusOr<Vertices> ReadTargetVertices(const v1::TargetBody& body, const ModelBundle& bundle,
                                            const ServerLimits& limits) {
  const int n = bundle.body.num_vertices();
  if (body.body_case() == v1::TargetBody::kShape) {
    // The body model's T-pose for these parameters (a T-pose is well inside the limits).
    return bundle.body.ShapedVertices({body.shape().values().begin(), body.shape().values().end()},
                                      "body.shape.values");
  }
  if (body.body_case() != v1::TargetBody::kVertices) {
    return Invalid("body", "is missing: set body.vertices (N x 3 float32, little-endian) or body.shape");
  }
  const std::string& bytes = body.vertices();
  const size_t expected = static_cast<size_t>(n) * 3 * sizeof(float);
  if (bytes.size() != expected) {
    return Invalid("body.vertices",
                   absl::StrCat("has ", bytes.size(), " bytes (", bytes.size() / 12.0,
                                " vertices); the model's body has ", n, " vertices = ", expected,
                                " bytes of float32 x, y, z"));
  }
  Vertices v(n, 3);
  std::memcpy(v.data(), bytes.data(), expected);  // little-endian hosts only (x86, ARM)
  for (int i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) {
      const float x = v(i, a);
      if (!std::isfinite(x)) {
        return Invalid("body.vertices", absl::StrCat("vertex ", i, " has a NaN or infinite coordinate"));
      }
      if (std::abs(x) > limits.max_coordinate) {
        return Invalid("body.vertices", absl::StrCat("vertex ", i, " is ", std::abs(x),
                                                     " m from the origin on one axis; the limit is ",
                                                     limits.max_coordinate, " m (units are metres)"));
      }
    }
  }
  return v;
}

// The byte offset of the first invalid UTF-8 sequence (overlong forms, surrogates and code
// points past U+10FFFF included), or npos. Protobuf refuses such a proto3 string while
// parsing; this catches a message built in memory, which never was parsed.
size_t InvalidUtf8At(absl::string_view s) {
  size_t i = 0;
  while (i < s.size()) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    int length = 0;
    uint32_t code = 0, min = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      length = 2, code = c & 0x1F, min = 0x80;
    } else if ((c & 0xF0) == 0xE0) {
      length = 3, code = c & 0x0F, min = 0x800;
    } else if ((c & 0xF8) == 0xF0) {
      length = 4, code = c & 0x07, min = 0x10000;
    } else {
      return i;
    }
    if (i + length > s.size()) return i;
    for (int b = 1; b < length; ++b) {
      const unsigned char next = static_cast<unsigned char>(s[i + b]);
      if ((next & 0xC0) != 0x80) return i;
      code = (code << 6) | (next & 0x3F);
    }
    if (code < min || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return i;
    i += length;
  }
  return absl::string_view::npos;
}

// The text's words checked against what the trained text encoder knows, after WordNet
// has mapped the unknown ones onto known ones (bundle.prompt_mapper): none known is
// refused (the motion would ignore the prompt entirely); mapped words and words still
// unknown are served with a warning each. A bundle with an external (open-vocabulary)
// text encoder knows every word.
absl::Status CheckTextWords(const std::string& text, const ModelBundle& bundle, GenerationSpec* spec) {
  const std::vector<std::string> words = TokenizeCaption(text);
  if (words.empty()) return Invalid("text", "has no words");
  if (bundle.external_text != nullptr) return absl::OkStatus();
  const PromptMapper no_mapping(bundle.vocabulary, nullptr);
  const PromptMapper& mapper = bundle.prompt_mapper != nullptr ? *bundle.prompt_mapper : no_mapping;
  absl::StatusOr<std::vector<std::string>> warnings =
      CheckPrompt(text, mapper, bundle.vocabulary.words().size(), bundle.config.text_max_tokens);
  if (!warnings.ok()) {
    return Invalid("text", absl::StrCat(warnings.status().message(), "; GetModelInfo lists its actions"));
  }
  for (const std::string& w : *warnings) spec->warnings.push_back(absl::StrCat("text: ", w));
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<GenerationSpec> ValidateGenerateRequest(const v1::GenerateMotionRequest& request,
                                                       const ModelBundle& bundle,
                                                       const ServerLimits& limits) {
  GenerationSpec spec;
  spec.request_id = request.request_id();
  if (spec.request_id.size() > 128) return Invalid("request_id", "is longer than 128 bytes");
  for (size_t i = 0; i < spec.request_id.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(spec.request_id[i]);
    if (c < 0x20 || c > 0x7E) {
      return Invalid("request_id", absl::StrCat("byte ", i, " (0x", absl::Hex(c, absl::kZeroPad2),
                                                ") is not printable ASCII"));
    }
  }
  absl::StatusOr<Vertices> target = ReadTargetVertices(request.body(), bundle, limits);
  if (!target.ok()) return target.status();
  spec.target = *std::move(target);

  switch (request.dynamic_case()) {
    case v1::GenerateMotionRequest::kText:
      if (static_cast<int>(request.text().size()) > limits.max_text_bytes) {
        return Invalid("text", absl::StrCat("is ", request.text().size(), " bytes; the limit is ",
                                            limits.max_text_bytes));
      }
      if (size_t at = InvalidUtf8At(request.text()); at != absl::string_view::npos) {
        return Invalid("text", absl::StrCat("is not valid UTF-8 (at byte ", at, ")"));
      }
      if (absl::Status words = CheckTextWords(request.text(), bundle, &spec); !words.ok()) return words;
      spec.text = request.text();
      break;
    case v1::GenerateMotionRequest::kAction: {
      absl::StatusOr<int> id = FindAction(bundle, request.action());
      if (!id.ok()) return Invalid("action", id.status().message());
      spec.action = request.action();
      break;
    }
    default:
      return Invalid("text", "set text or action (the dynamic condition)");
  }

  if (!std::isfinite(request.fps())) return Invalid("fps", "is not a finite number; use 0 for the model's rate");
  if (request.fps() != 0 && std::abs(request.fps() - bundle.fps) > 1e-3) {
    return Invalid("fps", absl::StrCat(request.fps(), " is not the model's rate; use 0 or ", bundle.fps));
  }
  const int max_frames = bundle.config.max_frames;
  if (request.length_case() == v1::GenerateMotionRequest::kSeconds) {
    const double frames = request.seconds() * bundle.fps;
    if (!std::isfinite(frames) || frames < 1 || frames > max_frames + 0.5) {
      return Invalid("seconds", absl::StrCat(request.seconds(), " s is outside (0, ",
                                             max_frames / bundle.fps, "] s"));
    }
    spec.frames = static_cast<int>(std::lround(frames));
  } else if (request.length_case() == v1::GenerateMotionRequest::kFrames) {
    spec.frames = request.frames();
  } else {
    return Invalid("frames", "set frames or seconds");
  }
  if (spec.frames < 1 || spec.frames > max_frames) {
    return Invalid("frames", absl::StrCat(spec.frames, " is outside [1, ", max_frames, "]"));
  }

  const GenerationDefaults& defaults = bundle.defaults;
  spec.guidance.dynamic = request.has_guidance_dynamic() ? request.guidance_dynamic() : defaults.guidance.dynamic;
  spec.guidance.shape = request.has_guidance_shape() ? request.guidance_shape() : defaults.guidance.shape;
  if (absl::Status g = ValidateGuidance(spec.guidance); !g.ok()) return g;  // names the field
  switch (request.sampler()) {
    case v1::SAMPLER_UNSPECIFIED: spec.sampler.kind = defaults.sampler.kind; break;
    case v1::SAMPLER_DDPM: spec.sampler.kind = SamplerKind::kDdpm; break;
    case v1::SAMPLER_DDIM: spec.sampler.kind = SamplerKind::kDdim; break;
    default: return Invalid("sampler", absl::StrCat("unknown value ", request.sampler()));
  }
  spec.sampler.steps = request.steps() == 0 ? defaults.sampler.steps : request.steps();
  const int max_steps = std::min(limits.max_steps, bundle.diffusion_steps);
  if (spec.sampler.steps < 1 || spec.sampler.steps > max_steps) {
    return Invalid("steps", absl::StrCat(spec.sampler.steps, " is outside [1, ", max_steps, "]"));
  }
  if (request.has_seed()) spec.seed = request.seed();

  const v1::Outputs& out = request.outputs();
  spec.want_coefficients = out.coefficients();
  spec.want_vertices = out.vertices();
  spec.want_joints = out.joints();
  if (!spec.want_coefficients && !spec.want_vertices && !spec.want_joints) {
    return Invalid("outputs", "request at least one of coefficients, vertices, joints");
  }
  if (out.vertex_format() != v1::VERTEX_FORMAT_FLOAT32 && out.vertex_format() != v1::VERTEX_FORMAT_FLOAT16) {
    return Invalid("outputs.vertex_format", absl::StrCat("unknown value ", out.vertex_format()));
  }
  spec.float16_vertices = out.vertex_format() == v1::VERTEX_FORMAT_FLOAT16;
  const int k = bundle.config.k;
  spec.coefficient_count = request.coefficient_count() == 0 ? k : request.coefficient_count();
  if (spec.coefficient_count < 1 || spec.coefficient_count > k) {
    return Invalid("coefficient_count", absl::StrCat(spec.coefficient_count, " is outside [1, ", k, "]"));
  }
  if (request.preview_every() < 0) return Invalid("preview_every", "is negative");
  spec.preview_every = request.preview_every();
  spec.preview_coefficients = request.preview_coefficients() == 0 ? std::min(16, k) : request.preview_coefficients();
  if (spec.preview_coefficients < 1 || spec.preview_coefficients > k) {
    return Invalid("preview_coefficients", absl::StrCat(spec.preview_coefficients, " is outside [1, ", k, "]"));
  }

  // Bytes per frame of a chunk, to keep every message under the server's chunk size.
  const int64_t n = bundle.body.num_vertices(), j = static_cast<int64_t>(bundle.body.parents.size());
  int64_t frame_bytes = 2 * 3 * 4;
  if (spec.want_coefficients) frame_bytes += spec.coefficient_count * 3 * 4;
  if (spec.want_vertices) frame_bytes += n * 3 * (spec.float16_vertices ? 2 : 4);
  if (spec.want_joints) frame_bytes += j * 3 * 4;
  const int fit = static_cast<int>(std::max<int64_t>(1, limits.max_chunk_bytes / frame_bytes));
  if (request.frames_per_chunk() < 0) return Invalid("frames_per_chunk", "is negative");
  spec.frames_per_chunk = request.frames_per_chunk() == 0 ? fit : std::min(request.frames_per_chunk(), fit);
  return spec;
}

}  // namespace smd::server
