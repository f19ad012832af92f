#include "core/model/torchscript_text_encoder.h"

#include <sstream>

#include <torch/script.h>
#include <torch/torch.h>

#include "absl/strings/str_cat.h"
#include "core/util/file_util.h"
#include "core/util/status_macros.h"
#include "core/util/torch_status.h"

namespace smd {

absl::StatusOr<TorchScriptTextEncoder> TorchScriptTextEncoder::Load(const std::string& path,
                                                                    const c10::Device& device) {
  SMD_ASSIGN_OR_RETURN(std::string bytes, ReadFileToString(path));
  return FromBytes(bytes, path, device);
}

absl::StatusOr<TorchScriptTextEncoder> TorchScriptTextEncoder::FromBytes(
    const std::string& bytes, const std::string& source, const c10::Device& device) {
  TorchScriptTextEncoder enc;
  enc.bytes_ = bytes;
  enc.source_ = source;
  enc.device_ = device;
  absl::Status loaded = TorchCall(absl::StrCat(source, ": loading the TorchScript text encoder"), [&] {
    std::istringstream in(bytes);
    enc.module_ = std::make_shared<torch::jit::Module>(torch::jit::load(in, device));
    enc.module_->eval();
  });
  if (!loaded.ok()) return absl::InvalidArgumentError(loaded.message());
  absl::StatusOr<at::Tensor> probe = enc.Encode({"a person walks forward", "jump"});
  if (!probe.ok()) return probe.status();
  enc.dim_ = static_cast<int>(probe->size(1));
  return enc;
}

absl::StatusOr<at::Tensor> TorchScriptTextEncoder::Encode(const std::vector<std::string>& texts) const {
  at::Tensor out;
  absl::Status s = TorchCall(absl::StrCat(source_, ": forward(List[str])"), [&] {
    torch::NoGradGuard no_grad;
    c10::List<std::string> list;
    for (const std::string& t : texts) list.push_back(t);
    c10::IValue result = module_->forward({c10::IValue(list)});
    TORCH_CHECK(result.isTensor(), "forward must return a Tensor");
    out = result.toTensor();
  });
  if (!s.ok()) return absl::InvalidArgumentError(s.message());
  if (out.dim() != 2 || out.size(0) != static_cast<int64_t>(texts.size()) || out.size(1) < 1 ||
      !out.is_floating_point()) {
    return absl::InvalidArgumentError(absl::StrCat(
        source_, ": forward(List[str]) must return a [B, D] float tensor, got sizes ",
        c10::str(out.sizes())));
  }
  out = out.to(device_, torch::kFloat32);
  if (!out.isfinite().all().item<bool>()) {
    return absl::InvalidArgumentError(absl::StrCat(source_, ": the text features are not finite"));
  }
  return out;
}

}  // namespace smd
