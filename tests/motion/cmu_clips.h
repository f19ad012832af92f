// The CMU motion-capture clips in ../shared/data/cmu-mocap for the motion tests: both BVH
// folders (bvh/, the Daz/Poser-style conversion, and bvh-mb/, the MotionBuilder-style one;
// cmu-mocap/README in the data), each clip with its folder's description, and what a test
// must know about a clip that it reads from the clip itself.
//
//   absl::StatusOr<std::vector<CmuClip>> clips = ListCmuClips(testing::SharedDataDirectory());
//   for (const CmuClip& c : *clips) { ... ReadBvh(c.path) ... }
#ifndef SMD_TESTS_MOTION_CMU_CLIPS_H_
#define SMD_TESTS_MOTION_CMU_CLIPS_H_

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "core/motion/bvh.h"
#include "core/motion/motion_descriptions.h"
#include "core/util/status_macros.h"

namespace smd::testing {

// The BVH folders under cmu-mocap/ and their descriptions (clip<TAB>description): bvh/'s
// are cmu-mocap/descriptions.tsv, bvh-mb/'s are in the folder.
struct CmuFolder {
  std::string name;          // "bvh"
  std::string descriptions;  // relative to cmu-mocap/
};
inline const std::vector<CmuFolder>& CmuFolders() {
  static const std::vector<CmuFolder> folders = {{"bvh", "descriptions.tsv"},
                                                 {"bvh-mb", "bvh-mb/descriptions.tsv"}};
  return folders;
}

struct CmuClip {
  std::string folder;       // "bvh" or "bvh-mb"
  std::string stem;         // "02_01"
  std::string path;         // the .bvh file
  std::string description;  // CMU's description of the trial; "" if the TSV lacks it
};

// Every .bvh of every folder, sorted by folder then stem. NOT_FOUND / INVALID_ARGUMENT
// when a folder's descriptions are missing or malformed.
inline absl::StatusOr<std::vector<CmuClip>> ListCmuClips(const std::string& shared_data) {
  std::vector<CmuClip> clips;
  for (const CmuFolder& folder : CmuFolders()) {
    const std::string dir = absl::StrCat(shared_data, "/cmu-mocap/", folder.name);
    using Descriptions = std::map<std::string, std::string>;
    SMD_ASSIGN_OR_RETURN(const Descriptions descriptions,
                         ReadDescriptionsTsv(absl::StrCat(shared_data, "/cmu-mocap/", folder.descriptions)));
    std::vector<CmuClip> in_folder;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() != ".bvh") continue;
      CmuClip clip{folder.name, entry.path().stem().string(), entry.path().string(), ""};
      if (auto it = descriptions.find(clip.stem); it != descriptions.end()) clip.description = it->second;
      in_folder.push_back(clip);
    }
    std::sort(in_folder.begin(), in_folder.end(),
              [](const CmuClip& a, const CmuClip& b) { return a.stem < b.stem; });
    clips.insert(clips.end(), in_folder.begin(), in_folder.end());
  }
  return clips;
}

// Root-relative joint positions at `frame`, in units of the frame-0 hip height (root to
// lowest joint along +Y).
inline std::vector<Eigen::Vector3d> RootRelativePose(const BvhMotion& bvh, int frame, double hip) {
  std::vector<Eigen::Vector3d> p = BvhGlobalPositions(bvh, frame);
  const Eigen::Vector3d root = p[0];
  for (Eigen::Vector3d& q : p) q = (q - root) / hip;
  return p;
}

// How far (in hip heights) some joint moves relative to the root from frame `a` to `b`.
inline double LargestPoseChange(const BvhMotion& bvh, int a, int b) {
  const std::vector<Eigen::Vector3d> p0 = BvhGlobalPositions(bvh, 0);
  double lowest = p0[0].y();
  for (const Eigen::Vector3d& q : p0) lowest = std::min(lowest, q.y());
  const double hip = std::max(1e-9, p0[0].y() - lowest);
  const std::vector<Eigen::Vector3d> pa = RootRelativePose(bvh, a, hip), pb = RootRelativePose(bvh, b, hip);
  double largest = 0;
  for (size_t j = 0; j < pa.size(); ++j) largest = std::max(largest, (pa[j] - pb[j]).norm());
  return largest;
}

