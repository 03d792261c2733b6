// The solver on many ranks (tlsph/SolverRanks.hpp, tlsph/RankParticles.hpp), run by CTest with
// mpirun -np 2 and 3: each case runs on one rank (every rank runs the whole problem alone) and on
// all ranks (each rank its part and halo), and the owned particles' fields must be the same bits
// by global id: every sum is a gather over a row in global-id order, so each particle sees the
// same operations on any rank count. The energies and momenta are sums over the ranks, in another
// order: equal to 1e-12 relative. The time step is a minimum: the same bits.
#include "CaseModel.hpp"
#include "CaseBuild.hpp"
#include "CaseSolverTypes.hpp"
#include "CaseReader.hpp"

#include <tlsph/RankParticles.hpp>
#include <tlsph/Solver.hpp>

#include "MpiWorld.hpp"

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <tuple>
#include <unistd.h>

namespace
{
using namespace tlsph;
using Memory = Kokkos::HostSpace;
using CaseSolver = Solver<Memory>;

using tlsph::test::worldRank;
using tlsph::test::worldSize;

struct Problem
{
    ParticleBuilder particles;
    std::vector<BodyModel> bodies;
    SolverSettings settings;
};

Problem problem(std::string const& name, std::string const& text)
{
    // Each rank its own file: no rank reads a file another one is writing.
    std::string const path = "/tmp/tlsph_mpi_" + name + "_" + std::to_string(getpid()) + ".yaml";
    std::ofstream(path) << text;
    auto const c = parseDynamicsCase(CaseNode::load(path));
    std::remove(path.c_str());
    return {buildParticles(c), bodyModels(c), solverSettings(c)};
}

// The owned particles' fields, by global id: x, v, Cauchy stress, energy, plastic strain, damage,
// failure and pair damage.
std::map<long, std::vector<double>> fields(CaseSolver const& s)
{
    auto const& p = s.particles();
    std::map<long, std::vector<double>> out;
    for (LocalIndex i = 0; i < p.numOwned; ++i)
    {
        std::vector<double> f;
        for (int a = 0; a < 3; ++a)
        {
            f.push_back(p.x(i, a));
            f.push_back(p.v(i, a));
            for (int b = 0; b < 3; ++b)
                f.push_back(p.sigma(i, a, b));
        }
        for (double d : {p.energy(i), p.epsP(i), p.damage(i), double(p.failed(i)), p.pairDamage(i)})
            f.push_back(d);
        out[long(p.gid(i))] = f;
    }
    return out;
}

double relative(double a, double b) { return std::fabs(a - b) / std::max({std::fabs(a), std::fabs(b), 1e-300}); }

// Runs `steps` steps on one rank and on all, and compares. `check` names what the case must show
// (so that the comparison covers the physics it is there for).
// Returns the particles in the contact halos of all ranks at the end (0 without contact).
long expectSameOnAnyRankCount(std::string const& name, std::string const& text, long steps,
                              PairGradientSource source = PairGradientSource::Automatic)
{
    SCOPED_TRACE(name);
    auto const pr = problem(name, text);
    auto settings = pr.settings;
    settings.pairGradient = source;
    CaseSolver one(pr.particles.build<Memory>(), pr.bodies, settings);
    auto const oneStatus = one.run(1.0, steps);
    EXPECT_TRUE(oneStatus.ok()) << oneStatus.describe();
    if (!oneStatus.ok())
        return 0;

    auto const part = distributeParticles<Memory>(pr.particles.build<Memory>(), settings, MPI_COMM_WORLD);
    CaseSolver many(part.particles, pr.bodies, settings, part.halo);
    EXPECT_TRUE(many.ranks().distributed());
    auto const manyStatus = many.run(1.0, steps);
    EXPECT_TRUE(manyStatus.ok()) << manyStatus.describe();
    if (!manyStatus.ok())
        return 0;
    EXPECT_EQ(many.stepCount(), one.stepCount());
    double const tMany = many.time(), tOne = one.time();
    EXPECT_EQ(std::memcmp(&tMany, &tOne, sizeof(double)), 0) << tMany << " vs " << tOne;

    auto const expected = fields(one);
    auto const got = fields(many);
    long compared = 0, different = 0;
    long firstDifferent = -1;
    for (auto const& [gid, f] : got)
    {
        auto const& e = expected.at(gid);
        ++compared;
        if (std::memcmp(f.data(), e.data(), f.size() * sizeof(double)) != 0)
        {
            if (firstDifferent < 0)
                firstDifferent = gid;
            ++different;
        }
    }
    long allCompared = 0, allDifferent = 0;
    MPI_Allreduce(&compared, &allCompared, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    MPI_Allreduce(&different, &allDifferent, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    EXPECT_EQ(allCompared, long(one.particles().numOwned)) << "every particle owned once";
    EXPECT_EQ(different, 0) << "rank " << worldRank() << ": " << different << " of " << compared
                            << " particles differ, first gid " << firstDifferent;

    auto const e1 = one.energy(), eN = many.energy();
    for (auto [a, b, what] : {std::tuple{e1.kinetic, eN.kinetic, "kinetic"}, {e1.internal, eN.internal, "internal"},
                              {e1.hourglass, eN.hourglass, "hourglass"}, {e1.external, eN.external, "external"},
                              {e1.fracture, eN.fracture, "fracture"}, {e1.contact, eN.contact, "contact"},
                              {e1.friction, eN.friction, "friction"}})
        EXPECT_LE(relative(a, b), 1e-12) << what << ": " << a << " vs " << b;
    // Momenta against the sum of |m v| (a total near 0 has no relative precision).
    auto const m1 = one.momentum(), mN = many.momentum();
    double scale = 0.0;
    auto const& p1 = one.particles();
    for (LocalIndex i = 0; i < p1.numOwned; ++i)
        scale += p1.mass(i) * std::sqrt(p1.v(i, 0) * p1.v(i, 0) + p1.v(i, 1) * p1.v(i, 1) + p1.v(i, 2) * p1.v(i, 2));
    for (int d = 0; d < 3; ++d)
        EXPECT_LE(std::fabs(m1.linear[d] - mN.linear[d]), 1e-12 * scale) << "momentum " << d;
    long const broken = many.brokenPairs();
    EXPECT_EQ(broken, one.brokenPairs());
    long contactHalo = many.contact().halo() ? long(many.contact().halo()->numRemote()) : 0;
    MPI_Allreduce(MPI_IN_PLACE, &contactHalo, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    if (worldRank() == 0)
        std::printf("[mpi solver] %-22s %d ranks: %ld particles, %ld steps, %ld broken pairs, %ld of them differ; "
                    "halo %ld (first layer %ld) on rank 0, %.3g kB sent by rank 0; contact halos %ld\n",
                    name.c_str(), worldSize(), allCompared, many.stepCount(), broken, allDifferent,
                    long(part.halo.particles), long(part.halo.rows), many.ranks().bytesSent() / 1e3, contactHalo);
    return contactHalo;
}

// 3D copper bar with hourglass control, struck by a piston, elastic-plastic (Johnson-Cook).
std::string const hourglassBar = "problem: dynamics\n"
                                 "dimension: 3\n"
                                 "bodies:\n"
                                 "  - {name: bar, shape: box, min: [0.0, 0.0, 0.0], max: [3.0e-3, 1.0e-3, 1.0e-3],\n"
                                 "     spacing: 1.0e-4, material: ofhc_copper, hourglass: 0.5,\n"
                                 "     velocity: [0.0, 20.0, 0.0]}\n"
                                 "boundary_conditions:\n"
                                 "  - {name: piston, type: velocity, region: {min: [-1.0, -1.0, -1.0], max: [1.0e-4, 1.0, 1.0]},\n"
                                 "     velocity: [100.0, 0.0, 0.0], components: [x]}\n"
                                 "time: {end_time: 1.0}\n";

TEST(MpiSolver, HourglassControlledBarStoredGradients)
{
    expectSameOnAnyRankCount("hourglass_bar", hourglassBar, 40, PairGradientSource::Stored);
}

TEST(MpiSolver, HourglassControlledBarRecomputedGradients)
{
    expectSameOnAnyRankCount("hourglass_bar_recomputed", hourglassBar, 40, PairGradientSource::Recomputed);
}

// A copper column between two mirror planes: mirror particles of halo particles.
TEST(MpiSolver, MirrorPlanes)
{
    expectSameOnAnyRankCount(
        "mirror_column",
        "problem: dynamics\n"
        "dimension: 3\n"
        "bodies:\n"
        "  - {name: column, shape: box, min: [-2.0e-4, 0.0, 0.0], max: [2.0e-3, 5.0e-4, 5.0e-4],\n"
        "     spacing: 1.0e-4, material: ofhc_copper, hourglass: 0.5, velocity: [0.0, 20.0, 0.0]}\n"
        "boundary_conditions:\n"
        "  - {name: piston, type: velocity, region: {min: [-1.0, -1.0, -1.0], max: [0.0, 1.0, 1.0]},\n"
        "     velocity: [100.0, 0.0, 0.0], components: [x]}\n"
        "  - {type: symmetry_plane, normal: z, position: 0.0}\n"
        "  - {type: symmetry_plane, normal: z, position: 5.0e-4}\n"
        "time: {end_time: 1.0}\n",
        40);
}

// Johnson-Cook damage to failure: a copper strip hit along its long side by a piston (so that
// the bisection cuts across the struck face and particles fail next to every rank boundary);
// failed particles break their pairs on every rank that holds them, and the rows that lost
// pairs are recomputed there.
TEST(MpiSolver, JohnsonCookFailureBreaksPairsAcrossRanks)
{
    expectSameOnAnyRankCount("jc_failure",
                             "problem: dynamics\n"
                             "dimension: 2\n"
                             "bodies:\n"
                             "  - {name: strip, shape: box, min: [0.0, 0.0], max: [1.0e-3, 4.0e-3], spacing: 5.0e-5,\n"
                             "     material: {library: ofhc_copper, D1: 0.01, D2: 0.0}}\n"
                             "boundary_conditions:\n"
                             "  - {name: piston, type: velocity, region: {min: [-1.0, -1.0], max: [5.0e-5, 1.0]},\n"
                             "     velocity: [300.0, 0.0]}\n"
                             "time: {end_time: 1.0}\n",
                             150);
}

// Spall in 1D: a copper bar pulled at both ends; the tension waves meet just right of the middle,
// where two ranks meet, and the particles that fail there first are on one side: the other rank
// learns it from the halo's failure flags in the same step.
TEST(MpiSolver, SpallAtTheRankBoundary)
{
    expectSameOnAnyRankCount("spall_middle",
                             "problem: dynamics\n"
                             "dimension: 1\n"
                             "bodies:\n"
                             "  - {name: bar, shape: box, min: [0.0], max: [0.002], spacing: 1.0e-5,\n"
                             "     material: {library: ofhc_copper, spall_stress: 5.0e9}}\n"
                             "boundary_conditions:\n"
                             "  - {name: left, type: velocity, region: {min: [-1.0], max: [6.0e-5]}, velocity: [-100.0]}\n"
                             "  - {name: right, type: velocity, region: {min: [0.00197], max: [1.0]}, velocity: [100.0]}\n"
                             "time: {end_time: 1.0}\n",
                             500);
}

// 2D plate with a mirror plane, a pre-crack, hourglass control and pairs that break by critical
// stretch (recomputed rows) or soften as cohesive pairs (their integrity, the fracture energy).
std::string crackingPlate(std::string const& pairFailure)
{
    return "problem: dynamics\n"
           "dimension: 2\n"
           "bodies:\n"
           "  - {name: plate, shape: box, min: [0.0, 0.0], max: [0.1, 0.1], spacing: 4.0e-3,\n"
           "     material: {strength: elastic, eos: linear, density: 8000.0, youngs_modulus: 1.91e11,\n"
           "                poisson_ratio: 0.3},\n"
           "     hourglass: 1.0,\n"
           "     pair_failure: {criterion: critical_stretch, critical_stretch: 4.0e-3, " +
           pairFailure +
           "},\n"
           "     pre_cracks: [{from: [0.0, 0.024], to: [0.05, 0.024]}]}\n"
           "boundary_conditions:\n"
           "  - {type: symmetry_plane, normal: y, position: 0.0}\n"
           "  - {name: impact, type: velocity, region: {min: [0.0, 0.0], max: [4.1e-3, 0.0239]},\n"
           "     velocity: [16.0, 0.0], components: [x]}\n"
           "time: {end_time: 1.0}\n";
}

TEST(MpiSolver, CrackingPlateRecomputedRows)
{
    expectSameOnAnyRankCount("cracking_plate", crackingPlate("correction_after_break: recomputed"), 400);
}

TEST(MpiSolver, CrackingPlateCohesivePairs)
{
    expectSameOnAnyRankCount("cohesive_plate", crackingPlate("correction_after_break: reference, softening_onset: 0.5"),
                             400);
}

// Contact between bodies across the ranks' cuts (tlsph/ContactHalo.hpp): a 1D copper flyer on a
// target with spall failure, and a 2D steel projectile on a copper plate beside a mirror plane,
// with friction, the bisection's first cut near the contact face: the contact halo holds other
// ranks' particles and their mirror images (where a rank owns both bodies near a cut, its
// reference halo holds the partners already).
TEST(MpiSolver, ContactFlyerOnTarget)
{
    long const halo = expectSameOnAnyRankCount("contact_flyer",
                             "problem: dynamics\n"
                             "dimension: 1\n"
                             "bodies:\n"
                             "  - {name: flyer, shape: box, min: [-0.001], max: [0.0], spacing: 1.0e-5,\n"
                             "     material: {library: ofhc_copper, spall_stress: 5.0e9}, velocity: [305.0]}\n"
                             "  - {name: target, shape: box, min: [1.0e-5], max: [0.002], spacing: 1.0e-5,\n"
                             "     material: {library: ofhc_copper, spall_stress: 5.0e9}}\n"
                             "contact: {type: particle_to_particle}\n"
                             "time: {end_time: 1.0}\n",
                             400);
    if (worldSize() == 3) // a cut at the impact face
    {
        EXPECT_GT(halo, 0) << "the flyer meets the target across a cut";
    }
}

TEST(MpiSolver, ContactWithFrictionBesideAMirrorPlane)
{
    long const halo = expectSameOnAnyRankCount("contact_mirror",
                             "problem: dynamics\n"
                             "dimension: 2\n"
                             "bodies:\n"
                             "  - {name: plate, shape: box, min: [0.0, 0.0], max: [0.004, 0.002], spacing: 2.0e-4,\n"
                             "     material: ofhc_copper, hourglass: 0.5}\n"
                             "  - {name: projectile, shape: box, min: [0.0, 0.0022], max: [0.002, 0.0062], spacing: 2.0e-4,\n"
                             "     material: steel_elastic, velocity: [60.0, -300.0]}\n"
                             "contact: {type: particle_to_particle, friction: 0.3}\n"
                             "boundary_conditions:\n"
                             "  - {type: symmetry_plane, normal: x, position: 0.0}\n"
                             "time: {end_time: 1.0}\n",
                             150);
    if (worldSize() == 2) // the cut between the bodies (on 3 ranks each rank near the face owns both)
    {
        EXPECT_GT(halo, 0) << "the projectile meets the plate across a cut";
    }
}

// A 3D plate one particle thick: every particle's moment matrix is singular (coplanar
// neighbours), and the many-rank setup refuses it naming every particle once (the halo rows a
// rank keeps are counted by their owners).
TEST(MpiSolver, SingularCorrectionsAreCountedOnce)
{
    auto const pr = problem("singular", "problem: dynamics\n"
                                        "dimension: 3\n"
                                        "bodies:\n"
                                        "  - {name: sheet, shape: box, min: [0.0, 0.0, 0.0], max: [2.0e-3, 1.0e-3, 1.0e-4],\n"
                                        "     spacing: 1.0e-4, material: ofhc_copper}\n"
                                        "time: {end_time: 1.0}\n");
    long const n = long(pr.particles.build<Memory>().numOwned);
    auto const part = distributeParticles<Memory>(pr.particles.build<Memory>(), pr.settings, MPI_COMM_WORLD);
    std::string what;
    try
    {
        CaseSolver many(part.particles, pr.bodies, pr.settings, part.halo);
    }
    catch (std::exception const& e)
    {
        what = e.what();
    }
    EXPECT_NE(what.find("the correction matrix of " + std::to_string(n) + " particle(s) is singular"),
              std::string::npos)
        << what << " (" << n << " particles)";
}

// A saved state that only one rank finds wrong (here one value short in the rows it reads):
// every rank refuses it, and none is left waiting in the restore's next collective call.
TEST(MpiSolver, ASavedStateOneRankRefusesStopsEveryRank)
{
    auto const pr = problem("restore_refused", hourglassBar);
    CaseSolver one(pr.particles.build<Memory>(), pr.bodies, pr.settings);
    ASSERT_TRUE(one.run(1.0, 5).ok());
    auto state = one.state(); // every particle, in global-id order
    auto const part = distributeParticles<Memory>(pr.particles.build<Memory>(), pr.settings, MPI_COMM_WORLD);
    CaseSolver many(part.particles, pr.bodies, pr.settings, part.halo);
    int const last = worldSize() - 1;
    if (worldRank() == last)
        state.fields[0].values.pop_back();
    std::string what;
    try
    {
        many.restoreState(state);
    }
    catch (std::exception const& e)
    {
        what = e.what();
    }
    if (worldRank() == last)
        EXPECT_NE(what.find("solver field '" + state.fields[0].name + "'"), std::string::npos) << what;
    else
        EXPECT_NE(what.find("on another rank"), std::string::npos) << what;
}

// Axisymmetric copper bar on a wall: the axis mirror, the hoop terms.
TEST(MpiSolver, AxisymmetricTaylorBar)
{
    expectSameOnAnyRankCount("axisymmetric_taylor",
                             "problem: dynamics\n"
                             "dimension: 2\n"
                             "axisymmetric: true\n"
                             "bodies:\n"
                             "  - {name: bar, shape: box, min: [0.0, 0.0], max: [0.00381, 0.0127], spacing: 3.175e-4,\n"
                             "     material: ofhc_copper, velocity: [0.0, -190.0], hourglass: 0.5}\n"
                             "boundary_conditions:\n"
                             "  - {name: wall, type: symmetry_plane, normal: y, position: 0.0}\n"
                             "time: {end_time: 1.0}\n",
                             100);
}
} // namespace
