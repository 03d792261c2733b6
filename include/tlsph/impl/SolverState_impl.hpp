#pragma once
// tlsph::Solver::state and restoreState (included by tlsph/Solver.hpp): the solver's own state
// for checkpoints, gathered on the host in global-id order.
#include <tlsph/Solver.hpp>
#include <tlsph/solver/StateRows.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace tlsph
{

template <class MemorySpace>
SolverState Solver<MemorySpace>::state() const
{
    std::size_t const n = std::size_t(p_.numOwned);
    auto gid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p_.gid);
    // The owned rows by ascending global id: on one rank 0 .. n - 1 (a checkpoint's order); on
    // many ranks this rank's share, which the runner merges with the others'.
    std::vector<LocalIndex> order(n);
    for (std::size_t k = 0; k < n; ++k)
        order[k] = LocalIndex(k);
    std::sort(order.begin(), order.end(), [&](LocalIndex a, LocalIndex b) { return gid(a) < gid(b); });
    SolverState s;
    for (LocalIndex k : order)
        s.gid.push_back(long(gid(k)));
    works_.save(s, order);
    if (contact_.active())
    {
        contact_.save(s, order);
        ranks_.sum(&s.frictionWork, 1); // every rank's (the same on every rank)
    }
    cohesive_.save(s, order);
    s.brokenPairs = brokenPairs();
    if (!anyUpdatedLagrangian_) // UL lists are searched again every step: no mask to keep
    {
        // In each row's order, whatever the list's layout (a checkpoint restarts on any).
        auto const list = hostCopy(list_);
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
            for (PairIndex p = rows.begin(k); p < rows.end(k); p += rows.stride(), ++slot)
            {
                s.pairMask[std::size_t(slot)] = std::uint8_t(indices(p) >= 0);
                if (cohesive_.active())
                    s.pairIntegrity[std::size_t(slot)] = phi(p);
            }
        }
    }
    return s;
}

