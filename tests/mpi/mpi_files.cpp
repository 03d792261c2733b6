// The rows of a file on many ranks (src/RunRanks.hpp, src/Checkpoint.hpp): every rank's block of
// the rows is whole units of fileUnitRows in rank order; particles move from the ranks that own
// them to the rank whose block holds their global id and back; a checkpoint that every rank
// wrote its block of reads back as one (the same rows and the same checksums as a one-process
// write), and a damaged one is refused on every rank. Every value is a function of the global id
// and the component, set only by the particle's owner.
#include "Checkpoint.hpp"
#include "MpiWorld.hpp"
#include "RunRanks.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <filesystem>
#include <numeric>
#include <random>

namespace
{
using namespace tlsph;
using tlsph::test::worldRank;
using tlsph::test::worldSize;

std::size_t const total = 2 * fileUnitRows + 500; // three units: a short last one

double value(long gid, std::size_t c) { return 1000.0 * double(gid) + double(c) + 0.25; }

// Every field of row k set to value(gid[k], c) (integers: its integer part).
HostParticles particlesWithIds(std::vector<GlobalId> const& gid)
{
    HostParticles h(3, LocalIndex(gid.size()));
    forEachParticleField(h,
                         [&](char const* name, auto& view)
                         {
                             using T = typename std::decay_t<decltype(view)>::non_const_value_type;
                             std::size_t const w = Impl::rowWidth(view);
                             for (std::size_t k = 0; k < gid.size(); ++k)
                                 for (std::size_t c = 0; c < w; ++c)
                                     view.data()[k * w + c] =
                                         std::string(name) == "gid" ? T(gid[k]) : T(value(gid[k], c));
                         });
    return h;
}

// Rows whose fields are not value(gid, c), as "field row" ("" if none).
std::string wrongRow(HostParticles const& h, std::vector<GlobalId> const& gid)
{
    std::string wrong;
    auto copy = h;
    forEachParticleField(copy,
                         [&](char const* name, auto& view)
                         {
                             using T = typename std::decay_t<decltype(view)>::non_const_value_type;
                             std::size_t const w = Impl::rowWidth(view);
                             for (std::size_t k = 0; k < gid.size() && wrong.empty(); ++k)
                                 for (std::size_t c = 0; c < w; ++c)
                                 {
                                     T const want = std::string(name) == "gid" ? T(gid[k]) : T(value(gid[k], c));
                                     if (view.data()[k * w + c] != want)
                                         wrong = std::string(name) + " " + std::to_string(k);
                                 }
                         });
    return wrong;
}

// This rank's particles: every size-th global id from its rank, in a shuffled order.
std::vector<GlobalId> ownedIds()
{
    std::vector<GlobalId> gid;
    for (std::size_t g = std::size_t(worldRank()); g < total; g += std::size_t(worldSize()))
        gid.push_back(GlobalId(g));
    std::mt19937 rng(unsigned(worldRank()) + 5u);
    std::shuffle(gid.begin(), gid.end(), rng);
    return gid;
}

TEST(MpiFiles, BlocksAreWholeUnitsInRankOrder)
{
    RunRanks const ranks;
    ASSERT_GE(ranks.size(), 2) << "run under mpirun -np 2 or more";
    for (std::size_t n : {std::size_t(1), fileUnitRows, total, 7 * fileUnitRows + 1})
    {
        Rows const b = ranks.block(n);
        std::vector<long> firsts(std::size_t(ranks.size())), counts(std::size_t(ranks.size()));
        long const first = long(b.first), count = long(b.count);
        MPI_Allgather(&first, 1, MPI_LONG, firsts.data(), 1, MPI_LONG, MPI_COMM_WORLD);
        MPI_Allgather(&count, 1, MPI_LONG, counts.data(), 1, MPI_LONG, MPI_COMM_WORLD);
        long expected = 0;
        for (int r = 0; r < ranks.size(); ++r)
        {
            EXPECT_EQ(firsts[std::size_t(r)], expected) << "rank " << r << " of " << n << " rows";
            EXPECT_EQ(firsts[std::size_t(r)] % long(fileUnitRows), 0);
            expected += counts[std::size_t(r)];
        }
        EXPECT_EQ(expected, long(n));
        EXPECT_EQ(b.total, n);
    }
}

TEST(MpiFiles, ParticlesReachTheirBlockAndComeBack)
{
    RunRanks const ranks;
    auto const mine = ownedIds();
    Rows const b = ranks.block(total);
    auto const block = ranks.toBlock(particlesWithIds(mine), total);
    ASSERT_EQ(std::size_t(block.numOwned), b.count);
    std::vector<GlobalId> blockIds(b.count);
    std::iota(blockIds.begin(), blockIds.end(), GlobalId(b.first));
    EXPECT_EQ(wrongRow(block, blockIds), "") << "rank " << ranks.rank();

    // Any rows, in any order, from the blocks of every rank: here every third particle from the
    // rank's number, last first, and particle 0 twice.
    std::vector<GlobalId> wanted{0};
    for (long g = long(total) - 1 - ranks.rank(); g >= 0; g -= 3)
        wanted.push_back(GlobalId(g));
    wanted.push_back(0);
    auto const fetched = ranks.fetch(block, b, wanted);
    ASSERT_EQ(std::size_t(fetched.numOwned), wanted.size());
    EXPECT_EQ(wrongRow(fetched, wanted), "") << "rank " << ranks.rank();
}

// A solver state with g % 5 pairs per row (some none), pair p of row g masked (g + p) % 2 and
// of integrity g + p / 8.
SolverState stateOf(std::vector<long> const& gid)
{
    SolverState s;
    s.gid = gid;
    s.brokenPairs = 17;
    s.fields.push_back({"two", 2, {}});
    for (long g : gid)
    {
        for (std::size_t c = 0; c < 2; ++c)
            s.fields[0].values.push_back(value(g, c));
        s.rowLength.push_back(g % 5);
        for (long p = 0; p < g % 5; ++p)
        {
            s.pairMask.push_back(std::uint8_t((g + p) % 2));
            s.pairIntegrity.push_back(double(g) + double(p) / 8.0);
        }
    }
    return s;
}

void expectState(SolverState const& got, std::vector<long> const& gid)
{
    auto const want = stateOf(gid);
    EXPECT_EQ(got.gid, want.gid);
    ASSERT_EQ(got.fields.size(), 1u);
    EXPECT_EQ(got.fields[0].values, want.fields[0].values);
    EXPECT_EQ(got.rowLength, want.rowLength);
    EXPECT_EQ(got.pairMask, want.pairMask);
    EXPECT_EQ(got.pairIntegrity, want.pairIntegrity);
    EXPECT_EQ(got.brokenPairs, 17);
}

TEST(MpiFiles, SolverStateRowsMoveWithTheirPairs)
{
    RunRanks const ranks;
    auto ids = ownedIds();
    std::sort(ids.begin(), ids.end());
    auto const block = ranks.toBlock(stateOf(std::vector<long>(ids.begin(), ids.end())), total);
    Rows const b = ranks.block(total);
    std::vector<long> blockIds(b.count);
    std::iota(blockIds.begin(), blockIds.end(), long(b.first));
    expectState(block, blockIds);

    std::vector<long> wanted;
    for (long g = ranks.rank(); g < long(total); g += 7)
        wanted.push_back(g);
    expectState(ranks.fetch(block, b, wanted), wanted);
}

std::string outputDir()
{
    std::string const d = std::string(TLSPH_BINARY_DIR) + "/test-output/mpi_files/ranks_" + std::to_string(worldSize());
    if (worldRank() == 0)
        std::filesystem::create_directories(d);
    MPI_Barrier(MPI_COMM_WORLD);
    return d;
}

TEST(MpiFiles, ACheckpointOfEveryRanksBlockReadsAsOne)
{
    RunRanks const ranks;
    auto ids = ownedIds();
    Checkpoint ck;
    ck.rows = ranks.block(total);
    ck.particles = ranks.toBlock(particlesWithIds(ids), total);
    std::sort(ids.begin(), ids.end());
    ck.solver = ranks.toBlock(stateOf(std::vector<long>(ids.begin(), ids.end())), total);
    ck.solver.fields[0].name = "hourglass_force";
    ck.counters.time = 1e-3;
    ck.counters.dt = 1e-6;
    ck.counters.step = 1000;
    ck.caseFile = "blocks.yaml";
    ck.physics = "{}";
    std::string const dir = outputDir();
    std::string const many = dir + "/many.h5", one = dir + "/one.h5";
    writeCheckpoint(many, ck, ranks);

    // The same rows written by one process: the same checksums.
    std::vector<GlobalId> all(total);
    std::iota(all.begin(), all.end(), GlobalId(0));
    if (ranks.root())
    {
        Checkpoint whole = ck;
        whole.rows = Rows::all(total);
        whole.particles = particlesWithIds(all);
        whole.solver = stateOf(std::vector<long>(all.begin(), all.end()));
        whole.solver.fields[0].name = "hourglass_force";
        writeCheckpoint(one, whole);
        auto const read = readCheckpoint(many); // by this process alone
        EXPECT_EQ(wrongRow(read.particles, all), "");
        expectState(read.solver, std::vector<long>(all.begin(), all.end()));
        hid_t const a = H5Fopen(many.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        hid_t const b = H5Fopen(one.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        for (std::string name : {"checksum_x", "checksum_F", "checksum_pair_mask", "checksum_pair_integrity",
                                 "checksum_solver_hourglass_force", "checksum_scalars"})
        {
            auto text = [&](hid_t f)
            {
                hid_t const at = H5Aopen(f, name.c_str(), H5P_DEFAULT);
                hid_t const type = H5Aget_type(at);
                std::string s(H5Tget_size(type), '\0');
                H5Aread(at, type, s.data());
                H5Tclose(type);
                H5Aclose(at);
                return s;
            };
            EXPECT_EQ(text(a), text(b)) << name;
        }
        H5Fclose(a);
        H5Fclose(b);
    }
    // Read by every rank: its block.
    auto const back = readCheckpoint(many, ranks);
    EXPECT_EQ(back.rows.first, ck.rows.first);
    EXPECT_EQ(back.rows.count, ck.rows.count);
    std::vector<GlobalId> blockIds(ck.rows.count);
    std::iota(blockIds.begin(), blockIds.end(), GlobalId(ck.rows.first));
    EXPECT_EQ(wrongRow(back.particles, blockIds), "") << "rank " << ranks.rank();
    expectState(back.solver, std::vector<long>(blockIds.begin(), blockIds.end()));

    // One value changed in the last rank's block: every rank refuses the file.
    MPI_Barrier(MPI_COMM_WORLD);
    if (ranks.root())
    {
        hid_t const f = H5Fopen(many.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        hid_t const set = H5Dopen2(f, "mass", H5P_DEFAULT);
        hid_t const space = H5Dget_space(set);
        hsize_t const at = total - 3, one = 1;
        H5Sselect_hyperslab(space, H5S_SELECT_SET, &at, nullptr, &one, nullptr);
        hid_t const mem = H5Screate_simple(1, &one, nullptr);
        double const changed = -1.0;
        H5Dwrite(set, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, &changed);
        H5Sclose(mem);
        H5Sclose(space);
        H5Dclose(set);
        H5Fclose(f);
    }
    MPI_Barrier(MPI_COMM_WORLD);
    // Refused by the seal (rank 0 reads the bytes, every rank gets the verdict), then, sealed
    // again, by the checksum of the block that holds the change.
    for (std::string const expected : {"its bytes do not match its seal", "dataset 'mass' does not match its checksum"})
    {
        try
        {
            readCheckpoint(many, ranks);
            ADD_FAILURE() << "rank " << ranks.rank() << " read a damaged checkpoint";
        }
        catch (std::exception const& e)
        {
            EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
        }
        MPI_Barrier(MPI_COMM_WORLD);
        if (ranks.root())
            sealCheckpoint(many);
        MPI_Barrier(MPI_COMM_WORLD);
    }
}
} // namespace
