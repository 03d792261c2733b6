#pragma once
// The breaking of reference pairs (tlsph/PairFailure.hpp), in place in the reference list: a
// broken pair keeps its slot with the index -1 - J, so that every loop skips it with one test
// and nothing else per pair is stored. Pairs break
//   - where a particle failed (its material's failure model, in the stress update): all its
//     pairs, both directions (the same rule runs in row J), between the stress and the force;
//   - where a pair's stretch passes its body's critical stretch, or a cohesive pair's integrity
//     reaches 0 (tlsph/solver/CohesivePairs.hpp), before F is formed from the pairs that remain;
//   - where a pair crosses a pre-crack of the settings (and its mirror images), at set-up.
// A row that lost pairs gets new C, B, A, c from the pairs it has left (RowRecorrected), or keeps
// its reference correction (RowKeepsReference, the body's choice); its pair damage is the share
// of its pairs broken. The pair masks, the integrities and the count are part of the checkpoint.
#include <tlsph/BodyModel.hpp>
#include <tlsph/MirrorGhosts.hpp>
#include <tlsph/NeighborList.hpp>
#include <tlsph/PairFailure.hpp>
#include <tlsph/ParticleSet.hpp>
#include <tlsph/SolverRanks.hpp>
#include <tlsph/SolverSettings.hpp>
#include <tlsph/SolverState.hpp>
#include <tlsph/solver/CohesivePairs.hpp>
#include <tlsph/solver/ReferenceGradient.hpp>
#include <tlsph/solver/StateRows.hpp>
#include <tlsph/step/Axisymmetric.hpp>
#include <tlsph/step/StepFlags.hpp>
#include <tlsph/step/StepLaunch.hpp>

