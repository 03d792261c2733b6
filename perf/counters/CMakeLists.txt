# The launch / fence / allocation / copy counter, a Kokkos Tools library (no link to Kokkos).
add_library(tlsph_kokkos_counters SHARED KokkosCounters.cpp)
set_target_properties(tlsph_kokkos_counters PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/..)
target_compile_options(tlsph_kokkos_counters PRIVATE ${TLSPH_WARNINGS})
