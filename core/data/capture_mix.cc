#include "core/data/capture_mix.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <set>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/data/dataset_builder.h"
#include "core/data/mirror.h"
#include "core/motion/bvh_retarget.h"
#include "core/motion/captions.h"
#include "core/motion/motion_descriptions.h"
#include "core/motion/procedural_motion.h"
#include "core/util/status_macros.h"
#include "spdlog/spdlog.h"

namespace smd {
namespace {

std::vector<std::string> ListBvhFiles(const std::string& directory) {
  std::vector<std::string> files;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(directory, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (it->is_regular_file() && absl::EndsWithIgnoreCase(it->path().string(), ".bvh")) {
      files.push_back(it->path().string());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// Seeded draws that are the same on every platform: mt19937_64's raw output, without the
// standard distributions (whose algorithms the library chooses).
uint64_t Seeded(uint64_t seed, const std::string& what) {
  return SubjectHash(absl::StrCat("capture/", seed, "/", what));
}

constexpr const char* kSplits[kNumSplits] = {"train", "val", "test"};

// The procedural class a description's label names: the class itself, or the class its
// first word names ("sit" -> "sit_down_stand_up"); "" for "other".
std::string ProceduralActionOfLabel(const std::string& label) {
  for (const std::string& name : ActionNames()) {
    if (name == label || absl::StartsWith(name, label + "_")) return name;
  }
  return "";
}

}  // namespace

std::vector<CaptureBody> ProceduralCaptureBodies(const ProceduralMotionSource& source) {
  std::vector<CaptureBody> bodies;
  for (int s = 0; s < source.options().num_subjects; ++s) {
    bodies.push_back({ProceduralMotionSource::SubjectId(s), source.SubjectShape(s)});
  }
  return bodies;
}

std::string CaptureMixSource::WindowId(const std::string& clip_id, int start,
                                       const std::string& subject) {
  return absl::StrCat(clip_id, ":", start, ":", subject);
}

std::string CaptureMixSource::ClipOfWindowId(const std::string& id) {
  const std::string plain = UnmirroredId(id);
  const size_t colon = plain.find(':');
  if (colon == std::string::npos || plain.find(':', colon + 1) == std::string::npos) return "";
  return plain.substr(0, colon);
}

absl::StatusOr<std::unique_ptr<CaptureMixSource>> CaptureMixSource::Create(
    const BodyModel& body, const std::vector<CaptureFolder>& folders,
    std::vector<JointMapping> mappings, std::map<std::string, std::string> human_captions,
    CaptureMixOptions options) {
  const CaptureMixOptions& o = options;
  if (!(o.weight >= 0 && o.weight < 1)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("capture mix: weight %g is not in [0, 1)", o.weight));
  }
  if (o.weight > 0 && o.other_train_samples <= 0) {
    return absl::InvalidArgumentError(
        "capture mix: a weight needs the other sources' training samples to weigh against");
  }
  if (!(o.fps > 0) || o.window < 1 || o.stride < 1 || o.min_frames < 0 || o.captions_per_action < 0) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "capture mix: bad options fps %g window %d stride %d min_frames %d", o.fps, o.window,
        o.stride, o.min_frames));
  }
  SMD_RETURN_IF_ERROR(ValidateSplitRatios(o.split_ratios));
  if (mappings.empty()) return absl::InvalidArgumentError("capture mix: no joint mapping given");
  if (folders.empty()) return absl::InvalidArgumentError("capture mix: no BVH folder given");

