// ValidateGenerateRequest field by field against the bundled model: for every field of
// GenerateMotionRequest an edge value that must pass and a value that must be refused with
// INVALID_ARGUMENT whose message starts with the field's name.
#include "server/request_validation.h"

#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/model/model_bundle.h"
#include "tests/server/motion_call.h"
#include "tests/testing/wordnet.h"

namespace smd::server {
namespace {

const ModelBundle& Bundle() {
  static const ModelBundle* bundle = [] {
    absl::StatusOr<ModelBundle> b = LoadModelBundle(smd::testing::BundledModel(), torch::kCPU);
    EXPECT_TRUE(b.ok()) << b.status();
    return new ModelBundle(*std::move(b));
  }();
  return *bundle;
}

std::string TemplateBytes() {
  torch::Tensor v = Bundle().body.template_vertices.contiguous();
  return std::string(static_cast<const char*>(v.data_ptr()), v.numel() * 4);
}

v1::GenerateMotionRequest Valid() { return smd::testing::WalkRequest(TemplateBytes(), 1); }

struct Case {
  const char* field;  // the refusal must start with "<field>:"
  std::function<void(v1::GenerateMotionRequest*)> change;
};

void ExpectRefused(const std::vector<Case>& cases) {
  for (const Case& c : cases) {
    v1::GenerateMotionRequest r = Valid();
    c.change(&r);
    absl::StatusOr<GenerationSpec> spec = ValidateGenerateRequest(r, Bundle(), ServerLimits{});
    ASSERT_FALSE(spec.ok()) << c.field << " was accepted: " << r.ShortDebugString().substr(0, 200);
    EXPECT_EQ(spec.status().code(), absl::StatusCode::kInvalidArgument) << c.field;
    EXPECT_EQ(spec.status().message().rfind(std::string(c.field) + ":", 0), 0u)
        << "should start with " << c.field << ": " << spec.status().message();
  }
}

GenerationSpec ExpectAccepted(const std::function<void(v1::GenerateMotionRequest*)>& change, const char* what) {
  v1::GenerateMotionRequest r = Valid();
  change(&r);
  absl::StatusOr<GenerationSpec> spec = ValidateGenerateRequest(r, Bundle(), ServerLimits{});
  EXPECT_TRUE(spec.ok()) << what << ": " << spec.status();
  return spec.ok() ? *spec : GenerationSpec{};
}

TEST(RequestValidation, RequestId) {
  EXPECT_EQ(ExpectAccepted([](auto* r) { r->set_request_id(std::string(128, '~')); }, "128 printable").request_id,
            std::string(128, '~'));
  ExpectAccepted([](auto* r) { r->set_request_id(" !azAZ09~"); }, "printable edges");
  ExpectRefused({
      {"request_id", [](auto* r) { r->set_request_id(std::string(129, 'a')); }},
      {"request_id", [](auto* r) { r->set_request_id("line\nbreak"); }},
      {"request_id", [](auto* r) { r->set_request_id("tab\there"); }},
      {"request_id", [](auto* r) { r->set_request_id("del\x7f"); }},
      {"request_id", [](auto* r) { r->set_request_id("caf\xc3\xa9"); }},  // UTF-8, not ASCII
  });
}

TEST(RequestValidation, Body) {
  const int n = Bundle().body.num_vertices();
  ExpectAccepted([](auto* r) { r->mutable_body()->mutable_shape(); }, "no shape values: the template");
  const ShapeComponent& c0 = Bundle().body.shape_components.at(0);
  ExpectAccepted([&](auto* r) { r->mutable_body()->mutable_shape()->add_values(c0.max_value); }, "shape at its max");
  ExpectAccepted(
      [&](auto* r) {
        std::string v = r->body().vertices();
        const float edge = 10.0f;  // the coordinate limit itself
        std::memcpy(v.data(), &edge, 4);
        r->mutable_body()->set_vertices(v);
      },
      "vertex at the limit");
  ExpectRefused({
      {"body", [](auto* r) { r->clear_body(); }},
      {"body.vertices", [&](auto* r) { r->mutable_body()->set_vertices(std::string(12 * (n - 1), '\0')); }},
      {"body.vertices", [&](auto* r) { r->mutable_body()->set_vertices(std::string(12 * n + 1, '\0')); }},
      {"body.vertices",
       [](auto* r) {
         std::string v = r->body().vertices();
         const float nan = std::nanf("");
         std::memcpy(v.data() + 40, &nan, 4);
         r->mutable_body()->set_vertices(v);
       }},
      {"body.vertices",
       [](auto* r) {
         std::string v = r->body().vertices();
         const float far = 10.01f;
         std::memcpy(v.data() + 8, &far, 4);
         r->mutable_body()->set_vertices(v);
       }},
      {"body.shape.values",
       [](auto* r) {
         for (int i = 0; i < 100; ++i) r->mutable_body()->mutable_shape()->add_values(0);
       }},
      {"body.shape.values[0]", [&](auto* r) { r->mutable_body()->mutable_shape()->add_values(c0.max_value + 1); }},
      {"body.shape.values[0]",
       [](auto* r) { r->mutable_body()->mutable_shape()->add_values(std::numeric_limits<float>::quiet_NaN()); }},
  });
}

TEST(RequestValidation, TextAndAction) {
  ExpectAccepted([](auto* r) { r->set_text(std::string(1000, 'a').replace(0, 7, "walks ")); }, "at the byte limit");
  ExpectAccepted([&](auto* r) { r->set_action(Bundle().action_names.back()); }, "the last action");
  // Some unknown words: served, with a warning naming them.
  const GenerationSpec partly =
      ExpectAccepted([](auto* r) { r->set_text("a person walks forward zorblax quickly"); }, "one unknown word");
  ASSERT_EQ(partly.warnings.size(), 1u);
  EXPECT_NE(partly.warnings[0].find("\"zorblax\""), std::string::npos) << partly.warnings[0];
  EXPECT_TRUE(ExpectAccepted([](auto* r) { r->set_text("A person walks forward."); }, "known").warnings.empty());
  ExpectRefused({
      {"text", [](auto* r) { r->clear_dynamic(); }},
      {"text", [](auto* r) { r->set_text(""); }},
      {"text", [](auto* r) { r->set_text("  ..  "); }},
      {"text", [](auto* r) { r->set_text(std::string(1001, 'a')); }},
      {"text", [](auto* r) { r->set_text("walks \xc3\x28 forward"); }},   // invalid UTF-8
      {"text", [](auto* r) { r->set_text("walks \xed\xa0\x80"); }},       // a UTF-16 surrogate
      {"text", [](auto* r) { r->set_text("zorblax quuxly"); }},            // no known word
      {"text", [](auto* r) { r->set_text("the a"); }},                     // grammar words only
      {"action", [](auto* r) { r->set_action("moonwalk"); }},
      {"action", [](auto* r) { r->set_action(""); }},
  });
  // The refusal of an all-unknown text names the words.
  v1::GenerateMotionRequest r = Valid();
  r.set_text("zorblax quuxly zorblax");
  absl::StatusOr<GenerationSpec> spec = ValidateGenerateRequest(r, Bundle(), ServerLimits{});
  ASSERT_FALSE(spec.ok());
  EXPECT_NE(spec.status().message().find("\"zorblax\", \"quuxly\""), std::string::npos) << spec.status();
}

TEST(RequestValidation, UnknownWordsMapThroughWordNetWithAWarningNamingTheMapping) {
  SMD_WORDNET_OR_SKIP(wordnet);
  const GenerationSpec spec =
      ExpectAccepted([](auto* r) { r->set_text("a woman bolts forward"); }, "a paraphrase");
  ASSERT_EQ(spec.warnings.size(), 1u);
  EXPECT_EQ(spec.warnings[0].rfind("text: words mapped through WordNet: \"bolts\" -> \"", 0), 0u)
      << spec.warnings[0];
  EXPECT_EQ(spec.text, "a woman bolts forward");  // the request's own text; the generator maps it
  // A prompt that is all paraphrase is served, not refused.
  ExpectAccepted([](auto* r) { r->set_text("he bolts"); }, "all mapped");
  // Nonsense still maps to nothing: refused, saying WordNet found nothing either.
  v1::GenerateMotionRequest r = Valid();
  r.set_text("zorblax quuxly");
  absl::StatusOr<GenerationSpec> refused = ValidateGenerateRequest(r, Bundle(), ServerLimits{});
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("maps onto one through WordNet"), std::string::npos) << refused.status();
}

TEST(RequestValidation, LengthAndRate) {
  const int max_frames = Bundle().config.max_frames;
  EXPECT_EQ(ExpectAccepted([](auto* r) { r->set_frames(1); }, "one frame").frames, 1);
  EXPECT_EQ(ExpectAccepted([&](auto* r) { r->set_frames(max_frames); }, "max frames").frames, max_frames);
  EXPECT_EQ(ExpectAccepted([&](auto* r) { r->set_seconds(max_frames / Bundle().fps); }, "max seconds").frames,
            max_frames);
  ExpectAccepted([&](auto* r) { r->set_fps(static_cast<float>(Bundle().fps)); }, "the model's fps");
  ExpectRefused({
      {"frames", [](auto* r) { r->clear_length(); }},
      {"frames", [](auto* r) { r->set_frames(0); }},
      {"frames", [](auto* r) { r->set_frames(-5); }},
      {"frames", [&](auto* r) { r->set_frames(max_frames + 1); }},
      {"seconds", [](auto* r) { r->set_seconds(0); }},
      {"seconds", [](auto* r) { r->set_seconds(std::numeric_limits<float>::quiet_NaN()); }},
      {"seconds", [](auto* r) { r->set_seconds(std::numeric_limits<float>::infinity()); }},
      {"seconds", [&](auto* r) { r->set_seconds((max_frames + 1) / static_cast<float>(Bundle().fps)); }},
      {"fps", [](auto* r) { r->set_fps(33); }},
      {"fps", [](auto* r) { r->set_fps(std::numeric_limits<float>::quiet_NaN()); }},
      {"fps", [](auto* r) { r->set_fps(-std::numeric_limits<float>::infinity()); }},
  });
}

TEST(RequestValidation, SamplingTakesTheBundlesDefaults) {
  const GenerationSpec defaults = ExpectAccepted(
      [](auto* r) {
        r->clear_guidance_dynamic();
        r->clear_guidance_shape();
        r->set_sampler(v1::SAMPLER_UNSPECIFIED);
        r->set_steps(0);
      },
      "all defaults");
  EXPECT_EQ(defaults.sampler.kind, Bundle().defaults.sampler.kind);
  EXPECT_EQ(defaults.sampler.steps, Bundle().defaults.sampler.steps);
  EXPECT_EQ(defaults.guidance.dynamic, Bundle().defaults.guidance.dynamic);
  EXPECT_EQ(defaults.guidance.shape, Bundle().defaults.guidance.shape);
  // ... and from the bundle, not from constants: another bundle's defaults are followed.
  ModelBundle other = Bundle();
  other.defaults.sampler = {SamplerKind::kDdpm, 77};
  other.defaults.guidance = {1.5f, 0.25f};
  v1::GenerateMotionRequest r = Valid();
  r.clear_guidance_dynamic();
  r.set_sampler(v1::SAMPLER_UNSPECIFIED);
  r.set_steps(0);
  absl::StatusOr<GenerationSpec> spec = ValidateGenerateRequest(r, other, ServerLimits{});
  ASSERT_TRUE(spec.ok()) << spec.status();
  EXPECT_EQ(spec->sampler.kind, SamplerKind::kDdpm);
  EXPECT_EQ(spec->sampler.steps, 77);
  EXPECT_EQ(spec->guidance.dynamic, 1.5f);
  EXPECT_EQ(spec->guidance.shape, 0.25f);

  ExpectAccepted([](auto* r) { r->set_steps(1); }, "one step");
  ExpectAccepted([&](auto* r) { r->set_steps(Bundle().diffusion_steps); }, "T steps");
  ExpectAccepted([](auto* r) { r->set_guidance_dynamic(0); r->set_guidance_shape(10); }, "scale edges");
  ExpectAccepted([](auto* r) { r->set_sampler(v1::SAMPLER_DDPM); }, "ddpm");
  ExpectAccepted([](auto* r) { r->clear_seed(); }, "no seed");
  ExpectRefused({
      {"steps", [](auto* r) { r->set_steps(-1); }},
      {"steps", [&](auto* r) { r->set_steps(Bundle().diffusion_steps + 1); }},
      {"guidance_dynamic", [](auto* r) { r->set_guidance_dynamic(-0.01f); }},
      {"guidance_dynamic", [](auto* r) { r->set_guidance_dynamic(std::numeric_limits<float>::quiet_NaN()); }},
      {"guidance_shape", [](auto* r) { r->set_guidance_shape(10.01f); }},
      {"sampler", [](auto* r) { r->set_sampler(static_cast<v1::Sampler>(9)); }},
  });
}

TEST(RequestValidation, OutputsAndChunks) {
  const int k = Bundle().config.k;
  ExpectAccepted([](auto* r) { r->mutable_outputs()->set_vertices(false); r->mutable_outputs()->set_joints(false); },
                 "coefficients only");
  ExpectAccepted([](auto* r) { r->mutable_outputs()->set_vertex_format(v1::VERTEX_FORMAT_FLOAT16); }, "float16");
  ExpectAccepted([](auto* r) { r->set_coefficient_count(1); }, "k' = 1");
  ExpectAccepted([&](auto* r) { r->set_coefficient_count(k); }, "k' = k");
  EXPECT_EQ(ExpectAccepted([](auto* r) { r->set_frames_per_chunk(1); }, "one frame per chunk").frames_per_chunk, 1);
  ExpectAccepted([&](auto* r) { r->set_preview_every(1); r->set_preview_coefficients(k); }, "previews");
  ExpectRefused({
      {"outputs", [](auto* r) { r->clear_outputs(); }},
      {"outputs.vertex_format", [](auto* r) { r->mutable_outputs()->set_vertex_format(static_cast<v1::VertexFormat>(5)); }},
      {"coefficient_count", [](auto* r) { r->set_coefficient_count(-1); }},
      {"coefficient_count", [&](auto* r) { r->set_coefficient_count(k + 1); }},
      {"frames_per_chunk", [](auto* r) { r->set_frames_per_chunk(-1); }},
      {"preview_every", [](auto* r) { r->set_preview_every(-1); }},
      {"preview_coefficients", [](auto* r) { r->set_preview_coefficients(-3); }},
      {"preview_coefficients", [&](auto* r) { r->set_preview_coefficients(k + 1); }},
  });
}

}  // namespace
}  // namespace smd::server
