cmake_minimum_required(VERSION 3.18)
project(chopper_vdb VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CHOPPER_BUILD_TESTS "Build the Catch2 test suite" ON)
option(CHOPPER_FUZZ "Build only the libFuzzer targets (needs clang; see tools/fuzz.sh)" OFF)
set(CHOPPER_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# Put every executable at the top of the build tree: build/chopper-vdb.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

if(CHOPPER_SANITIZE)
  # Every report is fatal (UBSan would print and go on: a test, or a run, could pass with it).
  add_compile_options(-fsanitize=${CHOPPER_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g1)
  add_link_options(-fsanitize=${CHOPPER_SANITIZE})
endif()

if(CHOPPER_FUZZ)
  find_package(Boost REQUIRED COMPONENTS program_options)
  find_package(Eigen3 REQUIRED NO_MODULE)
  find_package(TBB REQUIRED)  # tools/chopper-vdb/common_options (--threads)
  enable_testing()
  add_subdirectory(tests/fuzz)
  return()
endif()

list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)
find_package(TBB REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Boost REQUIRED COMPONENTS program_options)
find_package(nlohmann_json REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIB3MF REQUIRED IMPORTED_TARGET lib3MF)

# Warnings for our own code only; third-party headers are SYSTEM.
add_library(chopper_warnings INTERFACE)
target_compile_options(chopper_warnings INTERFACE -Wall -Wextra)

add_subdirectory(vdb_ops)
add_subdirectory(fem)
add_subdirectory(src)
add_subdirectory(tools)

if(CHOPPER_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
