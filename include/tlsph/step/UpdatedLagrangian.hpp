#pragma once
// Conventional (updated Lagrangian) SPH on the same particles, for comparison with the total
// Lagrangian form: the gradients g_IJ come from the current positions (recomputed every step
// with the body's correction), the velocity gradient L = - sum_J V_J (v_J - v_I) (outer) g_IJ
// with V_J = m_J / rho_J advances F^n+1 = F^n + dt L F^n, and the force is the symmetric
// f_I = - sum_J m_I m_J (sigma_I / rho_I^2 + sigma_J / rho_J^2) g_IJ.
#include <tlsph/SmallMatrix.hpp>
#include <tlsph/step/StepFlags.hpp>
#include <tlsph/step/StressUpdate.hpp>

#include <Kokkos_Core.hpp>

namespace tlsph
{
template <class MemorySpace>
struct UpdatedLagrangianKinematicsStress
{
    Kokkos::View<PairIndex const*, MemorySpace> offsets;
    Kokkos::View<LocalIndex const*, MemorySpace> indices;
    typename Views<MemorySpace>::ConstVector g;
    typename Views<MemorySpace>::ConstVector v;
    // V_J = m_J / rho_J at the start of the step (the list rebuild): the stress update of this
    // kernel writes rho, so reading rho(j) here would race with row j's update.
    Kokkos::View<double const*, MemorySpace> volume;
    typename Views<MemorySpace>::Tensor F;
    ParticleStress<MemorySpace> stress;
    StepFlags<MemorySpace> flags;
    double dt = 0.0;

    KOKKOS_INLINE_FUNCTION void operator()(int i) const
    {
        Mat3 Gd; // sum of V (dv) x g
        for (PairIndex p = offsets(i); p < offsets(i + 1); ++p)
        {
            int const j = indices(p);
            double const vol = volume(j);
            for (int a = 0; a < 3; ++a)
            {
                double const dv = vol * (v(j, a) - v(i, a));
                for (int b = 0; b < 3; ++b)
                    Gd(a, b) += dv * g(p, b);
            }
        }
        Mat3 const L = -1.0 * Gd; // velocity gradient in the current configuration
        Mat3 const Fo = loadTensor(F, i);
        Mat3 const Fn = Fo + dt * (L * Fo);
        finishParticleStep(i, Fo, Fn, L, true, dt, F, stress, flags);
    }
};

// The force of particle i (tlsph/step/ForceKick.hpp calls it for updated Lagrangian bodies).
template <class MemorySpace>
struct UpdatedLagrangianForce
{
    Kokkos::View<PairIndex const*, MemorySpace> offsets;
    Kokkos::View<LocalIndex const*, MemorySpace> indices;
    typename Views<MemorySpace>::ConstVector g;
    typename Views<MemorySpace>::ConstTensor P; // holds sigma for updated Lagrangian bodies
    Kokkos::View<double const*, MemorySpace> mass, rho;

    KOKKOS_INLINE_FUNCTION void operator()(int i, double f[3]) const
    {
        Mat3 const Pi = loadTensor(P, i);
        double const ri2 = rho(i) * rho(i);
        for (int c = 0; c < 3; ++c)
            f[c] = 0.0;
        for (PairIndex p = offsets(i); p < offsets(i + 1); ++p)
        {
            int const j = indices(p);
            if (j == i)
                continue;
            double const rj2 = rho(j) * rho(j);
            for (int c = 0; c < 3; ++c)
                for (int b = 0; b < 3; ++b)
                    f[c] -= mass(i) * mass(j) * (Pi(c, b) / ri2 + P(j, c, b) / rj2) * g(p, b);
        }
    }
};
} // namespace tlsph
