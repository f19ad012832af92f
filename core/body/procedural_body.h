// smd's own parametric body, built by project code from first principles (no data
// files, no downloads): a smooth signed distance field of a neutral adult in a T-pose,
// meshed into one closed genus-0 surface that is exactly left/right symmetric, with
// SMPL's 24-joint skeleton, smooth skinning weights, a joint regressor and a documented
// 12-component linear shape space (stature, mass, shoulder and hip width, limb
// proportions, sex-typical build, ...). See docs/BODY.md.
//
//   SMD_ASSIGN_OR_RETURN(BodyModel body, BuildProceduralBody());
//   // body.id == "smd-procedural-v1"; about 7,000 vertices; 1.70 m at zero shape
//
// Deterministic: the same options give the same bytes on every run (fixed constants,
// ordered loops, no threads, no randomness). Takes well under a second.
#ifndef SMD_CORE_BODY_PROCEDURAL_BODY_H_
#define SMD_CORE_BODY_PROCEDURAL_BODY_H_

#include "absl/status/statusor.h"
#include "core/body/body_model.h"

namespace smd {

inline constexpr char kProceduralBodyId[] = "smd-procedural-v1";

struct ProceduralBodyOptions {
  // Mesh resolution: the builder searches the grid step for a vertex count within 4% of
  // this. The default gives SMPL's scale (6,890 vertices); other values give other
  // topologies (and a different id suffix) for tests and experiments.
  int target_vertices = 7000;
};

// Builds the body. On success the model passes ValidateBodyModel, its template is one
// closed 2-manifold of Euler characteristic 2 without pinched vertices, mirror maps are
// exact (v_template[vertex_mirror[v]] is the reflection of v_template[v] bit for bit),
// the template's soles are on y = 0 and its crown at y = 1.70 m, and the regressed
// joints of the template are the designed skeleton.
// Fails with INVALID_ARGUMENT if target_vertices is outside [2000, 50000], and with
// INTERNAL if a construction step does not meet its checks (a bug: please report).
absl::StatusOr<BodyModel> BuildProceduralBody(const ProceduralBodyOptions& options = {});

}  // namespace smd

#endif  // SMD_CORE_BODY_PROCEDURAL_BODY_H_
