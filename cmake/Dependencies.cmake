# Every dependency of DESIGN.md, found from Debian packages (see BUILD-NOTES.md).
find_package(MPI REQUIRED COMPONENTS C CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(toml11 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(PkgConfig REQUIRED)

# PETSc: pkg-config only; its .pc lacks the MPI include path, so MPI is linked beside it.
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
add_library(ignis::petsc INTERFACE IMPORTED)
target_link_libraries(ignis::petsc INTERFACE PkgConfig::PETSC MPI::MPI_C MPI::MPI_CXX)

# p4est and libsc: headers in /usr/include, no pkg-config or CMake config.
find_path(P4EST_INCLUDE_DIR p4est.h REQUIRED)
find_library(P4EST_LIBRARY p4est REQUIRED)
find_library(SC_LIBRARY sc REQUIRED)
add_library(ignis::p4est INTERFACE IMPORTED)
target_include_directories(ignis::p4est INTERFACE ${P4EST_INCLUDE_DIR})
target_link_libraries(ignis::p4est INTERFACE ${P4EST_LIBRARY} ${SC_LIBRARY} MPI::MPI_C)

# HDF5 built with MPI (Debian's openmpi flavour).
set(HDF5_PREFER_PARALLEL TRUE)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "ignis needs the parallel HDF5 (libhdf5-openmpi-dev)")
endif()
add_library(ignis::hdf5 INTERFACE IMPORTED)
target_include_directories(ignis::hdf5 INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(ignis::hdf5 INTERFACE ${HDF5_LIBRARIES} MPI::MPI_C)
target_compile_definitions(ignis::hdf5 INTERFACE ${HDF5_DEFINITIONS})
