cmake_minimum_required(VERSION 3.25)
project(stirdem VERSION 0.4.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(STIRDEM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(STIRDEM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(STIRDEM_BUILD_FUZZ "Build the libFuzzer targets (clang; the fuzz preset)" OFF)
option(STIRDEM_MPI "Share a sweep's points out over MPI ranks when MPI is found (Open MPI)" ON)

# Every dependency is a Debian package (scripts/install-deps.sh); nothing is downloaded.
find_package(OpenMP REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fmt REQUIRED)
find_package(ZLIB REQUIRED)
find_package(assimp REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# Python 3 runs the layer check (scripts/check_layers.py) and draws the figures.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# MPI is optional: without it `stirdem sweep` runs its points as local processes only.
if(STIRDEM_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
# libcsv (Debian libcsv-dev) ships no CMake package.
find_path(CSV_INCLUDE_DIR csv.h REQUIRED)
find_library(CSV_LIBRARY csv REQUIRED)

option(STIRDEM_WERROR "Treat warnings in stirdem's own code as errors (CI)" OFF)
add_library(stirdem_warnings INTERFACE)
target_compile_options(stirdem_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(STIRDEM_WERROR)
  target_compile_options(stirdem_warnings INTERFACE -Werror)
endif()
# GCC 12 at -O3 reports std::string assignments from literals as overlapping memcpy
# (false positive, GCC bug 105329); the check stays on for other compilers.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(stirdem_warnings INTERFACE -Wno-restrict)
endif()

add_subdirectory(src)

if(STIRDEM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(STIRDEM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

if(STIRDEM_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
