// A case's particles on one rank of a many-rank run (CaseParticles.hpp).
#include "CaseParticles.hpp"
#include "CaseSize.hpp"
#include "CaseBuild.hpp"
#include "CaseSolverTypes.hpp"

#include <tlsph/ReferenceRows.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace tlsph
{
double partitionWeight(DynamicsCase const& c, int body)
{
    return std::round(estimateBodySize(c, std::size_t(body)).pairsPerParticle);
}

BisectionTree caseBisection(DynamicsCase const& c, ParticleBuilder const& pb, int parts,
                            PointReductions const& reduce)
{
    std::vector<double> perBody(c.bodies.size()), weight(pb.size());
    for (std::size_t b = 0; b < c.bodies.size(); ++b)
        perBody[b] = partitionWeight(c, int(b));
    for (std::size_t i = 0; i < pb.size(); ++i)
        weight[i] = perBody[std::size_t(pb.body[i])];
    return bisectionTree(pb.X, pb.gid, weight, parts, c.dim, reduce);
}

RankCaseParticles rankCaseParticles(DynamicsCase const& c, MemoryLimit const& limit,
                                    RunRanks const& ranks)
{
    int const size = ranks.size(), rank = ranks.rank();
    RankCaseParticles out;
    PointReductions const reduce{[&](std::vector<double>& v) { ranks.sum(v); },
                                 [&](std::vector<double>& v) { ranks.max(v); }};
    // 1. A share of the particles: the cuts, and the problem's ordering grid (its box and each
    // body's smallest h: the orderingGrid that one rank builds from every particle).
    BisectionTree tree;
    OrderingGrid grid;
    {
        auto share = buildCaseParticles(
            c, limit, [&](Point3 const&, GlobalId g) { return g % size == rank; }, size);
        out.probes = share.probes;
        out.total = share.total;
        out.mostHeld = long(share.particles.size());
        tree = caseBisection(c, share.particles, size, reduce);
        double const inf = std::numeric_limits<double>::infinity();
        std::size_t const bodies = c.bodies.size();
        std::vector<double> extent(6 + bodies, -inf); // the maxima of X, of -X and of each body's -h
        for (std::size_t i = 0; i < share.particles.size(); ++i)
        {
            for (std::size_t d = 0; d < 3; ++d)
            {
                extent[d] = std::max(extent[d], share.particles.X[i][d]);
                extent[3 + d] = std::max(extent[3 + d], -share.particles.X[i][d]);
            }
            auto const b = std::size_t(share.particles.body[i]);
            extent[6 + b] = std::max(extent[6 + b], -share.particles.h[i]);
        }
        ranks.max(extent);
        for (std::size_t d = 0; d < 3; ++d)
        {
            grid.lo[d] = -extent[3 + d];
            grid.hi[d] = extent[d];
        }
        grid.cell.resize(bodies);
        for (std::size_t b = 0; b < bodies; ++b)
            grid.cell[b] = 0.5 * -extent[6 + b]; // +inf for a body without particles
    }
    // 2. The particles near this rank's first box: the pairs of its own rows, the weights of the
    // cut a run makes (the work of each row; the first cut only estimated them by body).
    double maxH = 0.0;
    for (auto const& b : c.bodies)
        maxH = std::max(maxH, b.hFactor * b.spacing);
    double const reach = std::max(4.0 * maxH, neighbourCheckReach(c)) * (1.0 + 1e-9);
    auto const settings = solverSettings(c);
    {
        auto first = buildCaseParticles(
            c, limit, [&](Point3 const& p, GlobalId) { return tree.distanceTo(rank, p, c.dim) <= reach; }, size);
        out.mostHeld = std::max(out.mostHeld, long(first.particles.size()));
        auto const set = first.particles.build<Kokkos::HostSpace>(false);
        first = CaseParticles{ParticleBuilder(c.dim), 0, {}};
        auto const reference = referenceRows(set, settings, maxH);
        auto const rows = reference.list.rows(); // views of reference.list
        std::vector<Point3> X;
        std::vector<GlobalId> gid;
        std::vector<double> pairs;
        for (LocalIndex k = 0; k < set.numOwned; ++k)
        {
            Point3 const p{set.X(k, 0), set.X(k, 1), set.X(k, 2)};
            if (tree.partOf(p, set.gid(k)) != rank)
                continue;
            X.push_back(p);
            gid.push_back(set.gid(k));
            pairs.push_back(double(rows.count(k)));
        }
        tree = bisectionTree(X, gid, pairs, size, c.dim, reduce);
    }
    // 3. This rank's part and what lies within the halo layers and the checks' reach of it.
    auto near = buildCaseParticles(
        c, limit, [&](Point3 const& p, GlobalId) { return tree.distanceTo(rank, p, c.dim) <= reach; }, size);
    auto const& pb = near.particles;
    out.mostHeld = std::max(out.mostHeld, long(pb.size()));
    std::vector<char> owned(pb.size());
    for (std::size_t i = 0; i < pb.size(); ++i)
        owned[i] = tree.partOf(pb.X[i], pb.gid[i]) == rank;
    checkParticleNeighbours(c, pb, owned, ranks);
    out.particles = pb.build<Kokkos::HostSpace>(true, grid);
    out.cuts = tree;
    out.part.resize(pb.size());
    for (std::size_t k = 0; k < pb.size(); ++k)
        out.part[k] =
            tree.partOf({out.particles.X(k, 0), out.particles.X(k, 1), out.particles.X(k, 2)},
                        out.particles.gid(k));
    return out;
}
} // namespace tlsph