template <class MemorySpace>
void Solver<MemorySpace>::restoreState(SolverState const& s)
{
    // The saved state holds rows by global id (s.gid, ascending: every particle, or at least this
    // rank's); this rank's rows pick theirs (on many ranks: the owned rows, and the halo's
    // first-layer rows their masks).
    std::size_t const owned = std::size_t(p_.numOwned);
    Impl::SavedRows const savedRows{s.gid};
    // What only this rank can find wrong (its rows) is agreed on before the next collective call:
    // every rank stops, or none.
    std::string problem;
    auto onThisRank = [&](auto&& f)
    {
        try
        {
            f();
        }
        catch (std::exception const& e)
        {
            problem = e.what();
        }
    };
    auto agree = [&]()
    {
        if (ranks_.anyRank(!problem.empty()))
            throw std::runtime_error(problem.empty() ? "the saved state does not fit this case's rows on another rank"
                                                     : problem);
    };
    auto gid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p_.gid);
    std::vector<std::string> expected = WorkAccounts<MemorySpace>::fieldNames();
    if (contact_.active())
    {
        auto const names = Contact<MemorySpace>::fieldNames();
        expected.insert(expected.end(), names.begin(), names.end());
    }
    for (auto const& name : cohesive_.fieldNames())
        expected.push_back(name);
    auto field = [&](std::string const& name) -> SolverState::Field const&
    {
        for (auto const& f : s.fields)
            if (f.name == name)
                return f;
        throw std::runtime_error("the saved state has no solver field '" + name + "'" +
                                 (name.rfind("contact", 0) == 0
                                      ? " (it was written by a run without contact)"
                                      : ""));
    };
    for (auto const& f : s.fields)
        if (std::find(expected.begin(), expected.end(), f.name) == expected.end())
            throw std::runtime_error("the saved state has solver field '" + f.name +
                                     "', which this case does not use" +
                                     (f.name.rfind("contact", 0) == 0
                                          ? " (it was written by a run with contact)"
                                          : ""));
    onThisRank(
        [&]
        {
            works_.restore(field, gid, savedRows, owned);
            cohesive_.restore(field, gid, savedRows, owned);
        });
    agree();
    if (countersRestored_)
    {
        // The counters' works are the sums of these accumulators: a mismatch is a damaged file.
        // Equal to rounding, not to the bit: a run on another number of ranks summed them in
        // another order (the file's checksums catch damage).
        SolverCounters const c = counters();
        WorkAccounts<MemorySpace>::checkTotals({c.hourglassWork, c.externalWork}, restoredCounters_.hourglassWork,
                                               restoredCounters_.externalWork);
    }
    if (contact_.active())
    {
        onThisRank([&] { contact_.restoreFields(field, gid, savedRows, owned); });
        agree();
        ranks_.exchange(contact_.searchPositions()); // the reference halo's, from their owners
        refreshGhostPositions(ghosts_, contact_.searchPositions());
        double friction = contact_.frictionWork();
        ranks_.sum(&friction, 1);
        // Equal to rounding, not to the bit: a run on another number of ranks summed it in
        // another order (the file's checksums catch damage).
        if (std::fabs(friction - s.frictionWork) > 1e-12 * std::max({std::fabs(friction), std::fabs(s.frictionWork), 1e-300}))
            throw std::runtime_error("the saved friction work (" + std::to_string(s.frictionWork) +
                                     " J) is not the sum of the saved per-particle friction works (" +
                                     std::to_string(friction) + " J)");
        contact_.restoreSearch(p_, s.contactSearched);
    }

    // Broken pairs: the saved masks, and new C, B and g for every row that lost a pair and
    // recomputes its correction (such a row's correction depends only on its own intact pairs, so
    // this equals the run's own updates).
    if (anyUpdatedLagrangian_ != s.rowLength.empty())
        throw std::runtime_error(anyUpdatedLagrangian_
                                     ? "the saved state has a reference pair list; this case is "
                                       "updated Lagrangian"
                                     : "the saved state has no reference pair list; this case is "
                                       "total Lagrangian");
    if (!anyUpdatedLagrangian_)
    {
        auto const list = hostCopy(list_);
        auto const rows = list.rows();
        auto const indices = list.indices;
        auto phi = Kokkos::create_mirror_view(cohesive_.phi());
        auto body = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p_.body);
        Kokkos::View<int*, Kokkos::HostSpace> selected("selected", std::size_t(numRows_));
        long broken = 0, touched = 0; // broken pairs of the owned rows, of all rows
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
                if (s.pairIntegrity.size() != (cohesive_.active() ? s.pairMask.size() : 0))
                    throw std::runtime_error("the saved state has " + std::to_string(s.pairIntegrity.size()) +
                                             " pair integrities, this case " +
                                             (cohesive_.active() ? "one per pair (" + std::to_string(s.pairMask.size()) + ")"
                                                           : std::string("none (no cohesive pairs)")));
                for (std::size_t k = 0; k < std::size_t(numRows_); ++k)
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
                    for (PairIndex p = rows.begin(LocalIndex(k)); p < rows.end(LocalIndex(k)); p += rows.stride())
                    {
                        std::size_t const at = std::size_t(slot++);
                        bool const intact = s.pairMask[at] != 0;
                        int const j = Impl::pairNeighbour(indices(p));
                        indices(p) = intact ? j : -1 - j;
                        if (cohesive_.active()) // a pair a failed particle broke keeps its phi until the next break
                            phi(p) = s.pairIntegrity[at];
                        if (!intact)
                        {
                            // As the run marked it: a row that keeps its reference correction keeps the
                            // one this solver built (the reference list with the case's pre-cracks).
                            selected(k) = bodiesHost_[std::size_t(body(k))].pairFailure.keepsReferenceCorrection()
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
        broken = ranks_.sum(broken);
        if (broken != s.brokenPairs)
            throw std::runtime_error("the saved pair mask has " + std::to_string(broken) +
                                     " broken pairs, the saved count " +
                                     std::to_string(s.brokenPairs));
        Kokkos::deep_copy(list_.indices, indices);
        if (cohesive_.active())
            cohesive_.restoreIntegrity(phi);
        auto countHost = Kokkos::create_mirror_view(brokenCount_);
        countHost(0) = ownedBroken;
        Kokkos::deep_copy(brokenCount_, countHost);
        if (touched > 0)
        {
            Kokkos::deep_copy(rowLostPair_, selected);
            updateRowsThatLostPairs();
        }
    }
    exchangeMotion();
    exchangeStressState(false);
    refreshGhostMotion(ghosts_, p_);
    refreshGhostStressState();
}
} // namespace tlsph
