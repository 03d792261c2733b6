// The halo exchange under MPI (tlsph/HaloExchange.hpp), run by CTest with mpirun -np 2 and 3:
// every rank owns a part of a jittered 3D lattice (tlsph/Decomposition.hpp), exchanges particle
// fields, and checks every halo row against the value its owner wrote (a function of the global
// id that only the owner sets).
#include <tlsph/Decomposition.hpp>
#include <tlsph/HaloExchange.hpp>
#include <tlsph/NeighborList.hpp>

#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <map>
#include <random>

namespace
{
using namespace tlsph;
using Memory = Kokkos::HostSpace;
using Exec = Kokkos::DefaultHostExecutionSpace;

struct Lattice
{
    std::vector<std::array<double, 3>> X;
    NeighborList<Memory> list;
};

// 14 x 12 x 10 points, spacing 1, jittered by 0.1, support radius 2.4 (about 53 neighbours).
Lattice lattice()
{
    Lattice l;
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> jitter(-0.1, 0.1);
    for (int k = 0; k < 10; ++k)
        for (int j = 0; j < 12; ++j)
            for (int i = 0; i < 14; ++i)
                l.X.push_back({i + jitter(rng), j + jitter(rng), k + jitter(rng)});
    int const n = int(l.X.size());
    Kokkos::View<double* [3], Memory> x("x", n);
    Kokkos::View<double*, Memory> radius("radius", n);
    Kokkos::View<int*, Memory> body("body", n);
    for (int i = 0; i < n; ++i)
    {
        for (int c = 0; c < 3; ++c)
            x(i, c) = l.X[std::size_t(i)][std::size_t(c)];
        radius(i) = 2.4;
    }
    SearchOptions so;
    so.dim = 3;
    l.list = hostCopy(buildNeighborList(Exec(), x, radius, body, n, n, so));
    return l;
}

double value(long gid, int c) { return 1000.0 * double(gid) + c + 0.25; }

TEST(MpiHalo, EveryHaloRowHoldsItsOwnersValue)
{
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    ASSERT_GE(size, 2) << "run under mpirun -np 2 or more";
    auto const l = lattice();
    std::vector<double> weight(l.X.size());
    auto const rows = l.list.rows();
    for (std::size_t i = 0; i < l.X.size(); ++i)
        weight[i] = rows.count(LocalIndex(i));
    for (auto const method : {PartitionMethod::MortonRanges, PartitionMethod::CoordinateBisection})
    {
        SCOPED_TRACE(partitionMethodName(method));
        auto const part = partitionParticles(l.X, weight, size, 3, method);
        auto const layout = rankLayout(part, rank, l.list, {});
        // The halo is the brute-force one of tlsph/Decomposition.hpp's test (partHalos).
        auto const halos = partHalos(part, size, l.list, {});
        ASSERT_EQ(long(layout.numOwned), halos[std::size_t(rank)].owned);
        ASSERT_EQ(long(layout.gid.size()) - long(layout.numOwned), halos[std::size_t(rank)].halo);
        std::vector<HaloNeighbour> neighbours;
        for (std::size_t k = 0; k < layout.neighbourRanks.size(); ++k)
            neighbours.push_back({layout.neighbourRanks[k], layout.send[k], layout.receive[k]});
        HaloExchange<Memory> halo(MPI_COMM_WORLD, neighbours);
        EXPECT_EQ(halo.rowsReceived(), layout.gid.size() - std::size_t(layout.numOwned));
        std::size_t const local = layout.gid.size();
        Kokkos::View<double* [3], Memory> vec("vec", local);
        Kokkos::View<double* [3][3], Memory> ten("ten", local);
        for (std::size_t k = 0; k < local; ++k)
            for (int c = 0; c < 9; ++c)
            {
                bool const owned = k < std::size_t(layout.numOwned);
                double const v = owned ? value(layout.gid[k], c) : std::nan("");
                if (c < 3)
                    vec(k, c) = v;
                ten(k, c / 3, c % 3) = -v;
            }
        halo.exchange(vec);
        halo.exchange(ten);
        long wrong = 0;
        for (std::size_t k = 0; k < local; ++k)
            for (int c = 0; c < 9; ++c)
            {
                wrong += c < 3 && vec(k, c) != value(layout.gid[k], c);
                wrong += ten(k, c / 3, c % 3) != -value(layout.gid[k], c);
            }
        EXPECT_EQ(wrong, 0) << "rank " << rank;
        EXPECT_EQ(halo.bytesSent(), double(halo.rowsSent()) * (3 + 9) * sizeof(double));
        // What every rank sent is what the others received.
        long sent = long(halo.rowsSent()), received = long(halo.rowsReceived()), allSent = 0, allReceived = 0;
        MPI_Allreduce(&sent, &allSent, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
        MPI_Allreduce(&received, &allReceived, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
        EXPECT_EQ(allSent, allReceived);
        if (rank == 0)
            std::printf("[mpi halo] %s over %d ranks: %ld rows exchanged per field\n", partitionMethodName(method),
                        size, allSent);
    }
}

// Two layers (what the solver's ranks hold, tlsph/SolverRanks.hpp): every pair of every row the
// rank keeps (owned and first layer) reaches a particle the rank holds, every second-layer
// particle is reached by a first-layer row, and one exchange of an int and a double field
// together fills every halo row with its owner's values.
TEST(MpiHalo, TwoLayersHoldEveryRowTheRankKeeps)
{
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    auto const l = lattice();
    std::vector<double> weight(l.X.size(), 1.0);
    auto const part = partitionParticles(l.X, weight, size, 3, PartitionMethod::CoordinateBisection);
    auto const layout = rankLayout(part, rank, l.list, {}, 2);
    std::map<long, LocalIndex> local;
    for (std::size_t k = 0; k < layout.gid.size(); ++k)
        local[layout.gid[k]] = LocalIndex(k);
    auto const rows = l.list.rows();
    long unreached = 0;
    std::vector<int> reachedByFirst(layout.gid.size(), 0);
    for (LocalIndex k = 0; k < layout.numRows; ++k)
        for (PairIndex p = rows.begin(LocalIndex(layout.gid[std::size_t(k)]));
             p < rows.end(LocalIndex(layout.gid[std::size_t(k)])); p += rows.stride())
        {
            auto const it = local.find(l.list.indices(p));
            if (it == local.end())
                ++unreached;
            else if (k >= layout.numOwned)
                reachedByFirst[std::size_t(it->second)] = 1;
        }
    EXPECT_EQ(unreached, 0) << "rank " << rank;
    long idle = 0;
    for (std::size_t k = std::size_t(layout.numRows); k < layout.gid.size(); ++k)
        idle += reachedByFirst[k] == 0;
    EXPECT_EQ(idle, 0) << "second-layer particles no first-layer row reaches";
    EXPECT_GT(long(layout.gid.size()), long(layout.numRows)) << "a second layer";

    std::vector<HaloNeighbour> neighbours;
    for (std::size_t k = 0; k < layout.neighbourRanks.size(); ++k)
        neighbours.push_back({layout.neighbourRanks[k], layout.send[k], layout.receive[k]});
    HaloExchange<Memory> halo(MPI_COMM_WORLD, neighbours);
    EXPECT_EQ(halo.rowsReceived(), layout.gid.size() - std::size_t(layout.numOwned));
    Kokkos::View<int*, Memory> id("id", layout.gid.size());
    Kokkos::View<double* [3], Memory> vec("vec", layout.gid.size());
    for (std::size_t k = 0; k < layout.gid.size(); ++k)
    {
        bool const owned = k < std::size_t(layout.numOwned);
        id(k) = owned ? int(layout.gid[k]) : -1;
        for (int c = 0; c < 3; ++c)
            vec(k, c) = owned ? value(layout.gid[k], c) : std::nan("");
    }
    halo.exchange(id, vec);
    long wrong = 0;
    for (std::size_t k = 0; k < layout.gid.size(); ++k)
    {
        wrong += id(k) != int(layout.gid[k]);
        for (int c = 0; c < 3; ++c)
            wrong += vec(k, c) != value(layout.gid[k], c);
    }
    EXPECT_EQ(wrong, 0) << "rank " << rank;
    EXPECT_EQ(halo.exchanges(), 1);
    EXPECT_EQ(halo.bytesSent(), double(halo.rowsSent()) * 4 * sizeof(double));
}
} // namespace
