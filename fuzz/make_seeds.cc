// Writes the seed inputs of the fuzz targets, made by the project's own encoders, into
// OUT/<target>/ (fuzz/corpus/<target>/ holds a committed copy of the small ones):
//
//   build-fuzz/fuzz/make_seeds fuzz/corpus
//
// Binary formats get the fuzzers' mode byte in front (fuzz_util.h: BinaryInput).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/data/dataset_format.h"
#include "core/geometry/obj_io.h"
#include "core/geometry/ply_io.h"
#include "core/model/model_config.h"
#include "core/spectral/basis_file.h"
#include "core/util/npz.h"

namespace {

std::string out_dir;

void Write(const std::string& target, const std::string& name, const std::string& bytes) {
  const std::filesystem::path dir = std::filesystem::path(out_dir) / target;
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
}

// Both modes of a binary format: `mode` | 1 fixes the CRC, `mode` & ~1 takes it as is.
void WriteBinary(const std::string& target, const std::string& name, uint8_t mode,
                 const std::string& bytes) {
  Write(target, name, std::string(1, static_cast<char>(mode | 1)) + bytes);
  Write(target, name + ".raw", std::string(1, static_cast<char>(mode & ~1)) + bytes);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds OUT_DIR\n");
    return 2;
  }
  out_dir = argv[1];

  smd::Mesh quad;  // two triangles
  quad.vertices.resize(4, 3);
  quad.vertices << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0.5f;
  quad.faces.resize(2, 3);
  quad.faces << 0, 1, 2, 0, 2, 3;
  Write("obj", "quad.obj", smd::FormatObj(quad));
  Write("ply", "quad-binary.ply", smd::FormatPly(quad, {.binary = true}));
  Write("ply", "quad-ascii.ply", smd::FormatPly(quad, {.binary = false}));
  smd::VertexColors colors(4, 3);
  colors.setConstant(200);
  Write("ply", "quad-colors.ply", smd::FormatPly(quad, {.binary = true, .colors = &colors}));

  smd::NpzArrays arrays;
  const std::vector<float> f = {1, 2, 3, 4, 5, 6};
  const std::vector<int64_t> i64 = {-1, 7};
  const std::vector<uint8_t> u8 = {0, 1, 255};
  arrays["v_template"] = smd::MakeNpyArray({2, 3}, f);
  arrays["kintree"] = smd::MakeNpyArray({2}, i64);
  arrays["mask"] = smd::MakeNpyArray({3}, u8);
  arrays["gender"] = smd::MakeNpyStringArray({}, {"neutral"});
  for (const auto& [name, a] : arrays) Write("npy", name + ".npy", smd::FormatNpy(a));
  Write("npz", "stored.npz", *smd::FormatNpz(arrays, /*compress=*/false));
  Write("npz", "deflated.npz", *smd::FormatNpz(arrays, /*compress=*/true));

  smd::SpectralBasis basis;
  basis.num_vertices = 4;
  basis.topology_hash = 0x0123456789abcdefULL;
  basis.eigenvalues.resize(2);
  basis.eigenvalues << 0, 1.5;
  basis.vectors.resize(4, 2);
  basis.vectors << 0.5f, 0.1f, 0.5f, 0.2f, 0.5f, -0.1f, 0.5f, -0.2f;
  WriteBinary("basis", "n4-k2.smdbasis", 0, smd::EncodeSpectralBasis(basis));

  const int k = 2;
  smd::SampleRecord rec;
  rec.sample_id = "clip@0";
  rec.subject = "s1";
  rec.clip_id = "clip";
  rec.action_id = 1;
  rec.captions = {"a person walks forward", "walking"};
  rec.rows = smd::FrameBatch::Constant(2, (k + 2) * 3, 0.25f);
  WriteBinary("dataset_shard", "shard.smdshard", 0 << 1, smd::EncodeShard(k, {rec, rec}));
  smd::SubjectRecord subject;
  subject.subject = "s1";
  subject.split = "train";
  subject.shape = {0.5f, -1};
  subject.tpose = smd::FrameBatch::Constant(1, k * 3, 0.1f);
  subject.posed = smd::FrameBatch::Constant(2, k * 3, 0.2f);
  smd::SubjectRecord no_shape = subject;
  no_shape.shape.clear();
  WriteBinary("dataset_shard", "subjects.smdsubjects", 1 << 1,
              smd::EncodeSubjects(k, {subject, no_shape}));
  smd::NormalizationStats stats;
  stats.k = k;
  stats.frames = 40;
  stats.mean = Eigen::VectorXf::Constant((k + 2) * 3, 0.1f);
  stats.std = Eigen::VectorXf::Constant((k + 2) * 3, 1.0f);
  WriteBinary("dataset_shard", "stats.smdstats", 2 << 1, smd::EncodeStats(stats));

  smd::DatasetManifest m;
  m.source = "procedural";
  m.body_model_id = "smd-procedural-v1";
  m.body_model_hash = 0xfeedULL;
  m.basis_topology_hash = 0xbeefULL;
  m.num_vertices = 6942;
  m.k = 256;
  m.fps = 20;
  m.window = 120;
  m.stride = 40;
  m.action_names = {"walk", "run"};
  m.splits["train"].samples = 2;
  m.splits["train"].samples_per_action["walk"] = 2;
  m.shards.push_back({"train-00000.smdshard", "train", 1234, 0xabcdef01u, 2, 80});
  Write("dataset_manifest", "manifest.json", smd::ManifestToJson(m));

  Write("model_config", "stae.json", "\x01" + smd::StaeConfigToJson({}));
  Write("model_config", "shape.json", std::string(1, '\0') + smd::ShapeAutoencoderConfigToJson({}));
  return 0;
}
