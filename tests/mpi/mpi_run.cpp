// `tlsph run` under mpirun (src/RunRanks.hpp), in process: every rank runs the runner on its part
// of a case, and rank 0's files are compared with those of a run on one process (which every rank
// makes alone, into its own folder): the particle frames and checkpoints bitwise, the works and
// energies of the checkpoints to 1e-12 (sums over the ranks). Then a checkpoint of the many-rank
// run continues on all ranks and on one, and both end as the uninterrupted run; a run that goes
// unstable stops every rank with one report; a bad case file throws the same located error on
// every rank; contact with friction runs across the ranks' cuts with the answers of one rank.
#include "CaseReader.hpp"
#include "CaseRun.hpp"
#include "Checkpoint.hpp"
#include "OutputHdf5.hpp"

#include "../HostRunHelpers.hpp"
#include "../ReducedCases.hpp"
#include "MpiWorld.hpp"

#include <gtest/gtest.h>
#include <mpi.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

namespace
{
namespace fs = std::filesystem;

using tlsph::test::worldRank;
using tlsph::test::worldSize;

// A folder shared by the ranks (rank 0 names it, every rank gets the name).
std::string sharedFolder(std::string const& name)
{
    char path[256] = {};
    if (worldRank() == 0)
    {
        auto const p = fs::temp_directory_path() / ("tlsph_mpi_run_" + std::to_string(::getpid())) / name;
        fs::remove_all(p);
        fs::create_directories(p.parent_path());
        std::snprintf(path, sizeof path, "%s", p.string().c_str());
    }
    MPI_Bcast(path, sizeof path, MPI_CHAR, 0, MPI_COMM_WORLD);
    return path;
}

// The many-rank run of this job, kept for the job on another number of ranks (CTest runs the
// 2-rank job before the 3-rank one): <build>/test-output/mpi_run/ranks_<N>.
fs::path keptRun(int ranks) { return fs::path(TLSPH_BINARY_DIR) / "test-output" / "mpi_run" / ("ranks_" + std::to_string(ranks)); }

std::string writeCase(std::string const& folder, std::string const& text)
{
    std::string const file = folder + "_case.yaml";
    if (worldRank() == 0)
        std::ofstream(file) << text;
    MPI_Barrier(MPI_COMM_WORLD);
    return file;
}

tlsph::RunSummary run(std::string const& file, std::string const& out, bool alone, std::string const& restart = "",
                      long abortAfter = -1)
{
    auto const s = tlsph::test::runQuietly(file, out, restart, abortAfter, false, alone);
    MPI_Barrier(MPI_COMM_WORLD); // rank 0's files are complete
    return s;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool close(double a, double b) { return std::fabs(a - b) <= 1e-12 * std::max({std::fabs(a), std::fabs(b), 1e-300}); }

// Rank 0: two checkpoints of the same state, written by runs on different numbers of ranks.
void expectSameCheckpoint(std::string const& a, std::string const& b)
{
    if (worldRank() != 0)
        return;
    SCOPED_TRACE(a + " vs " + b);
    auto const A = tlsph::readCheckpoint(a), B = tlsph::readCheckpoint(b);
    EXPECT_EQ(A.counters.step, B.counters.step);
    EXPECT_TRUE(sameBits(A.counters.time, B.counters.time));
    EXPECT_TRUE(sameBits(A.counters.dt, B.counters.dt));
    EXPECT_TRUE(sameBits(A.counters.nextStepLimit, B.counters.nextStepLimit));
    EXPECT_TRUE(close(A.counters.hourglassWork, B.counters.hourglassWork));
    EXPECT_TRUE(close(A.counters.externalWork, B.counters.externalWork));
    EXPECT_EQ(A.solver.brokenPairs, B.solver.brokenPairs);
    EXPECT_EQ(A.solver.rowLength, B.solver.rowLength);
    EXPECT_EQ(A.solver.pairMask, B.solver.pairMask);
    ASSERT_EQ(A.solver.fields.size(), B.solver.fields.size());
    for (std::size_t f = 0; f < A.solver.fields.size(); ++f)
        EXPECT_EQ(std::memcmp(A.solver.fields[f].values.data(), B.solver.fields[f].values.data(),
                              A.solver.fields[f].values.size() * sizeof(double)),
                  0)
            << "solver field " << A.solver.fields[f].name;
    auto pa = A.particles;
    auto pb = B.particles;
    ASSERT_EQ(pa.numOwned, pb.numOwned);
    tlsph::forEachParticleFieldPair(pa, pb,
                                    [&](char const* name, auto& va, auto& vb)
                                    {
                                        EXPECT_EQ(std::memcmp(va.data(), vb.data(), va.span() * sizeof(*va.data())), 0)
                                            << "particle field " << name;
                                    });
}

// Rank 0: the last frame of two runs, every dataset bitwise.
void expectSameFrame(std::string const& a, std::string const& b, long step, long particles)
{
    if (worldRank() != 0)
        return;
    auto const name = "/particles_" + std::string(9 - std::to_string(step).size(), '0') + std::to_string(step) + ".h5";
    auto fa = tlsph::Hdf5File::openReadOnly(a + name), fb = tlsph::Hdf5File::openReadOnly(b + name);
    for (char const* field : {"x", "velocity", "damage"})
    {
        std::size_t const size = (std::string(field) == "damage" ? 1 : 3) * std::size_t(particles);
        std::vector<double> va(size), vb(size);
        fa.read(field, va.data(), va.size());
        fb.read(field, vb.data(), vb.size());
        EXPECT_EQ(std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)), 0) << field << " in " << name;
    }
}

