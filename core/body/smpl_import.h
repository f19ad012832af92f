// Importing SMPL, SMPL-H and SMPL-X model files (.npz) into smd's BodyModel.
//
//   SMD_ASSIGN_OR_RETURN(BodyModel smplx, ImportSmplNpz("SMPLX_NEUTRAL.npz", {}));
//   // smplx.num_joints() == 55, smplx.num_shape_components() == 300
//
// The models are licence-gated: users bring their own file. Expected arrays (float32 or
// float64 unless noted; extra arrays such as SMPL-X's hand PCA or landmarks are ignored):
//   v_template    [N, 3]      rest template, metres, +Y up, facing +Z
//   shapedirs     [N, 3, S]   shape blend shapes (SMPL-X: shape then expression columns)
//   posedirs      [N, 3, P]   optional pose correctives, P = 9 (J - 1), driven by
//                             (R_j - I) of joints 1..J-1, row-major 3x3 (SMPL's layout,
//                             the same as BodyModel's)
//   J_regressor   [J, N]      dense (stored sparse here, exact zeros dropped)
//   weights       [N, J]      skinning weights
//   kintree_table [2, J]      integer; row 0 parents (root: any out-of-range sentinel such
//                             as 4294967295 or -1), row 1 joint ids 0..J-1
//   f             [M, 3]      integer faces
// Joint names follow the public SMPL (J = 24), SMPL-H (52) and SMPL-X (55) orders; other
// joint counts get "joint<j>". The joint mirror swaps left_/right_ names; the vertex
// mirror pairs each vertex with the nearest one to its reflection (x -> -x) within
// SmplImportOptions::mirror_tolerance, left empty if that is not a consistent involution.
#ifndef SMD_CORE_BODY_SMPL_IMPORT_H_
#define SMD_CORE_BODY_SMPL_IMPORT_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "core/body/body_model.h"
#include "core/util/npz.h"

namespace smd {

struct SmplImportOptions {
  // Shape columns to keep (the first ones). -1: all of them for SMPL and SMPL-H; for
  // SMPL-X, whose shapedirs packs identity shape and then facial expression, the shape
  // part only: 300 of 400 (SMPL-X 1.1) or 10 of 20 (SMPL-X 1.0), otherwise all. Facial
  // expression is not body shape, so it never belongs in BodyModel's shape space.
  int num_betas = -1;
  // Vertex mirror search radius, metres. SMPL-family templates are symmetric to well
  // under a millimetre; a looser radius risks pairing neighbours on the midplane.
  float mirror_tolerance = 1e-3f;
  // Keep posedirs (if present). Off gives a shape-only model.
  bool pose_correctives = true;
};

// Which family a joint count identifies.
enum class SmplFamily { kSmpl, kSmplH, kSmplX, kUnknown };
SmplFamily SmplFamilyFromJointCount(int num_joints);
// The public joint-name order of `family` (24, 52 or 55 names); empty for kUnknown.
std::vector<std::string> SmplJointNames(SmplFamily family);

// Builds a BodyModel from already-parsed arrays; `source` names them in errors.
// INVALID_ARGUMENT naming the array for a missing array, a wrong rank or size, an
// out-of-range face index or parent, or a num_betas beyond the available columns.
// The id is "<smpl|smplh|smplx|smpl-like>-<16 hex digits of a hash of the arrays>".
absl::StatusOr<BodyModel> ImportSmplArrays(const NpzArrays& arrays, absl::string_view source,
                                           const SmplImportOptions& options);

// Reads `path` (see ReadNpz for file errors) and imports it as above.
absl::StatusOr<BodyModel> ImportSmplNpz(const std::string& path,
                                        const SmplImportOptions& options);

}  // namespace smd

#endif  // SMD_CORE_BODY_SMPL_IMPORT_H_
