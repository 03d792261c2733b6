#pragma once
// tlsph::Solver's accounts (included by tlsph/Solver.hpp): the bytes every view holds, the
// counters a checkpoint keeps, and the energy and momentum balances, summed in a fixed order
// (the same bits at any thread count); on many ranks, each rank's sum is added over the ranks
// (the same to rounding: the per-rank sums are in another order than one rank's).
#include <tlsph/Solver.hpp>

namespace tlsph
{
template <class MemorySpace>
double Solver<MemorySpace>::allocatedBytes() const
{
    auto b = [](auto const& v) { return double(v.span()) * sizeof(typename std::decay_t<decltype(v)>::value_type); };
    double total = 0.0;
    Particles::forEachField([&](char const*, auto const& v) { total += b(v); }, p_);
    total += reference_.allocatedBytes() + breaking_.allocatedBytes() + packed_.allocatedBytes() + b(bodies_);
    total += works_.allocatedBytes() + b(stepLimit_) + b(flags_.values);
    total += b(ghosts_.source) + b(ghosts_.reflection) + b(ghosts_.centre) + b(ghosts_.ghostOf);
    return total + contact_.allocatedBytes();
}

template <class MemorySpace>
SolverCounters Solver<MemorySpace>::counters() const
{
    auto works = works_.sums(sum2_, p_.numOwned);
    ranks_.sum(works.data(), 2);
    // The limiting particle is a local index: on many ranks it is not one a checkpoint can keep.
    return {time_, dt_, firstDt_, step_, works[0], works[1], dtNextValid_ ? dtNext_ : 0.0,
            dtNextValid_ && !ranks_.distributed() ? dtNextParticle_ : -1};
}

template <class MemorySpace>
void Solver<MemorySpace>::restoreCounters(SolverCounters const& c)
{
    time_ = c.time;
    dt_ = c.dt;
    firstDt_ = c.firstDt;
    step_ = c.step;
    restoredCounters_ = c;
    countersRestored_ = true;
    dtNext_ = c.nextStepLimit;
    // A local index of the run that wrote it: on many ranks (or from a many-rank run) unknown.
    dtNextParticle_ = ranks_.distributed() ? -1 : c.nextStepParticle;
    dtNextValid_ = c.nextStepLimit != 0.0;
}

template <class MemorySpace>
EnergyBalance Solver<MemorySpace>::energy() const
{
    auto v = p_.v;
    auto mass = p_.mass;
    auto e = p_.energy;
    auto vw = p_.viscousWork;
    auto sums = sum3_(
        "tlsph::Solver::energy", p_.numOwned, KOKKOS_LAMBDA(long i, double* s) {
            s[0] += 0.5 * mass(i) * (v(i, 0) * v(i, 0) + v(i, 1) * v(i, 1) + v(i, 2) * v(i, 2));
            s[1] += mass(i) * e(i);
            s[2] += vw(i);
        });
    ranks_.sum(sums.data(), 3);
    SolverCounters const c = counters();
    EnergyBalance b;
    b.kinetic = sums[0];
    b.internal = sums[1];
    b.viscous = sums[2];
    b.hourglass = c.hourglassWork;
    b.external = c.externalWork;
    double contact[2] = {contact_.potentialEnergy(), contact_.frictionWork()};
    if (contact_.active())
        ranks_.sum(contact, 2);
    b.contact = contact[0];
    b.friction = contact[1];
    if (breaking_.cohesive().active())
    {
        b.fracture = breaking_.cohesive().fractureWorkSum(sum2_, p_.numOwned);
        ranks_.sum(&b.fracture, 1);
    }
    return b;
}

template <class MemorySpace>
MomentumBalance Solver<MemorySpace>::momentum() const
{
    auto v = p_.v;
    auto x = p_.x;
    auto mass = p_.mass;
    MomentumBalance m;
    auto sums = sum6_(
        "tlsph::Solver::momentum", p_.numOwned, KOKKOS_LAMBDA(long i, double* s) {
            double const mi = mass(i);
            s[0] += mi * v(i, 0);
            s[1] += mi * v(i, 1);
            s[2] += mi * v(i, 2);
            s[3] += mi * (x(i, 1) * v(i, 2) - x(i, 2) * v(i, 1));
            s[4] += mi * (x(i, 2) * v(i, 0) - x(i, 0) * v(i, 2));
            s[5] += mi * (x(i, 0) * v(i, 1) - x(i, 1) * v(i, 0));
        });
    ranks_.sum(sums.data(), 6);
    for (int d = 0; d < 3; ++d)
    {
        m.linear[d] = sums[d];
        m.angular[d] = sums[3 + d];
    }
    return m;
}
} // namespace tlsph
