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
    breaking_.saveFields(s, order);
    s.brokenPairs = brokenPairs();
    if (!reference_.updatedLagrangian()) // UL lists are searched again every step: no mask to keep
        breaking_.save(s, reference_.list(), order);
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
    for (auto const& name : breaking_.fieldNames())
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
            breaking_.restoreFields(field, gid, savedRows, owned);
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

    // Broken pairs: the saved masks (tlsph/solver/PairBreaking.hpp).
    bool const updatedLagrangian = reference_.updatedLagrangian();
    if (updatedLagrangian != s.rowLength.empty())
        throw std::runtime_error(updatedLagrangian ? "the saved state has a reference pair list; this case is "
                                                     "updated Lagrangian"
                                                   : "the saved state has no reference pair list; this case is "
                                                     "total Lagrangian");
    if (!updatedLagrangian)
        breaking_.restore(s, savedRows, gid, bodiesHost_, p_, ghosts_, reference_, axisymmetry(), ranks_, onThisRank,
                          agree);
    exchangeMotion();
    exchangeStressState(false);
    refreshGhostMotion(ghosts_, p_);
    refreshGhostStressState();
}
} // namespace tlsph
