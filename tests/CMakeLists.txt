# Tests are written once against TEST_EXECSPACE / TEST_MEMSPACE in tst*.hpp headers and
# instantiated for every enabled host backend (Cabana's test-harness pattern). Host-only tests
# (parsers, I/O, the command) live in host_*.cpp and are built once.
file(GLOB TLSPH_BACKEND_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tst*.hpp)
file(GLOB TLSPH_HOST_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/host_*.cpp)

# A backend is an execution space and a memory space (a Kokkos::Device, so that classes templated
# on it run their kernels on this backend: HostSpace alone would default to OpenMP).
set(TLSPH_TEST_BACKENDS)
if(TLSPH_DEVICE_SHAPED_HOST)
  list(APPEND TLSPH_TEST_BACKENDS DeviceShaped)
  set(TLSPH_EXECSPACE_DeviceShaped Kokkos::OpenMP)
  set(TLSPH_MEMSPACE_DeviceShaped "Kokkos::Device<Kokkos::OpenMP, tlsph::DeviceShapedSpace>")
else()
  foreach(backend Serial OpenMP Cuda)
    string(TOUPPER ${backend} upper)
    if(Kokkos_ENABLE_${upper})
      list(APPEND TLSPH_TEST_BACKENDS ${backend})
      set(TLSPH_EXECSPACE_${backend} Kokkos::${backend})
      set(TLSPH_MEMSPACE_${backend} "Kokkos::Device<Kokkos::${backend}, Kokkos::${backend}::memory_space>")
    endif()
  endforeach()
endif()

