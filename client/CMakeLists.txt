# smd-client and its library (the tests and benchmarks use the library directly).
add_library(smd_client_lib STATIC
  call_status.cc connection.cc load_test.cc motion_call.cc motion_request.cc progress_bar.cc)
target_include_directories(smd_client_lib PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(smd_client_lib PUBLIC smd_core smd_proto PRIVATE nlohmann_json::nlohmann_json)

add_executable(smd-client main.cc generate_command.cc info_command.cc bench_command.cc)
target_link_libraries(smd-client PRIVATE smd_client_lib CLI11::CLI11 nlohmann_json::nlohmann_json)
