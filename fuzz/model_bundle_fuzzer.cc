// Fuzzes the model files' loaders (core/model/model_bundle.h: LoadModelBundle for
// .smdmodel, LoadShapeModel for .smdshape; core/util/array_file.h and the .npy parser
// underneath, core/model/module_arrays.h above). Input byte 0: bit 0 set = the rest is the
// payload (the array count and the arrays), wrapped here in a correct header (magic, version,
// size) and CRC-32 so that mutations reach the arrays and smd's consistency checks; clear =
// the rest is the whole file, header and checksum included. Bit 1 picks the shape model.
// Loaders take a path, so each input is written to a temporary file first.
//
// A bundle that loads must hold together: its template mesh passes CheckBundleTopology.
//
// Not reached in practice: a bundle's external text encoder (config external_text_dim > 0),
// a TorchScript program that LibTorch compiles. The seeds carry none, and a program from a
// crafted file is code from an untrusted source whatever its parser does.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "core/model/model_bundle.h"
#include "fuzz/fuzz_util.h"

namespace {

const std::string& TempPath() {
  static const std::string* path = new std::string(smd::fuzz::TempFilePath("model-fuzz"));
  return *path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const bool wrap = data[0] & 1;
  const bool shape = data[0] & 2;
  const absl::string_view rest = smd::fuzz::AsText(data + 1, size - 1);
  const std::string bytes =
      !wrap ? std::string(rest)
            : shape ? smd::fuzz::InArrayFileEnvelope(smd::kShapeModelMagic, smd::kShapeModelVersion, rest)
                    : smd::fuzz::InArrayFileEnvelope(smd::kModelBundleMagic, smd::kModelBundleVersion, rest);
  {
    std::ofstream out(TempPath(), std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    SMD_FUZZ_CHECK(out.good(), "writing the temporary file");
  }
  if (shape) {
    absl::StatusOr<smd::ShapeModel> model = smd::LoadShapeModel(TempPath(), c10::Device(c10::kCPU));
    (void)model;
  } else {
    absl::StatusOr<smd::ModelBundle> bundle = smd::LoadModelBundle(TempPath(), c10::Device(c10::kCPU));
    if (bundle.ok()) {
      SMD_FUZZ_CHECK(smd::CheckBundleTopology(*bundle, bundle->body.TemplateMesh()).ok(),
                     "a loaded bundle's own template matches its topology");
    }
  }
  std::remove(TempPath().c_str());
  return 0;
}
