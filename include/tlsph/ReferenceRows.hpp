#pragma once
// The reference list of a set of owned particles with their mirror particles, on the host, as
// the solver makes it (SolverSetup_impl.hpp: radius 2 h, the self pair, pairs within a body):
// what a partition weighs (the pairs of each row) and what a rank's layout is cut from
// (tlsph/RankParticles.hpp, the runner's src/CaseParticles.cpp).
#include <tlsph/MirrorGhosts.hpp>
#include <tlsph/NeighborList.hpp>
#include <tlsph/ParticleSet.hpp>
#include <tlsph/Solver.hpp>

#include <Kokkos_Core.hpp>

#include <vector>

namespace tlsph
{
struct ReferenceRows
{
    NeighborList<Kokkos::HostSpace> list; // a row for every particle of the set
    std::vector<int> ghostSource;         // the source of each mirror particle (index - numOwned)
};

// `maxH`: the largest smoothing length (the mirror layer is 2 maxH deep).
inline ReferenceRows referenceRows(ParticleSet<Kokkos::HostSpace> const& owned, SolverSettings const& settings,
                                   double maxH)
{
    using Host = Kokkos::HostSpace;
    MirrorGhosts<Host> ghosts;
    auto const planes = mirrorPlanes(settings);
    ParticleSet<Host> withMirrors = planes.empty() ? owned : addMirrorGhosts(owned, planes, 2.0 * maxH, ghosts);
    LocalIndex const total = withMirrors.numTotal();
    Kokkos::View<double*, Host> radius("tlsph::referenceRows::radius", total);
    for (LocalIndex i = 0; i < total; ++i)
        radius(i) = 2.0 * withMirrors.h(i);
    SearchOptions so;
    so.dim = settings.dim;
    so.includeSelf = true;
    so.filter = BodyFilter::SameBody;
    ReferenceRows out;
    out.list = hostCopy(buildNeighborList(Kokkos::DefaultHostExecutionSpace(), withMirrors.X, radius,
                                          withMirrors.body, owned.numOwned, total, so));
    out.ghostSource.resize(std::size_t(ghosts.numGhost));
    for (int k = 0; k < ghosts.numGhost; ++k)
        out.ghostSource[std::size_t(k)] = ghosts.source(k);
    return out;
}
} // namespace tlsph
