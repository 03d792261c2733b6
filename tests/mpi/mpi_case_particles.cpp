// A case's particles built rank by rank (src/CaseParticles.hpp: no rank holds them all) against
// the same case built whole on every process: the same cuts as a bisection of all particles on
// one process, every particle owned once, each rank's [owned | halo] rows (their global ids,
// order, fields and exchange lists) those that tlsph::rankParticles makes from all particles
// with the same parts, the probes' particles those of a search over all particles, and a case
// error found by one rank thrown on every rank with the message of one process.
#include "CaseModel.hpp"
#include "CaseBuild.hpp"
#include "CaseSolverTypes.hpp"
#include "CaseParticles.hpp"
#include "CaseReader.hpp"

#include "MpiWorld.hpp"

#include <tlsph/RankParticles.hpp>
#include <tlsph/ReferenceRows.hpp>

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace
{
namespace fs = std::filesystem;
using Host = Kokkos::HostSpace;
using tlsph::test::worldRank;
using tlsph::test::worldSize;

// A steel plate against a mirror plane (x = 0) under a copper disk of half its spacing and a
// larger h: two bodies of different pairs per particle, mirror particles, a point probe and a
// region probe.
std::string twoBodies(double diskX, double diskY)
{
    return "problem: dynamics\n"
           "dimension: 2\n"
           "bodies:\n"
           "  - {name: plate, shape: box, min: [0.0, -0.004], max: [0.012, 0.0], spacing: 5.0e-4,\n"
           "     material: steel_elastic}\n"
           "  - {name: disk, shape: cylinder, center: [" +
           std::to_string(diskX) + ", " + std::to_string(diskY) +
           "], radius: 0.002, spacing: 2.5e-4,\n"
           "     h_factor: 1.5, material: ofhc_copper, velocity: [0.0, -100.0]}\n"
           "boundary_conditions:\n"
           "  - {type: symmetry_plane, normal: x, position: 0.0}\n"
           "  - {name: base, type: fixed, region: {min: [0.0, -0.004], max: [0.012, -0.0035]}}\n"
           "probes:\n"
           "  - {name: centre, quantity: velocity_y, at: [0.00301, 0.0021]}\n"
           "  - {name: under, quantity: stress_yy, region: {min: [0.0, -0.001], max: [0.006, "
           "0.0]}}\n"
           "time: {end_time: 1.0e-6}\n";
}

tlsph::DynamicsCase writeAndParse(std::string const& name, std::string const& text)
{
    char path[256] = {};
    if (worldRank() == 0)
    {
        auto const p = fs::temp_directory_path() /
                       ("tlsph_mpi_case_" + std::to_string(::getpid())) / (name + ".yaml");
        fs::create_directories(p.parent_path());
        std::ofstream(p) << text;
        std::snprintf(path, sizeof path, "%s", p.string().c_str());
    }
    MPI_Bcast(path, sizeof path, MPI_CHAR, 0, MPI_COMM_WORLD);
    return tlsph::parseDynamicsCase(tlsph::CaseNode::load(path));
}

bool sameBits(double a, double b)
{
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// The global ids of local rows.
std::vector<long> gids(tlsph::ParticleSet<Host> const& p,
                       std::vector<tlsph::LocalIndex> const& rows)
{
    std::vector<long> out;
    for (auto k : rows)
        out.push_back(long(p.gid(k)));
    return out;
}

// What the ranks built of case c, checked against every particle of it built here (the cuts,
// the ownership, each rank's rows and exchange lists).
// (A void function: gtest's ASSERT returns from it.)
void expectTheRowsOfAllParticles(tlsph::DynamicsCase const& c, tlsph::RankCaseParticles& near,
                                 long& halo)
{
    tlsph::RunRanks const ranks;
    ASSERT_EQ(ranks.size(), worldSize());
    near = tlsph::rankCaseParticles(c, tlsph::memoryLimit(), ranks);
    // The reference: every particle, on every process.
    auto const all = tlsph::buildParticles(c);
    long const total = long(all.size());
    EXPECT_EQ(long(near.total), total);
    if (worldSize() > 1)
    {
        EXPECT_LT(near.mostHeld, total) << "rank " << worldRank() << " held every particle";
    }

    // The cuts, from each rank's particles with sums over the ranks: those of all particles here,
    // by the pairs of their reference rows.
    auto const settings = tlsph::solverSettings(c);
    auto const everyone = all.build<Host>();
    std::vector<std::array<double, 3>> position;
    std::vector<tlsph::GlobalId> id;
    std::vector<double> pairs;
    auto const reference =
        tlsph::referenceRows(everyone, settings, *std::max_element(all.h.begin(), all.h.end()));
    auto const rows = reference.list.rows();
    for (int i = 0; i < everyone.numOwned; ++i)
    {
        position.push_back({everyone.X(i, 0), everyone.X(i, 1), everyone.X(i, 2)});
        id.push_back(everyone.gid(i));
        pairs.push_back(double(rows.count(i)));
    }
    auto const serial = tlsph::bisectionTree(position, id, pairs, worldSize(), c.dim);
    ASSERT_EQ(near.cuts.nodes.size(), serial.nodes.size());
    for (std::size_t k = 0; k < serial.nodes.size(); ++k)
    {
        auto const &a = near.cuts.nodes[k], &b = serial.nodes[k];
        EXPECT_EQ(a.axis, b.axis) << "node " << k;
        EXPECT_TRUE(sameBits(a.value, b.value))
            << "node " << k << ": " << a.value << " vs " << b.value;
        EXPECT_EQ(a.gidBound, b.gidBound) << "node " << k;
        EXPECT_EQ(a.firstPart, b.firstPart);
        EXPECT_EQ(a.parts, b.parts);
    }
    // Every particle is owned once, and the parts balance the pairs.
    long owned = 0;
    for (int q : near.part)
        owned += q == worldRank();
    EXPECT_EQ(ranks.sum(owned), total);

    // The rows: those rankParticles makes from all particles with the same parts.
    auto const mine =
        tlsph::rankParticles<Host>(near.particles, near.part, settings, MPI_COMM_WORLD);
    std::vector<int> parts(std::size_t(everyone.numOwned));
    for (int i = 0; i < everyone.numOwned; ++i)
        parts[std::size_t(i)] =
            serial.partOf({everyone.X(i, 0), everyone.X(i, 1), everyone.X(i, 2)}, everyone.gid(i));
    auto const ref = tlsph::rankParticles<Host>(everyone, parts, settings, MPI_COMM_WORLD);
    ASSERT_EQ(mine.layout.numOwned, ref.layout.numOwned);
    ASSERT_EQ(mine.layout.numRows, ref.layout.numRows);
    ASSERT_EQ(mine.particles.numTotal(), ref.particles.numTotal());
    EXPECT_GT(mine.halo.particles, 0);
    long differ = 0;
    for (int k = 0; k < ref.particles.numTotal(); ++k)
    {
        differ += mine.particles.gid(k) != ref.particles.gid(k) ||
                  mine.particles.body(k) != ref.particles.body(k) ||
                  !sameBits(mine.particles.mass(k), ref.particles.mass(k)) ||
                  mine.particles.constraint(k) != ref.particles.constraint(k);
        for (int d = 0; d < 3; ++d)
            differ += !sameBits(mine.particles.X(k, d), ref.particles.X(k, d)) ||
                      !sameBits(mine.particles.v(k, d), ref.particles.v(k, d));
    }
    EXPECT_EQ(differ, 0) << "rows that differ on rank " << worldRank();
    ASSERT_EQ(mine.layout.neighbourRanks, ref.layout.neighbourRanks);
    for (std::size_t q = 0; q < ref.layout.neighbourRanks.size(); ++q)
    {
        EXPECT_EQ(gids(mine.particles, mine.layout.send[q]),
                  gids(ref.particles, ref.layout.send[q]));
        EXPECT_EQ(gids(mine.particles, mine.layout.receive[q]),
                  gids(ref.particles, ref.layout.receive[q]));
    }
    halo = long(mine.halo.particles);
}

TEST(MpiCaseParticles, NoRankHoldsEveryParticleAndEachHoldsWhatItsRowsReach)
{
    auto const c = writeAndParse("two_bodies", twoBodies(0.003, 0.0022));
    long halo = 0;
    tlsph::RankCaseParticles near;
    expectTheRowsOfAllParticles(c, near, halo);
    auto const all = tlsph::buildParticles(c);
    long const total = long(all.size());

    // The probes: the nearest particle of a point, and a region's count, searched over all.
    ASSERT_EQ(near.probes.size(), 2u);
    long nearest = -1, inRegion = 0;
    double best = 1e308;
    for (std::size_t i = 0; i < all.size(); ++i)
    {
        double const d2 = std::pow(all.X[i][0] - 0.00301, 2) + std::pow(all.X[i][1] - 0.0021, 2);
        if (d2 < best)
        {
            best = d2;
            nearest = long(all.gid[i]);
        }
        inRegion += all.X[i][1] >= -0.001 && all.X[i][1] <= 0.0 && all.X[i][0] <= 0.006;
    }
    EXPECT_EQ(long(near.probes[0].nearest), nearest);
    EXPECT_EQ(near.probes[0].firstBody, 1);
    EXPECT_EQ(near.probes[1].count, inRegion);
    if (worldRank() == 0)
        std::printf("[mpi case particles] %d ranks: %ld particles, rank 0 built at most %ld at "
                    "once, owns %ld "
                    "with a halo of %d\n",
                    worldSize(), total, near.mostHeld,
                    long(std::count(near.part.begin(), near.part.end(), 0)), int(halo));
}

// A jittered particle file (a volume column) against a mirror plane: its rows are read through by
// every rank, which keeps its own.
TEST(MpiCaseParticles, AParticleFileIsReadIntoTheSameRows)
{
    char path[256] = {};
    if (worldRank() == 0)
    {
        auto const csv = fs::temp_directory_path() /
                         ("tlsph_mpi_case_" + std::to_string(::getpid())) / "cloud.csv";
        fs::create_directories(csv.parent_path());
        std::ofstream out(csv);
        out << "x,y,volume\n";
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> jitter(-1e-4, 1e-4);
        for (int j = 0; j < 12; ++j)
            for (int i = 0; i < 30; ++i)
                out << (i + 0.5) * 1e-3 + jitter(rng) << "," << (j + 0.5) * 1e-3 + jitter(rng)
                    << ",1.0e-6\n";
        std::snprintf(path, sizeof path, "%s", csv.string().c_str());
    }
    MPI_Bcast(path, sizeof path, MPI_CHAR, 0, MPI_COMM_WORLD);
    auto const c =
        writeAndParse("cloud", std::string("problem: dynamics\ndimension: 2\nbodies:\n"
                                           "  - {name: cloud, shape: file, file: ") +
                                   path +
                                   ", spacing: 0.001, material: steel_elastic}\n"
                                   "boundary_conditions:\n"
                                   "  - {type: symmetry_plane, normal: x, position: 0.0}\n"
                                   "time: {end_time: 1.0e-6}\n");
    long halo = 0;
    tlsph::RankCaseParticles near;
    expectTheRowsOfAllParticles(c, near, halo);
    EXPECT_EQ(long(near.total), 360L);
    EXPECT_GT(halo, 0);
}

TEST(MpiCaseParticles, AnOverlapOneRankFindsIsRefusedOnEveryRankAsOnOne)
{
    // The disk sunk 0.8 mm into the plate: the ranks whose part holds the overlap find it.
    auto const c = writeAndParse("overlap", twoBodies(0.0031, 0.0012));
    std::string one, many;
    try
    {
        tlsph::buildParticles(c);
    }
    catch (tlsph::CaseError const& e)
    {
        one = e.what();
    }
    ASSERT_NE(one.find("overlap at the start"), std::string::npos) << one;
    try
    {
        tlsph::rankCaseParticles(c, tlsph::memoryLimit(), tlsph::RunRanks());
    }
    catch (tlsph::CaseError const& e)
    {
        many = e.what();
    }
    EXPECT_EQ(many, one) << "rank " << worldRank();
}
} // namespace
