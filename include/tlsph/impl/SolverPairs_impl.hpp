#pragma once
// tlsph::Solver's reference-pair bookkeeping (included by tlsph/Solver.hpp): the corrected
// gradients of the rows, the reverse pairs, and the breaking of pairs (failed particles,
// critical stretch, pre-cracks). A broken pair keeps its place in the list with the index
// -1 - J, so that every loop skips it with one test and nothing else per pair is stored.
#include <tlsph/Solver.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace tlsph
{
template <class MemorySpace>
void Solver<MemorySpace>::recomputeGradientRows(bool all, typename Particles::V::Vector const& x,
                                               typename Particles::V::Scalar const& volume)
{
    // Each row with its own body's kernel and correction, on the device.
    GradientOptions opt;
    opt.dim = settings_.dim;
    auto const selected =
        all ? Kokkos::View<int const*, MemorySpace>() : Kokkos::View<int const*, MemorySpace>(rowLostPair_);
    updateCorrectedGradient(execution_space(), list_, x, volume, p_.h, opt, grad_,
                            Kokkos::View<int const*, device_type>(selected), false,
                            Kokkos::View<GradientOptions const*, device_type>(gradientOptions_),
                            Kokkos::View<int const*, device_type>(p_.body));
    refreshGhostCorrection(ghosts_, grad_.shepard, grad_.gradShepard, grad_.B);
    if (rowA_.extent(0) > 0) // the rows recomputed here: the others keep their factors
        factorRowCorrections<MemorySpace>(grad_, p_.body, gradientOptions_, rowA_, rowC_, selected);
}

template <class MemorySpace>
void Solver<MemorySpace>::findReversePairs()
{
    // Pair (J, I) of every pair (I, J), for the pre-cracks (they break both directions). A ghost J
    // has no row: its reverse is the pair (source of J, ghost of I with J's reflection). On many
    // ranks the halo's first-layer rows get theirs too, where the reverse row is here: their
    // pairs into the second layer have none.
    int const n = p_.numOwned, rowCount = numRows_, first = ghosts_.numSources;
    auto rows = list_.rows();
    auto indices = list_.indices;
    reverse_ = Kokkos::View<PairIndex*, MemorySpace>(Kokkos::ViewAllocateWithoutInitializing("tlsph::Solver::reverse"),
                                                     list_.numPairs());
    auto reverse = reverse_;
    auto ghostSource = ghosts_.source;
    auto ghostRefl = ghosts_.reflection;
    auto ghostOf = ghosts_.ghostOf;
    int missing = 0;
    Kokkos::parallel_reduce(
        "tlsph::Solver::setup::reverse", Kokkos::RangePolicy<execution_space>(execution_space(), 0, rowCount),
        KOKKOS_LAMBDA(int i, int& miss) {
            for (PairIndex p = rows.begin(i); p < rows.end(i); p += rows.stride())
            {
                int row = indices(p), target = i, m = 0;
                if (row >= first) // a ghost
                {
                    m = ghostRefl(row - first);
                    target = ghostOf(i, m);
                    row = ghostSource(row - first);
                }
                PairIndex r = -1;
                if (target >= 0 && row < rowCount)
                    for (PairIndex q = rows.begin(row); q < rows.end(row); q += rows.stride())
                        if (indices(q) == target)
                        {
                            r = q;
                            break;
                        }
                reverse(p) = r;
                miss += r < 0 && (i < n || row < rowCount);
            }
        },
        missing);
    if (missing > 0)
        throw std::invalid_argument("tlsph::Solver: the reference neighbour list is not symmetric (" +
                                    std::to_string(missing) +
                                    " pairs): particles of one body must share one smoothing length");
}

template <class MemorySpace>
void Solver<MemorySpace>::fillPairKernel()
{
    // The reference geometry and volumes never change: the stored source's V_J s_IJ (and V_J W_IJ,
    // for a Shepard term) and, with hourglass control, V_J W_IJ / |X_IJ|^2, once.
    if (settings_.pairGradient != PairGradientSource::Stored)
        return;
    auto const make = [&](char const* label, bool need)
    {
        using View = Kokkos::View<double*, MemorySpace>;
        return need ? View(Kokkos::ViewAllocateWithoutInitializing(label), list_.numPairs()) : View();
    };
    pairSlope_ = make("tlsph::Solver::pairSlope", true);
    pairValue_ = make("tlsph::Solver::pairValue", shepardTerm_);
    hourglassWeight_ = make("tlsph::Solver::hourglassWeight", anyHourglass_);
    withKernels( // the stored source of this dimension (it holds the views just made)
        [&](auto const& grad)
        {
            tlsph::fillPairKernel(execution_space(), grad, list_.rows(),
                                  Kokkos::View<LocalIndex const*, MemorySpace>(list_.indices), p_.numOwned,
                                  pairSlope_, pairValue_, hourglassWeight_);
        });
}

template <class MemorySpace>
Kokkos::View<int*, MemorySpace> Solver<MemorySpace>::pairMask() const
{
    Kokkos::View<int*, MemorySpace> mask("tlsph::Solver::pairMask", list_.numPairs());
    auto indices = list_.indices;
    Kokkos::parallel_for(
        "tlsph::Solver::pairMask", Kokkos::RangePolicy<execution_space>(execution_space(), 0, list_.numPairs()),
        KOKKOS_LAMBDA(PairIndex p) { mask(p) = indices(p) >= 0 ? 1 : 0; });
    return mask;
}

template <class MemorySpace>
long Solver<MemorySpace>::brokenPairs() const
{
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), brokenCount_);
    return ranks_.sum(long(h(0)));
}

