// A small scripted text encoder standing in for an exported CLIP text tower in tests:
// forward(List[str]) -> [B, 4] features (length, word count, and two letter counts).
#ifndef SMD_TESTS_MODEL_SCRIPTED_TEXT_MODULE_H_
#define SMD_TESTS_MODEL_SCRIPTED_TEXT_MODULE_H_

#include <string>

#include <torch/script.h>

namespace smd::testing {

inline void SaveScriptedTextModule(const std::string& path) {
  torch::jit::Module m("TinyText");
  m.define(R"(
    def forward(self, texts: List[str]) -> Tensor:
        out = torch.zeros([len(texts), 4])
        for i in range(len(texts)):
            t = texts[i]
            out[i, 0] = float(len(t))
            out[i, 1] = float(len(t.split(" ")))
            out[i, 2] = float(t.count("w"))
            out[i, 3] = float(t.count("j"))
        return out
  )");
  m.save(path);
}

}  // namespace smd::testing

#endif  // SMD_TESTS_MODEL_SCRIPTED_TEXT_MODULE_H_
