cmake_minimum_required(VERSION 3.25)
# C is required: Debian's VTK config needs MPI's C target.
project(UAVMapFusion VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "RTK-aligned, uncertainty-aware multi-session UAV LiDAR mapping")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(UMF_WARNINGS_AS_ERRORS "Treat compiler warnings in project code as errors" OFF)
option(UMF_BUILD_GUI "Build the Qt6 widgets, application layer and GUI executable" ON)
option(UMF_BUILD_BENCHMARKS "Build the Google Benchmark targets (the ci preset turns them on)" OFF)
option(UMF_BUILD_TESTS "Build the Qt Test suites" ON)
option(UMF_BUILD_FUZZERS "Build only the libFuzzer targets of the readers (clang)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(UmfDependencies)   # order matters: Qt6 first, PCL without VTK, then VTK
include(UmfWarnings)
add_custom_target(check_layout ALL
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/check_layout.cmake
  COMMENT "Checking the core / widgets / ui layout rules" VERBATIM)

if(UMF_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
  return()
endif()

add_subdirectory(core)
if(UMF_BUILD_GUI)
  add_subdirectory(widgets)
  add_subdirectory(ui)
endif()
add_subdirectory(app)

if(UMF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(packaging/CPackConfig.cmake)
