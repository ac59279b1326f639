# RAC, the Robotic Assembly Controller.
# Layers (see README.md): rt/core -> io, nnc -> rt/cell. Every target is prefixed rac_
# (a target named "rt" would shadow the system's librt).
cmake_minimum_required(VERSION 3.25)
project(rac VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(RAC_BUILD_TESTS "Build the GoogleTest suites" ON)
option(RAC_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(RAC_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(RAC_KEEP_ASSERTS "Keep assert() in Release builds" OFF)
set(RAC_SANITIZE "" CACHE STRING "Sanitizer build: '', 'address' (ASan+UBSan) or 'thread' (TSan)")

include(cmake/RacWarnings.cmake)
include(cmake/RacDependencies.cmake)
include(cmake/RacVersion.cmake)
include(cmake/RacPrecompiledHeaders.cmake)
include(GNUInstallDirs)

add_subdirectory(cli)  # rac_cli: --version, exit codes, --help shared by every tool

add_subdirectory(rt/core)
add_subdirectory(nnc)
add_subdirectory(io)
add_subdirectory(rt/cell)

include(cmake/RacInstall.cmake)  # install rules, find_package(rac) export, the Debian package

if(RAC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RAC_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(RAC_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
# Every program that parses its command line with CLI11 reuses one precompiled header.
rac_add_program_pch()
