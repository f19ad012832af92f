// Putting a motion's feet on the ground plane y = 0: per-frame lowest vertex of the
// posed body, and either a constant vertical shift of the root translation (GroundClip)
// or a per-frame one anchored at detected foot contacts (GroundClipAtContacts).
//
//   SMD_ASSIGN_OR_RETURN(BodyModelTensors tensors, BodyModelTensors::Create(body, torch::kCPU));
//   SMD_ASSIGN_OR_RETURN(float shift, GroundClip(tensors, /*percentile=*/0.2, &clip));
//   // or, for retargeted capture whose stance feet float or sink by a few cm:
//   SMD_ASSIGN_OR_RETURN(ContactGroundingReport r,
//                        GroundClipAtContacts(tensors, ContactGroundingOptions{}, &clip));
//   // or, for a generated mesh sequence (the same rule on its vertices):
//   SMD_ASSIGN_OR_RETURN(ContactGroundingReport r, GroundMeshMotion({}, &mesh_motion));
//
// A constant shift (not per frame) keeps jumps in the air and the vertical motion of the
// root as it was captured, but cannot undo retargeting error that changes from frame to
// frame (a body whose legs and feet are proportioned differently from the performer's
// lifts its stance foot by a different amount in each phase of the gait).
#ifndef SMD_CORE_MOTION_CLIP_GROUNDING_H_
#define SMD_CORE_MOTION_CLIP_GROUNDING_H_

#include <vector>

#include "absl/status/statusor.h"
#include "core/body/body_forward.h"
#include "core/motion/mesh_motion.h"
#include "core/motion/motion_clip.h"

