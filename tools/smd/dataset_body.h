// What the commands that consume a dataset (data export-clip, train) need besides it: the
// body it was built on and its spectral basis, taken from the basis cache so that they
// are the very eigenvectors the dataset's coefficients were computed with.
#ifndef SMD_TOOLS_SMD_DATASET_BODY_H_
#define SMD_TOOLS_SMD_DATASET_BODY_H_

#include <string>

#include "absl/status/statusor.h"
#include "core/body/body_model.h"
#include "core/data/dataset_format.h"
#include "core/spectral/spectral_basis.h"

namespace smd::tools {

// The basis at k for `body`'s template topology, from CACHE/basis or computed and cached.
absl::StatusOr<SpectralBasis> LoadCachedBasis(const BodyModel& body, int k,
                                              const std::string& cache_dir);

// `body_file` if given, else smd's procedural body when the manifest names it;
// FAILED_PRECONDITION if the body's hash is not the manifest's, or if the dataset is on
// another body and no file was given.
absl::StatusOr<BodyModel> LoadDatasetBody(const DatasetManifest& manifest,
                                          const std::string& body_file);

}  // namespace smd::tools

#endif  // SMD_TOOLS_SMD_DATASET_BODY_H_
