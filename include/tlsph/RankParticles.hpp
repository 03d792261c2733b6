#pragma once
// One rank's particles for a many-rank run (MPI): its part of a partition of the reference
// configuration (tlsph/Decomposition.hpp, recursive coordinate bisection by default), then the
// two halo layers its solver needs (tlsph/SolverRanks.hpp), with every field copied from the
// particles it was given, and the halo's description for the Solver's constructor:
//
//   auto part = rankParticles(near, partOfEach, settings, MPI_COMM_WORLD);
//   Solver<Memory> solver(part.particles, bodies, settings, part.halo);
//
// `near` is what a rank builds of the problem (the runner: src/CaseParticles.cpp): the particles
// of its part and every particle within two kernel supports (4 h) of its part's box; no rank holds
// every particle. distributeParticles does the same from the set of all particles (tests, the
// perf harness).
#ifdef TLSPH_HAVE_MPI
#include <tlsph/Decomposition.hpp>
#include <tlsph/ParticleSet.hpp>
#include <tlsph/ReferenceRows.hpp>
#include <tlsph/Solver.hpp>
#include <tlsph/SolverRanks.hpp>

#include <Kokkos_Core.hpp>
#include <mpi.h>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace tlsph
{
template <class MemorySpace>
struct RankParticles
{
    ParticleSet<MemorySpace> particles; // [owned | halo]
    RankHalo halo;
    RankLayout layout;       // local row -> global id, and the exchange lists
    std::vector<int> part;   // the rank of every particle given
};

// `near`: this rank's particles and every particle within 4 h (two kernel supports, h the largest
// smoothing length) of them, owned (no ghosts), in the order of the problem's ordering grid
// (tlsph/ParticleBuilder.hpp; every rank then agrees on the order of what it exchanges);
// `part`: the rank of each; `settings`: the problem's (its dimension and mirror planes).
template <class MemorySpace>
RankParticles<MemorySpace> rankParticles(ParticleSet<Kokkos::HostSpace> const& near, std::vector<int> const& part,
                                         SolverSettings const& settings, MPI_Comm comm)
{
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    if (near.numGhost != 0)
        throw std::invalid_argument("tlsph::rankParticles: the particles given have ghosts");
    LocalIndex const n = near.numOwned;
    if (part.size() != std::size_t(n))
        throw std::invalid_argument("tlsph::rankParticles: " + std::to_string(part.size()) + " parts for " +
                                    std::to_string(n) + " particles");
    // The reference list of the particles with their mirror particles, as the solver makes it.
    double maxH = 0.0;
    for (LocalIndex i = 0; i < n; ++i)
        maxH = near.h(i) > maxH ? near.h(i) : maxH;
    MPI_Allreduce(MPI_IN_PLACE, &maxH, 1, MPI_DOUBLE, MPI_MAX, comm); // the mirror layer of one rank
    auto const reference = referenceRows(near, settings, maxH);

    RankParticles<MemorySpace> out;
    out.part = part;
    out.layout = rankLayout(part, rank, reference.list, reference.ghostSource, 2);
    auto const& layout = out.layout;

    // This rank's particles: [owned | halo], every field copied from its row in `near`.
    LocalIndex const local = LocalIndex(layout.gid.size());
    out.particles = ParticleSet<MemorySpace>(near.dim, layout.numOwned, local - layout.numOwned);
    ParticleSet<MemorySpace>::forEachField(
        [&](char const*, auto& to, auto const& from)
        {
            auto m = Kokkos::create_mirror_view(to);
            using View = std::decay_t<decltype(to)>;
            for (LocalIndex k = 0; k < local; ++k)
            {
                LocalIndex const g = LocalIndex(layout.gid[std::size_t(k)]);
                if constexpr (int(View::rank) == 1)
                    m(k) = from(g);
                else if constexpr (int(View::rank) == 2)
                    for (std::size_t a = 0; a < to.extent(1); ++a)
                        m(k, a) = from(g, a);
                else
                    for (std::size_t a = 0; a < to.extent(1); ++a)
                        for (std::size_t b = 0; b < to.extent(2); ++b)
                            m(k, a, b) = from(g, a, b);
            }
            Kokkos::deep_copy(to, m);
        },
        out.particles, near);
    out.halo.rows = layout.numRows - layout.numOwned;
    out.halo.particles = local - layout.numOwned;
    out.halo.comm = comm;
    for (std::size_t k = 0; k < layout.neighbourRanks.size(); ++k)
        out.halo.neighbours.push_back({layout.neighbourRanks[k], layout.send[k], layout.receive[k]});
    return out;
}

// The same from every particle of the problem, `all` (owned, no ghosts, in the order the case
// builds them), partitioned here by their reference pairs as a run's second cut is.
template <class MemorySpace, class AllMemory>
RankParticles<MemorySpace> distributeParticles(ParticleSet<AllMemory> const& all, SolverSettings const& settings,
                                               MPI_Comm comm,
                                               PartitionMethod method = PartitionMethod::CoordinateBisection)
{
    using Host = Kokkos::HostSpace;
    int size = 1;
    MPI_Comm_size(comm, &size);
    if (all.numGhost != 0)
        throw std::invalid_argument("tlsph::distributeParticles: the set of all particles has ghosts");
    LocalIndex const n = all.numOwned;
    ParticleSet<Host> global(all.dim, n);
    ParticleSet<Host>::forEachField(
        [](char const*, auto& to, auto const& from) { Kokkos::deep_copy(to, Kokkos::create_mirror_view_and_copy(Host(), from)); },
        global, all);
    // The weight of a particle: the pairs of its row (its mirror particles' included).
    double maxH = 0.0;
    for (LocalIndex i = 0; i < n; ++i)
        maxH = global.h(i) > maxH ? global.h(i) : maxH;
    auto const list = referenceRows(global, settings, maxH).list;
    auto const rows = list.rows();
    std::vector<std::array<double, 3>> X(static_cast<std::size_t>(n));
    std::vector<double> weight(static_cast<std::size_t>(n));
    std::vector<GlobalId> gid(static_cast<std::size_t>(n));
    for (LocalIndex i = 0; i < n; ++i)
    {
        for (int c = 0; c < 3; ++c)
            X[std::size_t(i)][std::size_t(c)] = global.X(i, c);
        weight[std::size_t(i)] = rows.count(i);
        gid[std::size_t(i)] = global.gid(i);
    }
    // The cut a run makes (src/CaseParticles.cpp): by each row's pairs, a plane split by global id.
    return rankParticles<MemorySpace>(global, partitionParticles(X, weight, size, settings.dim, method, gid),
                                      settings, comm);
}
} // namespace tlsph
#endif // TLSPH_HAVE_MPI