namespace smd {

// [F] the lowest y (metres) of the posed mesh in each frame of `clip` on `body` (clip.shape
// as the shape), posed in batches of `batch_frames` frames. INVALID_ARGUMENT if the clip
// fails ValidateMotionClip for the body's joint count or `body` is not float32 on the CPU.
absl::StatusOr<std::vector<float>> LowestVertexPerFrame(const BodyModelTensors& body,
                                                        const MotionClip& clip,
                                                        int batch_frames = 64);

// The `percentile` (in [0, 1]) of values, by linear interpolation between order
// statistics. REQUIRES: values is not empty.
float Percentile(std::vector<float> values, double percentile);

// Shifts clip->root_translation's y so that the `percentile` of the per-frame lowest
// vertex lies at y = 0 and returns the shift subtracted (metres). A low percentile rather
// than the median, because jumps spend many frames in the air; not the minimum, so that
// one frame of foot penetration does not lift the whole clip. Errors as
// LowestVertexPerFrame; clip is unchanged on failure.
absl::StatusOr<float> GroundClip(const BodyModelTensors& body, double percentile,
                                 MotionClip* clip);

// Per-frame lowest vertex of a posed clip and how fast that vertex moves.
struct LowestVertexTrack {
  std::vector<float> height;  // [F] y of the frame's lowest vertex, metres
  // [F] horizontal speed (m/s) of that same vertex (by index), central difference over
  // the neighbouring frames, one-sided at the clip's ends; 0 for a one-frame clip. A
  // vertex of a planted foot barely slides; a swinging foot's does. Not the 3-D speed:
  // a planted foot's lowest vertex also moves up and down as the foot rolls from heel to
  // toe and with the retargeting error (by up to 1.5 m/s in a run at 20 fps).
  std::vector<float> speed;
  std::vector<int> vertex;  // [F] index of the frame's lowest vertex
};

// Poses every frame of `clip` on `body` (clip.shape as the shape) in batches of
// `batch_frames` and tracks its lowest vertex. Errors as LowestVertexPerFrame; clip.fps
// must be positive (INVALID_ARGUMENT otherwise).
absl::StatusOr<LowestVertexTrack> TrackLowestVertex(const BodyModelTensors& body,
                                                    const MotionClip& clip,
                                                    int batch_frames = 64);

struct ContactGroundingOptions {
  // A frame is in foot contact when its lowest vertex moves horizontally slower than
  // this (m/s) ... 1.0: a swinging foot moves 3-5 m/s. A running stance lasts 4-5
  // frames at 20 fps and in the first and last the speed (a difference over 0.1 s, to
  // frames where that vertex has not landed yet or has lifted) reaches 0.5-0.8 m/s; with
  // 0.5 (and the 3-D speed) only 2-8 of the ~24 frames of a CMU run were contacts, and
  // its feet were 1.3-2.4 cm up at the median frame, 0.4-1.6 cm now.
  double max_contact_speed = 1.0;
  // ... and lies at most this far (metres) above the clip's provisional ground, the
  // `ground_percentile` of the per-frame lowest vertex. 0.08: above the retargeting
  // error (stance feet at 0-6 cm), below the feet's height at the top of a jump.
  double max_contact_height = 0.08;
  double ground_percentile = 0.1;  // the provisional ground; see GroundClip
  // Contact runs shorter than this (seconds; at least one frame) are not anchors: one
  // slow frame of a swinging foot near the ground must not pull the body down for a frame.
  double min_contact_seconds = 0.1;
  // Standard deviation (seconds) of the Gaussian that smooths the per-frame shift before
  // the no-penetration lift. The raw shift follows the retargeting error, which changes
  // by 4-7 cm within one 20 fps frame when the swing foot lands; unsmoothed, that is a
  // visible bounce of the root (the no-penetration lift after it can still step). 0
  // disables the smoothing.
  double smoothing_seconds = 0.1;
  // Lift every frame whose lowest vertex would be below y = 0 onto it (by the root).
  // Retargeting turns it off and first raises sinking feet by bending their legs.
  bool lift_below_ground = true;
};

struct ContactGroundingReport {
  int contact_frames = 0;      // frames detected in contact (anchors)
  float provisional_shift = 0;  // the constant shift GroundClip would have applied, metres
  float mean_shift = 0;         // mean over frames of the shift subtracted from root y
  float max_step = 0;           // largest change of that shift between frames, metres
};

// Shifts clip->root_translation's y per frame so that the body's lowest vertex is at
// y = 0 in every contact frame (see ContactGroundingOptions), by the shift linearly
// interpolated between the nearest contact frames elsewhere (held at the clip's ends), so
// flight phases keep their captured vertical motion; that shift is smoothed over time
// (smoothing_seconds), which leaves contact frames up to a few mm off the ground, and a
// frame whose lowest vertex would then be below y = 0 is lifted onto it (no ground
// penetration in any frame). With no
// contact frame at all, the constant shift of GroundClip(options.ground_percentile) is
// applied. Deterministic. Not smooth everywhere: where the lift follows a landing foot
// the shift can change by several cm between frames (ContactGroundingReport::max_step
// reports it). RetargetBvh therefore turns lift_below_ground off and raises such feet by
// leg IK first (core/motion/bvh_retarget.h). Errors as TrackLowestVertex; clip is
// unchanged on failure.
absl::StatusOr<ContactGroundingReport> GroundClipAtContacts(const BodyModelTensors& body,
                                                            const ContactGroundingOptions& options,
                                                            MotionClip* clip);

// The same track for a sequence of world-space meshes. INVALID_ARGUMENT for an empty
// motion or fps <= 0.
absl::StatusOr<LowestVertexTrack> TrackLowestVertex(const MeshMotion& motion);

// The per-frame vertical shift (metres, to subtract) that GroundClipAtContacts applies,
// from a lowest-vertex track at `fps`; fills *report.
std::vector<float> ContactGroundShift(const LowestVertexTrack& track, double fps,
                                      const ContactGroundingOptions& options,
                                      ContactGroundingReport* report);

// GroundClipAtContacts for a generated mesh sequence: shifts its vertices, joints and
// root translation vertically per frame. The model's feet float or sink by a few cm; this
// puts planted feet on the ground without touching the pose. Errors as the mesh
// TrackLowestVertex; motion is unchanged on failure.
absl::StatusOr<ContactGroundingReport> GroundMeshMotion(const ContactGroundingOptions& options,
                                                        MeshMotion* motion);

}  // namespace smd

#endif  // SMD_CORE_MOTION_CLIP_GROUNDING_H_
