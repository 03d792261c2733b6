#pragma once
// Fenced, labelled timing of one phase of the solver into an accumulator; nothing (no fence, no
// wait for the device) when timings are off (SolverSettings::timePhases).
#include <tlsph/KokkosCompat.hpp>

#include <Kokkos_Core.hpp>
#include <Kokkos_Timer.hpp>

namespace tlsph
{
namespace Impl
{
// Fenced, labelled timing of one phase into an accumulator; nothing (no fence) when off.
template <class ExecutionSpace>
struct PhaseTimer
{
    double* sink;
    Kokkos::Timer timer;
    PhaseTimer(double& s, bool on) : sink(on ? &s : nullptr) {}
    ~PhaseTimer()
    {
        if (!sink)
            return;
        tlsph::fence(ExecutionSpace(), "tlsph::PhaseTimer");
        *sink += timer.seconds();
    }
};
} // namespace Impl
} // namespace tlsph
