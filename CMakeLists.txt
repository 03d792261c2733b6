cmake_minimum_required(VERSION 3.16)
project(tlsph VERSION 0.1.0 LANGUAGES C CXX)

option(TLSPH_ENABLE_TESTS "Build the unit and regression tests" ON)
option(TLSPH_ENABLE_PERF "Build the perf harness" ON)
option(TLSPH_ENABLE_APP "Build the tlsph command-line program" ON)
# -march=native for host builds: the pair loops gain about 20 % from AVX2/FMA (perf/README.md).
# Off for binaries that must run on other CPUs than the one that builds them.
option(TLSPH_NATIVE_ARCH "Compile host code for this machine's CPU (-march=native)" ON)
# MPI (Open MPI from Debian's libopenmpi-dev; any MPI 3): the halo exchange of many-rank runs
# (include/tlsph/HaloExchange.hpp) and its tests under mpirun. Used when found.
option(TLSPH_ENABLE_MPI "Use MPI when it is found" ON)
# The test command sets this: a machine without MPI (or with a serial HDF5) then fails to
# configure instead of passing without the many-rank tests.
option(TLSPH_REQUIRE_MPI "Fail the configuration when MPI with a parallel HDF5 is not found" OFF)
# A host build that takes every choice of the CUDA build but the hardware (include/tlsph/MemorySpaces.hpp):
# the step's data in a memory space of its own whose mirrors are copies, LayoutLeft Views where a
# GPU gives them, the GPU's defaults, and a stop where host code reads device memory or a copy
# would throw on a GPU. Its tests are the unit suite on that space and the host case tests.
option(TLSPH_DEVICE_SHAPED_HOST "Host build with the device's rules (tests of the GPU's code path)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Kokkos_ROOT (or CMAKE_PREFIX_PATH) points at a Kokkos install; Kokkos Kernels is looked for
# beside it unless KokkosKernels_ROOT says otherwise.
if(DEFINED Kokkos_ROOT AND NOT DEFINED KokkosKernels_ROOT)
  set(KokkosKernels_ROOT ${Kokkos_ROOT})
endif()
cmake_policy(SET CMP0074 NEW)
find_package(Kokkos REQUIRED)
find_package(KokkosKernels REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
# Many ranks need MPI and a parallel HDF5 (Debian: libhdf5-openmpi-dev, beside the serial
# libhdf5-dev): every rank writes its rows of each frame and checkpoint through MPI-IO.
set(TLSPH_HAVE_MPI OFF)
if(TLSPH_ENABLE_MPI)
  find_package(MPI COMPONENTS C CXX)
  if(MPI_CXX_FOUND)
    set(HDF5_PREFER_PARALLEL TRUE)
  endif()
endif()
find_package(HDF5 REQUIRED COMPONENTS C)
if(MPI_CXX_FOUND)
  if(HDF5_IS_PARALLEL)
    set(TLSPH_HAVE_MPI ON)
  else()
    message(WARNING "tlsph: MPI found, but HDF5 (${HDF5_C_LIBRARIES}) is serial: many-rank runs "
                    "need a parallel HDF5 (Debian: libhdf5-openmpi-dev). Building without MPI.")
  endif()
endif()
message(STATUS "tlsph: MPI ${TLSPH_HAVE_MPI}")
if(TLSPH_REQUIRE_MPI AND NOT TLSPH_HAVE_MPI)
  message(FATAL_ERROR "tlsph: TLSPH_REQUIRE_MPI is on, but MPI with a parallel HDF5 was not found "
                      "(Debian: libopenmpi-dev libhdf5-openmpi-dev; scripts/install-deps.sh installs them)")
endif()

if(TLSPH_DEVICE_SHAPED_HOST)
  if(Kokkos_ENABLE_CUDA OR NOT Kokkos_ENABLE_OPENMP OR Kokkos_VERSION VERSION_GREATER_EQUAL 4.0)
    message(FATAL_ERROR "tlsph: TLSPH_DEVICE_SHAPED_HOST needs a host Kokkos 3.x with OpenMP "
                        "(it builds on Kokkos::Experimental::LogicalMemorySpace); this one is "
                        "${Kokkos_VERSION} with ${Kokkos_DEVICES}")
  endif()
  set(TLSPH_HAVE_MPI OFF) # the device-shaped job runs one rank
  set(TLSPH_ENABLE_PERF OFF)
endif()

# Kokkos 5 requires C++20; Kokkos 3.4/4.x are used with C++17.
if(Kokkos_VERSION VERSION_GREATER_EQUAL 5.0)
  set(TLSPH_CXX_STANDARD 20)
else()
  set(TLSPH_CXX_STANDARD 17)
endif()
set(CMAKE_CXX_STANDARD ${TLSPH_CXX_STANDARD})
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

set(TLSPH_WARNINGS -Wall -Wextra)
if(Kokkos_ENABLE_CUDA)
  set(TLSPH_WARNINGS)
endif()
if(TLSPH_NATIVE_ARCH AND NOT Kokkos_ENABLE_CUDA AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-march=native)
endif()

include(GNUInstallDirs)
add_subdirectory(src)
if(TLSPH_ENABLE_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(TLSPH_ENABLE_PERF)
  add_subdirectory(perf)
endif()

# ---------------------------------------------------------------- install / package config
include(CMakePackageConfigHelpers)
install(DIRECTORY include/tlsph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES scripts/plot_timeseries.py scripts/plot_particles.py DESTINATION ${CMAKE_INSTALL_DATADIR}/tlsph)
install(EXPORT tlsphTargets NAMESPACE tlsph:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tlsph)
configure_package_config_file(cmake/tlsphConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tlsphConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tlsph)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tlsphConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tlsphConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/tlsphConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tlsph)
