#pragma once
// tlsph::Solver's set-up (included by tlsph/Solver.hpp): bodies and their models on the device,
// mirror particles, the reference list (sliced on a GPU), the corrected gradients, the reverse
// pairs, pair failure and pre-cracks, contact; and the choice of the step's kernels by dimension
// and gradient source (withKernels).
#include <tlsph/BodySetupError.hpp>
#include <tlsph/Solver.hpp>
#include <tlsph/impl/PhaseTimer.hpp>
#include <tlsph/step/PackedPairSums.hpp>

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
    for (auto const& b : bodiesHost_)
        numUL += b.formulation == Formulation::UpdatedLagrangian;
    if (numUL != 0 && numUL != int(bodiesHost_.size()))
        throw std::invalid_argument("tlsph::Solver: total and updated Lagrangian bodies cannot be mixed");
    anyUpdatedLagrangian_ = numUL > 0;
    if (ranks_.distributed() && anyUpdatedLagrangian_)
        throw std::invalid_argument("tlsph::Solver: updated Lagrangian bodies cannot run on many ranks yet (run "
                                    "this case on one rank)");
    anyHourglass_ = false;
    anyFailureModel_ = false;
    for (auto const& b : bodiesHost_)
    {
        anyHourglass_ = anyHourglass_ || b.hourglass > 0.0;
        anyFailureModel_ = anyFailureModel_ || b.material.canFail();
    }

    bodies_ = Kokkos::View<BodyModel*, MemorySpace>("tlsph::Solver::bodies", bodiesHost_.size());
    auto bodiesMirror = Kokkos::create_mirror_view(bodies_);
    for (std::size_t b = 0; b < bodiesHost_.size(); ++b)
        bodiesMirror(b) = bodiesHost_[b];
    Kokkos::deep_copy(bodies_, bodiesMirror);

    // Reference state.
    auto X = p_.X;
    auto x = p_.x;
    auto u = p_.u;
    auto F = p_.F;
    auto rho = p_.rho;
    auto rho0 = p_.rho0;
    auto mass = p_.mass;
    auto V0 = p_.volume0;
    auto T = p_.temperature;
    auto body = p_.body;
    auto bodies = bodies_;
    int const numBodies = int(bodiesHost_.size());
    bool const axisymmetric = settings_.axisymmetric;
    int badBody = -1;
    Kokkos::parallel_reduce(
        "tlsph::Solver::setup::reference", Kokkos::RangePolicy<execution_space>(space, 0, sources),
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
            // Axisymmetric: masses per radian, rho0 R A, and volume0 the areas A of the (r, z) plane.
            V0(i) = axisymmetric ? mass(i) / (rho0(i) * X(i, 0)) : mass(i) / rho0(i);
            T(i) = bodies(b).material.roomTemperature;
        },
        Kokkos::Max<int>(badBody));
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
        if (anyUpdatedLagrangian_)
            throw std::invalid_argument("tlsph::Solver: axisymmetric bodies need total Lagrangian bodies");
        for (auto const& pl : settings_.symmetryPlanes)
            if (pl.axis == 0)
                throw std::invalid_argument("tlsph::Solver: a symmetry plane normal to x (r) in an axisymmetric "
                                            "problem: the axis r = 0 is the solver's own mirror plane");
        int offAxis = sources;
        Kokkos::parallel_reduce(
            "tlsph::Solver::setup::axis", Kokkos::RangePolicy<execution_space>(space, 0, sources),
            KOKKOS_LAMBDA(int i, int& first) {
                if (!(X(i, 0) > 0.0) && i < first)
                    first = i;
            },
            Kokkos::Min<int>(offAxis));
        if (offAxis < sources)
        {
            auto const Xh = Kokkos::create_mirror_view_and_copy(
                Kokkos::HostSpace(), Kokkos::subview(X, std::make_pair(offAxis, offAxis + 1), Kokkos::ALL));
            throw std::invalid_argument("tlsph::Solver: particle " + std::to_string(offAxis) + " lies at r = " +
                                        std::to_string(Xh(0, 0)) +
                                        " m: an axisymmetric body needs every particle at r > 0");
        }
    }
    // Mirror ghosts of the symmetry planes, appended after the owned particles.
    if (!planes.empty())
    {
        if (anyUpdatedLagrangian_)
            throw std::invalid_argument("tlsph::Solver: symmetry planes (mirror ghosts) need total "
                                        "Lagrangian bodies");
        double maxH = 0.0;
        auto hh = p_.h;
        Kokkos::parallel_reduce(
            "tlsph::Solver::setup::maxH", Kokkos::RangePolicy<execution_space>(space, 0, sources),
            KOKKOS_LAMBDA(int i, double& m) { m = hh(i) > m ? hh(i) : m; }, Kokkos::Max<double>(maxH));
        p_ = addMirrorGhosts(p_, planes, 2.0 * maxH, ghosts_);
    }
    else
    {
        ghosts_ = MirrorGhosts<MemorySpace>();
        ghosts_.numSources = sources;
    }
    int const nt = p_.numTotal();

    radius_ = Kokkos::View<double*, MemorySpace>("tlsph::Solver::radius", nt);
    auto radius = radius_;
    auto h = p_.h;
    Kokkos::parallel_for(
        "tlsph::Solver::setup::radius", Kokkos::RangePolicy<execution_space>(space, 0, nt),
        KOKKOS_LAMBDA(int i) { radius(i) = 2.0 * h(i); });

    works_ = WorkAccounts<MemorySpace>(n);
    stepLimit_ = Kokkos::View<double*, MemorySpace>("tlsph::Solver::stepLimit", n);
    flags_ = StepFlags<MemorySpace>("tlsph::Solver::flags");
    brokenCount_ = Kokkos::View<long[1], MemorySpace>("tlsph::Solver::brokenCount");
    rowLostPair_ = Kokkos::View<int*, MemorySpace>("tlsph::Solver::rowLostPair", numRows_);
    if (ranks_.distributed() && anyFailureModel_)
        haloFailed_ = Kokkos::View<int*, MemorySpace>("tlsph::Solver::haloFailed", sources - n);
    gradientOptions_ = Kokkos::View<GradientOptions*, MemorySpace>("tlsph::Solver::gradientOptions", bodiesHost_.size());
    {
        auto m = Kokkos::create_mirror_view(gradientOptions_);
        for (std::size_t b = 0; b < bodiesHost_.size(); ++b)
        {
            m(b).dim = dim;
            m(b).kernel = bodiesHost_[b].kernel;
            m(b).correction = bodiesHost_[b].correction;
        }
        Kokkos::deep_copy(gradientOptions_, m);
    }

    if (settings_.pairGradient == PairGradientSource::Automatic)
        settings_.pairGradient = Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename MemorySpace::memory_space>::accessible
                                     ? PairGradientSource::Stored
                                     : PairGradientSource::Recomputed;
    shepardTerm_ = false;
    for (auto const& b : bodiesHost_)
        shepardTerm_ = shepardTerm_ || b.correction == Correction::Shepard || b.correction == Correction::MixedEulerian;
    if (!anyUpdatedLagrangian_)
    {
        rowA_ = typename Views<MemorySpace>::Tensor("tlsph::Solver::rowA", nt);
        stressQ_ = typename Views<MemorySpace>::Tensor("tlsph::Solver::stressQ", nt);
        // c_I and r_I = P_I c_I are zero unless a body takes a Shepard term: without one they
        // stay empty (48 bytes a particle less), and every loop that would read them skips them.
        int const withShepard = shepardTerm_ ? nt : 0;
        rowC_ = typename Views<MemorySpace>::Vector("tlsph::Solver::rowC", withShepard);
        stressR_ = typename Views<MemorySpace>::Vector("tlsph::Solver::stressR", withShepard);
    }
    {
        Impl::PhaseTimer<execution_space> t(timers_.neighbors, true);
        rebuildUpdatedLagrangian(); // for TL: the one reference build
    }
    if (!anyUpdatedLagrangian_)
        findReversePairs();
    if (!anyUpdatedLagrangian_)
        fillPairKernel();

    // Brittle fracture: pair failure criteria and pre-cracks (tlsph/PairFailure.hpp).
    anyPairFailure_ = false;
    for (auto const& b : bodiesHost_)
        anyPairFailure_ = anyPairFailure_ || b.pairFailure.active();
    if ((anyPairFailure_ || !settings_.preCracks.empty()) && anyUpdatedLagrangian_)
        throw std::invalid_argument("tlsph::Solver: pair failure and pre-cracks need total Lagrangian "
                                    "bodies (a reference pair list)");
    bool anyCohesive = false;
    for (auto const& b : bodiesHost_)
        anyCohesive = anyCohesive || b.pairFailure.cohesive();
    applyPreCracks();
    cohesive_ = CohesivePairs<MemorySpace>();
    if (anyCohesive) // phi = 1 on intact pairs, 0 on the pre-cracks' broken ones
        cohesive_.initialize(Kokkos::View<LocalIndex const*, MemorySpace>(list_.indices), list_.numPairs(), numRows_,
                             p_.numOwned);
    neighbourBlocks_ = Kokkos::View<double*, MemorySpace>();
    if (packedForce()) // zeroed: the padding, read by the unused fourth lane of the last loads, is defined
        neighbourBlocks_ = Kokkos::View<double*, MemorySpace>(
            "tlsph::Solver::neighbourBlocks", std::size_t(NeighbourBlock::size) * p_.numTotal() + NeighbourBlock::padding);
    // The kinematics blocks' chunks: those in which the step's range loops over the owned
    // particles reach the threads (tlsph/step/PackedPairSums.hpp).
    kinematicsChunkShift_ =
        KinematicsBlock::chunkShift(long(Kokkos::RangePolicy<execution_space>(space, 0, p_.numOwned).chunk_size()));
    reverse_ = Kokkos::View<PairIndex*, MemorySpace>(); // nothing needs the reverse pairs after the pre-cracks

    auto const [count, first] = countSingular(space, grad_, p_.numOwned); // each particle once over the ranks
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
    // updated Lagrangian rebuilds): elsewhere the step reads their factors A_I, c_I alone
    // (tlsph/PairGradient.hpp), and the rows' memory goes.
    if (!anyUpdatedLagrangian_ && !anyPairFailure_ && !anyFailureModel_ && settings_.preCracks.empty())
    {
        grad_.shepard = decltype(grad_.shepard)();
        grad_.gradShepard = decltype(grad_.gradShepard)();
        grad_.B = decltype(grad_.B)();
        grad_.status = decltype(grad_.status)();
    }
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
Kokkos::View<long long*, MemorySpace> Solver<MemorySpace>::rowKeys() const
{
    Kokkos::View<long long*, MemorySpace> key(Kokkos::ViewAllocateWithoutInitializing("tlsph::Solver::rowKey"),
                                              p_.numTotal());
    auto const gid = p_.gid;
    int const firstMirror = ghosts_.numSources, numMirrors = ghosts_.numGhost;
    auto const refl = ghosts_.reflection;
    Kokkos::parallel_for(
        "tlsph::Solver::rowKey", Kokkos::RangePolicy<execution_space>(execution_space(), 0, p_.numTotal()),
        KOKKOS_LAMBDA(int i) {
            int const m = i - firstMirror;
            key(i) = 8 * (long long)gid(i) + (m >= 0 && m < numMirrors ? refl(m) : 0);
        });
    return key;
}

