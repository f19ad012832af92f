#include "tools/smd/eval_motion_report.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_replace.h"

namespace smd::tools {
namespace {

std::string Cell(const Interval& v, int decimals) {
  if (std::isnan(v.mean)) return "-";  // not measured (e.g. R-precision with under 32 pairs)
  return absl::StrFormat("%.*f±%.*f", decimals, v.mean, decimals, v.half_width);
}

nlohmann::json IntervalJson(const Interval& v) {
  if (std::isnan(v.mean)) return nullptr;
  return {{"mean", v.mean}, {"ci95", v.half_width}};
}

nlohmann::json PercentilesJson(const Percentiles& p) {
  return {{"p50", p.p50}, {"p95", p.p95}, {"p99", p.p99}, {"max", p.max}};
}

std::string Escape(const std::string& s) {
  return absl::StrReplaceAll(s, {{"&", "&amp;"}, {"<", "&lt;"}, {">", "&gt;"}, {"\"", "&quot;"}});
}

const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"};

struct Series {
  std::string name;
  std::vector<std::pair<double, double>> points;  // (x, y), sorted by x
};

// A line plot with points, axes with min/max ticks, a legend; log x if asked.
std::string LinePlot(const std::string& title, const std::string& x_label, const std::string& y_label,
                     const std::vector<Series>& series, bool log_x) {
  const double W = 460, H = 280, L = 60, R = 150, T = 30, B = 45;
  double x0 = 1e300, x1 = -1e300, y0 = 0, y1 = -1e300;
  for (const Series& s : series) {
    for (auto [x, y] : s.points) {
      const double lx = log_x ? std::log10(x) : x;
      x0 = std::min(x0, lx), x1 = std::max(x1, lx), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  }
  if (x1 <= x0) x1 = x0 + 1;
  if (y1 <= y0) y1 = y0 + 1;
  auto px = [&](double x) { return L + (W - L - R) * ((log_x ? std::log10(x) : x) - x0) / (x1 - x0); };
  auto py = [&](double y) { return H - B - (H - T - B) * (y - y0) / (y1 - y0); };
  std::string svg = absl::StrFormat(
      "<svg class=\"plot\" xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\">"
      "<text x=\"%.0f\" y=\"18\" font-weight=\"bold\">%s</text>"
      "<line x1=\"%.0f\" y1=\"%.0f\" x2=\"%.0f\" y2=\"%.0f\" stroke=\"#000\"/>"
      "<line x1=\"%.0f\" y1=\"%.0f\" x2=\"%.0f\" y2=\"%.0f\" stroke=\"#000\"/>"
      "<text x=\"%.0f\" y=\"%.0f\" text-anchor=\"middle\">%s</text>"
      "<text x=\"12\" y=\"%.0f\" transform=\"rotate(-90 12 %.0f)\" text-anchor=\"middle\">%s</text>",
      W, H, L, Escape(title), L, H - B, W - R, H - B, L, T, L, H - B, (L + W - R) / 2, H - 8, Escape(x_label),
      (T + H - B) / 2, (T + H - B) / 2, Escape(y_label));
  absl::StrAppendFormat(&svg, "<text x=\"%.0f\" y=\"%.0f\" text-anchor=\"end\">%.3g</text>", L - 4, py(y0) + 4, y0);
  absl::StrAppendFormat(&svg, "<text x=\"%.0f\" y=\"%.0f\" text-anchor=\"end\">%.3g</text>", L - 4, py(y1) + 4, y1);
  std::set<double> xs;
  for (const Series& s : series) {
    for (auto [x, y] : s.points) xs.insert(x);
  }
  for (double x : xs) {
    absl::StrAppendFormat(&svg, "<text x=\"%.1f\" y=\"%.0f\" text-anchor=\"middle\">%g</text>", px(x), H - B + 16, x);
  }
  for (size_t i = 0; i < series.size(); ++i) {
    const char* colour = kColours[i % 8];
    std::vector<std::string> path;
    for (auto [x, y] : series[i].points) path.push_back(absl::StrFormat("%.1f,%.1f", px(x), py(y)));
    absl::StrAppendFormat(&svg, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"2\" points=\"%s\"/>", colour,
                          absl::StrJoin(path, " "));
    for (auto [x, y] : series[i].points) {
      absl::StrAppendFormat(&svg, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\"/>", px(x), py(y), colour);
    }
    absl::StrAppendFormat(&svg, "<text x=\"%.0f\" y=\"%.0f\" fill=\"%s\">%s</text>", W - R + 8, T + 16 * (i + 1.0),
                          colour, Escape(series[i].name));
  }
  return svg + "</svg>";
}

// Grouped bars: one group per category, one bar per series.
std::string BarChart(const std::string& title, const std::string& y_label, const std::vector<std::string>& categories,
                     const std::vector<std::pair<std::string, std::vector<double>>>& series) {
  const double group = 18.0 * std::max<size_t>(1, series.size()) + 14, L = 60, T = 30, B = 70, H = 300;
  const double W = L + group * categories.size() + 170;
  double y1 = 0;
  for (const auto& [name, values] : series) {
    for (double v : values) y1 = std::max(y1, v);
  }
  if (y1 <= 0) y1 = 1;
  auto py = [&](double y) { return H - B - (H - T - B) * y / y1; };
  std::string svg = absl::StrFormat(
      "<svg class=\"plot\" xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\">"
      "<text x=\"%.0f\" y=\"18\" font-weight=\"bold\">%s</text>"
      "<line x1=\"%.0f\" y1=\"%.0f\" x2=\"%.0f\" y2=\"%.0f\" stroke=\"#000\"/>"
      "<text x=\"12\" y=\"%.0f\" transform=\"rotate(-90 12 %.0f)\" text-anchor=\"middle\">%s</text>"
      "<text x=\"%.0f\" y=\"%.0f\" text-anchor=\"end\">%.3g</text>",
      W, H, L, Escape(title), L, H - B, W - 170, H - B, (T + H - B) / 2, (T + H - B) / 2, Escape(y_label), L - 4,
      py(y1) + 4, y1);
  for (size_t c = 0; c < categories.size(); ++c) {
    const double gx = L + group * c + 7;
    for (size_t s = 0; s < series.size(); ++s) {
      const double v = series[s].second[c];
      absl::StrAppendFormat(&svg, "<rect x=\"%.1f\" y=\"%.1f\" width=\"16\" height=\"%.1f\" fill=\"%s\"/>",
                            gx + 18.0 * s, py(v), H - B - py(v), kColours[s % 8]);
    }
    absl::StrAppendFormat(&svg, "<text x=\"%.1f\" y=\"%.0f\" transform=\"rotate(40 %.1f %.0f)\">%s</text>", gx,
                          H - B + 14, gx, H - B + 14, Escape(categories[c]));
  }
  for (size_t s = 0; s < series.size(); ++s) {
    absl::StrAppendFormat(&svg, "<text x=\"%.0f\" y=\"%.0f\" fill=\"%s\">%s</text>", W - 162, T + 16 * (s + 1.0),
                          kColours[s % 8], Escape(series[s].first));
  }
  return svg + "</svg>";
}

// Lines of `metric` over the generated rows: against steps for rows sharing a sampler and
// guidance, or against s_d for rows sharing a sampler, steps and s_s. Lines of one point
// are left out.
std::vector<Series> Lines(const MotionEvalReport& r, bool against_steps, double (*metric)(const MotionEvalRow&)) {
  std::map<std::string, Series> lines;
  for (const MotionEvalRow& row : r.rows) {
    if (row.real) continue;
    const std::string key = against_steps
                                ? absl::StrFormat("%s s_d %g s_s %g", row.sampler, row.guidance_dynamic, row.guidance_shape)
                                : absl::StrFormat("%s-%d s_s %g", row.sampler, row.steps, row.guidance_shape);
    Series& s = lines[key];
    s.name = key;
    s.points.push_back({against_steps ? row.steps : row.guidance_dynamic, metric(row)});
  }
  std::vector<Series> out;
  for (auto& [key, s] : lines) {
    std::sort(s.points.begin(), s.points.end());
    if (s.points.size() >= 2) out.push_back(std::move(s));
  }
  return out;
}

double Fid(const MotionEvalRow& r) { return r.fid.mean; }
double Top3(const MotionEvalRow& r) { return r.top3.mean; }
double Accuracy(const MotionEvalRow& r) { return r.accuracy.mean; }

std::vector<std::string> Actions(const MotionEvalReport& r) {
  std::set<std::string> actions;
  for (const MotionEvalRow& row : r.rows) {
    for (const auto& [a, v] : row.ground_speed) actions.insert(a);
  }
  return {actions.begin(), actions.end()};
}

std::string CaptureNote(const MotionEvalReport& r) {
  return r.capture_test_clips > 0 ? absl::StrCat("; ", r.capture_test_clips, " of them real capture") : "";
}

}  // namespace

std::string FormatMotionEvalTable(const MotionEvalReport& r) {
  int w = 26;  // the label column: wider when the labels name their models
  for (const MotionEvalRow& row : r.rows) w = std::max(w, static_cast<int>(row.label.size()));
  std::string out = absl::StrFormat(
      "model: %s\nevaluator: %s\nmotions: %d frames (%.1f s) each; %d test clips (held-out subjects%s), Real "
      "against %d train clips; texts: %s; %d draws, ± is the 95 %% interval\n\n",
      r.model, r.evaluator, r.frames, r.frames / 20.0, r.test_clips, CaptureNote(r), r.train_clips, r.text_source,
      r.repeats);
  absl::StrAppendFormat(&out, "%-*s %13s %12s %12s %12s %12s %12s %12s %12s %13s %12s\n", w, "", "FID", "R-prec top-1",
                        "top-2", "top-3", "MM-Dist", "Diversity", "MModality", "action acc.", "action FID",
                        "text acc.");
  for (const MotionEvalRow& row : r.rows) {
    absl::StrAppendFormat(&out, "%-*s %13s %12s %12s %12s %12s %12s %12s %12s %13s %12s\n", w, row.label,
                          Cell(row.fid, 3),
                          Cell(row.top1, 3), Cell(row.top2, 3), Cell(row.top3, 3), Cell(row.mm_dist, 3),
                          Cell(row.diversity, 3), row.has_multimodality ? Cell(row.multimodality, 3) : "-",
                          Cell(row.accuracy, 3), Cell(row.action_fid, 3), Cell(row.text_accuracy, 3));
  }
  absl::StrAppendFormat(&out, "\nphysical (mm, mean over motions), joint dynamics (22 joints, 20 fps), shape (mm):\n");
  absl::StrAppendFormat(&out, "%-*s %8s %8s %8s %10s %10s %11s %11s %11s %8s %8s\n", w, "", "penetr.", "floating",
                        "skating", "speed p99", "speed max", "accel. p99", "accel. max", "jerk p99", "shape in",
                        "target");
  for (const MotionEvalRow& row : r.rows) {
    const JointDynamicsSummary& d = row.dynamics;
    absl::StrAppendFormat(&out, "%-*s %8.1f %8.1f %8.2f %10.2f %10.2f %11.1f %11.1f %11.0f %8.2f %8.2f\n", w, row.label,
                          row.penetration_mm, row.floating_mm, row.skating_mm, d.speed.p99, d.speed.max,
                          d.acceleration.p99, d.acceleration.max, d.jerk.p99, row.shape_within_mm,
                          row.shape_target_mm);
  }
  absl::StrAppendFormat(&out, "\nground speed (m/s) and action recognition per action:\n%-16s", "action");
  for (const MotionEvalRow& row : r.rows) absl::StrAppendFormat(&out, " %*s", w, row.label);
  out += "\n";
  for (const std::string& a : Actions(r)) {
    absl::StrAppendFormat(&out, "%-16s", a);
    for (const MotionEvalRow& row : r.rows) {
      auto speed = row.ground_speed.find(a);
      auto acc = row.action_accuracy.find(a);
      absl::StrAppendFormat(&out, " %*s", w,
                            absl::StrFormat("%.2f m/s, %3.0f %%", speed == row.ground_speed.end() ? 0.0 : speed->second,
                                            acc == row.action_accuracy.end() ? 0.0 : 100 * acc->second));
    }
    out += "\n";
  }
  out += "\n";
  for (const MotionEvalRow& row : r.rows) {
    if (row.real) continue;
    absl::StrAppendFormat(&out, "%s: generation %.1f s, evaluation %.1f s for %d motions x %d draws (%.1f s per 1,000 "
                          "motions, generation excluded)\n",
                          row.label, row.generation_seconds, row.evaluation_seconds, row.motions, r.repeats,
                          1000 * row.evaluation_seconds / std::max(1, row.motions * r.repeats));
  }
  return out;
}

nlohmann::json MotionEvalJson(const MotionEvalReport& r) {
  nlohmann::json j = {{"model", r.model},   {"evaluator", r.evaluator},   {"text_source", r.text_source},
                      {"frames", r.frames}, {"test_clips", r.test_clips}, {"train_clips", r.train_clips},
                      {"capture_test_clips", r.capture_test_clips}, {"repeats", r.repeats}};
  for (const MotionEvalRow& row : r.rows) {
    nlohmann::json x = {{"label", row.label},
                        {"real", row.real},
                        {"fid", IntervalJson(row.fid)},
                        {"r_precision", {IntervalJson(row.top1), IntervalJson(row.top2), IntervalJson(row.top3)}},
                        {"mm_dist", IntervalJson(row.mm_dist)},
                        {"diversity", IntervalJson(row.diversity)},
                        {"action_accuracy", IntervalJson(row.accuracy)},
                        {"action_fid", IntervalJson(row.action_fid)},
                        {"text_action_accuracy", IntervalJson(row.text_accuracy)},
                        {"penetration_mm", row.penetration_mm},
                        {"floating_mm", row.floating_mm},
                        {"skating_mm", row.skating_mm},
                        {"joint_speed_m_per_s", PercentilesJson(row.dynamics.speed)},
                        {"joint_acceleration_m_per_s2", PercentilesJson(row.dynamics.acceleration)},
                        {"joint_jerk_m_per_s3", PercentilesJson(row.dynamics.jerk)},
                        {"shape_within_mm", row.shape_within_mm},
                        {"shape_target_mm", row.shape_target_mm},
                        {"ground_speed_m_per_s", row.ground_speed},
                        {"action_accuracy_per_action", row.action_accuracy},
                        {"motions_per_draw", row.motions}};
    if (row.has_multimodality) x["multimodality"] = IntervalJson(row.multimodality);
    if (!row.real) {
      x["sampler"] = row.sampler;
      x["steps"] = row.steps;
      x["guidance"] = {{"dynamic", row.guidance_dynamic}, {"shape", row.guidance_shape}};
      x["generation_seconds"] = row.generation_seconds;
      x["evaluation_seconds"] = row.evaluation_seconds;
    }
    j["rows"].push_back(std::move(x));
  }
  return j;
}

std::string MotionEvalHtml(const MotionEvalReport& r) {
  std::string html =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>smd eval motion</title><style>"
      "body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}td,th{border:1px solid #bbb;"
      "padding:3px 8px;text-align:right}td:first-child,th:first-child{text-align:left}tr.real{background:#eef}"
      "svg.plot{margin:1em 1em 0 0;font-size:11px}</style></head><body>\n";
  absl::StrAppendFormat(&html, "<h1>smd eval motion</h1><p>model <code>%s</code>, evaluator <code>%s</code>; %d-frame "
                        "motions; %d test clips%s, Real against %d train clips; texts: %s; %d draws, ± the 95 %% "
                        "interval.</p>\n",
                        Escape(r.model), Escape(r.evaluator), r.frames, r.test_clips, CaptureNote(r), r.train_clips,
                        Escape(r.text_source), r.repeats);
  html += "<h2>Learnt metrics</h2><table id=\"metrics\"><tr><th></th><th>FID</th><th>top-1</th><th>top-2</th>"
          "<th>top-3</th><th>MM-Dist</th><th>Diversity</th><th>MultiModality</th><th>action acc.</th>"
          "<th>action FID</th><th>text acc.</th></tr>\n";
  for (const MotionEvalRow& row : r.rows) {
    absl::StrAppendFormat(&html,
                          "<tr%s><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td>"
                          "<td>%s</td><td>%s</td><td>%s</td><td>%s</td></tr>\n",
                          row.real ? " class=\"real\"" : "", Escape(row.label), Cell(row.fid, 3), Cell(row.top1, 3),
                          Cell(row.top2, 3), Cell(row.top3, 3), Cell(row.mm_dist, 3), Cell(row.diversity, 3),
                          row.has_multimodality ? Cell(row.multimodality, 3) : "-", Cell(row.accuracy, 3),
                          Cell(row.action_fid, 3), Cell(row.text_accuracy, 3));
  }
  html += "</table>\n<h2>Physical metrics, joint dynamics, shape</h2><table id=\"physical\"><tr><th></th>"
          "<th>penetration mm</th><th>floating mm</th><th>skating mm</th><th>speed p99 m/s</th><th>speed max</th>"
          "<th>accel. p99 m/s²</th><th>accel. max</th><th>jerk p99 m/s³</th><th>shape within mm</th>"
          "<th>against target mm</th></tr>\n";
  for (const MotionEvalRow& row : r.rows) {
    const JointDynamicsSummary& d = row.dynamics;
    absl::StrAppendFormat(&html,
                          "<tr%s><td>%s</td><td>%.1f</td><td>%.1f</td><td>%.2f</td><td>%.2f</td><td>%.2f</td>"
                          "<td>%.1f</td><td>%.1f</td><td>%.0f</td><td>%.2f</td><td>%.2f</td></tr>\n",
                          row.real ? " class=\"real\"" : "", Escape(row.label), row.penetration_mm, row.floating_mm,
                          row.skating_mm, d.speed.p99, d.speed.max, d.acceleration.p99, d.acceleration.max, d.jerk.p99,
                          row.shape_within_mm, row.shape_target_mm);
  }
  html += "</table>\n<h2>Plots</h2>\n";
  for (bool steps : {true, false}) {
    for (auto [name, metric] : std::vector<std::pair<std::string, double (*)(const MotionEvalRow&)>>{
             {"FID", Fid}, {"R-precision top-3", Top3}, {"action accuracy", Accuracy}}) {
      const std::vector<Series> lines = Lines(r, steps, metric);
      if (lines.empty()) continue;
      html += LinePlot(absl::StrCat(name, steps ? " against sampler steps" : " against s_d"),
                       steps ? "steps" : "s_d (dynamic guidance)", name, lines, steps);
    }
  }
  const std::vector<std::string> actions = Actions(r);
  std::vector<std::pair<std::string, std::vector<double>>> speed, accuracy;
  for (const MotionEvalRow& row : r.rows) {
    std::vector<double> s, a;
    for (const std::string& action : actions) {
      s.push_back(row.ground_speed.count(action) ? row.ground_speed.at(action) : 0.0);
      a.push_back(row.action_accuracy.count(action) ? row.action_accuracy.at(action) : 0.0);
    }
    speed.push_back({row.label, s});
    accuracy.push_back({row.label, a});
  }
  html += "<div>" + BarChart("ground speed per action", "m/s", actions, speed) +
          BarChart("action recognition per action", "fraction", actions, accuracy) + "</div>\n";
  return html + "</body></html>\n";
}

}  // namespace smd::tools