template <class MemorySpace>
void Solver<MemorySpace>::breakFailedPairs()
{
    // Every row, the halo's first layer too (tlsph/SolverRanks.hpp); the count of the owned rows.
    int const n = p_.numOwned, rowCount = numRows_;
    auto rows = list_.rows();
    auto indices = list_.indices;
    auto failed = p_.failed;
    auto rowLost = rowLostPair_;
    auto count = brokenCount_;
    auto flags = flags_;
    auto bodies = bodies_;
    auto body = p_.body;
    Kokkos::parallel_for(
        "tlsph::Solver::breakFailedPairs", Kokkos::RangePolicy<execution_space>(execution_space(), 0, rowCount),
        KOKKOS_LAMBDA(int i) {
            if (!flags.anyFailedNow())
            {
                rowLost(i) = RowIntact; // nothing failed this step: no row changes
                return;
            }
            long broken = 0;
            for (PairIndex p = rows.begin(i); p < rows.end(i); p += rows.stride())
            {
                int const j = indices(p);
                if (j >= 0 && j != i && (failed(i) != 0 || failed(j) != 0))
                {
                    indices(p) = -1 - j; // the same rule breaks (J, I) in row J
                    ++broken;
                }
            }
            rowLost(i) = broken == 0 ? RowIntact
                         : bodies(body(i)).pairFailure.keepsReferenceCorrection() ? RowKeepsReference
                                                                                  : RowRecorrected;
            if (broken > 0 && i < n)
                Kokkos::atomic_fetch_add(&count(0), broken);
        });
    updateRowsThatLostPairs();
}

