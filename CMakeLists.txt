cmake_minimum_required(VERSION 3.25)
project(smd VERSION 0.1.0 LANGUAGES CXX)

# smd: Shape-conditioned Motion Diffusion. See README.md.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  # Numerical code is unusable at -O0; RelWithDebInfo keeps asserts off and symbols on.
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)
# LibTorch headers make every translation unit slow to compile: reuse objects across
# build directories and clean rebuilds when ccache is installed.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(SMD_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SMD_BUILD_BENCH "Build the Google Benchmark programs" ON)
# libFuzzer targets (fuzz/, with clang++): a build directory of its own that builds only
# them (scripts/fuzz.sh configures build-fuzz). Off: the gcc build is unchanged.
option(SMD_FUZZ "Build only the libFuzzer targets in fuzz/ (needs clang++)" OFF)

find_package(Torch REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(spectra REQUIRED)
find_package(absl REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(TinyGLTF REQUIRED)  # Debian's shared build of tinygltf (libtinygltf-dev)
find_package(BLAS REQUIRED)
find_library(LAPACKE_LIBRARY lapacke REQUIRED)

if(SMD_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

add_subdirectory(core)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(tools)

if(SMD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SMD_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
