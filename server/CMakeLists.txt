# smd-server and the generated smd.v1 API (also used by smd-client and the tests).
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
# Metrics: the registry and families (core) and the /metrics HTTP endpoint (pull), from
# Debian's prometheus-cpp-dev 1.0.1.
find_package(prometheus-cpp CONFIG REQUIRED)

# smd.v1 and the standard health protocol (typed health stubs for clients and tests).
set(SMD_PROTOS ${PROJECT_SOURCE_DIR}/proto/smd/v1/smd.proto
               ${PROJECT_SOURCE_DIR}/proto/grpc/health/v1/health.proto)
set(SMD_PROTO_OUT ${CMAKE_CURRENT_BINARY_DIR}/proto)
set(SMD_PROTO_SRCS ${SMD_PROTO_OUT}/smd/v1/smd.pb.cc ${SMD_PROTO_OUT}/smd/v1/smd.grpc.pb.cc
                   ${SMD_PROTO_OUT}/grpc/health/v1/health.pb.cc ${SMD_PROTO_OUT}/grpc/health/v1/health.grpc.pb.cc)
set(SMD_PROTO_HDRS ${SMD_PROTO_OUT}/smd/v1/smd.pb.h ${SMD_PROTO_OUT}/smd/v1/smd.grpc.pb.h
                   ${SMD_PROTO_OUT}/grpc/health/v1/health.pb.h ${SMD_PROTO_OUT}/grpc/health/v1/health.grpc.pb.h)
add_custom_command(
  OUTPUT ${SMD_PROTO_SRCS} ${SMD_PROTO_HDRS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SMD_PROTO_OUT}
  COMMAND protobuf::protoc
    --proto_path=${PROJECT_SOURCE_DIR}/proto
    --cpp_out=${SMD_PROTO_OUT}
    --grpc_out=${SMD_PROTO_OUT}
    --plugin=protoc-gen-grpc=$<TARGET_FILE:gRPC::grpc_cpp_plugin>
    ${SMD_PROTOS}
  DEPENDS ${SMD_PROTOS}
  COMMENT "protoc smd/v1/smd.proto grpc/health/v1/health.proto")
add_library(smd_proto STATIC ${SMD_PROTO_SRCS})
target_include_directories(smd_proto PUBLIC ${SMD_PROTO_OUT})
target_link_libraries(smd_proto PUBLIC gRPC::grpc++ protobuf::libprotobuf)

add_library(smd_server_lib STATIC
  auth.cc condition_encoder.cc denoiser.cc embedding_cache.cc logging.cc metrics_endpoint.cc motion_service.cc
  request_validation.cc scheduler.cc server_metrics.cc worker_pool.cc)
target_include_directories(smd_server_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(smd_server_lib PUBLIC smd_core smd_proto absl::synchronization prometheus-cpp::core PRIVATE prometheus-cpp::pull nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
# metrics_endpoint.cc raises civetweb's too-small thread stacks (see there); executables
# must export that pthread_attr_setstacksize so that libcivetweb binds to it.
target_link_options(smd_server_lib INTERFACE -Wl,--export-dynamic-symbol=pthread_attr_setstacksize)

add_executable(smd-server main.cc)
target_link_libraries(smd-server PRIVATE smd_server_lib gRPC::grpc++_reflection
  absl::flags absl::flags_parse absl::flags_usage absl::flags_reflection)
target_compile_definitions(smd-server PRIVATE SMD_VERSION="${PROJECT_VERSION}")