// A copper plate on a mirror plane, struck by a piston, with hourglass control and Johnson-Cook
// damage to failure (D1 = 0.01): pairs break, rows are recomputed, on both sides of the cuts.
std::string const plateCase = "problem: dynamics\n"
                              "dimension: 2\n"
                              "bodies:\n"
                              "  - {name: plate, shape: box, min: [0.0, 0.0], max: [1.0e-3, 3.0e-3], spacing: 5.0e-5,\n"
                              "     material: {library: ofhc_copper, D1: 0.01, D2: 0.0}, hourglass: 0.5}\n"
                              "boundary_conditions:\n"
                              "  - {name: piston, type: velocity, region: {min: [-1.0, -1.0], max: [5.0e-5, 1.0]},\n"
                              "     velocity: [300.0, 0.0]}\n"
                              "  - {type: symmetry_plane, normal: y, position: 0.0}\n"
                              "time: {end_time: 5.0e-7}\n"
                              "output: {interval: 2.0e-7, timeseries_interval: 2.0e-8, fields: [velocity, damage]}\n"
                              "checkpoint: {interval: 60, keep: 10}\n"
                              "probes:\n"
                              "  - {name: v_face, quantity: velocity_x, region: {min: [0.0, 0.0], max: [1.0e-4, 3.0e-3]}}\n";

TEST(MpiRun, ManyRanksWriteTheFilesOfOneAndRestartOnAny)
{
    auto const root = sharedFolder("plate");
    auto const file = writeCase(root, plateCase);
    // Every rank alone, into its own folder; rank 0's is the reference.
    std::string const alone = root + "/alone_" + std::to_string(worldRank());
    auto const one = run(file, alone, true);
    ASSERT_EQ(one.status, "finished");
    std::string const reference = root + "/alone_0";

    std::string const many = keptRun(worldSize()).string();
    if (worldRank() == 0)
    {
        fs::remove_all(many);
        fs::create_directories(fs::path(many).parent_path());
    }
    MPI_Barrier(MPI_COMM_WORLD);
    auto const s = run(file, many, false);
    ASSERT_EQ(s.status, "finished") << s.message;
    EXPECT_EQ(s.steps, one.steps);
    EXPECT_EQ(s.particles, one.particles);
    EXPECT_TRUE(close(s.energyError, one.energyError) || std::fabs(s.energyError - one.energyError) < 1e-12);
    std::string const last = "/" + tlsph::checkpointName(s.steps);
    expectSameCheckpoint(reference + last, many + last);
    expectSameFrame(reference, many, s.steps, s.particles);
    if (worldRank() == 0)
    {
        auto const ck = tlsph::readCheckpoint(many + last);
        EXPECT_GT(ck.solver.brokenPairs, 0) << "the case breaks pairs";
        std::printf("[mpi run] plate on %d ranks: %ld particles, %ld steps, %ld broken pairs: the checkpoint and "
                    "frame of one rank, bitwise\n",
                    worldSize(), s.particles, s.steps, ck.solver.brokenPairs);
    }

    // A restart in place of the finished run takes no step and writes what it had (every rank
    // takes the same branches: rank 0 alone holds the frames).
    auto const inPlace = run(file, many, false, many);
    EXPECT_EQ(inPlace.status, "finished") << inPlace.message;
    EXPECT_EQ(inPlace.stepsThisRun, 0);
    expectSameCheckpoint(reference + last, many + last);

    // The many-rank checkpoint at step 60 continues on all ranks and on one process.
    std::string const middle = many + "/" + tlsph::checkpointName(60);
    auto const again = run(file, root + "/restart_many", false, middle);
    ASSERT_EQ(again.status, "finished") << again.message;
    expectSameCheckpoint(reference + last, root + "/restart_many" + last);
    if (worldRank() == 0)
    {
        auto const alone0 = run(file, root + "/restart_alone", true, middle);
        EXPECT_EQ(alone0.status, "finished");
    }
    else
        MPI_Barrier(MPI_COMM_WORLD); // rank 0's run() ends with one
    expectSameCheckpoint(reference + last, root + "/restart_alone" + last);
}