template <class MemorySpace>
void Solver<MemorySpace>::rebuildUpdatedLagrangian()
{
    execution_space space;
    int const n = p_.numOwned;
    SearchOptions so;
    so.dim = settings_.dim;
    so.includeSelf = true;
    so.filter = BodyFilter::SameBody;
    bool const current = anyUpdatedLagrangian_;
    list_ = buildNeighborList(space, current ? p_.x : p_.X, radius_, p_.body, current ? n : numRows_,
                              p_.numTotal(), so);
    if (!current)
    {
        // The reference list, built once: each row in global-id order (the same sums on any
        // number of ranks), then sliced where that coalesces the loops.
        sortRowsByKey(space, list_, rowKeys());
        list_ = sliceNeighborList(space, list_, pairSliceWidth());
    }

    // Volumes: reference V0 for TL, current m / rho for UL.
    Kokkos::View<double*, MemorySpace> volume = p_.volume0;
    if (current)
    {
        if (currentVolume_.extent(0) != std::size_t(n))
            currentVolume_ = Kokkos::View<double*, MemorySpace>("tlsph::Solver::currentVolume", n);
        volume = currentVolume_;
        auto mass = p_.mass;
        auto rho = p_.rho;
        Kokkos::parallel_for(
            "tlsph::Solver::volume", Kokkos::RangePolicy<execution_space>(space, 0, n),
            KOKKOS_LAMBDA(int i) { volume(i) = mass(i) / rho(i); });
    }
    // Per-pair g only where the loops read it: updated Lagrangian (total Lagrangian loops apply
    // the rows' factors, tlsph/PairGradient.hpp).
    bool const perPair = current;
    grad_ = allocateCorrectedGradient<device_type>(bodiesHost_[0].correction, p_.numTotal(), list_.numPairs(),
                                                   perPair);
    grad_.w = Kokkos::View<double*, MemorySpace>(); // no loop reads the kernel value per pair
    recomputeGradientRows(true, current ? p_.x : p_.X, volume);
}

