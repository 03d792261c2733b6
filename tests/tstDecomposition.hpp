// Partitions of the reference configuration over ranks and their halos (tlsph/Decomposition.hpp),
// against a brute-force search of the reference positions.
#include "SolverSetup.hpp"
#include "TestHelpers.hpp"

#include <tlsph/Decomposition.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace
{
using ExecSpace = TEST_EXECSPACE;
using MemSpace = TEST_MEMSPACE;
using namespace tlsph;
using tlsph::test::host;

// Two bodies of different spacing beside a mirror plane x = 0 (3D), as a solver builds them.
Solver<MemSpace> twoBodies()
{
    ParticleBuilder pb(3);
    double const dx = 0.1;
    pb.addBody(latticeBox(3, {0, 0, 0}, {1.2, 0.6, 0.4}, dx, 0.1, 3), 0, dx, 1000.0, 1.3);
    pb.addBody(latticeBox(3, {0, 0, 0.5}, {0.6, 0.6, 0.8}, 0.5 * dx, 0.1, 5), 1, 0.5 * dx, 1000.0, 1.3);
    BodyModel a = tlsph::test::elasticBody(1000.0, 1e9, 0.3, dx);
    BodyModel b = tlsph::test::elasticBody(1000.0, 1e9, 0.3, 0.5 * dx);
    SolverSettings s;
    s.dim = 3;
    s.symmetryPlanes = {{0, 0.0}};
    return Solver<MemSpace>(pb.build<MemSpace>(), {a, b}, s);
}

TEST(TLSPH_SUITE(Decomposition), HaloOfEveryPartMatchesABruteForceSearch)
{
    // The halo that partHalos reads off the reference list, against the particles (and the
    // mirror images across x = 0, counted as their sources) that a brute-force distance search
    // finds within 2h of some particle of the part and in its body, owned by another part.
    auto solver = twoBodies();
    auto const& q = std::as_const(solver).particles();
    int const n = q.numOwned;
    auto X = host(q.X);
    auto h = host(q.h);
    auto body = host(q.body);
    auto const list = hostCopy(solver.referenceList());
    auto const sources = host(std::as_const(solver).ghosts().source);
    std::vector<int> const ghostSource(sources.data(), sources.data() + sources.extent(0));
    std::vector<std::array<double, 3>> position(static_cast<std::size_t>(n));
    std::vector<double> weight(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i)
    {
        position[std::size_t(i)] = {X(i, 0), X(i, 1), X(i, 2)};
        weight[std::size_t(i)] = list.rows().count(i);
    }
    for (auto const method : {PartitionMethod::MortonRanges, PartitionMethod::CoordinateBisection})
        for (int parts : {2, 3, 7})
        {
            SCOPED_TRACE(std::string(partitionMethodName(method)) + ", " + std::to_string(parts) + " parts");
            auto const part = partitionParticles(position, weight, parts, 3, method);
            auto const halos = partHalos(part, parts, list, ghostSource);
            std::vector<std::set<int>> halo(static_cast<std::size_t>(parts));
            std::vector<long> remote(static_cast<std::size_t>(parts), 0), pairs(std::size_t(parts), 0);
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j)
                    for (int image = 0; image < 2; ++image) // j itself, then its mirror across x = 0
                    {
                        if (body(i) != body(j))
                            continue;
                        double const xj = image == 0 ? X(j, 0) : -X(j, 0);
                        double const d2 = (xj - X(i, 0)) * (xj - X(i, 0)) + (X(j, 1) - X(i, 1)) * (X(j, 1) - X(i, 1)) +
                                          (X(j, 2) - X(i, 2)) * (X(j, 2) - X(i, 2));
                        if (!(d2 < 4.0 * h(i) * h(i)) || (image == 1 && X(j, 0) > 2.0 * h(i)))
                            continue;
                        int const r = part[std::size_t(i)];
                        ++pairs[std::size_t(r)];
                        if (part[std::size_t(j)] != r)
                        {
                            halo[std::size_t(r)].insert(j);
                            ++remote[std::size_t(r)];
                        }
                    }
            long owned = 0;
            for (int r = 0; r < parts; ++r)
            {
                EXPECT_GT(halos[std::size_t(r)].owned, 0) << "rank " << r;
                owned += halos[std::size_t(r)].owned;
                EXPECT_EQ(halos[std::size_t(r)].halo, long(halo[std::size_t(r)].size())) << "rank " << r;
                EXPECT_EQ(halos[std::size_t(r)].remotePairs, remote[std::size_t(r)]) << "rank " << r;
                EXPECT_EQ(halos[std::size_t(r)].pairs, pairs[std::size_t(r)]) << "rank " << r;
            }
            EXPECT_EQ(owned, n);
        }
}