# Every test job stops after this many seconds: a hang fails its job instead of holding CI to its
# limit (the slowest, unit_OpenMP_2thread, takes about a minute on the 2-core machine).
set(TLSPH_TEST_TIMEOUT 900 CACHE STRING "seconds after which a unit or host test job fails")
set(TLSPH_TEST_DATA_DIR ${PROJECT_SOURCE_DIR})
foreach(backend ${TLSPH_TEST_BACKENDS})
  set(sources ${CMAKE_CURRENT_SOURCE_DIR}/TestMain.cpp)
  foreach(header ${TLSPH_BACKEND_TESTS})
    get_filename_component(name ${header} NAME_WE)
    set(generated ${CMAKE_CURRENT_BINARY_DIR}/${backend}/${name}_${backend}.cpp)
    set(TEST_BACKEND ${backend})
    set(TEST_EXECSPACE ${TLSPH_EXECSPACE_${backend}})
    set(TEST_MEMSPACE ${TLSPH_MEMSPACE_${backend}})
    set(TEST_HEADER ${header})
    configure_file(${CMAKE_CURRENT_SOURCE_DIR}/BackendTest.cpp.in ${generated} @ONLY)
    list(APPEND sources ${generated})
  endforeach()
  add_executable(tlsph_tests_${backend} ${sources})
  target_include_directories(tlsph_tests_${backend} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # Kokkos Kernels: the independent implementations the tests compare with (BatchedLUInverse,
  # GradientOperator); the library itself does not use it.
  target_link_libraries(tlsph_tests_${backend} PRIVATE tlsph Kokkos::kokkoskernels GTest::gtest)
  target_compile_definitions(tlsph_tests_${backend} PRIVATE TLSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(tlsph_tests_${backend} PRIVATE ${TLSPH_WARNINGS})
endforeach()

foreach(backend ${TLSPH_TEST_BACKENDS})
  if(backend STREQUAL "OpenMP")
    foreach(threads 1 2)
      add_test(NAME unit_OpenMP_${threads}thread COMMAND tlsph_tests_OpenMP)
      set_tests_properties(unit_OpenMP_${threads}thread PROPERTIES
        ENVIRONMENT "OMP_NUM_THREADS=${threads};OMP_PROC_BIND=false;TLSPH_DETERMINISM_FILE=${CMAKE_CURRENT_BINARY_DIR}/determinism_${threads}.txt"
        LABELS unit TIMEOUT ${TLSPH_TEST_TIMEOUT})
      if(threads EQUAL 2)
        set_tests_properties(unit_OpenMP_${threads}thread PROPERTIES RUN_SERIAL TRUE)
      endif()
    endforeach()
  else()
    add_test(NAME unit_${backend} COMMAND tlsph_tests_${backend})
    # 2 threads each: with PROCESSORS 2, `ctest -j 2` runs it alone (two such jobs on 2 cores spin
    # in each other's OpenMP barriers: 157 s instead of 30 s, once over 7 minutes).
    set_tests_properties(unit_${backend} PROPERTIES LABELS unit PROCESSORS 2 TIMEOUT ${TLSPH_TEST_TIMEOUT}
      ENVIRONMENT "OMP_NUM_THREADS=2;OMP_PROC_BIND=false")
  endif()
endforeach()

# Determinism across thread counts: the 1- and 2-thread runs record bitwise hashes of their
# results; they must match exactly.
if("OpenMP" IN_LIST TLSPH_TEST_BACKENDS)
  add_test(NAME determinism_OpenMP_1_vs_2_threads
    COMMAND ${CMAKE_COMMAND} -DA=${CMAKE_CURRENT_BINARY_DIR}/determinism_1.txt
            -DB=${CMAKE_CURRENT_BINARY_DIR}/determinism_2.txt -P ${CMAKE_CURRENT_SOURCE_DIR}/CompareDeterminism.cmake)
  set_tests_properties(determinism_OpenMP_1_vs_2_threads PROPERTIES
    DEPENDS "unit_OpenMP_1thread;unit_OpenMP_2thread" LABELS unit)
endif()

if(TLSPH_HOST_TESTS)
  add_executable(tlsph_host_tests ${CMAKE_CURRENT_SOURCE_DIR}/TestMain.cpp ${TLSPH_HOST_TESTS})
  target_include_directories(tlsph_host_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(tlsph_host_tests PRIVATE tlsph GTest::gtest yaml-cpp fmt::fmt hdf5::hdf5)
  target_compile_definitions(tlsph_host_tests PRIVATE TLSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TLSPH_BINARY_DIR="${PROJECT_BINARY_DIR}" TLSPH_EXE="$<TARGET_FILE:tlsph_app>")
  if(TLSPH_HAVE_MPI) # the command under mpirun (signals)
    target_compile_definitions(tlsph_host_tests PRIVATE TLSPH_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
  target_compile_options(tlsph_host_tests PRIVATE ${TLSPH_WARNINGS})
  add_test(NAME host COMMAND tlsph_host_tests)
  set_tests_properties(host PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;OMP_PROC_BIND=false" LABELS unit PROCESSORS 2
    TIMEOUT ${TLSPH_TEST_TIMEOUT})
endif()

# The halo exchange and the solver under MPI: mpirun with 2 and 3 ranks (3 oversubscribe a
# 2-core machine).
# Open MPI refuses root without OMPI_ALLOW_RUN_AS_ROOT (CI containers run as root).
if(TLSPH_HAVE_MPI)
  add_executable(tlsph_mpi_tests ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_main.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_halo.cpp ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_solver.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_run.cpp ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_files.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/mpi/mpi_case_particles.cpp)
  target_include_directories(tlsph_mpi_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(tlsph_mpi_tests PRIVATE TLSPH_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  target_link_libraries(tlsph_mpi_tests PRIVATE tlsph GTest::gtest hdf5::hdf5)
  target_compile_options(tlsph_mpi_tests PRIVATE ${TLSPH_WARNINGS})
  foreach(ranks 2 3)
    add_test(NAME mpi_${ranks}ranks
      COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} ${MPIEXEC_PREFLAGS}
              $<TARGET_FILE:tlsph_mpi_tests> ${MPIEXEC_POSTFLAGS})
    set_tests_properties(mpi_${ranks}ranks PROPERTIES LABELS unit PROCESSORS 2 TIMEOUT 300
      ENVIRONMENT "OMP_NUM_THREADS=1;OMP_PROC_BIND=false;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  endforeach()
  # The 3-rank job continues a checkpoint of the 2-rank job (MpiRun.ACheckpointOfAnotherRankCount...):
  # a fixture, so that `ctest -R mpi_3ranks` runs the 2-rank job first and a failed 2-rank job
  # leaves the 3-rank job not run (a failure), not skipped.
  set_tests_properties(mpi_2ranks PROPERTIES FIXTURES_SETUP mpi_checkpoint_of_two_ranks)
  set_tests_properties(mpi_3ranks PROPERTIES FIXTURES_REQUIRED mpi_checkpoint_of_two_ranks)
endif()

if(NOT TLSPH_DEVICE_SHAPED_HOST) # the main build's job
  add_subdirectory(consumer)

  # Every View of rank 2 or more names its layout (a GPU's default differs from the host's).
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME view_layouts COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_view_layouts.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(view_layouts PROPERTIES LABELS unit)
  # Every kernel of the step launches light-weight (no constant-memory launch with a host wait on CUDA).
  add_test(NAME step_launches COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_step_launches.py ${PROJECT_SOURCE_DIR})
  set_tests_properties(step_launches PROPERTIES LABELS unit)

  # Compile-only check of every source against Kokkos 4.5.1 (+ Kokkos Kernels 4.5.1) and Kokkos 5.2.2
  # headers (scripts/check-kokkos-compat.sh); 77 = those headers could not be fetched (no network).
  add_test(NAME kokkos_compat_check COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-kokkos-compat.sh)
  set_tests_properties(kokkos_compat_check PROPERTIES LABELS compat PROCESSORS 2 TIMEOUT 1200
    SKIP_RETURN_CODE 77)
endif()
