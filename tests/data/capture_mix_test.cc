#include "core/data/capture_mix.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include "absl/strings/match.h"
#include "core/data/concatenated_source.h"
#include "core/data/dataset_builder.h"
#include "core/data/mirror.h"
#include "core/data/procedural_source.h"
#include "core/motion/captions.h"
#include "core/motion/motion_descriptions.h"
#include "core/spectral/spectral_basis.h"
#include "core/util/file_util.h"
#include "tests/testing/procedural_bodies.h"
#include "tests/testing/shared_data.h"
#include "tests/testing/temp_directory.h"

namespace smd {
namespace {

namespace fs = std::filesystem;

// The procedural body at ~2,000 vertices and its k = 32 basis, built once.
struct Fixture {
  const BodyModel* body;
  SpectralBasis basis;
};

const Fixture& Small() {
  static const Fixture* f = [] {
    auto* out = new Fixture;
    out->body = &testing::SharedProceduralBody(2000);
    absl::StatusOr<SpectralBasis> basis = ComputeSpectralBasis(out->body->TemplateMesh(), {.k = 32});
    EXPECT_TRUE(basis.ok()) << basis.status();
    out->basis = std::move(basis).value();
    return out;
  }();
  return *f;
}

std::vector<JointMapping> CmuMappings() {
  std::vector<JointMapping> mappings;
  for (const char* name : {"cmu_daz_to_smpl", "cmu_asf_to_smpl", "cmu_mb_to_smpl"}) {
    absl::StatusOr<JointMapping> m =
        ReadJointMapping(absl::StrCat(SMD_SOURCE_DIR, "/models/retarget/", name, ".json"));
    EXPECT_TRUE(m.ok()) << m.status();
    if (m.ok()) mappings.push_back(*std::move(m));
  }
  return mappings;
}

std::map<std::string, std::string> ReadTsv(const std::string& path) {
  absl::StatusOr<std::map<std::string, std::string>> tsv = ReadDescriptionsTsv(path);
  EXPECT_TRUE(tsv.ok()) << tsv.status();
  return tsv.ok() ? *std::move(tsv) : std::map<std::string, std::string>{};
}

// Links a few CMU clips into fresh folders (bvh/ and bvh-mb/), with their descriptions.
struct ClipSubset {
  std::vector<CaptureFolder> folders;
};

ClipSubset LinkClips(const std::string& cmu, const std::vector<std::string>& daz,
                     const std::vector<std::string>& mb) {
  const std::string root = testing::MakeTempDirectory("smd_capture_clips");
  ClipSubset subset;
  for (const auto& [name, stems, descriptions] :
       {std::tuple{"bvh", &daz, cmu + "/descriptions.tsv"},
        std::tuple{"bvh-mb", &mb, cmu + "/bvh-mb/descriptions.tsv"}}) {
    if (stems->empty()) continue;
    const fs::path dir = fs::path(root) / name;
    fs::create_directories(dir);
    for (const std::string& stem : *stems) {
      fs::create_symlink(fs::path(cmu) / name / (stem + ".bvh"), dir / (stem + ".bvh"));
    }
    subset.folders.push_back({dir.string(), descriptions});
  }
  return subset;
}

CaptureMixOptions SmallMixOptions(const ProceduralMotionSource& procedural, double weight) {
  CaptureMixOptions o;
  o.weight = weight;
  o.window = 40;
  o.stride = 20;
  o.other_train_samples = procedural.SamplesInSplit(Split::kTrain, o.split_ratios, o.window,
                                                    o.stride, o.min_frames);
  o.bodies = ProceduralCaptureBodies(procedural);
  o.seed = 7;
  return o;
}

// 20 procedural bodies (16 train, 1 val, 3 test with the default ratios), one 2 s clip of
// each action: 160 training samples of 40 frames.
ProceduralSourceOptions SmallProcedural() {
  return {.num_subjects = 20, .clips_per_action = 1, .seed = 3, .duration_seconds = 2};
}

TEST(CaptureMix, PlansEveryCmuClipByPerformerWithTheEvaluatorsSplit) {
  SMD_SHARED_FILE_OR_SKIP(cmu, "cmu-mocap");
  SMD_SHARED_FILE_OR_SKIP(captions_tsv, "cmu-mocap/captions.tsv");
  const BodyModel& body = *Small().body;
  ProceduralMotionSource procedural(body, {.num_subjects = 500, .clips_per_action = 1, .seed = 1});
  CaptureMixOptions o;
  o.weight = 0.25;
  o.other_train_samples = procedural.SamplesInSplit(Split::kTrain, o.split_ratios, o.window,
                                                    o.stride, o.min_frames);
  o.bodies = ProceduralCaptureBodies(procedural);
  o.seed = 1;
  const std::map<std::string, std::string> human = ReadTsv(captions_tsv);
  absl::StatusOr<std::unique_ptr<CaptureMixSource>> mix = CaptureMixSource::Create(
      body, {{cmu + "/bvh", cmu + "/descriptions.tsv"}, {cmu + "/bvh-mb", cmu + "/bvh-mb/descriptions.tsv"}},
      CmuMappings(), human, o);
  ASSERT_TRUE(mix.ok()) << mix.status();
  const CaptureManifest plan = (*mix)->Plan();

  // 90 + 63 clips, 8 trials in both skeletons read once.
  EXPECT_EQ(plan.clips, 145);
  // Held out: CMU subjects 01, 12 and 14 -- the evaluator's test performers, by the same
  // split function on the same ids.
  EXPECT_EQ(plan.performers.at("test"), std::vector<std::string>({"bvh/01", "bvh/12", "bvh/14"}));
  EXPECT_EQ(plan.performers.at("val"), std::vector<std::string>({"bvh/06", "bvh/10"}));
  for (const auto& [split, performers] : plan.performers) {
    for (const std::string& p : performers) EXPECT_STREQ(SplitName(AssignSplit(p, {})), split.c_str()) << p;
  }
  // The weight: capture / (capture + procedural) training samples, to rounding.
  const double train = static_cast<double>(plan.samples.at("train"));
  EXPECT_NEAR(train / (train + o.other_train_samples), 0.25, 1.0 / (train + o.other_train_samples));
  EXPECT_NEAR(plan.train_fraction, 0.25, 1e-3);
  EXPECT_GT(plan.samples.at("train"), plan.windows.at("train"));  // windows on several bodies
  EXPECT_EQ(plan.samples.at("val"), plan.windows.at("val"));      // val and test: once each
  EXPECT_EQ(plan.samples.at("test"), plan.windows.at("test"));

  std::map<std::string, std::set<std::string>> bodies_of_window;
  std::set<std::string> clips_with_human;
  for (int64_t i = 0; i < (*mix)->num_clips(); ++i) {
    const CaptureMixSource::WindowRef w = (*mix)->Window(i);
    const Split performer_split = AssignSplit(w.performer, {});
    // Never a held-out performer or body in train: each window is on a body of its
    // performer's split.
    EXPECT_TRUE(absl::StartsWith(w.subject, "procedural/s")) << w.subject;
    EXPECT_EQ(AssignSplit(w.subject, {}), performer_split) << w.clip_id << " on " << w.subject;
    EXPECT_LE(w.frames, o.window);
    EXPECT_TRUE(bodies_of_window[absl::StrCat(w.clip_id, "@", w.start)].insert(w.subject).second)
        << "the same window twice on " << w.subject;
    // CMU's description first; the human sentence where captions.tsv has one; the
    // generator's sentences for a procedural action.
    ASSERT_GE(w.captions->size(), 1u) << w.clip_id;
    const std::string stem = w.clip_id.substr(4);
    if (auto it = human.find(stem); it != human.end()) {
      EXPECT_NE(std::find(w.captions->begin(), w.captions->end(), it->second), w.captions->end());
      clips_with_human.insert(stem);
    }
    if (!w.action.empty()) {
      const std::string label = ActionLabelFromDescription((*w.captions)[0]);
      EXPECT_EQ(w.action, label == "sit" ? "sit_down_stand_up" : label) << w.clip_id;
      absl::StatusOr<Action> a = ParseAction(w.action);
      ASSERT_TRUE(a.ok()) << w.action;
      const std::string& generated = w.captions->back();
      bool names_it = false;
      for (const std::string& stemword : ActionVerbStems(*a)) names_it |= absl::StrContains(generated, stemword);
      EXPECT_TRUE(names_it) << generated;
    } else {
      EXPECT_EQ(ActionLabelFromDescription((*w.captions)[0]), "other");
    }
  }
  // Every sentence of captions.tsv is on its clip (all 22 clips are in the data).
  EXPECT_EQ(clips_with_human.size(), human.size());
}

TEST(CaptureMix, LongClipsAreCutIntoWindowsThatKeepTheirDescription) {
  SMD_SHARED_FILE_OR_SKIP(long_clip, "cmu-mocap/bvh/14_07.bvh");
  const ClipSubset subset = LinkClips(testing::SharedDataDirectory() + "/cmu-mocap", {"14_07"}, {});
  const BodyModel& body = *Small().body;
  ProceduralMotionSource procedural(body, SmallProcedural());
  absl::StatusOr<std::unique_ptr<CaptureMixSource>> mix =
      CaptureMixSource::Create(body, subset.folders, CmuMappings(), {}, SmallMixOptions(procedural, 0.1));
  ASSERT_TRUE(mix.ok()) << mix.status();
  // 18.5 s at 20 fps: 370 frames, windows of 40 every 20 frames and one ending at the last.
  ASSERT_EQ((*mix)->num_clips(), static_cast<int64_t>(WindowStarts(370, 40, 20).size()));
  EXPECT_EQ((*mix)->Plan().performers.at("test"), std::vector<std::string>({"bvh/14"}));
  std::vector<int> starts;
  for (int64_t i = 0; i < (*mix)->num_clips(); ++i) starts.push_back((*mix)->Window(i).start);
  EXPECT_EQ(starts, WindowStarts(370, 40, 20));
  // One window retargeted: a clip of the window's length on its body, with the clip's
  // description and the generator's "jump" sentences.
  absl::StatusOr<MotionClip> clip = (*mix)->Clip(3);
  ASSERT_TRUE(clip.ok()) << clip.status();
  EXPECT_EQ(clip->num_frames(), 40);
  EXPECT_EQ(clip->fps, 20);
  EXPECT_EQ(clip->id, CaptureMixSource::WindowId("bvh/14_07", 60, clip->subject));
  EXPECT_EQ(CaptureMixSource::ClipOfWindowId(clip->id), "bvh/14_07");
  EXPECT_EQ(CaptureMixSource::ClipOfWindowId(MirrorId(clip->id)), "bvh/14_07");
  EXPECT_EQ(CaptureMixSource::ClipOfWindowId("procedural/s0001/walk/00"), "");
  EXPECT_EQ(clip->action, "jump");
  ASSERT_EQ(clip->captions.size(), 4u);
  EXPECT_EQ(clip->captions[0], "jump up to grab, reach for, tiptoe");
  const std::vector<float> shape = procedural.SubjectShape(std::stoi(clip->subject.substr(12)));
  EXPECT_EQ(clip->shape, shape);
  EXPECT_TRUE(clip->joint_rotations.allFinite());
}

// Builds the small mixed dataset: 20 procedural bodies and five CMU clips (train
// performers 02 and 07, validation 10, held-out 12; 02_01 is in both folders).
struct MixedBuild {
  absl::StatusOr<DatasetBuildReport> report;
  CaptureManifest plan;
};

MixedBuild BuildSmallMix(const std::string& cmu, const std::string& out, uint64_t seed, int threads) {
  const Fixture& fx = Small();
  const ClipSubset subset = LinkClips(cmu, {"02_01", "07_03", "10_04", "12_01"}, {"02_01"});
  ProceduralMotionSource procedural(*fx.body, SmallProcedural());
  CaptureMixOptions o = SmallMixOptions(procedural, 0.1);
  o.seed = seed;
  MixedBuild result;
  absl::StatusOr<std::unique_ptr<CaptureMixSource>> mix = CaptureMixSource::Create(
      *fx.body, subset.folders, CmuMappings(), ReadTsv(cmu + "/captions.tsv"), o);
  if (!mix.ok()) {
    result.report = mix.status();
    return result;
  }
  result.plan = (*mix)->Plan();
  ConcatenatedMotionSource mixed("procedural+capture", {&procedural, mix->get()});
  DatasetBuildOptions options;
  options.out_dir = out;
  options.k = 32;
  options.window = 40;
  options.stride = 20;
  options.mirror = true;
  options.progress = false;
  options.num_threads = threads;
  options.seed = seed;
  options.capture = result.plan;
  result.report = BuildDataset(*fx.body, fx.basis, mixed, options);
  return result;
}

TEST(CaptureMix, MixedDatasetTrainsOnCaptureOfTrainPerformersOnlyAtTheWeight) {
  SMD_SHARED_FILE_OR_SKIP(cmu, "cmu-mocap");
  SMD_SHARED_FILE_OR_SKIP(captions_tsv, "cmu-mocap/captions.tsv");
  const std::string dir = testing::MakeTempDirectory("smd_capture_mix");
  const MixedBuild build = BuildSmallMix(cmu, dir, 7, 2);
  ASSERT_TRUE(build.report.ok()) << build.report.status();
  absl::StatusOr<Dataset> data = OpenDataset(dir);
  ASSERT_TRUE(data.ok()) << data.status();
  const DatasetManifest& m = data->manifest();
  EXPECT_EQ(m.source, "procedural+capture");
  ASSERT_TRUE(m.capture.has_value());
  EXPECT_EQ(m.capture->weight, 0.1);
  EXPECT_EQ(m.capture->clips, 4);  // bvh-mb/02_01 is bvh/02_01
  // The procedural action ids are the library's; capture adds none ("other" is no class).
  EXPECT_EQ(m.action_names, ActionNames());

  const std::map<std::string, std::string> descriptions = ReadTsv(cmu + "/descriptions.tsv");
  const std::map<std::string, std::string> human = ReadTsv(captions_tsv);
  std::map<std::string, int64_t> capture_samples, all_samples;
  std::set<std::string> performers_in[3];
  for (int s = 0; s < data->num_shards(); ++s) {
    absl::StatusOr<std::vector<SampleRecord>> records = data->ReadShard(s);
    ASSERT_TRUE(records.ok()) << records.status();
    const std::string& split = m.shards[s].split;
    for (const SampleRecord& r : *records) {
      ++all_samples[split];
      const std::string clip = CaptureMixSource::ClipOfWindowId(r.clip_id);
      if (clip.empty()) continue;
      ++capture_samples[split];
      const std::string stem = clip.substr(4);
      const std::string performer = "bvh/" + stem.substr(0, 2);
      performers_in[static_cast<int>(*ParseSplit(split))].insert(performer);
      // The performer's split, and a body of that split (or its mirror).
      EXPECT_STREQ(SplitName(AssignSplit(performer, {})), split.c_str()) << r.sample_id;
      EXPECT_STREQ(SplitName(AssignSplit(r.subject, {})), split.c_str()) << r.sample_id;
      EXPECT_TRUE(absl::StartsWith(r.subject, "procedural/s")) << r.subject;
      EXPECT_EQ(r.num_frames(), 40);
      // Every window keeps CMU's description (mirrored words swapped) and, for 07_03 and
      // 10_04, the human-written sentence; all four are walks.
      ASSERT_GE(r.captions.size(), 1u);
      const bool mirrored = absl::EndsWith(r.subject, kMirrorSuffix);
      const std::string& description = descriptions.at(stem);
      EXPECT_EQ(r.captions[0], mirrored ? MirrorCaption(description) : description) << r.sample_id;
      if (auto it = human.find(stem); it != human.end()) {
        EXPECT_EQ(r.captions[1], mirrored ? MirrorCaption(it->second) : it->second) << r.sample_id;
      }
      ASSERT_GE(r.action_id, 0);
      EXPECT_EQ(m.action_names[r.action_id], "walk");
    }
  }
  // Held out: performer 12 in test only; 10 in val only; 02 and 07 train.
  EXPECT_EQ(performers_in[0], std::set<std::string>({"bvh/02", "bvh/07"}));
  EXPECT_EQ(performers_in[1], std::set<std::string>({"bvh/10"}));
  EXPECT_EQ(performers_in[2], std::set<std::string>({"bvh/12"}));
  // The plan's counts are what was written (twice, with the mirror images).
  for (const char* split : {"train", "val", "test"}) {
    EXPECT_EQ(capture_samples[split], 2 * m.capture->samples.at(split)) << split;
  }
  // 160 procedural training samples, as SamplesInSplit counts them without generating a
  // clip; 0.1 of the training samples are capture.
  const ProceduralMotionSource procedural(*Small().body, SmallProcedural());
  EXPECT_EQ(procedural.SamplesInSplit(Split::kTrain, {}, 40, 20, 20), 160);
  EXPECT_EQ(all_samples["train"] - capture_samples["train"], 2 * 160);
  for (const char* split : {"val", "test"}) {
    EXPECT_EQ(all_samples[split] - capture_samples[split],
              2 * procedural.SamplesInSplit(*ParseSplit(split), {}, 40, 20, 20)) << split;
  }
  EXPECT_NEAR(m.capture->train_fraction, 0.1, 0.01);
  EXPECT_DOUBLE_EQ(m.capture->train_fraction,
                   static_cast<double>(capture_samples["train"]) / all_samples["train"]);
}

TEST(CaptureMix, SameSeedSameDatasetAnotherSeedOtherBodies) {
  SMD_SHARED_FILE_OR_SKIP(cmu, "cmu-mocap");
  const std::string a = testing::MakeTempDirectory("smd_capture_seed_a");
  const std::string b = testing::MakeTempDirectory("smd_capture_seed_b");
  const MixedBuild first = BuildSmallMix(cmu, a, 7, 2);
  const MixedBuild again = BuildSmallMix(cmu, b, 7, 1);
  ASSERT_TRUE(first.report.ok()) << first.report.status();
  ASSERT_TRUE(again.report.ok()) << again.report.status();
  // Byte-identical files, whatever the threads.
  for (const auto& entry : fs::directory_iterator(a)) {
    const std::string name = entry.path().filename().string();
    absl::StatusOr<std::string> x = ReadFileToString(entry.path().string());
    absl::StatusOr<std::string> y = ReadFileToString((fs::path(b) / name).string());
    ASSERT_TRUE(x.ok() && y.ok()) << name;
    EXPECT_TRUE(*x == *y) << name << " differs";
  }
  // Another seed poses the windows on other bodies.
  const ClipSubset subset = LinkClips(cmu, {"07_03"}, {});
  const BodyModel& body = *Small().body;
  ProceduralMotionSource procedural(body, SmallProcedural());
  std::vector<std::string> subjects[2];
  for (int s = 0; s < 2; ++s) {
    CaptureMixOptions o = SmallMixOptions(procedural, 0.1);
    o.seed = 7 + s;
    absl::StatusOr<std::unique_ptr<CaptureMixSource>> mix =
        CaptureMixSource::Create(body, subset.folders, CmuMappings(), {}, o);
    ASSERT_TRUE(mix.ok()) << mix.status();
    for (int64_t i = 0; i < (*mix)->num_clips(); ++i) subjects[s].push_back((*mix)->Window(i).subject);
  }
  EXPECT_NE(subjects[0], subjects[1]);
}

TEST(CaptureMix, RejectsBadWeightsAndMissingFolders) {
  SMD_SHARED_FILE_OR_SKIP(cmu, "cmu-mocap/bvh");
  const BodyModel& body = *Small().body;
  ProceduralMotionSource procedural(body, SmallProcedural());
  const std::vector<CaptureFolder> folders = {{cmu, ""}};
  for (double weight : {1.0, -0.1, std::nan("")}) {
    absl::StatusOr<std::unique_ptr<CaptureMixSource>> mix =
        CaptureMixSource::Create(body, folders, CmuMappings(), {}, SmallMixOptions(procedural, weight));
    EXPECT_TRUE(absl::IsInvalidArgument(mix.status())) << weight << ": " << mix.status();
  }
  CaptureMixOptions nothing_to_weigh = SmallMixOptions(procedural, 0.2);
  nothing_to_weigh.other_train_samples = 0;
  EXPECT_TRUE(absl::IsInvalidArgument(
      CaptureMixSource::Create(body, folders, CmuMappings(), {}, nothing_to_weigh).status()));
  const std::string missing = testing::MakeTempDirectory("smd_capture_empty");
  absl::StatusOr<std::unique_ptr<CaptureMixSource>> none = CaptureMixSource::Create(
      body, {{missing, ""}}, CmuMappings(), {}, SmallMixOptions(procedural, 0.1));
  EXPECT_TRUE(absl::IsNotFound(none.status())) << none.status();
  EXPECT_TRUE(absl::StrContains(none.status().message(), missing)) << none.status();
}

TEST(ConcatenatedMotionSource, ReadsThePartsInOrderAndSkipsEmptyOnes) {
  auto part = [](const std::string& name, int64_t n, std::vector<std::string> actions) {
    return CallbackMotionSource(
        name, n,
        [name](int64_t i) -> absl::StatusOr<MotionClip> {
          MotionClip c;
          c.id = absl::StrCat(name, "/", i);
          return c;
        },
        std::move(actions));
  };
  const CallbackMotionSource a = part("a", 2, {"walk", "run"});
  const CallbackMotionSource empty = part("empty", 0, {});
  const CallbackMotionSource b = part("b", 3, {"run", "dance"});
  const ConcatenatedMotionSource all("a+b", {&a, &empty, &b});
  EXPECT_EQ(all.name(), "a+b");
  ASSERT_EQ(all.num_clips(), 5);
  std::vector<std::string> ids;
  for (int64_t i = 0; i < all.num_clips(); ++i) ids.push_back(all.Clip(i)->id);
  EXPECT_EQ(ids, std::vector<std::string>({"a/0", "a/1", "b/0", "b/1", "b/2"}));
  EXPECT_TRUE(absl::IsOutOfRange(all.Clip(5).status()));
  EXPECT_TRUE(absl::IsOutOfRange(all.Clip(-1).status()));
  EXPECT_EQ(all.ActionNames(), std::vector<std::string>({"walk", "run", "dance"}));
}

TEST(CaptureManifest, RoundTripsThroughTheManifestAndIsAbsentWithoutCapture) {
  DatasetManifest m;
  m.source = "procedural";
  EXPECT_FALSE(absl::StrContains(ManifestToJson(m), "\"capture\""));
  absl::StatusOr<DatasetManifest> plain = ParseManifest(ManifestToJson(m), "plain.json");
  ASSERT_TRUE(plain.ok()) << plain.status();
  EXPECT_FALSE(plain->capture.has_value());

  CaptureManifest c;
  c.weight = 0.25;
  c.train_fraction = 0.2498;
  c.clips = 145;
  c.windows = {{"train", 500}, {"val", 40}, {"test", 170}};
  c.samples = {{"train", 1360}, {"val", 40}, {"test", 170}};
  c.performers = {{"train", {"bvh/02", "bvh/60"}}, {"val", {"bvh/06"}}, {"test", {"bvh/01"}}};
  m.capture = c;
  absl::StatusOr<DatasetManifest> back = ParseManifest(ManifestToJson(m), "mixed.json");
  ASSERT_TRUE(back.ok()) << back.status();
  ASSERT_TRUE(back->capture.has_value());
  EXPECT_EQ(back->capture->weight, c.weight);
  EXPECT_EQ(back->capture->train_fraction, c.train_fraction);
  EXPECT_EQ(back->capture->clips, c.clips);
  EXPECT_EQ(back->capture->windows, c.windows);
  EXPECT_EQ(back->capture->samples, c.samples);
  EXPECT_EQ(back->capture->performers, c.performers);

  std::string bad = ManifestToJson(m);
  bad.replace(bad.find("\"clips\": 145"), 12, "\"clips\": \"x\"");
  absl::StatusOr<DatasetManifest> broken = ParseManifest(bad, "broken.json");
  EXPECT_TRUE(absl::IsInvalidArgument(broken.status()));
  EXPECT_TRUE(absl::StrContains(broken.status().message(), "capture.clips")) << broken.status();
}

}  // namespace
}  // namespace smd
