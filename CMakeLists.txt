cmake_minimum_required(VERSION 3.25)
project(imbrt VERSION 0.1.0 LANGUAGES C CXX)
include(GNUInstallDirs)  # install layout (cmake/install.cmake), named by the install interface of targets

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(IMBRT_BUILD_HOST "Build host tools (imb CLI), targets and tests" ON)
option(IMBRT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(IMBRT_BUILD_BENCH "Build Google Benchmark programs" ON)
option(IMBRT_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(IMBRT_SANITIZED "Sanitizer build (tests that count allocations adapt)" OFF)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

# Host builds target a fixed x86-64 level, never the build machine's CPU, so a
# binary and its results are the same on every CPU of that level
# (docs/portability.md). `native` is for the opt-in benchmark preset only.
set(IMBRT_X86_LEVEL "x86-64-v3" CACHE STRING "x86-64 ISA level of host builds: x86-64-v2, x86-64-v3 or native")
if(NOT CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_compile_options(-march=${IMBRT_X86_LEVEL})
endif()

# core/ is header-only templates; the include root is the repository root so
# that every include names its layer: "core/...", "hal/...".
add_library(imbrt_core INTERFACE)
target_include_directories(imbrt_core INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(imbrt_core INTERFACE Eigen3::Eigen)
target_compile_definitions(imbrt_core INTERFACE EIGEN_NO_IO)

add_library(imbrt_hal INTERFACE)
target_link_libraries(imbrt_hal INTERFACE imbrt_core)

# Our own targets compile with IMBRT_WARNINGS; third-party headers come in as
# system includes (imported targets), so their noise is not ours. CI turns
# warnings in our code into errors: the host presets (Release and sanitizer) set IMBRT_WERROR.
option(IMBRT_WERROR "Treat warnings in imbrt's own targets as errors" OFF)
set(IMBRT_WARNINGS -Wall -Wextra -Wpedantic)
# GCC 12's libstdc++ raises a false -Wrestrict inside std::string's operator+
# (`"text" + std::string`) once inlined at -O2 and above (GCC bug 105651, fixed
# in GCC 13): noise from a system header that no include-site pragma can reach.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND IMBRT_WARNINGS -Wno-restrict)
endif()
# Under the sanitizers GCC 12 raises false -Wmaybe-uninitialized inside
# libstdc++'s std::function/std::regex (the instrumentation hides the
# initialisation from the optimiser); the Release build keeps the warning.
if(IMBRT_SANITIZED AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND IMBRT_WARNINGS -Wno-maybe-uninitialized)
endif()
if(IMBRT_WERROR)
  list(APPEND IMBRT_WARNINGS -Werror)
endif()

# Bare-metal cross build (toolchains/arm-none-eabi-*.cmake): only core/ and the
# firmware images that run it under QEMU.
if(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_NAME STREQUAL "Generic")
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)  # NDEBUG: no assert() on the target
  endif()
  enable_testing()
  add_subdirectory(targets/mps2)
  return()
endif()

# Cross build for aarch64 Linux (toolchains/aarch64-linux-gnu.cmake): the
# core/ tests, the golden vectors and a closed-loop episode, run under
# qemu-aarch64 by ctest. GoogleTest is built for the target from Debian's sources.
if(CMAKE_CROSSCOMPILING AND CMAKE_SYSTEM_NAME STREQUAL "Linux")
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
  endif()
  enable_testing()
  set(BUILD_GMOCK OFF CACHE BOOL "" FORCE)
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL SYSTEM)
  if(NOT TARGET GTest::gtest_main)
    add_library(GTest::gtest_main ALIAS gtest_main)
  endif()
  include(GoogleTest)
  add_subdirectory(tests/core)
  add_subdirectory(tests/embedded)
  return()
endif()

# Ed25519 and SHA-512 for signed deploys (core/signature/verify_image.hpp):
# Debian's libsodium-dev on the host (the firmware compiles the same
# library's sources: cmake/libsodium_verify.cmake).
find_path(IMBRT_SODIUM_INCLUDE_DIR sodium.h REQUIRED)
find_library(IMBRT_SODIUM_LIBRARY sodium REQUIRED)
add_library(imbrt_sodium INTERFACE)
target_include_directories(imbrt_sodium SYSTEM INTERFACE ${IMBRT_SODIUM_INCLUDE_DIR})
target_link_libraries(imbrt_sodium INTERFACE ${IMBRT_SODIUM_LIBRARY})

if(IMBRT_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()

if(IMBRT_BUILD_HOST)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json REQUIRED)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
  # ONNX models (imb blob import / export-onnx): libonnx-dev's generated classes.
  find_package(Protobuf REQUIRED)
  find_package(ONNX CONFIG REQUIRED)
  add_subdirectory(tools)
  add_subdirectory(targets)
  include(cmake/install.cmake)  # cmake --install: the package a project with its own plant uses
  if(IMBRT_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    add_subdirectory(tests)
  endif()
  if(IMBRT_BUILD_BENCH)
    find_package(benchmark REQUIRED)
    add_subdirectory(bench)
  endif()
endif()
