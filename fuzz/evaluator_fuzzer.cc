// Fuzzes the motion evaluator's loader (core/eval/evaluator_file.h: LoadMotionEvaluator for
// .smdeval, over core/util/array_file.h and core/model/module_arrays.h). Input byte 0: bit 0
// set = the rest is the payload, wrapped here in a correct header and CRC-32 so that
// mutations reach the arrays and the evaluator's consistency checks; clear = the rest is
// the whole file. The loader takes a path, so each input is written to a temporary file.
//
// An evaluator that loads must hold together: it embeds a motion and a text, and its
// classifier names one of its actions, without LibTorch throwing.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/eval/evaluator_file.h"
#include "fuzz/fuzz_util.h"

namespace {

const std::string& TempPath() {
  static const std::string* path = new std::string(smd::fuzz::TempFilePath("evaluator-fuzz"));
  return *path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const absl::string_view rest = smd::fuzz::AsText(data + 1, size - 1);
  const std::string bytes = (data[0] & 1)
                                ? smd::fuzz::InArrayFileEnvelope(smd::kEvaluatorMagic, smd::kEvaluatorVersion, rest)
                                : std::string(rest);
  {
    std::ofstream out(TempPath(), std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    SMD_FUZZ_CHECK(out.good(), "writing the temporary file");
  }
  absl::StatusOr<smd::MotionEvaluator> e = smd::LoadMotionEvaluator(TempPath(), c10::Device(c10::kCPU));
  std::remove(TempPath().c_str());
  if (!e.ok()) return 0;
  // A loaded evaluator's pieces fit: any LibTorch exception here escapes and is a finding.
  const torch::Tensor z = e->EmbedFeatureRows({smd::FeatureRows::Zero(8, smd::kMotionFeatureWidth)});
  SMD_FUZZ_CHECK(z.size(0) == 1 && z.size(1) == e->config.embedding, "one embedding of the config's width");
  const torch::Tensor t = e->EmbedTexts({"a person walks"});
  SMD_FUZZ_CHECK(t.size(0) == 1 && t.size(1) == e->config.embedding, "one text embedding of the config's width");
  const int64_t action = e->Classify(z)[0].item<int64_t>();
  SMD_FUZZ_CHECK(action >= 0 && action < static_cast<int64_t>(e->action_names.size()), "an action of its own");
  return 0;
}
