cmake_minimum_required(VERSION 3.20)
project(ignis LANGUAGES C CXX VERSION 0.1.0)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(IGNIS_NATIVE "Tune for this CPU (-march=native)" OFF)
option(IGNIS_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(IGNIS_WITH_MPI_TESTS "Register tests that start several MPI ranks" ON)
option(IGNIS_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(IGNIS_NATIVE)
  add_compile_options(-march=native)
endif()
if(IGNIS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(cmake/Dependencies.cmake)

# particles/: the SPH discretisation, header-only templates on the dimension.
add_library(ignis_particles INTERFACE)
target_include_directories(ignis_particles INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(ignis_particles INTERFACE Eigen3::Eigen OpenMP::OpenMP_CXX)

# src/materials: pure functions of state.
add_library(ignis_materials STATIC
  src/materials/eos.cpp
  src/materials/hugoniot.cpp
  src/materials/ignition_growth.cpp
  src/materials/detonation.cpp
  src/materials/explosives.cpp
  src/materials/strength.cpp)
target_include_directories(ignis_materials PUBLIC ${PROJECT_SOURCE_DIR})

# src/verification: exact solutions the tests and benchmarks compare against.
add_library(ignis_verification STATIC
  src/verification/riemann.cpp
  src/verification/sedov.cpp)
target_include_directories(ignis_verification PUBLIC ${PROJECT_SOURCE_DIR})

# grid/ and coupling/: p4est and PETSc live only here.
add_library(ignis_grid STATIC grid/p4est_session.cpp grid/forest_1d.cpp grid/forest_p4est.cpp
  grid/forest_p8est.cpp grid/partition_p4est.cpp grid/partition_p8est.cpp)
target_include_directories(ignis_grid PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ignis_grid PUBLIC ignis::p4est MPI::MPI_C)
# p4est's headers and grid/partition.hpp include mpi.h; its C++ bindings would need
# libmpi_cxx (for every target that includes them).
target_compile_definitions(ignis_grid PUBLIC OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)

add_library(ignis_coupling STATIC coupling/petsc_context.cpp coupling/h_field.cpp)
target_include_directories(ignis_coupling PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ignis_coupling PUBLIC ignis::petsc MPI::MPI_C)

# src/: deck, scenes, driver, output, diagnostics.
add_library(ignis_core STATIC
  src/deck/schema.cpp
  src/deck/deck.cpp
  src/deck/config.cpp
  src/scene/flyer_scene.cpp
  src/scene/reaction.cpp
  src/scene/material_table.cpp
  src/driver/run.cpp
  src/driver/progress.cpp
  src/driver/interrupt.cpp
  src/driver/estimate.cpp
  src/driver/checkpoint.cpp
  src/driver/sweep.cpp
  src/io/json.cpp
  src/io/archive.cpp
  src/io/run_directory.cpp
  src/io/snapshot.cpp
  src/io/summary.cpp
  src/diagnostics/gauges.cpp
  src/diagnostics/compare.cpp)
target_include_directories(ignis_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(ignis_core PUBLIC ignis_materials ignis_particles ignis_grid ignis_coupling
  toml11::toml11 fmt::fmt ignis::hdf5 MPI::MPI_C)

add_executable(ignis src/main.cpp)
target_link_libraries(ignis PRIVATE ignis_core CLI11::CLI11)

enable_testing()
add_subdirectory(tests)
if(IGNIS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
