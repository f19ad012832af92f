# libFuzzer targets for every parser of outside input (see fuzz/README.md). Configured only
# with -DSMD_FUZZ=ON and clang++ (scripts/fuzz.sh does both, in build-fuzz/):
#
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DSMD_FUZZ=ON
#   cmake --build build-fuzz && build-fuzz/fuzz/obj_fuzzer fuzz/corpus/obj
#
# The parser sources are compiled here with AddressSanitizer, UndefinedBehaviorSanitizer
# and libFuzzer's coverage instrumentation, and the fuzzers of torch-free parsers link
# nothing else of smd, so all of their code is instrumented. The model-bundle and request
# fuzzers (model_fuzzers.cmake) add the model code they call, compiled the same way; only
# that subset of core, not all of it, is compiled a second time.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "SMD_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(SMD_FUZZ_SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=all)
# The parsers and their helpers: sanitizers and coverage, no libFuzzer main.
set(SMD_FUZZ_INSTRUMENT ${SMD_FUZZ_SANITIZE} -fsanitize=fuzzer-no-link -fno-omit-frame-pointer)

set(SMD_ROOT ${PROJECT_SOURCE_DIR})
# core/util/internal holds the .npz reader's private helpers, if it has any.
file(GLOB SMD_FUZZ_UTIL_INTERNAL CONFIGURE_DEPENDS ${SMD_ROOT}/core/util/internal/*.cc)
add_library(smd_fuzz_parsers OBJECT
  ${SMD_ROOT}/core/util/file_util.cc
  ${SMD_ROOT}/core/util/checksum.cc
  ${SMD_ROOT}/core/util/byte_io.cc
  ${SMD_ROOT}/core/util/json_fields.cc
  ${SMD_ROOT}/core/util/npz.cc
  ${SMD_ROOT}/core/util/array_file.cc
  ${SMD_FUZZ_UTIL_INTERNAL}
  ${SMD_ROOT}/core/geometry/mesh.cc
  ${SMD_ROOT}/core/geometry/obj_io.cc
  ${SMD_ROOT}/core/geometry/ply_io.cc
  ${SMD_ROOT}/core/motion/bvh.cc
  ${SMD_ROOT}/core/motion/joint_mapping.cc
  ${SMD_ROOT}/core/spectral/basis_file.cc
  ${SMD_ROOT}/core/data/dataset_format.cc
  ${SMD_ROOT}/core/data/dataset_manifest.cc
  ${SMD_ROOT}/core/model/model_config.cc
)
target_include_directories(smd_fuzz_parsers PUBLIC ${SMD_ROOT})
# Same as smd_core's: Eigen's inline code must be the same in every object of a binary.
target_compile_definitions(smd_fuzz_parsers PUBLIC EIGEN_USE_BLAS)
target_compile_options(smd_fuzz_parsers PRIVATE ${SMD_FUZZ_INSTRUMENT})
target_link_libraries(smd_fuzz_parsers PUBLIC
  Eigen3::Eigen
  absl::status absl::statusor absl::strings absl::str_format absl::span
  nlohmann_json::nlohmann_json
  ZLIB::ZLIB)
# The .npz container through libzip, once core/util/npz.cc uses it.
find_package(PkgConfig)
if(PkgConfig_FOUND)
  pkg_check_modules(SMD_FUZZ_LIBZIP IMPORTED_TARGET libzip)
  if(SMD_FUZZ_LIBZIP_FOUND)
    target_link_libraries(smd_fuzz_parsers PUBLIC PkgConfig::SMD_FUZZ_LIBZIP)
  endif()
endif()

# smd_add_fuzzer(name source... [LIBS lib...])
function(smd_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${SMD_FUZZ_SANITIZE} -fno-omit-frame-pointer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${SMD_FUZZ_SANITIZE})
  target_link_libraries(${name} PRIVATE smd_fuzz_parsers ${ARG_LIBS})
  set_property(GLOBAL APPEND PROPERTY SMD_FUZZERS ${name})
endfunction()

smd_add_fuzzer(obj_fuzzer obj_fuzzer.cc)
smd_add_fuzzer(ply_fuzzer ply_fuzzer.cc)
smd_add_fuzzer(bvh_fuzzer bvh_fuzzer.cc)
smd_add_fuzzer(npy_fuzzer npy_fuzzer.cc)
smd_add_fuzzer(npz_fuzzer npz_fuzzer.cc)
smd_add_fuzzer(basis_fuzzer basis_fuzzer.cc)
smd_add_fuzzer(dataset_shard_fuzzer dataset_shard_fuzzer.cc)
smd_add_fuzzer(dataset_manifest_fuzzer dataset_manifest_fuzzer.cc)
smd_add_fuzzer(model_config_fuzzer model_config_fuzzer.cc)
smd_add_fuzzer(joint_mapping_fuzzer joint_mapping_fuzzer.cc)

# The training configs: train_config.h includes LibTorch's headers (for the losses' types)
# but the parser calls nothing of LibTorch, so no LibTorch library is linked.
add_library(smd_fuzz_train_config OBJECT ${SMD_ROOT}/core/train/train_config.cc)
target_compile_options(smd_fuzz_train_config PRIVATE ${SMD_FUZZ_INSTRUMENT})
target_include_directories(smd_fuzz_train_config SYSTEM PUBLIC ${TORCH_INCLUDE_DIRS})
target_compile_options(smd_fuzz_train_config PUBLIC ${TORCH_CXX_FLAGS})
target_link_libraries(smd_fuzz_train_config PUBLIC smd_fuzz_parsers)
smd_add_fuzzer(train_config_fuzzer train_config_fuzzer.cc LIBS smd_fuzz_train_config)

# The seed inputs (fuzz/corpus holds the committed copy; scripts/fuzz.sh writes fresh ones).
add_executable(make_seeds make_seeds.cc)
target_compile_options(make_seeds PRIVATE ${SMD_FUZZ_SANITIZE})
target_link_options(make_seeds PRIVATE ${SMD_FUZZ_SANITIZE})
target_link_libraries(make_seeds PRIVATE smd_fuzz_parsers)

include(model_fuzzers.cmake)