// A checkpoint written by the job on another number of ranks continues on this one and ends as
// this job's uninterrupted run (itself the same bits as one rank's).
TEST(MpiRun, ACheckpointOfAnotherRankCountContinuesHere)
{
    std::string const middle = "/" + tlsph::checkpointName(60);
    int other = 0;
    for (int r = 2; r < worldSize() && other == 0; ++r) // the jobs CTest ran before this one
        if (fs::exists(keptRun(r).string() + middle))
            other = r;
    if (worldSize() == 2 && other == 0)
        GTEST_SKIP() << "the 2-rank job writes the checkpoint that the 3-rank job continues";
    // On 3 ranks the 2-rank job's checkpoint must be there (CTest's fixture runs that job first):
    // a missing one is a failure of that job, not a reason to skip this test.
    ASSERT_NE(other, 0) << "no checkpoint of another rank count in " << keptRun(0).parent_path()
                        << ": the 2-rank job (ctest's mpi_2ranks) did not write it";
    auto const root = sharedFolder("other_ranks");
    auto const file = writeCase(root, plateCase);
    auto const s = run(file, root + "/out", false, keptRun(other).string() + middle);
    ASSERT_EQ(s.status, "finished") << s.message;
    std::string const last = "/" + tlsph::checkpointName(s.steps);
    expectSameCheckpoint(keptRun(worldSize()).string() + last, root + "/out" + last);
    if (worldRank() == 0)
        std::printf("[mpi run] a %d-rank checkpoint of step 60 continued on %d ranks: the uninterrupted run's "
                    "checkpoint of step %ld, bitwise\n",
                    other, worldSize(), s.steps);
}

TEST(MpiRun, AnUnstableRunStopsEveryRankWithOneReport)
{
    auto const root = sharedFolder("unstable");
    // A piston at 20 km/s, faster than the wave: it inverts the particles ahead of it.
    std::string text = plateCase;
    text.replace(text.find("velocity: [300.0, 0.0]"), 22, "velocity: [20000.0, 0.0]");
    auto const file = writeCase(root, text);
    auto const s = run(file, root + "/out", false);
    EXPECT_EQ(s.status, "unstable");
    EXPECT_EQ(s.exitCode, 2);
    EXPECT_NE(s.message.find("of body 0 'plate'"), std::string::npos) << s.message;
    EXPECT_NE(s.message.find(", rank "), std::string::npos) << s.message;
    // The same report on every rank.
    long length = long(s.message.size()), longest = 0, shortest = 0;
    MPI_Allreduce(&length, &longest, 1, MPI_LONG, MPI_MAX, MPI_COMM_WORLD);
    MPI_Allreduce(&length, &shortest, 1, MPI_LONG, MPI_MIN, MPI_COMM_WORLD);
    EXPECT_EQ(longest, shortest);
    if (worldRank() == 0)
        std::printf("[mpi run] %s\n", s.message.c_str());
}

