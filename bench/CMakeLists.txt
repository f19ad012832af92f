# Benchmarks: speed, never correctness (that is tests/). Figures go in docs/PERFORMANCE.md.
file(GLOB SMD_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(source ${SMD_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(smd_${name} ${source})
  target_link_libraries(smd_${name} PRIVATE smd_core benchmark::benchmark)
  target_compile_definitions(smd_${name} PRIVATE SMD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
