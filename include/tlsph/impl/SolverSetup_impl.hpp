#pragma once
// tlsph::Solver's set-up (included by tlsph/Solver.hpp): the checks of the case, the bodies'
// models on the device, the reference state, the mirror particles, and the modules in their
// order: the reference list and its corrections, the pre-cracks and cohesive pairs, the packed
// pair loops, contact; then the first forces.
#include <tlsph/BodySetupError.hpp>
#include <tlsph/Solver.hpp>
#include <tlsph/impl/PhaseTimer.hpp>
#include <tlsph/solver/ReferenceState.hpp>

#include <algorithm>
#include <stdexcept>
#include <type_traits>

namespace tlsph
{
template <class MemorySpace>
Solver<MemorySpace>::Solver(Particles particles, std::vector<BodyModel> const& bodies,
                            SolverSettings const& settings, RankHalo const& halo)
    : p_(particles), ranks_(halo), bodiesHost_(bodies), settings_(settings)
{
    if (halo.particles != p_.numGhost || halo.rows > halo.particles)
        throw std::invalid_argument("tlsph::Solver: the particle set holds " + std::to_string(p_.numGhost) +
                                    " particles after its owned ones, the halo " + std::to_string(halo.particles) +
                                    " (" + std::to_string(halo.rows) + " with rows)");
    setup();
}

template <class MemorySpace>
void Solver<MemorySpace>::setup()
{
    execution_space space;
    int const n = p_.numOwned;
    // The owned particles and the halo (many ranks): every one gets its reference state.
    int const sources = p_.numTotal();
    numRows_ = n + ranks_.halo().rows;
    int const dim = settings_.dim;
    if (dim < 1 || dim > 3)
        throw std::invalid_argument("tlsph::Solver: the dimension must be 1, 2 or 3, not " + std::to_string(dim));
    if (p_.dim != dim)
        throw std::invalid_argument("tlsph::Solver: particle set is " + std::to_string(p_.dim) +
                                    "D but the settings say " + std::to_string(dim) + "D");
    if (bodiesHost_.empty())
        throw std::invalid_argument("tlsph::Solver: no body models");
    int numUL = 0;
    bool anyPairFailure = false;
    anyHourglass_ = false;
    for (auto const& b : bodiesHost_)
    {
        numUL += b.formulation == Formulation::UpdatedLagrangian;
        anyHourglass_ = anyHourglass_ || b.hourglass > 0.0;
        anyPairFailure = anyPairFailure || b.pairFailure.active();
    }
    if (numUL != 0 && numUL != int(bodiesHost_.size()))
        throw std::invalid_argument("tlsph::Solver: total and updated Lagrangian bodies cannot be mixed");
    bool const updatedLagrangian = numUL > 0;
    if (ranks_.distributed() && updatedLagrangian)
        throw std::invalid_argument("tlsph::Solver: updated Lagrangian bodies cannot run on many ranks yet (run "
                                    "this case on one rank)");

    bodies_ = Kokkos::View<BodyModel*, MemorySpace>("tlsph::Solver::bodies", bodiesHost_.size());
    auto bodiesMirror = Kokkos::create_mirror_view(bodies_);
    for (std::size_t b = 0; b < bodiesHost_.size(); ++b)
        bodiesMirror(b) = bodiesHost_[b];
    Kokkos::deep_copy(bodies_, bodiesMirror);

    int const badBody = initializeReferenceState(p_, bodies_, sources, settings_.axisymmetric);
    if (badBody >= 0)
        throw std::invalid_argument("tlsph::Solver: particle " + std::to_string(badBody) +
                                    " has a body index without a body model");

    // Axisymmetric bodies: 2D, total Lagrangian, every particle off the axis, which is a mirror plane.
    std::vector<SymmetryPlane> const planes = mirrorPlanes(settings_);
    if (settings_.axisymmetric)
    {
        if (dim != 2)
            throw std::invalid_argument("tlsph::Solver: axisymmetric bodies need dimension 2 (r, z), not " +
                                        std::to_string(dim));
        if (updatedLagrangian)
            throw std::invalid_argument("tlsph::Solver: axisymmetric bodies need total Lagrangian bodies");
        for (auto const& pl : settings_.symmetryPlanes)
            if (pl.axis == 0)
                throw std::invalid_argument("tlsph::Solver: a symmetry plane normal to x (r) in an axisymmetric "
                                            "problem: the axis r = 0 is the solver's own mirror plane");
        int const onAxis = firstParticleOnAxis(p_, sources);
        if (onAxis < sources)
        {
            auto const Xh = Kokkos::create_mirror_view_and_copy(
                Kokkos::HostSpace(), Kokkos::subview(p_.X, std::make_pair(onAxis, onAxis + 1), Kokkos::ALL));
            throw std::invalid_argument("tlsph::Solver: particle " + std::to_string(onAxis) + " lies at r = " +
                                        std::to_string(Xh(0, 0)) +
                                        " m: an axisymmetric body needs every particle at r > 0");
        }
    }
    // Mirror ghosts of the symmetry planes, appended after the owned particles.
    if (!planes.empty())
    {
        if (updatedLagrangian)
            throw std::invalid_argument("tlsph::Solver: symmetry planes (mirror ghosts) need total "
                                        "Lagrangian bodies");
        p_ = addMirrorGhosts(p_, planes, 2.0 * largestSmoothingLength(p_, sources), ghosts_);
    }
    else
    {
        ghosts_ = MirrorGhosts<MemorySpace>();
        ghosts_.numSources = sources;
    }
    if ((anyPairFailure || !settings_.preCracks.empty()) && updatedLagrangian)
        throw std::invalid_argument("tlsph::Solver: pair failure and pre-cracks need total Lagrangian "
                                    "bodies (a reference pair list)");

    works_ = WorkAccounts<MemorySpace>(n);
    stepLimit_ = Kokkos::View<double*, MemorySpace>("tlsph::Solver::stepLimit", n);
    flags_ = StepFlags<MemorySpace>("tlsph::Solver::flags");
    breaking_ = PairBreaking<MemorySpace>(bodiesHost_, n, numRows_, ranks_.distributed() ? sources - n : 0,
                                          !settings_.preCracks.empty());

    if (settings_.pairGradient == PairGradientSource::Automatic)
        settings_.pairGradient = Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename MemorySpace::memory_space>::accessible
                                     ? PairGradientSource::Stored
                                     : PairGradientSource::Recomputed;
    reference_ = ReferenceGradient<MemorySpace>(bodiesHost_, dim, settings_.pairGradient, updatedLagrangian,
                                                anyHourglass_, p_);
    {
        Impl::PhaseTimer<execution_space> t(timers_.neighbors, true);
        if (updatedLagrangian)
            reference_.searchCurrent(p_, ghosts_);
        else
            reference_.buildReference(p_, ghosts_, numRows_, rowKeys(), pairSliceWidth());
    }
    if (!updatedLagrangian)
    {
        reference_.fillPairKernel(p_);
        // Brittle fracture: the pre-cracks, the cohesive pairs (tlsph/PairFailure.hpp).
        breaking_.setUp(settings_.preCracks, dim, int(bodiesHost_.size()), p_, ghosts_, reference_, axisymmetry());
    }
    packed_ = PackedPairLoops<MemorySpace>(
        PackedPairLoops<MemorySpace>::apply(settings_, bodiesHost_, updatedLagrangian, breaking_.cohesive().active(),
                                            reference_.list().width),
        p_.numTotal(), p_.numOwned);

    auto const [count, first] = countSingular(space, reference_.gradient(), p_.numOwned); // each particle once over the ranks
    long const singular = ranks_.sum(long(count)); // every rank stops, or none
    if (singular > 0)
    {
        std::string where = "on another rank";
        int body = -1;
        if (count > 0)
        {
            auto bh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p_.body);
            auto Xh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p_.X);
            body = bh(first);
            where = "particle " + std::to_string(first) + " of body " + std::to_string(bh(first)) + " at X = (" +
                    std::to_string(Xh(first, 0)) + ", " + std::to_string(Xh(first, 1)) + ", " +
                    std::to_string(Xh(first, 2)) + ")";
        }
        throw BodySetupError(body, "the correction matrix of " + std::to_string(singular) +
                                       " particle(s) is singular (too few or coplanar neighbours), first: " + where +
                                       "; use more particles across the body or a larger smoothing length");
    }
    // S_I, grad S_I and B_I are read again only where rows are recorrected (pairs that break,
    // updated Lagrangian searches): elsewhere the step reads their factors A_I, c_I alone
    // (tlsph/PairGradient.hpp), and the rows' memory goes.
    if (!updatedLagrangian && !breaking_.breaksPairs())
        reference_.releaseRowCorrections();
    contact_ = Contact<MemorySpace>(p_, bodiesHost_, settings_.contact, dim); // contact between bodies
    if (settings_.axisymmetric && (contact_.active() || settings_.bodyForce[0] != 0.0))
        throw std::invalid_argument("tlsph::Solver: axisymmetric problems take no contact between bodies (not "
                                    "verified per radian) and no radial body force");
    contact_.setTiming(settings_.timePhases);
    if (contact_.active())
        setupContactRows();
    refreshForces();
}

