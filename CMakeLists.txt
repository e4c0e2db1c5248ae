cmake_minimum_required(VERSION 3.25)
project(hfx VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(HFX_WERROR "Treat warnings as errors" OFF)
option(HFX_BUILD_TESTS "Build the tests" ON)
option(HFX_BUILD_BENCH "Build the benchmarks" ON)

# -Wrestrict: GCC 12 reports false positives inside std::string (GCC bug 105329).
set(HFX_WARNINGS -Wall -Wextra -Wno-unused-parameter -Wno-restrict)
if(HFX_WERROR)
  list(APPEND HFX_WARNINGS -Werror)
endif()

# Where the conformance corpus and benchmark inputs live (beside the project).
set(HFX_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "The shared folder with corpus/ and bench/")

add_subdirectory(core)
add_subdirectory(colorspaces)
add_subdirectory(plugins/povray)
add_subdirectory(cli)
if(HFX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# After enable_testing(): the plugins register their own test binaries.
add_subdirectory(plugins/vdb_export)
add_subdirectory(plugins/mesh)
add_subdirectory(capi)
add_subdirectory(plugins/blender_addon)
if(HFX_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# Shared libraries, install rules, find_package(hfx), hfx.pc and the Debian package.
include(cmake/HfxInstall.cmake)
