// Building a BodyModel from MakeHuman / MPFB2 assets (CC0): the hm08 base mesh's `body`
// group, a PCA shape space over sampled adult macro settings, a rig's joints and weights.
//
//   MakeHumanImportOptions options;
//   options.asset_dir = "../shared/data/makehuman";
//   SMD_ASSIGN_OR_RETURN(BodyModel mh, ImportMakeHuman(options));
//   // mh.num_vertices() == 13380, mh.num_joints() == 31 (cmu_mb)
//
// Files read under asset_dir: 3dobjs/base.obj, mesh_metadata/basemesh_vertex_groups.json,
// mesh_metadata/hm08.mirror, targets/macrodetails/{*,height/*,proportions/*}.target.gz,
// rigs/standard/rig.<rig>.json and weights.<rig>.json.
//
// Shape space. MakeHuman's macro sliders (gender, age, muscle, weight, height,
// proportions, and the African/Asian/Caucasian mix) blend targets multilinearly: each
// slider splits into weights over its named levels (gender: female 1-g, male g; age:
// baby/child/young/old piecewise linear with knots 0, 0.1875, 0.5, 1 = 1, 11, 25, 90
// years; muscle and weight: min/average/max with knots 0, 0.5, 1; height and proportions:
// min|max and uncommon|ideal only away from 0.5), and a target named after several levels
// gets the product of their weights:
//   <race>-<gender>-<age>                          race share * gender * age
//   universal-<gender>-<age>-<muscle>-<weight>     gender * age * muscle * weight
//   height/<gender>-<age>-<muscle>-<weight>-<h>    ... * height
//   proportions/<...>-<p>                          ... * proportions
// This reproduces MakeHuman's macro modifier scheme as far as these file names define it
// (breast cupsize/firmness are left at their neutral values: no targets are applied).
// `num_samples` adults are drawn with a fixed seed (uniform sliders, age 18..70 years,
// height slider limited so stature stays roughly 1.45..2.05 m, a random race mix), their
// meshes computed, and the template is their mean; shapedirs are the top principal
// components scaled so that each coefficient has unit standard deviation over the
// samples. Each component is named "pc<k>" and described by the macro parameters it
// correlates with most, plus the stature it gives at -2 and +2.
//
// Pose: the template is the base mesh's own rest pose (MakeHuman's default, arms down at
// about 45 degrees), not a T-pose; there are no pose correctives.
#ifndef SMD_CORE_BODY_MAKEHUMAN_IMPORT_H_
#define SMD_CORE_BODY_MAKEHUMAN_IMPORT_H_

#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "core/body/body_model.h"

namespace smd {

struct MakeHumanImportOptions {
  std::string asset_dir;           // root of the asset tree (contains 3dobjs/, targets/, ...)
  std::string rig = "cmu_mb";      // rigs/standard/rig.<rig>.json and weights.<rig>.json
  int num_components = 12;         // shape components kept (<= num_samples - 1)
  int num_samples = 300;           // sampled adult bodies for the PCA
  uint64_t seed = 20240601;        // sampling is deterministic for a given seed
  float min_age_years = 18.0f;
  float max_age_years = 70.0f;
  // Height slider range: 0.5 is MakeHuman's default; 0 / 1 give ~1.30 m / ~2.39 m bodies.
  float min_height_slider = 0.2f;
  float max_height_slider = 0.75f;
  // Body vertices around each joint-cube centroid that its regressor row spreads over;
  // more than 4 + 3 * num_components so the row can follow the cube along every component.
  int regressor_neighbours = 96;
};

// What the import measured, for logs, tests and docs. Distances in metres.
struct MakeHumanImportReport {
  double max_joint_error_template = 0;  // |regressed joint - helper-cube centroid|, template
  double max_joint_error_shapes = 0;    // the same at -2 and +2 of every component
  double mirror_error = 0;              // max |template[mirror(v)] - reflect(template[v])|
  int unweighted_vertices = 0;          // body vertices given their nearest neighbour's weights
  double min_stature = 0, max_stature = 0;  // over the sampled bodies
};

// Builds the model; see the file comment. `report`, if not null, receives measurements. NOT_FOUND naming the file when an asset is
// missing; INVALID_ARGUMENT naming the file for malformed JSON, targets, mirror files or
// rigs (unknown cube group, bone without parent, weights for unknown vertices); a
// hm08.mirror that is not an involution on the body leaves vertex_mirror empty instead.
// REQUIRES: 1 <= num_components < num_samples.
absl::StatusOr<BodyModel> ImportMakeHuman(const MakeHumanImportOptions& options,
                                          MakeHumanImportReport* report = nullptr);

}  // namespace smd

#endif  // SMD_CORE_BODY_MAKEHUMAN_IMPORT_H_
