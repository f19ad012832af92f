// Real motion capture mixed into a dataset of procedural motion: every BVH clip of some
// folders (the CMU clips of ../shared/data/cmu-mocap) is cut into the dataset's windows,
// and each window is retargeted (core/motion/bvh_retarget.h) onto procedural bodies, so
// the model sees real movement on the same range of shapes as the procedural motion.
//
//   CaptureMixOptions o;
//   o.weight = 0.25;                                  // a quarter of training draws
//   o.other_train_samples = procedural.SamplesInSplit(Split::kTrain, ratios, 120, 60);
//   o.bodies = ProceduralCaptureBodies(procedural);
//   SMD_ASSIGN_OR_RETURN(auto capture, CaptureMixSource::Create(body, folders, mappings,
//                                                               human_captions, o));
//   ConcatenatedMotionSource mixed("procedural+capture", {&procedural, capture.get()});
//
// Splits: by performer, with the dataset's own split function (core/data/split.h) on the
// performer's subject id ("bvh/02", as ImportBvhFile names it), so that with the default
// ratios the held-out performers are exactly those `smd train-evaluator` and
// `smd eval motion` hold out. A window of a performer of split S is posed only on bodies
// of split S and takes that body's subject id, so neither a held-out performer nor a
// held-out body reaches the training split. (With no body in split S, the window keeps
// the performer's own subject id and the body model's mean shape.)
//
// The weight: the fraction of the training split's samples -- and so of the training
// draws, which pick samples uniformly (MotionTrainingSet::SampleBatch) -- that are real
// capture. The train performers' windows are posed on bodies until capture makes up
// `weight` of capture + `other_train_samples`: each window on floor(T / W) or one more
// distinct bodies (T samples wanted, W windows; which windows get one more is seeded).
// A weight below the windows' own share leaves some windows out; one above what every
// window on every training body reaches stops there (the manifest records what was
// reached). Validation and test windows are each posed once, on one body of their split:
// they measure, they are not drawn from.
//
// Captions of every window of a clip: CMU's description, the human-written sentence of
// the captions file where it has one, and, when the description names one of the
// procedural action classes (ActionLabelFromDescription, whose "sit" is the class
// sit_down_stand_up), that action and the caption generator's sentences for it
// (GenerateActionCaptions, which state nothing the real clip may contradict). Clips whose
// description names no class get no action (action id -1: they train through their text
// only) rather than a class "other" no one can ask for.
//
// The same clip id in two folders (CMU trials converted in both skeletons) is read from
// the first folder only. Deterministic: the windows, bodies and captions are a function
// of the files, the options and options.seed; Clip(i) reads only constant state, so it
// is thread-safe.
#ifndef SMD_CORE_DATA_CAPTURE_MIX_H_
#define SMD_CORE_DATA_CAPTURE_MIX_H_

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/body/body_forward.h"
#include "core/body/body_model.h"
#include "core/data/dataset_format.h"
#include "core/data/motion_source.h"
#include "core/data/procedural_source.h"
#include "core/data/split.h"
#include "core/motion/bvh.h"
#include "core/motion/joint_mapping.h"

