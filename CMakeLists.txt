cmake_minimum_required(VERSION 3.25)
project(asmv VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ASMV_BUILD_TESTS "Build the tests" ON)
option(ASMV_BUILD_BENCHMARKS "Build the benchmarks" ON)
# libFuzzer targets of the parsers (tests/fuzz, tools/fuzz.sh): needs clang; everything is
# built with -fsanitize=fuzzer-no-link,address,undefined.
option(ASMV_FUZZ "Build the fuzzing targets (clang)" OFF)
# AddressSanitizer and UBSan on every target, any undefined behaviour fatal (.ci/run).
option(ASMV_SANITIZE "Build with AddressSanitizer and UBSan" OFF)

# Results must be bit-identical across runs and thread counts: no fused multiply-add
# contraction, no fast-math anywhere.
set(ASMV_COMPILE_OPTIONS -Wall -Wextra -Wpedantic -ffp-contract=off)

if(ASMV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ASMV_FUZZ needs clang (CXX=clang++): libFuzzer is part of clang")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ASMV_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET gmpxx)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
find_package(assimp REQUIRED CONFIG)
find_package(urdfdom REQUIRED)
# Rendering: libOSMesa alone (never OpenGL::GL as well: frames come out black), opened at
# run time by sim/render/osmesa; its headers are found here.
pkg_check_modules(OSMESA REQUIRED osmesa)
find_package(PNG REQUIRED)
# The MPI driver of `asmv validate` (tools/mpi_run): built when Open MPI's development files
# are found, unless -DASMV_WITH_MPI=OFF; nothing else links MPI.
# Its C API from C++ (MPI_CXX_SKIP_MPICXX: not the deprecated C++ bindings).
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
option(ASMV_WITH_MPI "Build the MPI driver (mpirun -n N asmv validate)" ${MPI_CXX_FOUND})
if(ASMV_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "ASMV_WITH_MPI is ON but MPI was not found (Debian: libopenmpi-dev)")
endif()

# asmv_add_library(NAME SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
# Defines asmv_NAME with the alias asmv::NAME, includes rooted at the repository.
function(asmv_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(asmv_${name} STATIC ${ARG_SOURCES})
  add_library(asmv::${name} ALIAS asmv_${name})
  target_include_directories(asmv_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(asmv_${name} PRIVATE ${ASMV_COMPILE_OPTIONS})
  target_link_libraries(asmv_${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
endfunction()

add_subdirectory(tools/base)
add_subdirectory(planner)
add_subdirectory(parts)
add_subdirectory(robots)
add_subdirectory(sim)
add_subdirectory(tools)

if(ASMV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
elseif(ASMV_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
