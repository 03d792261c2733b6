#pragma once
// The particles' state at t = 0, from their reference positions X, masses and densities rho0:
//   x = X, u = 0, F = I, rho = rho0, T = the body's room temperature, and
//   V0 = m / rho0, or in an axisymmetric body (masses per radian, rho0 R A) V0 = m / (rho0 R), the
//   area A of the (r, z) plane;
// and the displacement u = x - X of particles whose x was set elsewhere (the halo's, received).
#include <tlsph/BodyModel.hpp>
#include <tlsph/ParticleSet.hpp>
#include <tlsph/step/StepLaunch.hpp>

#include <Kokkos_Core.hpp>

namespace tlsph
{
// The reference state of particles [0, count); returns the first particle whose body index has no
// model in `bodies` (-1: none).
template <class MemorySpace>
int initializeReferenceState(ParticleSet<MemorySpace> const& p, Kokkos::View<BodyModel*, MemorySpace> const& bodies,
                             int count, bool axisymmetric)
{
    using exec = typename MemorySpace::execution_space;
    auto X = p.X;
    auto x = p.x;
    auto u = p.u;
    auto F = p.F;
    auto rho = p.rho;
    auto rho0 = p.rho0;
    auto mass = p.mass;
    auto V0 = p.volume0;
    auto T = p.temperature;
    auto body = p.body;
    int const numBodies = int(bodies.extent(0));
    int badBody = -1;
    Kokkos::parallel_reduce(
        "tlsph::Solver::setup::reference", Kokkos::RangePolicy<exec>(exec(), 0, count),
        KOKKOS_LAMBDA(int i, int& bad) {
            for (int d = 0; d < 3; ++d)
            {
                x(i, d) = X(i, d);
                u(i, d) = 0.0;
                for (int e = 0; e < 3; ++e)
                    F(i, d, e) = d == e ? 1.0 : 0.0;
            }
            int const b = body(i);
            if (b < 0 || b >= numBodies)
            {
                bad = i;
                return;
            }
            rho(i) = rho0(i);
            V0(i) = axisymmetric ? mass(i) / (rho0(i) * X(i, 0)) : mass(i) / rho0(i);
            T(i) = bodies(b).material.roomTemperature;
        },
        Kokkos::Max<int>(badBody));
    return badBody;
}

// The first of particles [0, count) on or across the axis, X_r <= 0 (count: none), for
// axisymmetric bodies.
template <class MemorySpace>
int firstParticleOnAxis(ParticleSet<MemorySpace> const& p, int count)
{
    using exec = typename MemorySpace::execution_space;
    auto X = p.X;
    int onAxis = count;
    Kokkos::parallel_reduce(
        "tlsph::Solver::setup::axis", Kokkos::RangePolicy<exec>(exec(), 0, count),
        KOKKOS_LAMBDA(int i, int& first) {
            if (!(X(i, 0) > 0.0) && i < first)
                first = i;
        },
        Kokkos::Min<int>(onAxis));
    return onAxis;
}

// The largest smoothing length of particles [0, count).
template <class MemorySpace>
double largestSmoothingLength(ParticleSet<MemorySpace> const& p, int count)
{
    using exec = typename MemorySpace::execution_space;
    double maxH = 0.0;
    auto h = p.h;
    Kokkos::parallel_reduce(
        "tlsph::Solver::setup::maxH", Kokkos::RangePolicy<exec>(exec(), 0, count),
        KOKKOS_LAMBDA(int i, double& m) { m = h(i) > m ? h(i) : m; }, Kokkos::Max<double>(maxH));
    return maxH;
}

// u = x - X for particles [begin, end), with the bits of the owner's kick-drift.
template <class MemorySpace>
void formDisplacement(ParticleSet<MemorySpace> const& p, int begin, int end)
{
    using exec = typename MemorySpace::execution_space;
    auto x = p.x;
    auto X = p.X;
    auto u = p.u;
    stepFor(
        "tlsph::Solver::haloDisplacement", exec(), begin, end, KOKKOS_LAMBDA(int i) {
            for (int c = 0; c < 3; ++c)
                u(i, c) = x(i, c) - X(i, c);
        });
}
} // namespace tlsph