// Whether frame 0 is a rest pose the conversion added, not captured motion: some joint
// moves by more than 0.1 hip heights (about 9 cm) relative to the root between frames 0
// and 1. Measured on the 153 clips: 0.24-1.9 where the conversion added its T-pose (the
// arms go from horizontal to the performer's first pose; the Daz-style conversion then
// blends into the motion over about 4 frames at 120 fps, 0.1-0.4 each), 0.001 on 16_01,
// whose conversion added none.
inline bool FirstFrameIsAddedRestPose(const BvhMotion& bvh) {
  return bvh.num_frames() >= 2 && LargestPoseChange(bvh, 0, 1) > 0.1;
}

// The performer's stance: the median over frames (after frame 0) of the root's height
// above the clip's lowest joint, as a fraction of that height at rest (all rotations
// zero). About 0.9-1.0 for walking and standing; a deep stance bends the knees and lowers
// it (martial_10's karate stances: 0.67).
// The hip's height above the lowest joint, per frame after frame 0, over the same at
// rest (all channels zero).
inline std::vector<double> HipHeightRatios(const BvhMotion& bvh) {
  auto hip_height = [](const std::vector<Eigen::Vector3d>& p) {
    double lowest = p[0].y();
    for (const Eigen::Vector3d& q : p) lowest = std::min(lowest, q.y());
    return p[0].y() - lowest;
  };
  BvhMotion rest = bvh;
  rest.values = Eigen::MatrixXd::Zero(1, bvh.values.cols());
  const double at_rest = std::max(1e-9, hip_height(BvhGlobalPositions(rest, 0)));
  std::vector<double> ratios;
  for (int f = std::min(1, bvh.num_frames() - 1); f < bvh.num_frames(); ++f) {
    ratios.push_back(hip_height(BvhGlobalPositions(bvh, f)) / at_rest);
  }
  return ratios;
}

inline double MedianStance(const BvhMotion& bvh) {
  std::vector<double> ratios = HipHeightRatios(bvh);
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  return ratios[ratios.size() / 2];
}

// The fraction of frames in a deep squat: the hip below half its rest height above the
// lowest joint, the legs folded more than halfway (indian_07's dance: over 10 % of its
// frames, down to 0.41; walks, runs and most dances: none).
inline double DeepSquatFraction(const BvhMotion& bvh) {
  const std::vector<double> ratios = HipHeightRatios(bvh);
  if (ratios.empty()) return 0;
  return static_cast<double>(std::count_if(ratios.begin(), ratios.end(), [](double r) { return r < 0.5; })) /
         static_cast<double>(ratios.size());
}

// How far above its floor the performer's lowest point is at the clip's median frame, in
// rest hip heights: per frame (after frame 0) the lowest joint's height (End Sites
// included), less the clip's floor, the 5th percentile of those heights (the lowest
// frames, not the minimum: one bad marker frame must not set the floor). About 0-0.09 on
// the ground (walks, runs, dances, dribbling); 0.14-0.22 for "walk on uneven terrain",
// whose performer steps onto raised blocks; up to 0.75 where subject 01 climbs, hangs
// and sits on a playground structure.
inline double MedianHeightAboveFloor(const BvhMotion& bvh) {
  BvhMotion rest = bvh;
  rest.values = Eigen::MatrixXd::Zero(1, bvh.values.cols());
  const std::vector<Eigen::Vector3d> at_rest = BvhGlobalPositions(rest, 0);
  double rest_lowest = at_rest[0].y();
  for (const Eigen::Vector3d& q : at_rest) rest_lowest = std::min(rest_lowest, q.y());
  const double hip = std::max(1e-9, at_rest[0].y() - rest_lowest);
  std::vector<double> lowest;
  for (int f = std::min(1, bvh.num_frames() - 1); f < bvh.num_frames(); ++f) {
    double y = 1e300;
    for (const Eigen::Vector3d& q : BvhGlobalPositions(bvh, f)) y = std::min(y, q.y());
    lowest.push_back(y);
  }
  std::vector<double> sorted = lowest;
  std::sort(sorted.begin(), sorted.end());
  const double floor = sorted[sorted.size() / 20];
  const double median = sorted[sorted.size() / 2];
  return (median - floor) / hip;
}

// Above this (MedianHeightAboveFloor) the performer spends most of the clip off the
// floor, so the floor is not where the body stands at the median frame.
constexpr double kOffTheFloor = 0.12;

}  // namespace smd::testing

#endif  // SMD_TESTS_MOTION_CMU_CLIPS_H_