template <class MemorySpace>
template <class Gradient>
void Solver<MemorySpace>::setFactors(Gradient& g) const
{
    g.X = p_.X;
    g.h = p_.h;
    g.body = p_.body;
    g.options = gradientOptions_;
    g.A = rowA_;
    g.c = rowC_;
    g.volume = p_.volume0;
    g.shepardTerm = shepardTerm_;
}

template <class MemorySpace>
template <int Dim>
RecomputedGradient<Dim, MemorySpace> Solver<MemorySpace>::recomputedGradient() const
{
    RecomputedGradient<Dim, MemorySpace> g;
    setFactors(g);
    return g;
}

template <class MemorySpace>
template <int Dim>
StoredKernel<Dim, MemorySpace> Solver<MemorySpace>::storedKernel() const
{
    StoredKernel<Dim, MemorySpace> g;
    setFactors(g);
    g.slope = pairSlope_;
    g.value = pairValue_;
    g.hgWeight = hourglassWeight_;
    return g;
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

// The packed pair sums (tlsph/step/PackedPairSums.hpp) serve the host's compressed rows of a 3D
// total Lagrangian problem with the stored kernel, some variational body and no cohesive pairs.
template <class MemorySpace>
bool Solver<MemorySpace>::packedForce() const
{
#ifdef TLSPH_PACKED_PAIR_SUMS
    bool variational = false;
    for (auto const& b : bodiesHost_)
        variational = variational || b.momentum == MomentumForm::Variational;
    return settings_.packedPairSums && variational && settings_.dim == 3 && !settings_.axisymmetric &&
           !anyUpdatedLagrangian_ && !cohesive_.active() && settings_.pairGradient == PairGradientSource::Stored &&
           list_.width == 1 && std::is_same<typename MemorySpace::memory_space, Kokkos::HostSpace>::value;
#else
    return false;
#endif
}

template <class MemorySpace>
template <class Function>
void Solver<MemorySpace>::withKernels(Function&& f) const
{
    bool const stored = settings_.pairGradient == PairGradientSource::Stored;
    switch (settings_.dim)
    {
    case 1:
        stored ? f(storedKernel<1>()) : f(recomputedGradient<1>());
        break;
    case 2:
        stored ? f(storedKernel<2>()) : f(recomputedGradient<2>());
        break;
    default:
        stored ? f(storedKernel<3>()) : f(recomputedGradient<3>());
        break;
    }
}

} // namespace tlsph
