#pragma once
// The next step's limit before the CFL factor: per particle h / (c + |v|) (and the contact's
// 2 / omega), and the step's one reduction of it. The reduction's work item 0 also reads (and
// clears) the first problem StepFlags holds and, if there is one, enters it as the limit
// `problemLimit` with the problem's key as its location: no finite state gives a limit below
// -1, so the one reduction, the step's one wait for the host, carries both.
#include <tlsph/BodyModel.hpp>
#include <tlsph/KokkosCompat.hpp>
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

// The minimum of the limits of the owned particles, with its particle, or the step's problem.
template <class MemorySpace>
struct StepLimitReduction
{
    using value_type = Kokkos::MinLoc<double, int>::value_type;
    static constexpr double problemLimit = -2.0;

    Kokkos::View<double const*, MemorySpace> stepLimit;
    StepFlags<MemorySpace> flags;

    KOKKOS_INLINE_FUNCTION void operator()(int i, value_type& limit) const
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
        double const dtI = stepLimit(i);
        if (dtI < limit.val && limit.val != problemLimit)
        {
            limit.val = dtI;
            limit.loc = i;
        }
    }
};
} // namespace tlsph
