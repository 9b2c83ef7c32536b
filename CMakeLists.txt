cmake_minimum_required(VERSION 3.20)
project(inflate VERSION 0.1 LANGUAGES C CXX)

# Research code: verification is built and run in Release unless asked otherwise.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# ---- dependencies (Debian 12 packages; README says why each is here) ----
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(GSL REQUIRED)
find_package(SUNDIALS REQUIRED)
find_package(deal.II 9.4 REQUIRED HINTS /usr/share/cmake/deal.II)
# OpenMPI (libopenmpi-dev, deal.II's MPI): mpirun for the distributed FE run (MPIEXEC_EXECUTABLE).
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(Boost 1.74 REQUIRED COMPONENTS unit_test_framework)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Python3 REQUIRED COMPONENTS Interpreter)
find_package(OpenMP REQUIRED COMPONENTS CXX)  # the kernels' threads (mechanics/parallel.hpp)
find_package(CGAL REQUIRED)  # exact triangle-triangle intersection of folded meshes
# dxflib ships no CMake config on Debian.
find_path(DXFLIB_INCLUDE_DIR dl_dxf.h PATH_SUFFIXES dxflib REQUIRED)
find_library(DXFLIB_LIBRARY dxflib REQUIRED)
add_library(dxflib_api INTERFACE)
target_include_directories(dxflib_api SYSTEM INTERFACE ${DXFLIB_INCLUDE_DIR})
target_link_libraries(dxflib_api INTERFACE ${DXFLIB_LIBRARY})
# gmsh ships no CMake config on Debian.
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
add_library(gmsh_api INTERFACE)
target_include_directories(gmsh_api SYSTEM INTERFACE ${GMSH_INCLUDE_DIR})
target_link_libraries(gmsh_api INTERFACE ${GMSH_LIBRARY})

# Debian's python3-matplotlib/meshio/ezdxf live in the system interpreter, not in a pyenv.
find_program(INFLATE_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT INFLATE_PYTHON)
  set(INFLATE_PYTHON ${Python3_EXECUTABLE})
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)

enable_testing()

# ---- sanitizers and fuzzing (README "Fuzzing and sanitizers") ----
# INFLATE_SANITIZERS (scripts/setup.sh turns it on): a second build of the same sources by clang
# in build/sanitized (ExternalProject, built by `cmake --build build`), with AddressSanitizer,
# UndefinedBehaviorSanitizer and libFuzzer's coverage: sanitized copies of the unit tests and of
# `inflate`, and the libFuzzer targets of fuzz/. Its ctest entries (asan_*, fuzz_*) are
# registered here, in the one build that ctest runs. The deal.II code (fem_reference) and the
# verification cases are not recompiled: the sanitized build links this build's Release
# libraries of them (uninstrumented), see cmake/sanitized_build.cmake.
option(INFLATE_SANITIZERS "also build ASan+UBSan copies of the unit tests and inflate, and the libFuzzer targets (clang, build/sanitized)" OFF)
# Internal: set only for the sanitized build, to the outer build whose libraries it links.
set(INFLATE_OUTER_BUILD "" CACHE PATH "internal: the build whose fem_reference and verification libraries the sanitized build links")
if(INFLATE_OUTER_BUILD)
  include(cmake/sanitized_build.cmake)
  return()
endif()

add_subdirectory(geometry)
add_subdirectory(gas)
add_subdirectory(contact)
add_subdirectory(mechanics)
add_subdirectory(springmass)
add_subdirectory(fem_reference)
add_subdirectory(apps)
add_subdirectory(verification)
add_subdirectory(tests)
add_subdirectory(bench)
if(INFLATE_SANITIZERS)
  include(cmake/sanitizers.cmake)
endif()
