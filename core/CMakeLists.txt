# smd_core: everything that is not gRPC. One folder per layer (util, geometry, spectral,
# body, ...); every .cc under core/ is part of the library, so adding a file to a layer
# needs no edit here. CONFIGURE_DEPENDS re-globs on every build.
file(GLOB_RECURSE SMD_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(smd_core ${SMD_CORE_SOURCES})
# libzip (libzip-dev) is the ZIP container under .npz (core/util/npz.cc). Through
# pkg-config: Debian's libzip CMake config also imports zipcmp and friends and fails
# unless the zip-tools package is installed too.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
target_include_directories(smd_core PUBLIC ${PROJECT_SOURCE_DIR})
# WordNet (wordnet-dev: a static libwordnet and wn.h; wordnet-base: the database) maps a
# prompt's unknown words onto a model's vocabulary (core/text/prompt_mapper.h).
find_library(WORDNET_LIBRARY NAMES wordnet REQUIRED)
find_path(WORDNET_INCLUDE_DIR wn.h REQUIRED)
target_include_directories(smd_core PRIVATE ${WORDNET_INCLUDE_DIR})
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
    TinyGLTF::TinyGLTF
    PkgConfig::LIBZIP
    ZLIB::ZLIB
    ${WORDNET_LIBRARY}
    ${LAPACKE_LIBRARY}
    ${BLAS_LIBRARIES}
    ${CMAKE_DL_LIBS}
)