template <class MemorySpace>
void Solver<MemorySpace>::breakStretchedPairs()
{
    // Every row, the halo's first layer too (tlsph/SolverRanks.hpp); the count of the owned rows.
    int const n = p_.numOwned, rowCount = numRows_, first = ghosts_.numSources;
    auto rows = list_.rows();
    auto indices = list_.indices;
    auto rowLost = rowLostPair_;
    auto count = brokenCount_;
    auto bodies = bodies_;
    auto body = p_.body;
    auto x = p_.x;
    auto X = p_.X;
    auto ghostSource = ghosts_.source;
    auto ghostRefl = ghosts_.reflection;
    auto ghostCentre = ghosts_.centre;
    auto damage = p_.pairDamage;
    auto sigma = p_.sigma;
    auto phi = cohesive_.phi();
    auto dphi = cohesive_.dphi();
    auto changed = cohesive_.rowChanged();
    Kokkos::parallel_for(
        "tlsph::Solver::breakStretchedPairs", Kokkos::RangePolicy<execution_space>(execution_space(), 0, rowCount),
        KOKKOS_LAMBDA(int i) {
            PairFailure const criterion = bodies(body(i)).pairFailure;
            bool const cohesive = criterion.cohesive();
            long broken = 0;
            // Cohesive rows: phi^n+1 = min(phi^n, law(s^n+1)), and its change for the kinematics
            // (tlsph/PairFailure.hpp). Row J forms the same stretch bits for (J, I): phi stays
            // symmetric. Only a row whose phi changed in the last step has changes to clear, and
            // only a row whose phi changes now is read for them (most rows: neither).
            bool const clear = cohesive && changed(i) != 0;
            bool any = false;
            auto lower = [&](PairIndex p, double to)
            {
                dphi(p) = to - phi(p);
                phi(p) = to;
                any = true;
            };
            if (criterion.active())
                for (PairIndex p = rows.begin(i); p < rows.end(i); p += rows.stride())
                {
                    int const j = indices(p);
                    if (clear)
                        dphi(p) = 0.0;
                    if (j < 0 || j == i)
                    {
                        // Broken since the last step by a failed particle (breakFailedPairs, after
                        // the stress): its phi falls to 0 now, so the kinematics sees it go.
                        if (cohesive && j < 0 && phi(p) > 0.0)
                            lower(p, 0.0);
                        continue;
                    }
                    int const jOwned = j < first ? j : ghostSource(j - first);
                    if (damage(i) >= criterion.detachDamage || damage(jOwned) >= criterion.detachDamage)
                    {
                        indices(p) = -1 - j; // a detached particle: the damage of both ends, same in row J
                        if (cohesive)
                            lower(p, 0.0);
                        ++broken;
                        continue;
                    }
                    // x_J - x_I and X_J - X_I, formed so that the reverse pair (J, I) gets the
                    // negated bits: for a mirror particle J' of source S across a plane through c,
                    // the reflected components are 2c - (x_I + x_S), which the reverse pair
                    // (S, mirror of I) forms from the same sum.
                    double dx[3], dX[3], signJ[3] = {1.0, 1.0, 1.0};
                    int rowJ = j;
                    if (j < first)
                        for (int a = 0; a < 3; ++a)
                        {
                            dx[a] = x(j, a) - x(i, a);
                            dX[a] = X(j, a) - X(i, a);
                        }
                    else
                    {
                        int const k = j - first, src = ghostSource(k), m = ghostRefl(k);
                        rowJ = src;
                        for (int a = 0; a < 3; ++a)
                            signJ[a] = Impl::mirrorSign(m, a);
                        for (int a = 0; a < 3; ++a)
                            if ((m >> a) & 1)
                            {
                                double const twoC = 2.0 * ghostCentre(k, a);
                                dx[a] = twoC - (x(i, a) + x(src, a));
                                dX[a] = twoC - (X(i, a) + X(src, a));
                            }
                            else
                            {
                                dx[a] = x(src, a) - x(i, a);
                                dX[a] = X(src, a) - X(i, a);
                            }
                    }
                    // The smaller normal stress of the pair's two particles; the mirror
                    // particle's stress is its source's, reflected (signJ).
                    auto pairStress = [&]()
                    {
                        double const signI[3] = {1.0, 1.0, 1.0};
                        double const sI = pairNormalStress(sigma, i, signI, dx);
                        double const sJ = pairNormalStress(sigma, rowJ, signJ, dx);
                        return sI < sJ ? sI : sJ;
                    };
                    double const normalStress = criterion.usesStress() ? pairStress() : 0.0;
                    double const stretch = pairStretch(dx, dX);
                    if (cohesive)
                    {
                        // In tension at both particles, or opened past the overstretch
                        // (tlsph/PairFailure.hpp: the sign of D); the stress is read only for
                        // the few pairs whose phi the law would lower.
                        double const law = criterion.integrity(stretch, normalStress);
                        if (law < phi(p) &&
                            (criterion.usesStress() || criterion.overstretched(stretch) || pairStress() > 0.0))
                            lower(p, law);
                        if (phi(p) > 0.0)
                            continue;
                        indices(p) = -1 - j; // phi reached 0: the broken pair
                        ++broken;
                    }
                    else if (criterion.breaks(stretch, normalStress))
                    {
                        indices(p) = -1 - j;
                        ++broken;
                    }
                }
            rowLost(i) = broken == 0 ? RowIntact : criterion.keepsReferenceCorrection() ? RowKeepsReference : RowRecorrected;
            if (cohesive)
                changed(i) = any ? 1 : 0;
            if (broken > 0 && i < n)
                Kokkos::atomic_fetch_add(&count(0), broken);
        });
    updateRowsThatLostPairs();
}

