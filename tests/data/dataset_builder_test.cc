#include "core/data/dataset_builder.h"

#include <filesystem>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "core/body/procedural_body.h"
#include "core/data/canonical_motion.h"
#include "core/data/dataset_format.h"
#include "core/data/mirror.h"
#include "core/data/sample_export.h"
#include "core/geometry/obj_io.h"
#include "core/util/file_util.h"
#include "tests/data/sine_motion.h"

namespace smd {
namespace {

struct Fixture {
  BodyModel body;
  SpectralBasis basis;
};

// The procedural body at ~2,000 vertices and its k = 32 basis, built once.
const Fixture& Small() {
  static const Fixture* f = [] {
    auto* out = new Fixture;
    absl::StatusOr<BodyModel> b = BuildProceduralBody({.target_vertices = 2000});
    EXPECT_TRUE(b.ok()) << b.status();
    out->body = std::move(b).value();
    absl::StatusOr<SpectralBasis> basis = ComputeSpectralBasis(out->body.TemplateMesh(), {.k = 32});
    EXPECT_TRUE(basis.ok()) << basis.status();
    out->basis = std::move(basis).value();
    return out;
  }();
  return *f;
}

// `subjects` x 2 actions, 2 s clips at 20 fps, plus one 0.5 s clip that must be dropped.
CallbackMotionSource SineSource(const BodyModel& body, int subjects) {
  return CallbackMotionSource(
      "sine", int64_t{subjects} * 2 + 1,
      [&body, subjects](int64_t i) -> absl::StatusOr<MotionClip> {
        if (i == int64_t{subjects} * 2) {
          MotionClip c = testing::MakeSineClip(body, 0, 1, 10, 20);
          c.id = "sine/short";
          return c;
        }
        return testing::MakeSineClip(body, static_cast<int>(i / 2), static_cast<int>(i % 2), 40,
                                     20);
      },
      {"sway"});
}

DatasetBuildOptions SmallOptions(const std::string& dir) {
  DatasetBuildOptions o;
  o.out_dir = dir;
  o.k = 32;
  o.window = 20;
  o.stride = 10;
  o.mirror = true;
  o.progress = false;
  o.split_ratios = {0.5, 0.25, 0.25};
  return o;
}

std::string TempDir(const std::string& name) {
  const std::string dir = (std::filesystem::path(::testing::TempDir()) / ("smd_data_" + name)).string();
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(DatasetBuilder, WindowStarts) {
  EXPECT_EQ(WindowStarts(10, 20, 10), std::vector<int>({0}));
  EXPECT_EQ(WindowStarts(40, 20, 10), std::vector<int>({0, 10, 20}));
  EXPECT_EQ(WindowStarts(45, 20, 10), std::vector<int>({0, 10, 20, 25}));
}

TEST(DatasetBuilder, EndToEndCountsStatsSplitsAndExport) {
  const Fixture& fx = Small();
  const std::string dir = TempDir("e2e");
  const CallbackMotionSource source = SineSource(fx.body, 4);
  absl::StatusOr<DatasetBuildReport> report = BuildDataset(fx.body, fx.basis, source, SmallOptions(dir));
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_EQ(report->clips_read, 9);
  EXPECT_EQ(report->clips_dropped, 1);
  EXPECT_EQ(report->subjects, 8);  // 4 and their mirrors
  EXPECT_EQ(report->samples, 8 * 2 * 3);  // 40 frames -> windows at 0, 10, 20

  absl::StatusOr<Dataset> data = OpenDataset(dir);
  ASSERT_TRUE(data.ok()) << data.status();
  const DatasetManifest& m = data->manifest();
  EXPECT_EQ(m.k, 32);
  EXPECT_EQ(m.body_model_id, fx.body.id);
  EXPECT_EQ(m.basis_topology_hash, fx.basis.topology_hash);
  EXPECT_EQ(m.action_names, std::vector<std::string>({"sway", "wave"}));

  std::map<std::string, SplitCounts> seen;
  std::map<std::string, std::string> split_of_subject;
  std::set<std::string> ids;
  for (int s = 0; s < data->num_shards(); ++s) {
    absl::StatusOr<std::vector<SampleRecord>> records = data->ReadShard(s);
    ASSERT_TRUE(records.ok()) << records.status();
    const std::string& split = m.shards[s].split;
    for (const SampleRecord& r : *records) {
      EXPECT_TRUE(ids.insert(r.sample_id).second) << r.sample_id;
      ++seen[split].samples;
      seen[split].frames += r.num_frames();
      ++seen[split].samples_per_action[m.action_names.at(r.action_id)];
      EXPECT_EQ(r.num_frames(), 20);
      EXPECT_EQ(r.captions.size(), 2u);
      EXPECT_TRUE(r.rows.allFinite());
      // One split per subject, and a mirror in its original's split.
      auto [it, inserted] = split_of_subject.emplace(UnmirroredId(r.subject), split);
      EXPECT_EQ(it->second, split) << r.subject;
    }
  }
  int64_t total = 0;
  for (const auto& [name, counts] : m.splits) {
    EXPECT_EQ(seen[name].samples, counts.samples) << name;
    EXPECT_EQ(seen[name].frames, counts.frames) << name;
    EXPECT_EQ(seen[name].samples_per_action, counts.samples_per_action) << name;
    total += counts.samples;
  }
  EXPECT_EQ(total, report->samples);

  absl::StatusOr<NormalizationStats> stats = data->ReadStats();
  ASSERT_TRUE(stats.ok()) << stats.status();
  EXPECT_EQ(stats->k, 32);
  EXPECT_EQ(stats->frames, m.splits.at("train").frames);
  EXPECT_TRUE(stats->mean.allFinite());
  EXPECT_TRUE(stats->std.allFinite());
  EXPECT_GT(stats->std.head(32 * 3).minCoeff(), 0.0f);

  absl::StatusOr<std::vector<SubjectRecord>> subjects = data->ReadSubjects();
  ASSERT_TRUE(subjects.ok()) << subjects.status();
  ASSERT_EQ(subjects->size(), 8u);
  for (const SubjectRecord& s : *subjects) {
    EXPECT_EQ(s.tpose.cols(), 32 * 3);
    EXPECT_EQ(s.posed.rows(), 2);  // one per clip, two clips per subject
    EXPECT_EQ(split_of_subject.at(UnmirroredId(s.subject)), s.split);
  }

  // Export: readable OBJ files whose vertices are the restored world meshes.
  absl::StatusOr<SampleRecord> sample = data->SampleAt(0);
  ASSERT_TRUE(sample.ok()) << sample.status();
  const std::string obj_dir = dir + "/export";
  absl::StatusOr<int> frames = WriteSampleObjSequence(*sample, fx.basis, fx.body.faces, obj_dir);
  ASSERT_TRUE(frames.ok()) << frames.status();
  EXPECT_EQ(*frames, 20);
  absl::StatusOr<Mesh> mesh = ReadObj(obj_dir + "/frame_019.obj");
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  EXPECT_EQ(mesh->num_vertices(), fx.body.num_vertices());
  EXPECT_EQ(mesh->num_faces(), fx.body.faces.rows());
  absl::StatusOr<FrameBatch> world = RestoreWorldMesh(fx.basis, sample->rows, sample->ground_origin);
  ASSERT_TRUE(world.ok());
  const FrameBatch last = Eigen::Map<const FrameBatch>(mesh->vertices.data(), 1, mesh->vertices.size());
  EXPECT_LT((last - world->row(19)).cwiseAbs().maxCoeff(), 1e-6f);
  // A plausible body: about 1.2-2.2 m tall.
  const float height = mesh->vertices.col(1).maxCoeff() - mesh->vertices.col(1).minCoeff();
  EXPECT_GT(height, 1.0f);
  EXPECT_LT(height, 2.3f);
}

TEST(DatasetBuilder, AFlippedByteInAShardIsDataLossNamingTheShard) {
  const Fixture& fx = Small();
  const std::string dir = TempDir("flip");
  const CallbackMotionSource source = SineSource(fx.body, 2);
  ASSERT_TRUE(BuildDataset(fx.body, fx.basis, source, SmallOptions(dir)).ok());
  absl::StatusOr<Dataset> data = OpenDataset(dir);
  ASSERT_TRUE(data.ok());
  ASSERT_GT(data->num_shards(), 0);
  const std::string path = dir + "/" + data->manifest().shards[0].file;
  absl::StatusOr<std::string> bytes = ReadFileToString(path);
  ASSERT_TRUE(bytes.ok());
  std::string bad = *bytes;
  bad[bad.size() / 2] ^= 0x01;
  ASSERT_TRUE(WriteFileAtomically(path, bad).ok());
  absl::StatusOr<std::vector<SampleRecord>> records = data->ReadShard(0);
  ASSERT_FALSE(records.ok());
  EXPECT_EQ(records.status().code(), absl::StatusCode::kDataLoss);
  EXPECT_NE(records.status().message().find(data->manifest().shards[0].file),
            absl::string_view::npos)
      << records.status();
}

TEST(DatasetBuilder, DeterministicAcrossThreadsAndRuns) {
  const Fixture& fx = Small();
  const CallbackMotionSource source = SineSource(fx.body, 3);
  std::vector<std::string> manifests;
  for (int threads : {1, 2, 2}) {
    const std::string dir = TempDir("det" + std::to_string(manifests.size()));
    DatasetBuildOptions o = SmallOptions(dir);
    o.num_threads = threads;
    o.shard_bytes = 20000;  // several shards per split
    ASSERT_TRUE(BuildDataset(fx.body, fx.basis, source, o).ok());
    absl::StatusOr<std::string> m = ReadFileToString(dir + "/manifest.json");
    ASSERT_TRUE(m.ok());
    manifests.push_back(*m);  // holds every shard's size and CRC
  }
  EXPECT_EQ(manifests[0], manifests[1]);
  EXPECT_EQ(manifests[1], manifests[2]);
}

TEST(DatasetBuilder, AddingSubjectsDoesNotMoveExistingOnes) {
  const Fixture& fx = Small();
  std::map<std::string, std::string> before;
  for (int subjects : {3, 6}) {
    const std::string dir = TempDir("grow" + std::to_string(subjects));
    const CallbackMotionSource source = SineSource(fx.body, subjects);
    DatasetBuildOptions o = SmallOptions(dir);
    o.split_ratios = {0.8, 0.1, 0.1};
    o.mirror = false;
    absl::StatusOr<DatasetBuildReport> r = BuildDataset(fx.body, fx.basis, source, o);
    if (!r.ok() && absl::IsFailedPrecondition(r.status())) GTEST_SKIP() << "no training subject";
    ASSERT_TRUE(r.ok()) << r.status();
    absl::StatusOr<Dataset> data = OpenDataset(dir);
    ASSERT_TRUE(data.ok());
    absl::StatusOr<std::vector<SubjectRecord>> subjects_read = data->ReadSubjects();
    ASSERT_TRUE(subjects_read.ok());
    EXPECT_EQ(static_cast<int>(subjects_read->size()), subjects);
    for (const SubjectRecord& s : *subjects_read) {
      auto [it, inserted] = before.emplace(s.subject, s.split);
      EXPECT_EQ(it->second, s.split) << s.subject;
    }
  }
}

TEST(DatasetBuilder, RejectsMismatchedBasisAndMissingManifest) {
  const Fixture& fx = Small();
  const CallbackMotionSource source = SineSource(fx.body, 1);
  DatasetBuildOptions o = SmallOptions(TempDir("bad"));
  o.k = 64;  // more than the basis has
  EXPECT_EQ(BuildDataset(fx.body, fx.basis, source, o).status().code(),
            absl::StatusCode::kInvalidArgument);
  EXPECT_EQ(OpenDataset(TempDir("none")).status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace smd
