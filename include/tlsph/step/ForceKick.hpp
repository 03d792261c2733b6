#pragma once
// The force, the second half kick and the next step's limit in one pass: the internal and
// hourglass forces (tlsph/step/TotalLagrangianForce.hpp), the contact force of this step (computed before,
// tlsph/Contact.hpp) and the body force; then v^n+1 = v^n+1/2 + dt/2 a^n+1 with the velocity
// constraints at t + dt, the work of the constraints and of the hourglass force accumulated per
// particle, and the CFL limit h / (c + |v|) of the new state (and the contact's 2 / omega).
// Each particle's limit goes to an array; tlsph/step/StepLimit.hpp reduces it with the step's
// problems (the step's one synchronisation). The force is a parallel_for so that it fills a GPU
// (a Kokkos 3.4 CUDA range reduction runs at most block-size blocks: 16k to 65k threads).
#include <tlsph/BodyModel.hpp>
#include <tlsph/step/ConstraintWork.hpp>
#include <tlsph/step/StepLimit.hpp>

#include <Kokkos_Core.hpp>

namespace tlsph
{
// Forces: f(i, f, fhg) gives particle i's internal and hourglass forces
// (tlsph/step/TotalLagrangianForce.hpp, or the updated Lagrangian one).
template <int Dim, class Forces, class MemorySpace>
struct ForceKick
{
    using Scalar = Kokkos::View<double*, MemorySpace>;
    using Vector = typename Views<MemorySpace>::Vector;
    Forces forces;
    Kokkos::View<BodyModel const*, MemorySpace> bodies;
    Kokkos::View<int const*, MemorySpace> body, constraint;
    typename Views<MemorySpace>::ConstVector prescribedV;
    Kokkos::View<double const*, MemorySpace> mass, h, rho, rho0, energy;
    Vector v, a, hourglassForce;
    Scalar externalWork, hourglassWork; // per particle, accumulated
    typename Views<MemorySpace>::ConstVector contactForce; // empty: no contact
    Kokkos::View<double const*, MemorySpace> contactSpringSum;
    Scalar stepLimit; // per owned particle: h / (c + |v|) of the new state, -1 not finite
    double dt = 0.0, halfDt = 0.0, ramp = 1.0;
    double bodyForce[3] = {0.0, 0.0, 0.0};
    bool kick = true; // false: the accelerations (and hourglass force) only, v and the limit untouched

    KOKKOS_INLINE_FUNCTION void operator()(int i) const
    {
        double f[Dim], fhg[Dim];
        forces(i, f, fhg);
        double const m = mass(i);
        int const mask = constraint(i);
        double power = 0.0, work = 0.0;
        for (int c = 0; c < Dim; ++c)
        {
            double acc = (f[c] + fhg[c]) / m + bodyForce[c];
            if (contactForce.extent(0) > 0)
                acc += contactForce(i, c) / m;
            a(i, c) = acc;
            // Trapezoidal in time with the mid-step velocity, as velocity Verlet's own work:
            // f^n+1 . v^n+1/2 alone drifts by -(dt/2) k v^2 per step for a spring.
            power += 0.5 * (hourglassForce(i, c) + fhg[c]) * v(i, c);
            hourglassForce(i, c) = fhg[c];
            if (!kick)
                continue;
            double const free = v(i, c) + halfDt * acc;
            if (mask & (1 << c))
            {
                double const target = prescribedV(i, c) * ramp;
                work += Impl::constraintWork(m, v(i, c), free, target);
                v(i, c) = target;
            }
            else
            {
                v(i, c) = free;
            }
        }
        if (!kick)
            return;
        hourglassWork(i) -= dt * power;
        externalWork(i) += work;
        double dtI = Impl::particleStepLimit(bodies, body, h, v, rho, rho0, energy, i);
        if (dtI > 0.0 && contactSpringSum.extent(0) > 0)
            dtI = Impl::contactStepLimit(contactSpringSum(i), dtI);
        stepLimit(i) = dtI;
    }
};
} // namespace tlsph
