#pragma once
// The few places where the Kokkos API differs between 3.4 and 4.x/5.x, and nothing else.
//  - math functions: Kokkos::Experimental:: in 3.4-3.6, Kokkos:: from 3.7 on;
//  - ExecutionSpace::concurrency(): static in 3.x, an instance call in 4.x/5.x;
//  - initialisation with a thread count: InitArguments in 3.x, InitializationSettings from 3.7;
//  - Kokkos 5 needs C++20 (handled in CMakeLists.txt).
//  - atomics: Kokkos::atomic_increment/atomic_decrement are deprecated in 4.x and gone in 5, while
//    atomic_inc/atomic_dec do not exist in 3.4: write Kokkos::atomic_add(p, 1) / atomic_sub(p, 1).
//  - fences: named, and seen by Kokkos Tools, from 3.5 on; 3.4's call no Tools callback.
// scripts/check-kokkos-compat.sh compile-checks all sources against Kokkos 4.5.1 and 5.2.2.
#include <Kokkos_Core.hpp>

#include <string>

namespace tlsph
{
namespace math
{
#if KOKKOS_VERSION >= 30700
#define TLSPH_KOKKOS_MATH Kokkos
#else
#define TLSPH_KOKKOS_MATH Kokkos::Experimental
#endif
KOKKOS_INLINE_FUNCTION double sqrt(double x) { return TLSPH_KOKKOS_MATH::sqrt(x); }
KOKKOS_INLINE_FUNCTION double cbrt(double x) { return TLSPH_KOKKOS_MATH::cbrt(x); }
KOKKOS_INLINE_FUNCTION double exp(double x) { return TLSPH_KOKKOS_MATH::exp(x); }
KOKKOS_INLINE_FUNCTION double log(double x) { return TLSPH_KOKKOS_MATH::log(x); }
KOKKOS_INLINE_FUNCTION double pow(double x, double y) { return TLSPH_KOKKOS_MATH::pow(x, y); }
KOKKOS_INLINE_FUNCTION double fabs(double x) { return TLSPH_KOKKOS_MATH::fabs(x); }
KOKKOS_INLINE_FUNCTION double floor(double x) { return TLSPH_KOKKOS_MATH::floor(x); }
KOKKOS_INLINE_FUNCTION double sin(double x) { return TLSPH_KOKKOS_MATH::sin(x); }
KOKKOS_INLINE_FUNCTION double cos(double x) { return TLSPH_KOKKOS_MATH::cos(x); }
KOKKOS_INLINE_FUNCTION double atan2(double y, double x) { return TLSPH_KOKKOS_MATH::atan2(y, x); }
KOKKOS_INLINE_FUNCTION bool isfinite(double x) { return x - x == 0.0; }
#undef TLSPH_KOKKOS_MATH
} // namespace math

// Number of threads (or concurrent work items) of an execution space instance.
template <class ExecutionSpace>
int concurrency(ExecutionSpace const& space)
{
    return space.concurrency(); // static in 3.x, callable on an instance in every version
}

// Initialises Kokkos with `threads` host threads (0: Kokkos' default / OMP_NUM_THREADS).
inline void initializeKokkos(int threads)
{
#if KOKKOS_VERSION >= 30700
    Kokkos::InitializationSettings settings;
    if (threads > 0)
        settings.set_num_threads(threads);
    Kokkos::initialize(settings);
#else
    Kokkos::InitArguments args;
    if (threads > 0)
        args.num_threads = threads;
    Kokkos::initialize(args);
#endif
}

// A fence of one execution space instance that Kokkos Tools see (perf/counters counts them):
// from Kokkos 3.5 on a named fence (kokkosp_begin_fence); on 3.4, whose fences call no Tools
// callback, also the profile event "tlsph::fence:<label>".
template <class ExecutionSpace>
void fence(ExecutionSpace const& space, std::string const& label)
{
#if KOKKOS_VERSION >= 30500
    space.fence(label);
#else
    Kokkos::Profiling::markEvent("tlsph::fence:" + label);
    space.fence();
#endif
}

inline std::string kokkosVersionString()
{
    int const v = KOKKOS_VERSION;
    return std::to_string(v / 10000) + "." + std::to_string((v / 100) % 100) + "." +
           std::to_string(v % 100);
}
} // namespace tlsph