  std::unique_ptr<CaptureMixSource> source(
      new CaptureMixSource(body, std::move(mappings), std::move(options)));
  SMD_ASSIGN_OR_RETURN(BodyModelTensors tensors, BodyModelTensors::Create(body, c10::kCPU));
  source->tensors_ = std::make_unique<BodyModelTensors>(std::move(tensors));
  std::set<std::string> ids;
  int duplicates = 0;
  for (const CaptureFolder& folder : folders) {
    const std::vector<std::string> files = ListBvhFiles(folder.directory);
    if (files.empty()) return absl::NotFoundError(absl::StrCat(folder.directory, ": no .bvh files"));
    std::map<std::string, std::string> descriptions;
    if (!folder.descriptions.empty()) {
      SMD_ASSIGN_OR_RETURN(descriptions, ReadDescriptionsTsv(folder.descriptions));
    }
    for (const std::string& path : files) {
      CaptureClip clip;
      const std::string stem = std::filesystem::path(path).stem().string();
      // Named as ImportBvhFile names them, so that the split of a performer is the one
      // the evaluator and `smd eval motion` give it.
      clip.id = absl::StrCat("bvh/", stem);
      clip.performer = absl::StrCat("bvh/", stem.substr(0, stem.find('_')));
      if (!ids.insert(clip.id).second) {
        ++duplicates;  // the same trial in another skeleton: read once
        continue;
      }
      clip.path = path;
      SMD_ASSIGN_OR_RETURN(BvhMotion bvh, ReadBvh(path));
      if (source->options_.drop_first_frame) {
        if (bvh.num_frames() < 2) {
          return absl::InvalidArgumentError(absl::StrCat(path, ": no frame after the T-pose"));
        }
        // Kept apart so each window can be retargeted with it in front, as a whole file
        // is (a mapping may take its rest pose from the first frame).
        clip.tpose = bvh.values.topRows(1);
        bvh = DropFirstFrames(bvh, 1);
      }
      absl::StatusOr<const JointMapping*> mapping = ChooseJointMapping(source->mappings_, bvh, body);
      if (!mapping.ok()) {
        return absl::Status(mapping.status().code(),
                            absl::StrCat(path, ": ", mapping.status().message()));
      }
      clip.mapping = *mapping;
      if (std::abs(bvh.fps() - source->options_.fps) > 1e-9) {
        bvh = ResampleBvh(bvh, source->options_.fps);
      }
      clip.motion = std::move(bvh);
      if (auto it = descriptions.find(stem); it != descriptions.end()) {
        clip.captions.push_back(it->second);
        clip.action = ProceduralActionOfLabel(ActionLabelFromDescription(it->second));
      }
      if (auto it = human_captions.find(stem); it != human_captions.end()) {
        clip.captions.push_back(it->second);
      }
      if (!clip.action.empty()) {
        SMD_ASSIGN_OR_RETURN(const Action action, ParseAction(clip.action));
        const auto seed = static_cast<uint32_t>(Seeded(source->options_.seed, clip.id));
        for (std::string& c : GenerateActionCaptions(action, seed, source->options_.captions_per_action)) {
          clip.captions.push_back(std::move(c));
        }
      }
      source->clips_.push_back(std::move(clip));
    }
  }
  if (duplicates > 0) {
    spdlog::info("capture: {} clips also in an earlier folder read from that folder only", duplicates);
  }
  SMD_RETURN_IF_ERROR(source->PlanEntries());
  return source;
}