TEST(MpiRun, ABadCaseFileGivesTheSameLocatedErrorOnEveryRank)
{
    auto const root = sharedFolder("bad");
    std::string text = plateCase;
    text.replace(text.find("spacing: 5.0e-5"), 15, "spacing: -5.0e-5");
    auto const file = writeCase(root, text);
    std::string what;
    try
    {
        run(file, root + "/out", false);
    }
    catch (std::exception const& e)
    {
        what = e.what();
    }
    EXPECT_NE(what.find("_case.yaml:4:"), std::string::npos) << what;
    EXPECT_NE(what.find("spacing"), std::string::npos) << what;
    long length = long(what.size()), longest = 0, shortest = 0;
    MPI_Allreduce(&length, &longest, 1, MPI_LONG, MPI_MAX, MPI_COMM_WORLD);
    MPI_Allreduce(&length, &shortest, 1, MPI_LONG, MPI_MIN, MPI_COMM_WORLD);
    EXPECT_EQ(longest, shortest);
    EXPECT_FALSE(fs::exists(root + "/out")) << "nothing written";
}

// What only rank 0 does (the output folder, the time series, the rotation of checkpoints) and
// fails there stops every rank with rank 0's message, instead of leaving the others waiting in
// the next collective call: here the folder holds a directory where the time series goes.
TEST(MpiRun, AFileOnlyRankZeroWritesFailsOnEveryRank)
{
    auto const root = sharedFolder("rank0_file");
    auto const file = writeCase(root, tlsph::test::anvilCase("time: {end_time: 2.0e-7}\n"));
    std::string const out = root + "/out";
    if (worldRank() == 0)
        fs::create_directories(out + "/timeseries.csv/kept");
    MPI_Barrier(MPI_COMM_WORLD);
    std::string what;
    try
    {
        tlsph::test::runQuietly(file, out, "", -1, true, false);
    }
    catch (std::exception const& e)
    {
        what = e.what();
    }
    EXPECT_NE(what.find("timeseries.csv"), std::string::npos) << "rank " << worldRank() << ": " << what;
    long length = long(what.size()), longest = 0, shortest = 0;
    MPI_Allreduce(&length, &longest, 1, MPI_LONG, MPI_MAX, MPI_COMM_WORLD);
    MPI_Allreduce(&length, &shortest, 1, MPI_LONG, MPI_MIN, MPI_COMM_WORLD);
    EXPECT_EQ(longest, shortest) << "one message on every rank";
}

// A copper cylinder with hourglass control on a steel anvil, Coulomb friction 0.3, struck
// obliquely so that it slides (tests/host_restart.cpp's anvil): contact across the ranks' cuts
// through the contact halo (tlsph/ContactHalo.hpp). The many-rank checkpoints are those of one
// rank, bitwise (contact forces, potentials, spring sums, search positions and friction work per
// particle included), and the step-20 one continues on all ranks to the same end.
TEST(MpiRun, ContactWithFrictionOnManyRanksAsOnOne)
{
    auto const root = sharedFolder("anvil");
    auto const file = writeCase(root, tlsph::test::anvilCase("time: {end_time: 2.0e-6}\n"
                                                             "output: {interval: 1.0e-6, fields: [velocity, damage]}\n"
                                                             "checkpoint: {interval: 20, keep: 100}\n"));
    std::string const alone = root + "/alone_" + std::to_string(worldRank());
    auto const one = run(file, alone, true);
    ASSERT_EQ(one.status, "finished") << one.message;
    std::string const reference = root + "/alone_0", many = root + "/many";
    auto const s = run(file, many, false);
    ASSERT_EQ(s.status, "finished") << s.message;
    EXPECT_EQ(s.steps, one.steps);
    std::string const last = "/" + tlsph::checkpointName(s.steps);
    expectSameCheckpoint(reference + last, many + last);
    expectSameFrame(reference, many, s.steps, s.particles);
    if (worldRank() == 0)
    {
        auto const a = tlsph::readCheckpoint(reference + last), b = tlsph::readCheckpoint(many + last);
        EXPECT_GT(a.solver.frictionWork, 0.0) << "the bar slides on the anvil";
        EXPECT_TRUE(close(a.solver.frictionWork, b.solver.frictionWork))
            << a.solver.frictionWork << " vs " << b.solver.frictionWork;
        std::printf("[mpi run] anvil with friction on %d ranks: %ld particles, %ld steps, friction work %.6g J: "
                    "the checkpoint of one rank, bitwise\n",
                    worldSize(), s.particles, s.steps, b.solver.frictionWork);
    }
    auto const again = run(file, root + "/restart_many", false, many + "/" + tlsph::checkpointName(20));
    ASSERT_EQ(again.status, "finished") << again.message;
    expectSameCheckpoint(reference + last, root + "/restart_many" + last);
}
} // namespace
