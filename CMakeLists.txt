cmake_minimum_required(VERSION 3.20)
project(soilunit VERSION 0.1.0 LANGUAGES CXX)

# Release by default: every timing in BENCHMARKS.md is a Release build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SOILUNIT_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SOILUNIT_NATIVE "Compile for the build machine's CPU (-march=native)" OFF)
set(SOILUNIT_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined or thread")

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
# MPI campaigns where OpenMPI's headers are installed (libopenmpi-dev);
# without them the binary runs campaigns in one process and refuses to be
# launched as several ranks (cli/mpi_campaign.hpp).
option(SOILUNIT_MPI "Build MPI campaigns if MPI is found" ON)
if(SOILUNIT_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  message(STATUS "soilunit: MPI campaigns (MPI ${MPI_CXX_VERSION})")
else()
  message(STATUS "soilunit: no MPI found: campaigns run in one process")
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
# No FMA contraction: the serial and the threaded force paths must round
# identically, so results are bit-identical whatever OMP_NUM_THREADS is.
add_compile_options(-ffp-contract=off)
# No errno from the math library (nothing reads it): std::sqrt becomes one
# instruction instead of an instruction, a test and a call for negative input.
# Results are unchanged bit for bit.
add_compile_options(-fno-math-errno)
if(SOILUNIT_NATIVE)
  add_compile_options(-march=native)
endif()
if(SOILUNIT_SANITIZE)
  add_compile_options(-fsanitize=${SOILUNIT_SANITIZE} -fno-omit-frame-pointer -O1 -g)
  add_link_options(-fsanitize=${SOILUNIT_SANITIZE})
endif()

# Version and commit in one object file (soilunit_version), so a commit does
# not recompile the project; the commit header is refreshed at every build
# (scripts/git_commit.cmake), not only at configure time.
set(SOILUNIT_COMMIT_HEADER ${CMAKE_BINARY_DIR}/generated/git_commit.inc)
add_custom_target(soilunit_git_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${SOILUNIT_COMMIT_HEADER}
          -P ${CMAKE_SOURCE_DIR}/scripts/git_commit.cmake
  BYPRODUCTS ${SOILUNIT_COMMIT_HEADER}
  COMMENT "Recording the git commit")
add_library(soilunit_version STATIC engine/core/version.cpp)
add_dependencies(soilunit_version soilunit_git_commit)
target_include_directories(soilunit_version PUBLIC ${CMAKE_SOURCE_DIR}/engine
                           PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(soilunit_version PRIVATE SOILUNIT_VERSION="${PROJECT_VERSION}")
set_target_properties(soilunit_version PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Layers, lowest first: the engine (no NLopt, no SQLite), the library, the
# calibrator, and the command line above them all (docs/architecture.md).
add_subdirectory(engine)
add_subdirectory(library_db)
add_subdirectory(calibrator)
add_subdirectory(cli)

if(SOILUNIT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