template <class MemorySpace>
void Solver<MemorySpace>::setupContactRows()
{
    // The candidates' keys (their order in every row), and on many ranks the contact halo: this
    // rank may send its owned rows and their mirrors.
    auto const key = rowKeys();
    contact_.setRowKeys(key);
#ifdef TLSPH_HAVE_MPI
    if (ranks_.distributed())
    {
        auto const keyHost = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), key);
        auto const source = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ghosts_.source);
        std::size_t const n = std::size_t(p_.numTotal());
        std::vector<long long> keys(keyHost.data(), keyHost.data() + n);
        std::vector<char> sendable(n, 0);
        for (std::size_t i = 0; i < n; ++i)
        {
            long const k = long(i) - ghosts_.numSources;
            sendable[i] = LocalIndex(i) < p_.numOwned ||
                          (k >= 0 && k < ghosts_.numGhost && source(std::size_t(k)) < p_.numOwned);
        }
        contact_.setHalo(ContactHalo<MemorySpace>(ranks_.halo().comm, std::move(keys), std::move(sendable)));
    }
#endif
}

template <class MemorySpace>
Axisymmetry Solver<MemorySpace>::axisymmetry() const
{
    Axisymmetry a;
    a.on = settings_.axisymmetric;
    if (a.on)
        a.X = p_.X;
    return a;
}

template <class MemorySpace>
int Solver<MemorySpace>::pairSliceWidth() const
{
    if (settings_.pairSliceWidth > 0)
        return settings_.pairSliceWidth;
    return Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename MemorySpace::memory_space>::accessible ? 1 : 32;
}

} // namespace tlsph