template <class MemorySpace>
long Solver<MemorySpace>::applyPreCracks()
{
    if (settings_.preCracks.empty())
        return 0;
    if (settings_.dim < 2)
        throw std::invalid_argument("tlsph::Solver: pre-cracks are cuts in the plane (2D) or through the "
                                    "thickness (3D); this problem is " +
                                    std::to_string(settings_.dim) + "D");
    // Every row, the halo's first layer too (tlsph/SolverRanks.hpp); the count of the owned rows.
    int const n = p_.numOwned, rowCount = numRows_, first = ghosts_.numSources;
    auto const host = Kokkos::HostSpace();
    auto X = Kokkos::create_mirror_view_and_copy(host, p_.X);
    auto body = Kokkos::create_mirror_view_and_copy(host, p_.body);
    auto const list = hostCopy(list_);
    auto const rows = list.rows();
    auto indices = list.indices;
    auto reverse = Kokkos::create_mirror_view_and_copy(host, reverse_);
    // Mirrors of the sources' own layouts (a View<double*[3]> of a GPU is LayoutLeft).
    auto refl = Kokkos::create_mirror_view_and_copy(host, ghosts_.reflection);
    auto centre = Kokkos::create_mirror_view_and_copy(host, ghosts_.centre);
    for (auto const& c : settings_.preCracks)
        if (c.body < 0 || c.body >= int(bodiesHost_.size()))
            throw std::invalid_argument("tlsph::Solver: a pre-crack names body " + std::to_string(c.body) +
                                        ", which has no body model");
    Kokkos::View<int*, Kokkos::HostSpace> lost("lost", rowCount);
    std::vector<int> rowOf(std::size_t(list.numPairs()), -1); // the row of each slot
    for (int i = 0; i < rowCount; ++i)
        for (PairIndex p = rows.begin(i); p < rows.end(i); p += rows.stride())
            rowOf[std::size_t(p)] = i;
    long broken = 0, touched = 0; // pairs of owned rows, of all rows
    auto breakPair = [&](PairIndex p)
    {
        if (p < 0 || indices(p) < 0)
            return;
        indices(p) = -1 - indices(p);
        broken += rowOf[std::size_t(p)] < n;
        ++touched;
        lost(rowOf[std::size_t(p)]) = RowRecorrected; // a notch is reference geometry: its faces are free surfaces
    };
    for (int i = 0; i < rowCount; ++i)
        for (PairIndex p = rows.begin(i); p < rows.end(i); p += rows.stride())
        {
            int const j = indices(p);
            if (j < 0 || j == i)
                continue;
            int const k = j - first, m = j >= first ? refl(k) : 0;
            double const a[2] = {X(i, 0), X(i, 1)}, b[2] = {X(j, 0), X(j, 1)};
            bool crosses = false;
            for (auto const& c : settings_.preCracks)
            {
                if (c.body != body(i))
                    continue;
                // Between two particles, both directions (the test rounds differently for an end
                // on the cut): rows (I, J) and (J, I) then agree, also where (J, I) is a row of
                // another rank only (a first-layer halo row's pair into the second layer).
                crosses = crosses || segmentsCross(a, b, c.from, c.to) || (m == 0 && segmentsCross(b, a, c.from, c.to));
                if (m != 0) // the whole body holds the cut's mirror image too
                {
                    double from[2], to[2];
                    for (int d = 0; d < 2; ++d)
                    {
                        from[d] = Impl::mirrorCoordinate(m, d, centre(k, d), c.from[d]);
                        to[d] = Impl::mirrorCoordinate(m, d, centre(k, d), c.to[d]);
                    }
                    crosses = crosses || segmentsCross(a, b, from, to);
                }
            }
            if (crosses)
            {
                breakPair(p);
                breakPair(reverse(p)); // (J, I) too, whatever the rounding of its own test
            }
        }
    Kokkos::deep_copy(list_.indices, indices);
    Kokkos::deep_copy(rowLostPair_, lost);
    auto countHost = Kokkos::create_mirror_view_and_copy(host, brokenCount_);
    countHost(0) += broken;
    Kokkos::deep_copy(brokenCount_, countHost);
    if (touched > 0)
        updateRowsThatLostPairs();
    return ranks_.sum(broken);
}