TEST(TLSPH_SUITE(Decomposition), PartsAreBalancedByPairsAndShapedAsPromised)
{
    // Weight balance (the pairs of each part's rows; the finer body's particles have as many
    // pairs as the coarse one's, so particle counts differ where a part holds both): Morton ranges
    // are within one particle's weight of the mean (the midpoint rule), the bisection within
    // one particle's weight per level. Morton parts are contiguous ranges of the Morton curve;
    // bisection parts are boxes whose interiors do not overlap.
    auto solver = twoBodies();
    auto const& q = std::as_const(solver).particles();
    int const n = q.numOwned;
    auto X = host(q.X);
    auto const hostList = hostCopy(solver.referenceList());
    auto const rows = hostList.rows();
    std::vector<std::array<double, 3>> position(static_cast<std::size_t>(n));
    std::vector<double> weight(static_cast<std::size_t>(n));
    double total = 0.0, heaviest = 0.0;
    for (int i = 0; i < n; ++i)
    {
        position[std::size_t(i)] = {X(i, 0), X(i, 1), X(i, 2)};
        weight[std::size_t(i)] = rows.count(i);
        total += weight[std::size_t(i)];
        heaviest = std::max(heaviest, weight[std::size_t(i)]);
    }
    for (int parts : {2, 5, 8})
    {
        SCOPED_TRACE(std::to_string(parts) + " parts");
        double const mean = total / parts;
        auto const morton = partitionParticles(position, weight, parts, 3, PartitionMethod::MortonRanges);
        auto const rcb = partitionParticles(position, weight, parts, 3, PartitionMethod::CoordinateBisection);
        // The cuts place every particle by its position and id alone, inside its part's box.
        std::vector<GlobalId> id(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i)
            id[std::size_t(i)] = i;
        auto const tree = bisectionTree(position, id, weight, parts, 3);
        EXPECT_EQ(tree.parts(), parts);
        int misplaced = 0;
        for (int i = 0; i < n; ++i)
            misplaced += tree.partOf(position[std::size_t(i)], i) != rcb[std::size_t(i)] ||
                         tree.distanceTo(rcb[std::size_t(i)], position[std::size_t(i)], 3) != 0.0;
        EXPECT_EQ(misplaced, 0);
        std::vector<double> wm(static_cast<std::size_t>(parts), 0.0), wr(std::size_t(parts), 0.0);
        std::vector<std::array<double, 6>> box(static_cast<std::size_t>(parts), {1e9, 1e9, 1e9, -1e9, -1e9, -1e9});
        auto const curve = mortonOrder(position); // Morton parts: contiguous along it
        for (int k = 1; k < n; ++k)
        {
            EXPECT_GE(morton[std::size_t(curve[std::size_t(k)])], morton[std::size_t(curve[std::size_t(k - 1)])])
                << "particle " << curve[std::size_t(k)];
        }
        for (int i = 0; i < n; ++i)
        {
            wm[std::size_t(morton[std::size_t(i)])] += weight[std::size_t(i)];
            wr[std::size_t(rcb[std::size_t(i)])] += weight[std::size_t(i)];
            auto& b = box[std::size_t(rcb[std::size_t(i)])];
            for (int a = 0; a < 3; ++a)
            {
                b[std::size_t(a)] = std::min(b[std::size_t(a)], X(i, a));
                b[std::size_t(a + 3)] = std::max(b[std::size_t(a + 3)], X(i, a));
            }
        }
        int levels = 0;
        while ((1 << levels) < parts)
            ++levels;
        for (int r = 0; r < parts; ++r)
        {
            EXPECT_LE(std::fabs(wm[std::size_t(r)] - mean), heaviest) << "Morton part " << r;
            EXPECT_LE(std::fabs(wr[std::size_t(r)] - mean), levels * heaviest) << "bisection part " << r;
            for (int s = r + 1; s < parts; ++s)
            {
                bool apart = false;
                for (int a = 0; a < 3; ++a)
                    apart = apart || box[std::size_t(r)][std::size_t(a + 3)] <= box[std::size_t(s)][std::size_t(a)] ||
                            box[std::size_t(s)][std::size_t(a + 3)] <= box[std::size_t(r)][std::size_t(a)];
                EXPECT_TRUE(apart) << "bisection parts " << r << " and " << s << " overlap";
            }
        }
    }
    EXPECT_THROW(partitionParticles(position, weight, 0, 3, PartitionMethod::MortonRanges), std::invalid_argument);
    EXPECT_THROW(partitionParticles(position, weight, n + 1, 3, PartitionMethod::CoordinateBisection),
                 std::invalid_argument);
}
} // namespace
