# The model-bundle, evaluator and request fuzzers (included from fuzz/CMakeLists.txt). They need the
# networks, the body and the sampler: the loader, the archive wrapper, the request
# validator and what they call, compiled here with the same instrumentation as the parsers
# (about 25 more translation units, most with LibTorch headers), plus smd.v1's messages
# generated here so that the protobuf parsing code is instrumented too. LibTorch and
# libprotobuf themselves are not.
find_package(Protobuf REQUIRED)
set(SMD_FUZZ_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/proto)
add_custom_command(
  OUTPUT ${SMD_FUZZ_PROTO_OUT}/smd/v1/smd.pb.cc ${SMD_FUZZ_PROTO_OUT}/smd/v1/smd.pb.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SMD_FUZZ_PROTO_OUT}
  COMMAND protobuf::protoc --proto_path=${SMD_ROOT}/proto --cpp_out=${SMD_FUZZ_PROTO_OUT}
          ${SMD_ROOT}/proto/smd/v1/smd.proto
  DEPENDS ${SMD_ROOT}/proto/smd/v1/smd.proto
  COMMENT "protoc smd/v1/smd.proto (fuzz)")
add_library(smd_fuzz_model OBJECT
  ${SMD_ROOT}/core/model/model_bundle.cc
  ${SMD_ROOT}/core/model/module_arrays.cc
  ${SMD_ROOT}/core/model/dynamic_encoder.cc
  ${SMD_ROOT}/core/model/normalizer.cc
  ${SMD_ROOT}/core/model/shape_autoencoder.cc
  ${SMD_ROOT}/core/model/spectral_codec.cc
  ${SMD_ROOT}/core/model/stae.cc
  ${SMD_ROOT}/core/model/text_vocabulary.cc
  ${SMD_ROOT}/core/model/torchscript_text_encoder.cc
  ${SMD_ROOT}/core/text/inflection.cc
  ${SMD_ROOT}/core/text/prompt_check.cc
  ${SMD_ROOT}/core/text/prompt_mapper.cc
  ${SMD_ROOT}/core/text/wordnet.cc
  ${SMD_ROOT}/core/body/body_model.cc
  ${SMD_ROOT}/core/diffusion/guidance.cc
  ${SMD_ROOT}/core/diffusion/noise_schedule.cc
  ${SMD_ROOT}/core/diffusion/sampler.cc
  ${SMD_ROOT}/core/geometry/primitives.cc
  ${SMD_ROOT}/core/geometry/topology.cc
  ${SMD_ROOT}/core/motion/foot_contact.cc
  ${SMD_ROOT}/core/motion/foot_locking.cc
  ${SMD_ROOT}/core/motion/leg_ik.cc
  ${SMD_ROOT}/core/motion/mesh_motion.cc
  ${SMD_ROOT}/core/spectral/eigensolver.cc
  ${SMD_ROOT}/core/spectral/laplacian.cc
  ${SMD_ROOT}/core/spectral/spectral_basis.cc
  ${SMD_ROOT}/core/spectral/tensor_transform.cc
  ${SMD_ROOT}/core/spectral/transform.cc
  ${SMD_ROOT}/core/util/torch_status.cc
  ${SMD_ROOT}/core/eval/evaluator_file.cc
  ${SMD_ROOT}/core/eval/evaluator_networks.cc
  ${SMD_ROOT}/core/eval/motion_features.cc
  ${SMD_ROOT}/core/eval/embedding_metrics.cc
  ${SMD_ROOT}/server/request_validation.cc
  ${SMD_FUZZ_PROTO_OUT}/smd/v1/smd.pb.cc)
find_library(WORDNET_LIBRARY NAMES wordnet REQUIRED)
find_path(WORDNET_INCLUDE_DIR wn.h REQUIRED)
target_include_directories(smd_fuzz_model PUBLIC ${SMD_FUZZ_PROTO_OUT} ${WORDNET_INCLUDE_DIR})
target_compile_options(smd_fuzz_model PRIVATE ${SMD_FUZZ_INSTRUMENT})
target_link_libraries(smd_fuzz_model PUBLIC
  smd_fuzz_parsers
  Spectra::Spectra spdlog::spdlog ${TORCH_LIBRARIES} protobuf::libprotobuf
  ${LAPACKE_LIBRARY} ${BLAS_LIBRARIES} ${CMAKE_DL_LIBS} ${WORDNET_LIBRARY})
smd_add_fuzzer(model_bundle_fuzzer model_bundle_fuzzer.cc LIBS smd_fuzz_model)
smd_add_fuzzer(generate_request_fuzzer generate_request_fuzzer.cc LIBS smd_fuzz_model)
smd_add_fuzzer(evaluator_fuzzer evaluator_fuzzer.cc LIBS smd_fuzz_model)
target_compile_definitions(generate_request_fuzzer PRIVATE SMD_SOURCE_DIR="${SMD_ROOT}")
add_executable(make_model_seeds make_model_seeds.cc)
target_compile_options(make_model_seeds PRIVATE ${SMD_FUZZ_SANITIZE})
target_link_options(make_model_seeds PRIVATE ${SMD_FUZZ_SANITIZE})
target_link_libraries(make_model_seeds PRIVATE smd_fuzz_model smd_fuzz_parsers)