#include <Kokkos_Core.hpp>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace tlsph
{
template <class MemorySpace>
class PairBreaking
{
  public:
    using execution_space = typename MemorySpace::execution_space;
    using Particles = ParticleSet<MemorySpace>;
    using Reference = ReferenceGradient<MemorySpace>;
    using Ghosts = MirrorGhosts<MemorySpace>;
    using Bodies = Kokkos::View<BodyModel*, MemorySpace>;

    // Per row, what the last break did to it.
    enum RowChange : int
    {
        RowIntact = 0,        // lost no pair
        RowRecorrected = 1,   // lost pairs, gets new C, B, g (the selection of updateCorrectedGradient)
        RowKeepsReference = 2 // lost pairs, keeps its reference correction (tlsph/PairFailure.hpp)
    };

    PairBreaking() = default;
    // rows: the rows of the reference list (owned, and on many ranks the halo's first layer);
    // halo: the halo's particles of a many-rank run (0 on one rank).
    PairBreaking(std::vector<BodyModel> const& bodies, LocalIndex owned, LocalIndex rows, LocalIndex halo,
                 bool preCracks)
        : owned_(owned), rows_(rows), preCracks_(preCracks)
    {
        for (auto const& b : bodies)
        {
            failureModels_ = failureModels_ || b.material.canFail();
            pairCriteria_ = pairCriteria_ || b.pairFailure.active();
            anyCohesive_ = anyCohesive_ || b.pairFailure.cohesive();
        }
        brokenCount_ = Kokkos::View<long[1], MemorySpace>("tlsph::Solver::brokenCount");
        rowLost_ = Kokkos::View<int*, MemorySpace>("tlsph::Solver::rowLostPair", rows);
        if (halo > 0 && failureModels_)
            haloFailed_ = Kokkos::View<int*, MemorySpace>("tlsph::Solver::haloFailed", halo);
    }

    // Some body's material can fail: its particles' pairs break after the stress update.
    bool failureModels() const { return failureModels_; }
    // Some body has a pair failure criterion: stretched pairs break before the kinematics.
    bool pairCriteria() const { return pairCriteria_; }
    // Whether pairs may ever break (rows are then recorrected and need their S, B kept).
    bool breaksPairs() const { return failureModels_ || pairCriteria_ || preCracks_; }
    CohesivePairs<MemorySpace> const& cohesive() const { return cohesive_; }

    // Set-up of a total Lagrangian list: the reverse pairs, the pre-cracks (which use them; then
    // they go), the cohesive pairs' integrity (0 on the pre-cracks). Returns the owned rows'
    // pairs the pre-cracks broke.
    long setUp(std::vector<PreCrack> const& cracks, int dim, int numBodies, Particles const& p, Ghosts const& ghosts,
               Reference& ref, Axisymmetry const& axisymmetric)
    {
        findReversePairs(ref.list(), ghosts);
        long const broken = applyPreCracks(cracks, dim, numBodies, p, ghosts, ref, axisymmetric);
        if (anyCohesive_) // phi = 1 on intact pairs, 0 on the pre-cracks' broken ones
            cohesive_.initialize(Kokkos::View<LocalIndex const*, MemorySpace>(ref.list().indices),
                                 ref.list().numPairs(), rows_, owned_);
        reverse_ = Kokkos::View<PairIndex*, MemorySpace>(); // nothing needs the reverse pairs after the pre-cracks
        return broken;
    }

    // Pair (J, I) of every pair (I, J), for the pre-cracks (they break both directions). A ghost
    // J has no row: its reverse is the pair (source of J, ghost of I with J's reflection). On many
    // ranks the halo's first-layer rows get theirs too, where the reverse row is here: their pairs
    // into the second layer have none. Throws where the list is not symmetric.
    template <class List>
    void findReversePairs(List const& list, Ghosts const& ghosts)
    {
        int const n = owned_, rowCount = rows_, first = ghosts.numSources;
        auto rows = list.rows();
        auto indices = list.indices;
        reverse_ = Kokkos::View<PairIndex*, MemorySpace>(Kokkos::ViewAllocateWithoutInitializing("tlsph::Solver::reverse"),
                                                         list.numPairs());
        auto reverse = reverse_;
        auto ghostSource = ghosts.source;
        auto ghostRefl = ghosts.reflection;
        auto ghostOf = ghosts.ghostOf;
        int missing = 0;
        Kokkos::parallel_reduce(
            "tlsph::Solver::setup::reverse", Kokkos::RangePolicy<execution_space>(execution_space(), 0, rowCount),
            KOKKOS_LAMBDA(int i, int& miss) {
                for (PairIndex q = rows.begin(i); q < rows.end(i); q += rows.stride())
                {
                    int row = indices(q), target = i, m = 0;
                    if (row >= first) // a ghost
                    {
                        m = ghostRefl(row - first);
                        target = ghostOf(i, m);
                        row = ghostSource(row - first);
                    }
                    PairIndex r = -1;
                    if (target >= 0 && row < rowCount)
                        for (PairIndex s = rows.begin(row); s < rows.end(row); s += rows.stride())
                            if (indices(s) == target)
                            {
                                r = s;
                                break;
                            }
                    reverse(q) = r;
                    miss += r < 0 && (i < n || row < rowCount);
                }
            },
            missing);
        if (missing > 0)
            throw std::invalid_argument("tlsph::Solver: the reference neighbour list is not symmetric (" +
                                        std::to_string(missing) +
                                        " pairs): particles of one body must share one smoothing length");
    }

    // Breaks the pairs that cross the pre-cracks (and their mirror images across the symmetry
    // planes, for pairs with a mirror particle), both directions; on the host, once. Returns the
    // owned rows' pairs broken.
    long applyPreCracks(std::vector<PreCrack> const& cracks, int dim, int numBodies, Particles const& p,
                        Ghosts const& ghosts, Reference& ref, Axisymmetry const& axisymmetric)
    {
        if (cracks.empty())
            return 0;
        if (dim < 2)
            throw std::invalid_argument("tlsph::Solver: pre-cracks are cuts in the plane (2D) or through the "
                                        "thickness (3D); this problem is " +
                                        std::to_string(dim) + "D");
        int const n = owned_, rowCount = rows_, first = ghosts.numSources;
        auto const host = Kokkos::HostSpace();
        auto X = Kokkos::create_mirror_view_and_copy(host, p.X);
        auto body = Kokkos::create_mirror_view_and_copy(host, p.body);
        auto const list = hostCopy(ref.list());
        auto const rows = list.rows();
        auto indices = list.indices;
        auto reverse = Kokkos::create_mirror_view_and_copy(host, reverse_);
        // Mirrors of the sources' own layouts (a View<double*[3]> of a GPU is LayoutLeft).
        auto refl = Kokkos::create_mirror_view_and_copy(host, ghosts.reflection);
        auto centre = Kokkos::create_mirror_view_and_copy(host, ghosts.centre);
        for (auto const& c : cracks)
            if (c.body < 0 || c.body >= numBodies)
                throw std::invalid_argument("tlsph::Solver: a pre-crack names body " + std::to_string(c.body) +
                                            ", which has no body model");
        Kokkos::View<int*, Kokkos::HostSpace> lost("lost", rowCount);
        std::vector<int> rowOf(std::size_t(list.numPairs()), -1); // the row of each slot
        for (int i = 0; i < rowCount; ++i)
            for (PairIndex q = rows.begin(i); q < rows.end(i); q += rows.stride())
                rowOf[std::size_t(q)] = i;
        long broken = 0, touched = 0; // pairs of owned rows, of all rows
        auto breakPair = [&](PairIndex q)
        {
            if (q < 0 || indices(q) < 0)
                return;
            indices(q) = -1 - indices(q);
            broken += rowOf[std::size_t(q)] < n;
            ++touched;
            lost(rowOf[std::size_t(q)]) = RowRecorrected; // a notch is reference geometry: its faces are free surfaces
        };
        for (int i = 0; i < rowCount; ++i)
            for (PairIndex q = rows.begin(i); q < rows.end(i); q += rows.stride())
            {
                int const j = indices(q);
                if (j < 0 || j == i)
                    continue;
                int const k = j - first, m = j >= first ? refl(k) : 0;
                double const a[2] = {X(i, 0), X(i, 1)}, b[2] = {X(j, 0), X(j, 1)};
                bool crosses = false;
                for (auto const& c : cracks)
                {
                    if (c.body != body(i))
                        continue;
                    // Between two particles, both directions (the test rounds differently for an
                    // end on the cut): rows (I, J) and (J, I) then agree, also where (J, I) is a
                    // row of another rank only (a first-layer halo row's pair into the second layer).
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
                    breakPair(q);
                    breakPair(reverse(q)); // (J, I) too, whatever the rounding of its own test
                }
            }
        Kokkos::deep_copy(ref.list().indices, indices);
        Kokkos::deep_copy(rowLost_, lost);
        addBroken(broken);
        if (touched > 0)
            updateRowsThatLostPairs(p, ghosts, ref, axisymmetric);
        return broken;
    }

    // Breaks the reference pairs of failed particles (both directions: the same rule runs in row
    // J) and recomputes every row that lost a pair, when a particle failed in this step's stress
    // update (StepFlags, read on the device: no reduction). Every row, the halo's first layer too;
    // the count of the owned rows.
    void breakFailedPairs(Particles const& p, Bodies const& bodies, StepFlags<MemorySpace> const& flags,
                          Ghosts const& ghosts, Reference& ref, Axisymmetry const& axisymmetric)
    {
        int const n = owned_, rowCount = rows_;
        auto rows = ref.list().rows();
        auto indices = ref.list().indices;
        auto failed = p.failed;
        auto rowLost = rowLost_;
        auto count = brokenCount_;
        auto body = p.body;
        Kokkos::parallel_for(
            "tlsph::Solver::breakFailedPairs", Kokkos::RangePolicy<execution_space>(execution_space(), 0, rowCount),
            KOKKOS_LAMBDA(int i) {
                if (!flags.anyFailedNow())
                {
                    rowLost(i) = RowIntact; // nothing failed this step: no row changes
                    return;
                }
                long broken = 0;
                for (PairIndex q = rows.begin(i); q < rows.end(i); q += rows.stride())
                {
                    int const j = indices(q);
                    if (j >= 0 && j != i && (failed(i) != 0 || failed(j) != 0))
                    {
                        indices(q) = -1 - j; // the same rule breaks (J, I) in row J
                        ++broken;
                    }
                }
                rowLost(i) = broken == 0 ? RowIntact
                             : bodies(body(i)).pairFailure.keepsReferenceCorrection() ? RowKeepsReference
                                                                                      : RowRecorrected;
                if (broken > 0 && i < n)
                    Kokkos::atomic_fetch_add(&count(0), broken);
            });
        updateRowsThatLostPairs(p, ghosts, ref, axisymmetric);
    }

    // Breaks the reference pairs whose stretch exceeds their body's critical stretch (both
    // directions), lowers the cohesive pairs' integrity, and recomputes the rows that lost a
    // pair. On the device, no reduction: the rows that lost nothing return at once.
    void breakStretchedPairs(Particles const& p, Bodies const& bodies, Ghosts const& ghosts, Reference& ref,
                             Axisymmetry const& axisymmetric)
    {
        int const n = owned_, rowCount = rows_, first = ghosts.numSources;
        auto rows = ref.list().rows();
        auto indices = ref.list().indices;
        auto rowLost = rowLost_;
        auto count = brokenCount_;
        auto body = p.body;
        auto x = p.x;
        auto X = p.X;
        auto ghostSource = ghosts.source;
        auto ghostRefl = ghosts.reflection;
        auto ghostCentre = ghosts.centre;
        auto damage = p.pairDamage;
        auto sigma = p.sigma;
        auto phi = cohesive_.phi();
        auto dphi = cohesive_.dphi();
        auto changed = cohesive_.rowChanged();
        Kokkos::parallel_for(
            "tlsph::Solver::breakStretchedPairs", Kokkos::RangePolicy<execution_space>(execution_space(), 0, rowCount),
            KOKKOS_LAMBDA(int i) {
                PairFailure const criterion = bodies(body(i)).pairFailure;
                bool const cohesive = criterion.cohesive();
                long broken = 0;
                // Cohesive rows: phi^n+1 = min(phi^n, law(s^n+1)), and its change for the
                // kinematics (tlsph/PairFailure.hpp). Row J forms the same stretch bits for (J, I):
                // phi stays symmetric. Only a row whose phi changed in the last step has changes
                // to clear, and only a row whose phi changes now is read for them (most rows:
                // neither).
                bool const clear = cohesive && changed(i) != 0;
                bool any = false;
                auto lower = [&](PairIndex q, double to)
                {
                    dphi(q) = to - phi(q);
                    phi(q) = to;
                    any = true;
                };
                if (criterion.active())
                    for (PairIndex q = rows.begin(i); q < rows.end(i); q += rows.stride())
                    {
                        int const j = indices(q);
                        if (clear)
                            dphi(q) = 0.0;
                        if (j < 0 || j == i)
                        {
                            // Broken since the last step by a failed particle (breakFailedPairs,
                            // after the stress): its phi falls to 0 now, so the kinematics sees it go.
                            if (cohesive && j < 0 && phi(q) > 0.0)
                                lower(q, 0.0);
                            continue;
                        }
                        int const jOwned = j < first ? j : ghostSource(j - first);
                        if (damage(i) >= criterion.detachDamage || damage(jOwned) >= criterion.detachDamage)
                        {
                            indices(q) = -1 - j; // a detached particle: the damage of both ends, same in row J
                            if (cohesive)
                                lower(q, 0.0);
                            ++broken;
                            continue;
                        }
                        // x_J - x_I and X_J - X_I, formed so that the reverse pair (J, I) gets the
                        // negated bits: for a mirror particle J' of source S across a plane through
                        // c, the reflected components are 2c - (x_I + x_S), which the reverse pair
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
                            if (law < phi(q) &&
                                (criterion.usesStress() || criterion.overstretched(stretch) || pairStress() > 0.0))
                                lower(q, law);
                            if (phi(q) > 0.0)
                                continue;
                            indices(q) = -1 - j; // phi reached 0: the broken pair
                            ++broken;
                        }
                        else if (criterion.breaks(stretch, normalStress))
                        {
                            indices(q) = -1 - j;
                            ++broken;
                        }
                    }
                rowLost(i) = broken == 0                                ? RowIntact
                             : criterion.keepsReferenceCorrection() ? RowKeepsReference
                                                                    : RowRecorrected;
                if (cohesive)
                    changed(i) = any ? 1 : 0;
                if (broken > 0 && i < n)
                    Kokkos::atomic_fetch_add(&count(0), broken);
            });
        updateRowsThatLostPairs(p, ghosts, ref, axisymmetric);
    }

    // After pairs broke (rowLost_ marks the rows): new C, B, A, c (and Q, r) for the rows marked
    // RowRecorrected, their mirror rows, and the pair damage of all. Nothing is copied to the host.
    void updateRowsThatLostPairs(Particles const& p, Ghosts const& ghosts, Reference& ref,
                                 Axisymmetry const& axisymmetric)
    {
        if (!ref.keepsRowCorrections()) // released at set-up: no body of this case breaks pairs
            throw std::runtime_error("tlsph::Solver: pairs are broken, but no body of this case has a failure "
                                     "model, a pair failure criterion or a pre-crack that breaks them");
        Kokkos::View<int const*, MemorySpace> const selected = rowLost_;
        ref.recomputeRows(selected, p.X, p.volume0, p, ghosts);
        updatePairDamage(ref.list(), p);
        // The factored force reads Q = P A^T and r = P c: renew them where A and c changed (a
        // failure breaks pairs between the stress update and the force).
        ref.refactorStress(selected, RowRecorrected, p, rows_, axisymmetric, ghosts);
    }

    // The share of each changed row's pairs that is broken.
    template <class List>
    void updatePairDamage(List const& list, Particles const& p)
    {
        auto rows = list.rows();
        auto indices = list.indices;
        auto rowLost = rowLost_;
        auto damage = p.pairDamage;
        Kokkos::parallel_for(
            "tlsph::Solver::pairDamage", Kokkos::RangePolicy<execution_space>(execution_space(), 0, rows_),
            KOKKOS_LAMBDA(int i) {
                if (rowLost(i) == RowIntact)
                    return;
                int pairs = 0, broken = 0;
                for (PairIndex q = rows.begin(i); q < rows.end(i); q += rows.stride())
                    if (Impl::pairNeighbour(indices(q)) != i)
                    {
                        ++pairs;
                        broken += indices(q) < 0;
                    }
                damage(i) = pairs > 0 ? double(broken) / double(pairs) : 0.0;
            });
    }

    // Many ranks, after the stress state's exchange: a halo particle that failed in this step's
    // stress update breaks pairs here too, counted as a failure of this step (StepFlags), as its
    // owner counted it.
    void flagHaloFailures(Particles const& p, StepFlags<MemorySpace> const& flags, bool flagFailures)
    {
        if (haloFailed_.extent(0) == 0)
            return;
        auto failed = p.failed;
        auto before = haloFailed_;
        int const n = owned_;
        stepFor(
            "tlsph::Solver::haloFailures", execution_space(), 0, int(before.extent(0)),
            KOKKOS_LAMBDA(int k) {
                if (failed(n + k) != before(k))
                {
                    before(k) = failed(n + k);
                    if (flagFailures)
                        flags.failedNow();
                }
            });
    }

    // The pairs of this rank's owned rows broken so far.
    long brokenHere() const
    {
        auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), brokenCount_);
        return long(h(0));
    }

    // The checkpoint: each owned row's pair mask (and integrities), in each row's order whatever
    // the list's layout (a checkpoint restarts on any), the rows in `order`.
    template <class List>
    void save(SolverState& s, List const& deviceList, std::vector<LocalIndex> const& order) const
    {
        std::size_t const n = order.size();
        auto const list = hostCopy(deviceList);
        auto const rows = list.rows();
        auto const indices = list.indices;
        auto phi = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), cohesive_.phi());
        s.rowLength.assign(n, 0);
        for (std::size_t r = 0; r < n; ++r)
            s.rowLength[r] = rows.count(order[r]);
        std::vector<long> start(n + 1, 0);
        for (std::size_t r = 0; r < n; ++r)
            start[r + 1] = start[r] + s.rowLength[r];
        s.pairMask.assign(std::size_t(start[n]), 1);
        if (cohesive_.active())
            s.pairIntegrity.assign(std::size_t(start[n]), 1.0);
        for (std::size_t r = 0; r < n; ++r)
        {
            LocalIndex const k = order[r];
            long slot = start[r];
            for (PairIndex q = rows.begin(k); q < rows.end(k); q += rows.stride(), ++slot)
            {
                s.pairMask[std::size_t(slot)] = std::uint8_t(indices(q) >= 0);
                if (cohesive_.active())
                    s.pairIntegrity[std::size_t(slot)] = phi(q);
            }
        }
    }
    // The checkpoint's per-particle solver fields (the cohesive pairs' fracture work).
    std::vector<std::string> fieldNames() const { return cohesive_.fieldNames(); }
    void saveFields(SolverState& s, std::vector<LocalIndex> const& order) const { cohesive_.save(s, order); }
    template <class FindField, class GidHost>
    void restoreFields(FindField const& field, GidHost const& gid, Impl::SavedRows const& saved, std::size_t owned)
    {
        cohesive_.restore(field, gid, saved, owned);
    }

    // Restart: the saved masks (and integrities) of this rank's rows (savedRows: the saved
    // state's rows by global id), and new C, B, g for every row that lost a pair and recomputes
    // its correction (such a row's correction depends only on its own intact pairs, so this
    // equals the run's own updates). onThisRank(f) runs what only this rank can find wrong,
    // agree() stops every rank or none.
    template <class GidHost, class OnThisRank, class Agree>
    void restore(SolverState const& s, Impl::SavedRows const& savedRows, GidHost const& gid,
                 std::vector<BodyModel> const& bodies, Particles const& p, Ghosts const& ghosts, Reference& ref,
                 Axisymmetry const& axisymmetric, SolverRanks<MemorySpace> const& ranks, OnThisRank&& onThisRank,
                 Agree&& agree)
    {
        auto const list = hostCopy(ref.list());
        auto const rows = list.rows();
        auto const indices = list.indices;
        auto phi = Kokkos::create_mirror_view(cohesive_.phi());
        auto body = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.body);
        Kokkos::View<int*, Kokkos::HostSpace> selected("selected", std::size_t(rows_));
        std::size_t const owned = std::size_t(owned_);
        long broken = 0, touched = 0; // broken pairs of the owned rows, of all rows
        bool const cohesive = cohesive_.active();
        onThisRank(
            [&]
            {
                std::size_t const saved = savedRows.size();
                if (s.rowLength.size() != saved)
                    throw std::runtime_error("the saved pair list has " + std::to_string(s.rowLength.size()) +
                                             " rows, the saved state " + std::to_string(saved));
                std::vector<long> start(saved + 1, 0);
                for (std::size_t r = 0; r < saved; ++r)
                    start[r + 1] = start[r] + s.rowLength[r];
                if (std::size_t(start[saved]) != s.pairMask.size())
                    throw std::runtime_error("the saved pair mask has " + std::to_string(s.pairMask.size()) +
                                             " entries, its rows " + std::to_string(start[saved]));
                if (s.pairIntegrity.size() != (cohesive ? s.pairMask.size() : 0))
                    throw std::runtime_error("the saved state has " + std::to_string(s.pairIntegrity.size()) +
                                             " pair integrities, this case " +
                                             (cohesive ? "one per pair (" + std::to_string(s.pairMask.size()) + ")"
                                                       : std::string("none (no cohesive pairs)")));
                for (std::size_t k = 0; k < std::size_t(rows_); ++k)
                {
                    long const length = rows.count(LocalIndex(k));
                    std::size_t const g = std::size_t(gid(k));
                    std::size_t const r = savedRows(long(g));
                    if (s.rowLength[r] != length)
                        throw std::runtime_error("particle " + std::to_string(g) + " has " +
                                                 std::to_string(s.rowLength[r]) +
                                                 " reference neighbours in the saved state, " +
                                                 std::to_string(length) + " in this case");
                    long slot = start[r];
                    for (PairIndex q = rows.begin(LocalIndex(k)); q < rows.end(LocalIndex(k)); q += rows.stride())
                    {
                        std::size_t const at = std::size_t(slot++);
                        bool const intact = s.pairMask[at] != 0;
                        int const j = Impl::pairNeighbour(indices(q));
                        indices(q) = intact ? j : -1 - j;
                        if (cohesive) // a pair a failed particle broke keeps its phi until the next break
                            phi(q) = s.pairIntegrity[at];
                        if (!intact)
                        {
                            // As the run marked it: a row that keeps its reference correction keeps
                            // the one this solver built (the reference list with the case's pre-cracks).
                            selected(k) = bodies[std::size_t(body(k))].pairFailure.keepsReferenceCorrection()
                                              ? RowKeepsReference
                                              : RowRecorrected;
                            broken += k < owned;
                            ++touched;
                        }
                    }
                }
            });
        agree();
        long const ownedBroken = broken;
        broken = ranks.sum(broken);
        if (broken != s.brokenPairs)
            throw std::runtime_error("the saved pair mask has " + std::to_string(broken) + " broken pairs, the saved count " +
                                     std::to_string(s.brokenPairs));
        Kokkos::deep_copy(ref.list().indices, indices);
        if (cohesive)
            cohesive_.restoreIntegrity(phi);
        auto countHost = Kokkos::create_mirror_view(brokenCount_);
        countHost(0) = ownedBroken;
        Kokkos::deep_copy(brokenCount_, countHost);
        if (touched > 0)
        {
            Kokkos::deep_copy(rowLost_, selected);
            updateRowsThatLostPairs(p, ghosts, ref, axisymmetric);
        }
    }

    double allocatedBytes() const
    {
        auto b = [](auto const& v) { return double(v.span()) * sizeof(typename std::decay_t<decltype(v)>::value_type); };
        return b(rowLost_) + b(brokenCount_) + b(reverse_) + b(haloFailed_) + cohesive_.allocatedBytes();
    }

  private:
    void addBroken(long broken)
    {
        auto countHost = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), brokenCount_);
        countHost(0) += broken;
        Kokkos::deep_copy(brokenCount_, countHost);
    }

    LocalIndex owned_ = 0, rows_ = 0;
    bool preCracks_ = false;
    bool failureModels_ = false; // some material can fail: its pairs break after the stress
    bool pairCriteria_ = false;  // some body has a pair failure criterion
    bool anyCohesive_ = false;
    Kokkos::View<int*, MemorySpace> rowLost_;        // RowChange per row
    Kokkos::View<long[1], MemorySpace> brokenCount_; // reference pairs of the owned rows broken so far
    // The index of pair (J, I) for pair (I, J), until the pre-cracks are cut; for a pair (I, ghost
    // J), the pair (source of J, ghost of I) in the source's row.
    Kokkos::View<PairIndex*, MemorySpace> reverse_;
    Kokkos::View<int*, MemorySpace> haloFailed_; // many ranks: the halo's failure flags before the exchange
    CohesivePairs<MemorySpace> cohesive_; // some body's pairs are cohesive: phi, its change, fracture work
};
} // namespace tlsph
