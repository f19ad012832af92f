// The plug-in for an external text encoder: a TorchScript module whose
// `forward(texts: List[str]) -> Tensor` returns one [B, D] float row per text, e.g. a CLIP
// text tower exported with torch.jit.script (tokeniser included). smd cannot ship CLIP, the
// paper's encoder, but users who have it can train and serve with it: the module is frozen,
// a trained projection maps its D features to the denoiser's width
// (DynamicEncoder::ProjectExternal), and the module's bytes travel inside the bundle.
//
//   SMD_ASSIGN_OR_RETURN(auto enc, TorchScriptTextEncoder::Load("clip_text.pt", device));
//   SMD_ASSIGN_OR_RETURN(torch::Tensor f, enc.Encode({"a person walks forward"}));  // [1, D]
#ifndef SMD_CORE_MODEL_TORCHSCRIPT_TEXT_ENCODER_H_
#define SMD_CORE_MODEL_TORCHSCRIPT_TEXT_ENCODER_H_

#include <memory>
#include <string>
#include <vector>

#include <ATen/core/Tensor.h>
#include <c10/core/Device.h>

#include "absl/status/statusor.h"

namespace torch::jit {
struct Module;
}  // namespace torch::jit

namespace smd {

class TorchScriptTextEncoder {
 public:
  // Loads the module from a file or from its serialized bytes and probes it with two
  // texts: INVALID_ARGUMENT naming `source` if it cannot be loaded or its forward does not
  // map List[str] to a finite [B, D] float tensor.
  static absl::StatusOr<TorchScriptTextEncoder> Load(const std::string& path,
                                                     const c10::Device& device);
  static absl::StatusOr<TorchScriptTextEncoder> FromBytes(const std::string& bytes,
                                                          const std::string& source,
                                                          const c10::Device& device);

  int dim() const { return dim_; }
  const std::string& bytes() const { return bytes_; }  // what the bundle stores

  // [B, D] float32 on the encoder's device, no gradient.
  absl::StatusOr<at::Tensor> Encode(const std::vector<std::string>& texts) const;

 private:
  std::shared_ptr<torch::jit::Module> module_;
  std::string bytes_;
  std::string source_;
  c10::Device device_ = c10::Device(c10::kCPU);
  int dim_ = 0;
};

}  // namespace smd

#endif  // SMD_CORE_MODEL_TORCHSCRIPT_TEXT_ENCODER_H_
