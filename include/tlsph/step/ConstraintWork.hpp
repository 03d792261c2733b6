#pragma once
// The work a velocity constraint does on its particle in a half kick (tlsph/step/KickDrift.hpp,
// tlsph/step/ForceKick.hpp), booked as external work in the energy balance.
#include <Kokkos_Core.hpp>

namespace tlsph
{
namespace Impl
{
// The work of a velocity constraint in a half kick: the particle's velocity v becomes `target`
// where the forces alone would make it `free` = v + dt/2 a, an impulse m (target - free) in two
// parts:
// - m (target - v), the change of the prescribed velocity itself: an impulse does the work of its
//   mean velocity, the kinetic-energy jump 0.5 m (target^2 - v^2) (a piston that starts at full
//   speed puts 0.5 m v0^2 into each of its particles, not m v0^2);
// - m (v - free) = -m dt/2 a, which holds the particle against the other forces while it moves
//   at the prescribed velocity: its work is m (v - free) target. (The kinetic-energy jump of the
//   whole impulse, 0.5 m (target^2 - free^2), would miss the (dt a)^2 part of this one: 4.8 % of
//   the energy a piston puts into a bar.)
// While the prescribed velocity is steady (target == v) the first part is exactly 0.
KOKKOS_INLINE_FUNCTION double constraintWork(double m, double v, double free, double target)
{
    return 0.5 * m * (target * target - v * v) + m * (v - free) * target;
}
} // namespace Impl
} // namespace tlsph
