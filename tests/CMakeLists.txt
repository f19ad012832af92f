# One GoogleTest binary per layer folder (tests/<layer>/*_test.cc), each registered with
# CTest test by test. Linking against LibTorch is the slow step, so layers share a binary.
include(GoogleTest)
# The tests' HTTP client (scraping /metrics, querying Prometheus): Debian's cpp-httplib.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
file(GLOB SMD_TEST_LAYERS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(layer_dir ${SMD_TEST_LAYERS})
  if(NOT IS_DIRECTORY ${layer_dir})
    continue()
  endif()
  get_filename_component(layer ${layer_dir} NAME)
  file(GLOB layer_sources CONFIGURE_DEPENDS ${layer_dir}/*.cc)
  if(NOT layer_sources)
    continue()
  endif()
  add_executable(smd_${layer}_tests ${layer_sources})
  target_link_libraries(smd_${layer}_tests PRIVATE smd_core GTest::gtest GTest::gtest_main GTest::gmock)
  if(layer STREQUAL "server" OR layer STREQUAL "client")
    # Integration tests: a real smd-server process, called through the generated stubs
    # (server) or by the real smd-client binary (client).
    target_link_libraries(smd_${layer}_tests PRIVATE smd_server_lib PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
    target_compile_definitions(smd_${layer}_tests PRIVATE SMD_SERVER_BINARY="$<TARGET_FILE:smd-server>")
    add_dependencies(smd_${layer}_tests smd-server)
  endif()
  if(layer STREQUAL "client")
    target_link_libraries(smd_${layer}_tests PRIVATE smd_client_lib)
    target_compile_definitions(smd_${layer}_tests PRIVATE SMD_CLIENT_BINARY="$<TARGET_FILE:smd-client>")
    add_dependencies(smd_${layer}_tests smd-client)
  endif()
  if(layer STREQUAL "tools")
    # The smd command-line tool run as users run it.
    target_link_libraries(smd_${layer}_tests PRIVATE nlohmann_json::nlohmann_json)
    target_compile_definitions(smd_${layer}_tests PRIVATE SMD_BINARY="$<TARGET_FILE:smd>")
    add_dependencies(smd_${layer}_tests smd)
  endif()
  # Tests find ../shared/data through SMD_SHARED_DATA (set here, overridable at run time).
  target_compile_definitions(smd_${layer}_tests PRIVATE
    SMD_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(smd_${layer}_tests
    DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "SMD_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endforeach()
# The soak test's label "soak", set by a file CTest reads after the discovered tests.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/server/soak_labels.cmake)
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/cuda_labels.cmake)

# The containers for real (scripts/container-test.sh): the image from the Dockerfile, the
# server container, the Compose stack and its Prometheus. It runs with
# SMD_CONTAINER_TESTS=1, which scripts/test.sh sets in CI (exit status 77 counts as
# skipped). The longest test by far, so it starts first (COST) beside the others.
add_test(NAME Containers.ImageServerComposeAndPrometheus
         COMMAND ${PROJECT_SOURCE_DIR}/scripts/container-test.sh)
set_tests_properties(Containers.ImageServerComposeAndPrometheus PROPERTIES
  TIMEOUT 5400 SKIP_RETURN_CODE 77 COST 100000
  ENVIRONMENT "SMD_BUILD_DIR=${CMAKE_BINARY_DIR};SMD_UNDER_CTEST=1")
