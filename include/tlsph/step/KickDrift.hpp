#pragma once
// The first half of a velocity-Verlet step in one pass over the particles:
//   v^n+1/2 = v^n + dt/2 a^n, with the velocity constraints at t + dt/2,
//   x^n+1   = x^n + dt v^n+1/2,  u = x - X,
// with the work of the constraints and of the body force accumulated per particle (summed in a
// fixed order only when an energy balance is asked for). With contact, it also returns the
// largest squared move since the last contact search (the Verlet skin test), as a reduction.
#include <tlsph/Types.hpp>
#include <tlsph/step/ConstraintWork.hpp>
#include <tlsph/step/PackedPairSums.hpp>

#include <Kokkos_Core.hpp>

namespace tlsph
{
template <int Dim, class MemorySpace>
struct KickDrift
{
    typename Views<MemorySpace>::Vector v, x, u;
    typename Views<MemorySpace>::ConstVector a, X, prescribedV;
    Kokkos::View<double const*, MemorySpace> mass;
    Kokkos::View<int const*, MemorySpace> constraint;
    typename Views<MemorySpace>::Scalar externalWork;
    typename Views<MemorySpace>::ConstVector searchPositions; // contact: x at the last search
    // The packed pair loops' kinematics blocks (tlsph/step/PackedPairSums.hpp), written here for
    // the particles moved; null where the kinematics takes the portable loop.
    double* kinematicsBlocks = nullptr;
    int kinematicsChunkShift = 0;
    double dt = 0.0, halfDt = 0.0, ramp = 1.0;
    double bodyForce[3] = {0.0, 0.0, 0.0};

    KOKKOS_INLINE_FUNCTION void operator()(int i) const
    {
        double const m = mass(i);
        int const mask = constraint(i);
        double work = 0.0;
        for (int c = 0; c < Dim; ++c)
        {
            double const free = v(i, c) + halfDt * a(i, c);
            double vc = free;
            if (mask & (1 << c))
            {
                double const target = prescribedV(i, c) * ramp;
                work += Impl::constraintWork(m, v(i, c), free, target);
                vc = target;
            }
            v(i, c) = vc;
            x(i, c) += dt * vc;
            u(i, c) = x(i, c) - X(i, c);
            if (kinematicsBlocks != nullptr)
                storeKinematicsBlock(kinematicsBlocks, kinematicsChunkShift, i, c, X(i, c), u(i, c), vc);
            work += dt * m * bodyForce[c] * vc;
        }
        externalWork(i) += work;
    }

    KOKKOS_INLINE_FUNCTION void operator()(int i, double& maxMove2) const
    {
        (*this)(i);
        double d2 = 0.0;
        for (int c = 0; c < Dim; ++c)
            d2 += (x(i, c) - searchPositions(i, c)) * (x(i, c) - searchPositions(i, c));
        maxMove2 = d2 > maxMove2 ? d2 : maxMove2;
    }
};
} // namespace tlsph
