#include "core/data/babel.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace smd {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr char kBabel[] = R"({
  "12906": {"babel_sid": 12906, "feat_p": "CMU/CMU/86/86_05_poses.npz", "dur": 10.0,
            "seq_ann": {"labels": [{"raw_label": "walking", "proc_label": "walk",
                                    "act_cat": ["walk"]}]},
            "frame_ann": {"labels": [
               {"raw_label": "walking", "proc_label": "walk", "act_cat": ["walk"],
                "start_t": 0.0, "end_t": 4.5},
               {"raw_label": "turn and jump", "proc_label": "turn and jump",
                "act_cat": ["turn", "jump"], "start_t": 4.5, "end_t": 10.05},
               {"proc_label": "transition", "act_cat": null, "start_t": 4.4, "end_t": 4.6}]}},
  "00042": {"feat_p": "BMLrub/x/y_poses.npz", "dur": 3.5,
            "seq_ann": {"labels": [{"proc_label": "wave", "act_cat": ["wave", "gesture"]}]},
            "frame_ann": null}
})";

TEST(Babel, FrameAndSequenceLabelsBecomeSegments) {
  absl::StatusOr<std::vector<BabelSequence>> seqs = ParseBabel(kBabel, "train.json");
  ASSERT_TRUE(seqs.ok()) << seqs.status();
  ASSERT_EQ(seqs->size(), 2u);
  const BabelSequence& whole = (*seqs)[0];  // sorted by id
  EXPECT_EQ(whole.seq_id, "00042");
  EXPECT_FALSE(whole.frame_level);
  ASSERT_EQ(whole.segments.size(), 1u);
  EXPECT_DOUBLE_EQ(whole.segments[0].start_seconds, 0);
  EXPECT_DOUBLE_EQ(whole.segments[0].end_seconds, 3.5);
  EXPECT_THAT(whole.segments[0].act_cat, ElementsAre("wave", "gesture"));

  const BabelSequence& framed = (*seqs)[1];
  EXPECT_EQ(framed.seq_id, "12906");
  EXPECT_EQ(framed.feat_p, "CMU/CMU/86/86_05_poses.npz");
  EXPECT_DOUBLE_EQ(framed.duration_seconds, 10.0);
  EXPECT_TRUE(framed.frame_level);
  ASSERT_EQ(framed.segments.size(), 3u);
  EXPECT_DOUBLE_EQ(framed.segments[1].start_seconds, 4.5);
  EXPECT_DOUBLE_EQ(framed.segments[1].end_seconds, 10.05);  // within the 0.1 s slack
  EXPECT_THAT(framed.segments[1].act_cat, ElementsAre("turn", "jump"));
  EXPECT_EQ(framed.segments[1].raw_label, "turn and jump");
  EXPECT_TRUE(framed.segments[2].act_cat.empty());
}

TEST(Babel, MalformedInputNamesSequenceAndField) {
  EXPECT_THAT(ParseBabel("{", "b.json").status().message(), HasSubstr("b.json: malformed JSON"));
  EXPECT_THAT(ParseBabel("[]", "b.json").status().message(), HasSubstr("object keyed by sequence id"));
  EXPECT_THAT(ParseBabel(R"({"7": {"seq_ann": {"labels": []}}})", "b.json").status().message(),
              HasSubstr("b.json: seq '7': dur"));
  EXPECT_THAT(ParseBabel(R"({"7": {"dur": 2, "frame_ann": {"labels": [
                             {"proc_label": "walk", "act_cat": ["walk"], "end_t": 1}]}}})",
                         "b.json")
                  .status()
                  .message(),
              HasSubstr("seq '7': frame_ann.labels[0].start_t"));
  EXPECT_THAT(ParseBabel(R"({"7": {"dur": 2, "frame_ann": {"labels": [
                             {"proc_label": "walk", "act_cat": ["walk"], "start_t": 1.5,
                              "end_t": 1}]}}})",
                         "b.json")
                  .status()
                  .message(),
              HasSubstr("frame_ann.labels[0]: segment [1.5, 1]"));
  EXPECT_THAT(ParseBabel(R"({"7": {"dur": 2, "seq_ann": {"labels": [
                             {"proc_label": "walk", "act_cat": "walk"}]}}})",
                         "b.json")
                  .status()
                  .message(),
              HasSubstr("seq_ann.labels[0].act_cat"));
  EXPECT_THAT(ParseBabel(R"({"7": {"dur": 2, "seq_ann": {"labels": [{"act_cat": []}]}}})",
                         "b.json")
                  .status()
                  .message(),
              HasSubstr("seq_ann.labels[0].proc_label"));
  EXPECT_EQ(ReadBabelFile("/nonexistent/b.json").status().code(), absl::StatusCode::kNotFound);
}

}  // namespace
}  // namespace smd
