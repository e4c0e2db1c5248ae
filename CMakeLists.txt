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
set(HFX_WARNINGS -Wall -Wextra -Wno-unused-parameter)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND HFX_WARNINGS -Wno-restrict)
endif()
if(HFX_WERROR)
  list(APPEND HFX_WARNINGS -Werror)
endif()

# Sanitizer builds in folders of their own (scripts/sanitize.sh): "address,undefined" (ASan
# and UBSan, every finding fatal) or "thread" (TSan). Every target of the tree is instrumented.
set(HFX_SANITIZE "" CACHE STRING "Sanitizers for the whole build: address,undefined or thread (empty: none)")
# The libFuzzer targets (fuzz/, docs/robustness.md): clang only, the whole tree instrumented
# for coverage, ASan and UBSan; the command, the tests, benchmarks and add-on are not built.
option(HFX_FUZZ "Build the libFuzzer targets in fuzz/ (clang; a build folder of its own)" OFF)
if(HFX_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "HFX_FUZZ needs clang: cmake -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ ...")
  endif()
  set(HFX_BUILD_TESTS OFF)
  set(HFX_BUILD_BENCH OFF)
  set(HFX_SANITIZE "address,undefined")
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(HFX_SANITIZE)
  # vptr is left out: the libraries hide their symbols (libhfx.so, the CLI module), so a
  # class's type_info can exist once per library and UBSan's dynamic type check would
  # report calls that are correct.
  # -g1: line tables, all a report's file:line stack needs (full -g takes half as long again to
  # compile the OpenVDB files, and more memory).
  add_compile_options(-fsanitize=${HFX_SANITIZE} -fno-sanitize=vptr -fno-sanitize-recover=all -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${HFX_SANITIZE} -fno-sanitize=vptr)
  if(HFX_SANITIZE MATCHES "thread")
    add_compile_options("$<$<COMPILE_LANGUAGE:CXX>:SHELL:-include ${CMAKE_SOURCE_DIR}/cmake/tsan_openvdb_templates.h>")
  endif()
endif()

# Where the conformance corpus and benchmark inputs live (beside the project).
set(HFX_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "The shared folder with corpus/ and bench/")

add_subdirectory(core)
add_subdirectory(colorspaces)
add_subdirectory(plugins/povray)
if(NOT HFX_FUZZ)
  add_subdirectory(cli)
endif()
if(HFX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# After enable_testing(): the plugins register their own test binaries.
add_subdirectory(plugins/vdb_export)
add_subdirectory(plugins/mesh)
add_subdirectory(capi)
if(HFX_FUZZ)
  add_subdirectory(fuzz)
else()
  add_subdirectory(plugins/blender_addon)
endif()
if(HFX_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# Shared libraries, install rules, find_package(hfx), hfx.pc and the Debian package.
include(cmake/HfxInstall.cmake)
