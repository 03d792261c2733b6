# The fuzz targets: libFuzzer with AddressSanitizer and UndefinedBehaviorSanitizer, a project of
# its own that scripts/fuzz.sh configures with clang against the same Kokkos as the main build.
# Only the readers' sources are compiled (no solver is built, no MPI): what a case file, a
# particle file, a mesh file or a checkpoint from someone else reaches.
cmake_minimum_required(VERSION 3.20)
project(tlsph_fuzz LANGUAGES C CXX) # C: FindHDF5 compiles a C test
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "tlsph_fuzz needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

find_package(Kokkos REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
set(HDF5_PREFER_PARALLEL FALSE)
find_package(HDF5 REQUIRED COMPONENTS C)

get_filename_component(TOP ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
set(READERS AtomicFile CaseBuild CaseModel CaseParticles CaseReader CaseSize CaseSolverTypes Checkpoint Correction Decomposition Material
    MaterialLibrary MemoryLimit MeshFill MeshFormats MeshSelfIntersection NumberText OutputHdf5 OutputManifest RunRanks
    SmoothingKernel TriangleMesh)
list(TRANSFORM READERS PREPEND ${TOP}/src/)
list(TRANSFORM READERS APPEND .cpp)

set(SANITIZE -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_library(tlsph_readers STATIC ${READERS})
target_include_directories(tlsph_readers PUBLIC ${TOP}/include ${TOP}/src)
target_link_libraries(tlsph_readers PUBLIC Kokkos::kokkos yaml-cpp fmt::fmt hdf5::hdf5)
target_compile_options(tlsph_readers PUBLIC -g -O1 -fsanitize=fuzzer-no-link ${SANITIZE})

foreach(target case_file particle_file mesh_file checkpoint_file)
  add_executable(fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE tlsph_readers)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer ${SANITIZE})
endforeach()
