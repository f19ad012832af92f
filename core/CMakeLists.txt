# smd_core: everything that is not gRPC. Grouped by layer; each folder is one area.
add_library(smd_core
  util/blas_info.cc
  util/byte_io.cc
  util/checksum.cc
  util/file_util.cc
  util/torch_status.cc
  geometry/mesh.cc
  geometry/obj_io.cc
  geometry/ply_io.cc
  geometry/mesh_io.cc
  geometry/topology.cc
  geometry/submesh.cc
  geometry/vertex_groups.cc
  spectral/laplacian.cc
  spectral/eigensolver.cc
  spectral/spectral_basis.cc
  spectral/basis_file.cc
  spectral/basis_cache.cc
  spectral/transform.cc
  spectral/tensor_transform.cc
  spectral/reconstruction_error.cc
)
target_include_directories(smd_core PUBLIC ${PROJECT_SOURCE_DIR})
# EIGEN_USE_BLAS sends Eigen's dense products (Spectra's restarts, the transforms) to
# OpenBLAS: several times faster on these machines than Eigen's own kernels. It must be
# the same in every translation unit that sees Eigen, hence PUBLIC.
target_compile_definitions(smd_core PUBLIC EIGEN_USE_BLAS)
target_link_libraries(smd_core
  PUBLIC
    Eigen3::Eigen
    Spectra::Spectra
    absl::status absl::statusor absl::strings absl::str_format absl::span
    spdlog::spdlog
    ${TORCH_LIBRARIES}
  PRIVATE
    nlohmann_json::nlohmann_json
    ZLIB::ZLIB
    ${LAPACKE_LIBRARY}
    ${BLAS_LIBRARIES}
    ${CMAKE_DL_LIBS}
)
