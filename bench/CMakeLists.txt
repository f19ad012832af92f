# Benchmarks: speed, never correctness (that is tests/). Figures go in docs/PERFORMANCE.md.
file(GLOB SMD_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(source ${SMD_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(smd_${name} ${source})
  target_link_libraries(smd_${name} PRIVATE smd_core benchmark::benchmark)
  target_compile_definitions(smd_${name} PRIVATE SMD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
# The server benchmark drives a real smd-server process through the generated stubs.
target_link_libraries(smd_server_bench PRIVATE smd_proto absl::flags absl::flags_parse)
target_compile_definitions(smd_server_bench PRIVATE SMD_SERVER_BINARY="$<TARGET_FILE:smd-server>")
add_dependencies(smd_server_bench smd-server)
