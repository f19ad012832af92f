#include "core/model/torchscript_text_encoder.h"

#include <filesystem>

#include <gtest/gtest.h>
#include <torch/script.h>
#include <torch/torch.h>

#include "tests/model/scripted_text_module.h"

namespace smd {
namespace {

TEST(TorchScriptTextEncoder, LoadsAScriptedModuleAndEncodesTexts) {
  const std::string path = (std::filesystem::path(::testing::TempDir()) / "text.pt").string();
  testing::SaveScriptedTextModule(path);
  absl::StatusOr<TorchScriptTextEncoder> enc = TorchScriptTextEncoder::Load(path, torch::kCPU);
  ASSERT_TRUE(enc.ok()) << enc.status();
  EXPECT_EQ(enc->dim(), 4);
  absl::StatusOr<at::Tensor> f = enc->Encode({"a person walks", "jump"});
  ASSERT_TRUE(f.ok()) << f.status();
  EXPECT_EQ(f->sizes(), torch::IntArrayRef({2, 4}));
  EXPECT_FLOAT_EQ((*f)[0][0].item<float>(), 14.0f);  // the text's length
  EXPECT_FLOAT_EQ((*f)[1][0].item<float>(), 4.0f);
  // The bytes it keeps load again (that is how bundles carry it).
  EXPECT_TRUE(TorchScriptTextEncoder::FromBytes(enc->bytes(), "bytes", torch::kCPU).ok());
}

TEST(TorchScriptTextEncoder, RejectsModulesThatDoNotMapTextsToRows) {
  torch::jit::Module m("WrongShape");
  m.define(R"(
    def forward(self, texts: List[str]) -> Tensor:
        return torch.zeros([3])
  )");
  const std::string path = (std::filesystem::path(::testing::TempDir()) / "wrong.pt").string();
  m.save(path);
  absl::StatusOr<TorchScriptTextEncoder> enc = TorchScriptTextEncoder::Load(path, torch::kCPU);
  EXPECT_EQ(enc.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_NE(enc.status().message().find("[B, D]"), std::string::npos) << enc.status();
  EXPECT_EQ(TorchScriptTextEncoder::FromBytes("not a module", "junk", torch::kCPU).status().code(),
            absl::StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace smd