absl::Status CaptureMixSource::PlanEntries() {
  const CaptureMixOptions& o = options_;
  struct Window {
    int clip, start, frames;
  };
  std::vector<Window> windows[kNumSplits];
  std::set<std::string> performers[kNumSplits];
  for (size_t c = 0; c < clips_.size(); ++c) {
    const int frames = clips_[c].motion.num_frames();
    if (frames < o.min_frames) continue;
    const int s = static_cast<int>(AssignSplit(clips_[c].performer, o.split_ratios));
    performers[s].insert(clips_[c].performer);
    for (int start : WindowStarts(frames, o.window, o.stride)) {
      windows[s].push_back({static_cast<int>(c), start, std::min(frames, o.window)});
    }
  }
  std::vector<int> bodies[kNumSplits];
  for (size_t b = 0; b < o.bodies.size(); ++b) {
    bodies[static_cast<int>(AssignSplit(o.bodies[b].subject, o.split_ratios))].push_back(
        static_cast<int>(b));
  }

  plan_ = CaptureManifest{};
  plan_.weight = o.weight;
  std::set<int> used_clips;
  for (int s = 0; s < kNumSplits; ++s) {
    const int64_t num_windows = static_cast<int64_t>(windows[s].size());
    // Bodies each window is posed on: one in val and test; in train as many as the weight
    // asks, none on the same body twice.
    std::vector<int64_t> count(windows[s].size(), 1);
    if (s == static_cast<int>(Split::kTrain) && num_windows > 0) {
      const int64_t most = num_windows * std::max<int64_t>(1, static_cast<int64_t>(bodies[s].size()));
      const int64_t wanted = std::llround(static_cast<double>(o.other_train_samples) * o.weight /
                                          (1.0 - o.weight));
      const int64_t total = std::min(wanted, most);
      if (wanted > most) {
        spdlog::warn("capture: weight {} wants {} training samples; every window on every "
                     "training body gives {}", o.weight, wanted, most);
      }
      // floor(total / W) for every window, one more for the first total % W of a seeded
      // Fisher-Yates permutation.
      std::vector<int64_t> order(windows[s].size());
      for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int64_t>(i);
      std::mt19937_64 rng(Seeded(o.seed, "windows"));
      for (size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng() % i]);
      for (size_t i = 0; i < order.size(); ++i) {
        count[static_cast<size_t>(order[i])] =
            total / num_windows + (static_cast<int64_t>(i) < total % num_windows ? 1 : 0);
      }
    }
    int64_t& samples = plan_.samples[kSplits[s]];  // present even when zero
    for (size_t w = 0; w < windows[s].size(); ++w) {
      const Window& win = windows[s][w];
      const int64_t nb = static_cast<int64_t>(bodies[s].size());
      // Consecutive bodies of the split from a seeded offset: distinct for one window,
      // different from one window to the next.
      const uint64_t offset =
          nb > 0 ? Seeded(o.seed, absl::StrCat("body/", clips_[win.clip].id, "/", win.start)) % nb : 0;
      for (int64_t r = 0; r < count[w]; ++r) {
        const int body = nb > 0 ? bodies[s][static_cast<size_t>((offset + r) % nb)] : -1;
        entries_.push_back({win.clip, win.start, win.frames, body});
        used_clips.insert(win.clip);
        ++samples;
      }
    }
    plan_.windows[kSplits[s]] = num_windows;
    plan_.performers[kSplits[s]] = std::vector<std::string>(performers[s].begin(), performers[s].end());
  }
  // In clip order (then window, then body), as the files are: the split decides nothing
  // about where a sample is written.
  std::stable_sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
    return a.clip != b.clip ? a.clip < b.clip : a.start < b.start;
  });
  plan_.clips = static_cast<int64_t>(used_clips.size());
  const double train = static_cast<double>(plan_.samples["train"]);
  plan_.train_fraction = train > 0 ? train / (train + static_cast<double>(o.other_train_samples)) : 0.0;
  return absl::OkStatus();
}

CaptureMixSource::WindowRef CaptureMixSource::Window(int64_t index) const {
  const Entry& e = entries_[static_cast<size_t>(index)];
  const CaptureClip& c = clips_[static_cast<size_t>(e.clip)];
  return {c.id,    c.performer, SubjectOf(e), e.start, e.frames, c.action, &c.captions};
}

std::string CaptureMixSource::SubjectOf(const Entry& e) const {
  return e.body >= 0 ? options_.bodies[static_cast<size_t>(e.body)].subject
                     : clips_[static_cast<size_t>(e.clip)].performer;
}

absl::StatusOr<MotionClip> CaptureMixSource::Clip(int64_t index) const {
  if (index < 0 || index >= num_clips()) {
    return absl::OutOfRangeError(absl::StrCat("capture clip ", index, " of ", num_clips()));
  }
  const Entry& e = entries_[static_cast<size_t>(index)];
  const CaptureClip& c = clips_[static_cast<size_t>(e.clip)];
  BvhMotion window;
  window.joints = c.motion.joints;
  window.frame_time = c.motion.frame_time;
  const Eigen::Index lead = c.tpose.rows();
  window.values.resize(lead + e.frames, c.motion.values.cols());
  if (lead > 0) window.values.topRows(lead) = c.tpose;
  window.values.bottomRows(e.frames) = c.motion.values.middleRows(e.start, e.frames);

  RetargetOptions ro;
  ro.fps = options_.fps;  // the window is at it already: no resampling
  ro.drop_first_frame = lead > 0;
  if (e.body >= 0) ro.shape = options_.bodies[static_cast<size_t>(e.body)].shape;
  ro.body_tensors = tensors_.get();
  absl::StatusOr<MotionClip> clip = RetargetBvh(window, body_, *c.mapping, ro);
  if (!clip.ok()) {
    return absl::Status(clip.status().code(), absl::StrCat(c.path, ": ", clip.status().message()));
  }
  clip->subject = SubjectOf(e);
  clip->id = WindowId(c.id, e.start, clip->subject);
  clip->action = c.action;
  clip->captions = c.captions;
  return clip;
}

}  // namespace smd