namespace smd {

// A body real capture may be posed on: a subject of the other source.
struct CaptureBody {
  std::string subject;       // e.g. "procedural/s0042"; its split is AssignSplit's
  std::vector<float> shape;  // its shape coefficients
};

// Every subject of the procedural library: the bodies its real capture is posed on.
std::vector<CaptureBody> ProceduralCaptureBodies(const ProceduralMotionSource& source);

// A folder of BVH clips and the descriptions TSV (clip stem -> CMU's description) for
// them; empty: none.
struct CaptureFolder {
  std::string directory;
  std::string descriptions;
};

struct CaptureMixOptions {
  double weight = 0.25;  // fraction of training samples that are real capture, in [0, 1)
  // Training samples of the other sources (before mirroring, which doubles both alike).
  int64_t other_train_samples = 0;
  std::vector<CaptureBody> bodies;
  // The dataset's: windows are cut at fps, `window` frames every `stride`, as the dataset
  // builder cuts clips (WindowStarts); windows under min_frames are left out.
  double fps = 20;
  int window = 120;
  int stride = 60;
  int min_frames = 20;
  SplitRatios split_ratios;
  bool drop_first_frame = true;  // the CMU conversions start with a T-pose frame
  uint64_t seed = 0;             // which windows are repeated and on which bodies
  int captions_per_action = 3;   // generator sentences for a clip with an action
};

class CaptureMixSource : public MotionSource {
 public:
  // Reads every *.bvh under each folder (recursively, sorted by path), resampled to
  // options.fps, and plans the windows and bodies. `body` must outlive the source;
  // `human_captions` maps clip stems to sentences (may be empty). INVALID_ARGUMENT for
  // options out of range (weight outside [0, 1), weight > 0 with no other training
  // samples, no mapping) or a clip no mapping fits (naming the file); NOT_FOUND for a
  // folder without .bvh files or a missing descriptions file; the readers' errors,
  // naming the file, otherwise.
  static absl::StatusOr<std::unique_ptr<CaptureMixSource>> Create(
      const BodyModel& body, const std::vector<CaptureFolder>& folders,
      std::vector<JointMapping> mappings, std::map<std::string, std::string> human_captions,
      CaptureMixOptions options);

  std::string name() const override { return "capture"; }
  int64_t num_clips() const override { return static_cast<int64_t>(entries_.size()); }
  // Window i retargeted onto its body: id CaptureWindowId(clip, start, subject), the
  // body's subject and shape, the clip's action and captions.
  absl::StatusOr<MotionClip> Clip(int64_t index) const override;

  // Where clip i comes from, without retargeting it.
  struct WindowRef {
    std::string clip_id;    // "bvh/02_01"
    std::string performer;  // "bvh/02"
    std::string subject;    // the body's subject id, or the performer's
    int start = 0;          // first frame in the real clip at options.fps
    int frames = 0;
    std::string action;     // "" if the description names no procedural class
    const std::vector<std::string>* captions = nullptr;  // the clip's, owned by the source
  };
  // REQUIRES: 0 <= index < num_clips().
  WindowRef Window(int64_t index) const;

  // What the dataset manifest records: the weight, the clips, windows and samples per
  // split (before mirroring doubles them, which the builder accounts for), and the
  // performers of each split.
  CaptureManifest Plan() const { return plan_; }

  // The clip id of a capture window: "<clip id>:<first frame>:<subject>", e.g.
  // "bvh/02_01:60:procedural/s0042" (the first frame at the dataset fps).
  static std::string WindowId(const std::string& clip_id, int start, const std::string& subject);
  // The real clip of a window id ("bvh/02_01"), or "" if `id` (mirror suffix ignored) is
  // not one.
  static std::string ClipOfWindowId(const std::string& id);

 private:
  struct CaptureClip {
    std::string path;
    std::string id;         // "bvh/<stem>"
    std::string performer;  // "bvh/<stem up to '_'>"
    std::string action;     // one of the procedural classes, or ""
    std::vector<std::string> captions;
    const JointMapping* mapping = nullptr;  // into mappings_
    Eigen::MatrixXd tpose;  // [1, channels] the file's first frame if drop_first_frame
    BvhMotion motion;       // resampled to options.fps, without that frame
  };
  struct Entry {
    int clip = 0;
    int start = 0;   // first frame at options.fps
    int frames = 0;
    int body = -1;   // index into options.bodies; -1: the performer on the mean shape
  };

  CaptureMixSource(const BodyModel& body, std::vector<JointMapping> mappings,
                   CaptureMixOptions options)
      : body_(body), mappings_(std::move(mappings)), options_(std::move(options)) {}
  absl::Status PlanEntries();
  std::string SubjectOf(const Entry& e) const;

  // Constant after Create.
  const BodyModel& body_;
  const std::vector<JointMapping> mappings_;
  const CaptureMixOptions options_;
  std::unique_ptr<BodyModelTensors> tensors_;  // for grounding, shared by every Clip
  std::vector<CaptureClip> clips_;
  std::vector<Entry> entries_;
  CaptureManifest plan_;
};

}  // namespace smd

#endif  // SMD_CORE_DATA_CAPTURE_MIX_H_
