// What `smd eval motion` found, and its three renderings: the terminal table, JSON and a
// self-contained HTML page with inline SVG plots (metric against sampler steps, against
// the guidance scales, per action), so the page opens anywhere without a network.
#ifndef SMD_TOOLS_SMD_EVAL_MOTION_REPORT_H_
#define SMD_TOOLS_SMD_EVAL_MOTION_REPORT_H_

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/eval/embedding_metrics.h"
#include "core/eval/joint_dynamics.h"

namespace smd::tools {

// One row: Real (the test split against the train split) or one sampler configuration.
struct MotionEvalRow {
  std::string label;    // "Real" or e.g. "ddim-50 s_d 2.5 s_s 1"
  bool real = false;
  std::string sampler;  // "ddim" or "ddpm"; empty for Real
  int steps = 0;
  double guidance_dynamic = 0, guidance_shape = 0;
  // Over repeated draws (95 % intervals):
  Interval fid, top1, top2, top3, mm_dist, diversity, multimodality, accuracy, action_fid;
  // The action classifier on the motions generated from text, against the action the text
  // describes (its clip's, or the prompt's with --prompts ACTION<TAB>TEXT); NaN if no text
  // names an action the evaluator knows.
  Interval text_accuracy;
  bool has_multimodality = false;  // Real has none: one motion per text
  // Pooled over every motion of every draw:
  double penetration_mm = 0, floating_mm = 0, skating_mm = 0;
  JointDynamicsSummary dynamics;
  double shape_within_mm = 0, shape_target_mm = 0;
  std::map<std::string, double> ground_speed;     // action -> m/s
  std::map<std::string, double> action_accuracy;  // action -> fraction recognised
  int motions = 0;                // per draw
  double generation_seconds = 0;  // all draws
  double evaluation_seconds = 0;  // features, embeddings and metrics, all draws
};

struct MotionEvalReport {
  std::string model, evaluator, text_source;  // text_source: "test captions" or the prompts file
  int frames = 0, test_clips = 0, train_clips = 0, repeats = 0;
  int capture_test_clips = 0;  // of test_clips, real capture (--bvh-dir)
  std::vector<MotionEvalRow> rows;  // Real first
};

std::string FormatMotionEvalTable(const MotionEvalReport& report);
nlohmann::json MotionEvalJson(const MotionEvalReport& report);
std::string MotionEvalHtml(const MotionEvalReport& report);

}  // namespace smd::tools

#endif  // SMD_TOOLS_SMD_EVAL_MOTION_REPORT_H_
