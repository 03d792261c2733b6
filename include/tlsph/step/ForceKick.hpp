#pragma once
// The force, the second half kick and the next step's limit in one pass: the internal and
// hourglass forces (tlsph/step/TotalLagrangianForce.hpp), the contact force of this step (computed before,
// tlsph/Contact.hpp) and the body force; then v^n+1 = v^n+1/2 + dt/2 a^n+1 with the velocity
// constraints at t + dt, the work of the constraints and of the hourglass force accumulated per
// particle, and the CFL limit h / (c + |v|) of the new state (and the contact's 2 / omega).
// The caller reduces the limit (the step's one synchronisation). Work item 0 also reads (and
// clears) the first problem StepFlags holds and, if there is one, enters it as the limit
// `problemLimit` with the problem's key as its location: no finite state gives a negative limit
// below -1, so the one reduction carries both.
#include <tlsph/BodyModel.hpp>
#include <tlsph/step/StepFlags.hpp>

#include <Kokkos_Core.hpp>

namespace tlsph
{
namespace Impl
{
// The time-step limit of particle i (before the CFL factor): its own h / (c + |v|); -1 for a
// state that is not finite (that particle is reported).
template <class BodyView, class IntView, class ScalarView, class VectorView>
KOKKOS_INLINE_FUNCTION double particleStepLimit(BodyView const& bodies, IntView const& body, ScalarView const& h,
                                                VectorView const& v, ScalarView const& rho,
                                                ScalarView const& rho0, ScalarView const& energy, int i)
{
    Material const& mat = bodies(body(i)).material;
    double const ratio = rho(i) / rho0(i);
    double const c = mat.soundSpeed(ratio, rho0(i) * energy(i));
    double const speed = math::sqrt(v(i, 0) * v(i, 0) + v(i, 1) * v(i, 1) + v(i, 2) * v(i, 2));
    double dt = h(i) / (c + speed);
    return math::isfinite(dt) ? dt : -1.0;
}
// The contact's limit 2 / omega from the spring sum omega^2 of the last contact evaluation.
KOKKOS_INLINE_FUNCTION double contactStepLimit(double omega2, double limit)
{
    if (omega2 > 0.0)
    {
        double const dt = 2.0 / math::sqrt(omega2);
        return dt < limit ? dt : limit;
    }
    return limit;
}
} // namespace Impl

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
    StepFlags<MemorySpace> flags;
    double dt = 0.0, halfDt = 0.0, ramp = 1.0;
    double bodyForce[3] = {0.0, 0.0, 0.0};
    bool kick = true; // false: the accelerations (and hourglass force) only, v untouched

    static constexpr double problemLimit = -2.0;

    KOKKOS_INLINE_FUNCTION void operator()(int i, Kokkos::MinLoc<double, int>::value_type& limit) const
    {
        if (i == 0)
        {
            int const key = flags.takeProblem();
            if (key != StepFlags<MemorySpace>::none)
            {
                limit.val = problemLimit;
                limit.loc = key;
            }
        }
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
                work += m * (target - free) * target; // see tlsph/step/KickDrift.hpp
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
        if (dtI < limit.val && limit.val != problemLimit)
        {
            limit.val = dtI;
            limit.loc = i;
        }
    }
};
} // namespace tlsph
