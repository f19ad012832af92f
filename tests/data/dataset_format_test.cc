#include "core/data/dataset_format.h"

#include <gtest/gtest.h>

namespace smd {
namespace {

SampleRecord MakeRecord(int k, int frames, int seed) {
  SampleRecord r;
  r.sample_id = "clip" + std::to_string(seed) + "@0";
  r.subject = "s" + std::to_string(seed % 3);
  r.clip_id = "clip" + std::to_string(seed);
  r.action_id = seed % 4;
  r.first_frame = 10 * seed;
  r.captions = {"a person walks", "someone walks forward"};
  r.ground_origin << 1.0f, 0.0f, -2.0f;
  r.rows = FrameBatch::Random(frames, (k + 2) * 3);
  return r;
}

TEST(DatasetFormat, ShardRoundTrip) {
  const std::vector<SampleRecord> records = {MakeRecord(8, 5, 1), MakeRecord(8, 3, 2)};
  const std::string bytes = EncodeShard(8, records);
  absl::StatusOr<std::vector<SampleRecord>> back = DecodeShard(bytes, "test.smdshard");
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_EQ(back->size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ((*back)[i].sample_id, records[i].sample_id);
    EXPECT_EQ((*back)[i].subject, records[i].subject);
    EXPECT_EQ((*back)[i].action_id, records[i].action_id);
    EXPECT_EQ((*back)[i].first_frame, records[i].first_frame);
    EXPECT_EQ((*back)[i].captions, records[i].captions);
    EXPECT_EQ((*back)[i].ground_origin, records[i].ground_origin);
    EXPECT_EQ((*back)[i].rows, records[i].rows);
  }
  EXPECT_EQ(EncodeShard(8, *back), bytes);  // deterministic
}

TEST(DatasetFormat, EveryFlippedByteIsDetected) {
  const std::string bytes = EncodeShard(4, {MakeRecord(4, 2, 1)});
  for (size_t i = 0; i < bytes.size(); i += 7) {
    std::string bad = bytes;
    bad[i] ^= 0x10;
    absl::StatusOr<std::vector<SampleRecord>> r = DecodeShard(bad, "x.smdshard");
    ASSERT_FALSE(r.ok()) << "byte " << i;
    EXPECT_EQ(r.status().code(), absl::StatusCode::kDataLoss);
    EXPECT_NE(r.status().message().find("x.smdshard"), absl::string_view::npos);
  }
  EXPECT_EQ(DecodeShard(bytes.substr(0, 10), "x").status().code(), absl::StatusCode::kDataLoss);
}

TEST(DatasetFormat, SubjectsAndStatsRoundTrip) {
  SubjectRecord s;
  s.subject = "s1~m";
  s.split = "val";
  s.shape = {0.5f, -1.0f};
  s.tpose = FrameBatch::Random(1, 12);
  s.posed = FrameBatch::Random(3, 12);
  absl::StatusOr<std::vector<SubjectRecord>> subjects =
      DecodeSubjects(EncodeSubjects(4, {s}), "subjects");
  ASSERT_TRUE(subjects.ok()) << subjects.status();
  ASSERT_EQ(subjects->size(), 1u);
  EXPECT_EQ((*subjects)[0].subject, s.subject);
  EXPECT_EQ((*subjects)[0].split, s.split);
  EXPECT_EQ((*subjects)[0].shape, s.shape);
  EXPECT_EQ((*subjects)[0].tpose, s.tpose);
  EXPECT_EQ((*subjects)[0].posed, s.posed);

  NormalizationStats stats;
  stats.k = 4;
  stats.frames = 77;
  stats.mean = Eigen::VectorXf::Random(18);
  stats.std = Eigen::VectorXf::Random(18).cwiseAbs();
  absl::StatusOr<NormalizationStats> back = DecodeStats(EncodeStats(stats), "stats");
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->frames, 77);
  EXPECT_EQ(back->mean, stats.mean);
  EXPECT_EQ(back->std, stats.std);
  // A subjects file is not a stats file.
  EXPECT_EQ(DecodeStats(EncodeSubjects(4, {s}), "s").status().code(), absl::StatusCode::kDataLoss);
}

TEST(DatasetFormat, ManifestRoundTrip) {
  DatasetManifest m;
  m.source = "procedural";
  m.body_model_id = "smd-procedural-v1";
  m.body_model_hash = 0xfedcba9876543210ull;
  m.basis_topology_hash = 0x0123456789abcdefull;
  m.num_vertices = 6890;
  m.k = 256;
  m.fps = 20;
  m.window = 120;
  m.stride = 60;
  m.seed = 42;
  m.mirrored = true;
  m.action_names = {"walk", "run"};
  m.splits["train"].samples = 10;
  m.splits["train"].samples_per_action["walk"] = 6;
  m.splits["val"].frames = 1200;
  m.shards.push_back({"train-00000.smdshard", "train", 1234, 0xdeadbeef, 10, 1200});
  m.stats_bytes = 99;
  m.stats_crc32 = 0x12345678;
  absl::StatusOr<DatasetManifest> back = ParseManifest(ManifestToJson(m), "manifest.json");
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(ManifestToJson(*back), ManifestToJson(m));
  EXPECT_EQ(back->body_model_hash, m.body_model_hash);
  EXPECT_EQ(back->shards[0].crc32, 0xdeadbeefu);
  EXPECT_EQ(back->splits.at("train").samples_per_action.at("walk"), 6);

  EXPECT_EQ(ParseManifest("{", "m").status().code(), absl::StatusCode::kInvalidArgument);
  absl::StatusOr<DatasetManifest> missing = ParseManifest(R"({"format_version": 1})", "m.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.status().message().find("source"), absl::string_view::npos);
  EXPECT_EQ(ParseManifest(R"({"format_version": 99})", "m").status().code(),
            absl::StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace smd
