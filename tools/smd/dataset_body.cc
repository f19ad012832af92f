#include "tools/smd/dataset_body.h"

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/body/body_model_file.h"
#include "core/body/procedural_body.h"
#include "core/spectral/basis_cache.h"
#include "core/util/status_macros.h"
#include "spdlog/spdlog.h"

namespace smd::tools {

absl::StatusOr<SpectralBasis> LoadCachedBasis(const BodyModel& body, int k,
                                              const std::string& cache_dir) {
  const BasisCache cache(cache_dir + "/basis");
  bool from_cache = false;
  SMD_ASSIGN_OR_RETURN(SpectralBasis basis,
                       cache.GetOrCompute(body.TemplateMesh(), {.k = k}, &from_cache));
  spdlog::info("basis k = {} for {} ({} vertices), {}", k, body.id, body.num_vertices(),
               from_cache ? "from the cache" : "computed");
  return basis;
}

absl::StatusOr<BodyModel> LoadDatasetBody(const DatasetManifest& manifest,
                                          const std::string& body_file) {
  BodyModel body;
  if (!body_file.empty()) {
    SMD_ASSIGN_OR_RETURN(body, LoadBodyModel(body_file));
  } else {
    SMD_ASSIGN_OR_RETURN(body, BuildProceduralBody());
    if (body.id != manifest.body_model_id) {
      return absl::FailedPreconditionError(absl::StrCat(
          "the dataset was built on body \"", manifest.body_model_id,
          "\"; pass that body with --body FILE.smdbody"));
    }
  }
  const uint64_t hash = BodyModelHash(body);
  if (hash != manifest.body_model_hash) {
    return absl::FailedPreconditionError(absl::StrFormat(
        "body %s has hash %016x, but the dataset was built on %s with hash %016x", body.id, hash,
        manifest.body_model_id, manifest.body_model_hash));
  }
  return body;
}

}  // namespace smd::tools