template <class MemorySpace>
void Solver<MemorySpace>::updateRowsThatLostPairs()
{
    // Rows marked RowRecorrected get new C_I, B_I, A_I, c_I from their remaining reference pairs;
    // the others return at once. Nothing is copied to the host.
    if (grad_.B.extent(0) == 0) // released at setup: no body of this case breaks pairs
        throw std::runtime_error("tlsph::Solver: pairs are broken, but no body of this case has a failure "
                                 "model, a pair failure criterion or a pre-crack that breaks them");
    recomputeGradientRows(false, p_.X, p_.volume0);
    updatePairDamage();
    if (stressQ_.extent(0) > 0)
    {
        // The factored force reads Q = P A^T and r = P c: renew them where A and c changed (a
        // failure breaks pairs between the stress update and the force).
        auto rowLost = rowLostPair_;
        auto P = p_.P;
        auto A = rowA_;
        auto c = rowC_;
        auto Q = stressQ_;
        auto r = stressR_;
        auto const axisymmetric = axisymmetry();
        Kokkos::parallel_for(
            "tlsph::Solver::refactorStress", Kokkos::RangePolicy<execution_space>(execution_space(), 0, numRows_),
            KOKKOS_LAMBDA(int i) {
                if (rowLost(i) == RowRecorrected)
                {
                    factorStress(i, P, A, c, Q, r);
                    if (axisymmetric.on)
                        axisymmetric.ringWeightFactors(i, Q, r);
                }
            });
        refreshGhostFactors();
    }
}

template <class MemorySpace>
void Solver<MemorySpace>::updatePairDamage()
{
    auto rows = list_.rows();
    auto indices = list_.indices;
    auto rowLost = rowLostPair_;
    auto damage = p_.pairDamage;
    Kokkos::parallel_for(
        "tlsph::Solver::pairDamage", Kokkos::RangePolicy<execution_space>(execution_space(), 0, numRows_),
        KOKKOS_LAMBDA(int i) {
            if (rowLost(i) == RowIntact)
                return;
            int pairs = 0, broken = 0;
            for (PairIndex p = rows.begin(i); p < rows.end(i); p += rows.stride())
                if (Impl::pairNeighbour(indices(p)) != i)
                {
                    ++pairs;
                    broken += indices(p) < 0;
                }
            damage(i) = pairs > 0 ? double(broken) / double(pairs) : 0.0;
        });
}
} // namespace tlsph
