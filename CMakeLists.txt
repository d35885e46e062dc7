# designate: video designation of manipulation targets (see README.md, docs/architecture.md).
cmake_minimum_required(VERSION 3.25)
# C as well as CXX: PCL's CMake config loads VTK, whose MPI target needs MPI's C component.
project(designate VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(DESIGNATE_WERROR "Treat warnings in our own targets as errors" OFF)
option(DESIGNATE_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(DESIGNATE_BUILD_TESTS "Build the tests" ON)
option(DESIGNATE_BUILD_BENCHMARKS "Build benchmarks/ (no test runs them)" ON)
option(DESIGNATE_FUZZ "Build tests/fuzz as libFuzzer targets (clang; tests/fuzz/run.sh)" OFF)
option(DESIGNATE_TSAN "Build with ThreadSanitizer (clang; tests/tsan.sh)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # Paths relative to the checkout and the working directory left out of the hash, so that two
  # clones of the project (a developer's and CI's) share the cache.
  set(ccache_launcher ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CMAKE_SOURCE_DIR} CCACHE_NOHASHDIR=1
      ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${ccache_launcher})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${ccache_launcher})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")

if(DESIGNATE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Under ASan, Eigen stops trusting malloc's 16-byte alignment and switches to its own aligned
  # allocator, which cannot free memory that Debian's PCL (built without ASan, trusting malloc)
  # allocated for Eigen-aligned containers (point clouds, voxel centre lists), and vice versa.
  # Keep the release build's allocation scheme so both sides agree.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

if(DESIGNATE_TSAN)
  # Our code only: Debian's libraries are not instrumented, so a race inside them goes unseen,
  # and our own locks are std::mutex underneath (libs/common/mutex.h), which TSan follows.
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

if(DESIGNATE_FUZZ)
  # Coverage for libFuzzer in every library a target reaches; the targets add the fuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")
include(DesignateTargets)

find_package(Threads REQUIRED)
find_package(absl CONFIG REQUIRED)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)
find_package(Eigen3 3.4 CONFIG REQUIRED)
find_package(urdfdom CONFIG REQUIRED)
find_package(console_bridge CONFIG REQUIRED)
find_package(yaml-cpp CONFIG REQUIRED)
find_package(spdlog CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

add_subdirectory(proto)
add_subdirectory(libs)
add_subdirectory(hardware_gateway)
add_subdirectory(services)
add_subdirectory(client)

if(DESIGNATE_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DESIGNATE_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
