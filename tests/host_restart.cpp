// The restart matrix: for each physics the cases use, a reduced case is run uninterrupted, and
// again interrupted a few steps after the interesting event (first failure, contact with friction
// under way, ...) and continued from the checkpoint written just after the event. The two runs'
// final checkpoints must be equal bitwise in every dataset and scalar (particle fields, solver
// state, counters) and the time series files byte for byte.
// Beside it: what a restart must refuse (another case, a changed physics key, a damaged or
// doctored checkpoint), what it may change (end time, output), --overwrite over an earlier run,
// SIGTERM, a failed write, and a zero time step at t = 0.
#include "CaseRun.hpp"
#include "CaseReader.hpp"
#include "Checkpoint.hpp"
#include "OutputHdf5.hpp"
#include "OutputManifest.hpp"

#include "HostRunHelpers.hpp"
#include "ReducedCases.hpp"

#include <gtest/gtest.h>

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>

#include <sys/wait.h>

namespace
{
using tlsph::test::slurp;
tlsph::RunSummary run(std::string const& caseFile, std::string const& out,
                      std::string const& restart = "", long abortAfter = -1, bool overwrite = false)
{
    return tlsph::test::runQuietly(caseFile, out, restart, abortAfter, overwrite);
}

namespace fs = std::filesystem;

fs::path testRoot()
{
    return fs::path(TLSPH_BINARY_DIR) / "test-output" / "host_restart";
}

std::string scratch(std::string const& name)
{
    auto const p = testRoot() / name;
    fs::remove_all(p);
    fs::create_directories(p.parent_path());
    return p.string();
}

std::string writeCase(std::string const& name, std::string const& text)
{
    auto const dir = testRoot() / "cases";
    fs::create_directories(dir);
    auto const path = (dir / (name + ".yaml")).string();
    std::ofstream(path) << text;
    return path;
}

template <class T>
bool sameBits(T const& a, T const& b)
{
    return std::memcmp(&a, &b, sizeof(T)) == 0;
}

// Every dataset and scalar of two checkpoints, bitwise.
void expectIdenticalCheckpoints(std::string const& a, std::string const& b)
{
    auto const A = tlsph::readCheckpoint(a), B = tlsph::readCheckpoint(b);
    EXPECT_EQ(A.counters.step, B.counters.step);
    EXPECT_TRUE(sameBits(A.counters.time, B.counters.time));
    EXPECT_TRUE(sameBits(A.counters.dt, B.counters.dt));
    EXPECT_TRUE(sameBits(A.counters.firstDt, B.counters.firstDt));
    EXPECT_TRUE(sameBits(A.counters.hourglassWork, B.counters.hourglassWork))
        << A.counters.hourglassWork << " vs " << B.counters.hourglassWork;
    EXPECT_TRUE(sameBits(A.counters.externalWork, B.counters.externalWork));
    EXPECT_TRUE(sameBits(A.counters.nextStepLimit, B.counters.nextStepLimit));
    EXPECT_TRUE(sameBits(A.solver.frictionWork, B.solver.frictionWork))
        << A.solver.frictionWork << " vs " << B.solver.frictionWork;
    EXPECT_EQ(A.solver.brokenPairs, B.solver.brokenPairs);
    EXPECT_EQ(A.solver.contactSearched, B.solver.contactSearched);
    EXPECT_EQ(A.solver.rowLength, B.solver.rowLength);
    EXPECT_EQ(A.solver.pairMask, B.solver.pairMask);
    ASSERT_EQ(A.solver.pairIntegrity.size(), B.solver.pairIntegrity.size());
    EXPECT_TRUE(A.solver.pairIntegrity.empty() || // memcmp takes no null pointers, even for 0 bytes
                std::memcmp(A.solver.pairIntegrity.data(), B.solver.pairIntegrity.data(),
                            A.solver.pairIntegrity.size() * sizeof(double)) == 0)
        << "pair integrity";
    EXPECT_EQ(A.physics, B.physics);
    ASSERT_EQ(A.extras.size(), B.extras.size());
    for (auto const& [k, v] : A.extras)
        EXPECT_TRUE(sameBits(v, B.extras.at(k))) << k;
    ASSERT_EQ(A.solver.fields.size(), B.solver.fields.size());
    for (std::size_t f = 0; f < A.solver.fields.size(); ++f)
    {
        EXPECT_EQ(A.solver.fields[f].name, B.solver.fields[f].name);
        EXPECT_EQ(std::memcmp(A.solver.fields[f].values.data(), B.solver.fields[f].values.data(),
                              A.solver.fields[f].values.size() * sizeof(double)),
                  0)
            << "solver field " << A.solver.fields[f].name;
    }
    auto pa = A.particles;
    auto pb = B.particles;
    int fields = 0;
    tlsph::forEachParticleFieldPair(
        pa, pb,
        [&](char const* name, auto& va, auto& vb)
        {
            ++fields;
            ASSERT_EQ(va.span(), vb.span()) << name;
            EXPECT_EQ(std::memcmp(va.data(), vb.data(), va.span() * sizeof(*va.data())), 0)
                << "field " << name;
        });
    EXPECT_EQ(fields, 25);
}

long failedCount(tlsph::Checkpoint const& c)
{
    long n = 0;
    for (long i = 0; i < c.particles.numOwned; ++i)
        n += c.particles.failed(i) != 0;
    return n;
}

double solverFieldNorm(tlsph::Checkpoint const& c, std::string const& name)
{
    double s = 0.0;
    for (auto const& f : c.solver.fields)
        if (f.name == name)
            for (double v : f.values)
                s += std::fabs(v);
    return s;
}

struct MatrixRow
{
    std::string name, text;
    long checkpointEvery;
    // The restart point: the first checkpoint of the uninterrupted run at which this holds.
    std::function<bool(tlsph::Checkpoint const&)> interesting;
    std::string event; // what the predicate means, for the report
};

// Runs the row: uninterrupted, then killed 7 steps after the chosen checkpoint and continued
// from it in place. Returns the restart step.
long runMatrixRow(MatrixRow const& row)
{
    std::string text = row.text;
    text += "checkpoint: {interval: " + std::to_string(row.checkpointEvery) + ", keep: 1000}\n";
    auto const file = writeCase(row.name, text);
    auto const full = scratch(row.name + "_full"), part = scratch(row.name + "_part");
    auto const s1 = run(file, full);
    EXPECT_EQ(s1.status, "finished") << s1.message;
    long restartStep = -1;
    for (long step = row.checkpointEvery; step < s1.steps; step += row.checkpointEvery)
        if (row.interesting(tlsph::readCheckpoint(full + "/" + tlsph::checkpointName(step))))
        {
            restartStep = step;
            break;
        }
    EXPECT_GT(restartStep, 0) << row.name << ": no checkpoint after the event (" << row.event << ")";
    if (restartStep <= 0)
        return -1;
    auto const s2 = run(file, part, "", restartStep + 7);
    EXPECT_EQ(s2.status, "aborted");
    auto const s3 = run(file, part, part + "/" + tlsph::checkpointName(restartStep));
    EXPECT_EQ(s3.status, "finished") << s3.message;
    EXPECT_EQ(s3.steps, s1.steps);
    std::string const last = "/" + tlsph::checkpointName(s1.steps);
    expectIdenticalCheckpoints(full + last, part + last);
    EXPECT_TRUE(slurp(full + "/timeseries.csv") == slurp(part + "/timeseries.csv"))
        << row.name << ": the time series differ";
    std::printf("[restart matrix] %-24s %s: restart at step %ld of %ld, bitwise\n", row.name.c_str(),
                row.event.c_str(), restartStep, s1.steps);
    return restartStep;
}

// 1D copper flyer on a target (spall_copper_305_fine.yaml at dx 10 um): contact without friction,
// Johnson-Cook strength and damage, Mie-Grueneisen, spall failure and pair breaking. The
// restart point follows the first failure (the case issue 13 reported: 2 failed uninterrupted,
// 4-6 after a restart, because the broken pairs were not restored).
std::string const spallCase = "problem: dynamics\n"
                              "dimension: 1\n"
                              "bodies:\n"
                              "  - {name: flyer, shape: box, min: [-0.001], max: [0.0], spacing: 1.0e-5,\n"
                              "     material: {library: ofhc_copper, spall_stress: 5.0e9}, velocity: [305.0]}\n"
                              "  - {name: target, shape: box, min: [0.0], max: [0.002], spacing: 1.0e-5,\n"
                              "     material: {library: ofhc_copper, spall_stress: 5.0e9}}\n"
                              "contact: {type: particle_to_particle}\n"
                              "time: {end_time: 1.4e-6}\n"
                              "output: {interval: 2.0e-7, timeseries_interval: 1.0e-8, fields: [velocity, failed]}\n"
                              "probes:\n"
                              "  - {name: v_free, quantity: velocity_x, at: [0.002]}\n";

TEST(RestartMatrix, SpallFailureWithPairBreakingAndContact)
{
    runMatrixRow({"spall_failure", spallCase, 100,
                  [](tlsph::Checkpoint const& c) { return failedCount(c) > 0; },
                  "after the first failure (broken pairs)"});
}

// A copper cylinder with hourglass control and JC damage on a steel anvil, Coulomb friction 0.3,
// struck obliquely so that it slides: contact with friction, the friction work and the
// contact time-step limit. Restart while the contact and the friction work are under way.
std::string const anvilCase = tlsph::test::anvilCase("time: {end_time: 3.0e-6}\n"
                                                     "output: {interval: 1.0e-6, fields: [velocity]}\n");

TEST(RestartMatrix, ContactWithFrictionAndHourglassControl)
{
    runMatrixRow({"anvil_friction", anvilCase, 20,
                  [](tlsph::Checkpoint const& c)
                  { return c.solver.frictionWork > 0.0 && solverFieldNorm(c, "contact_potential") > 0.0; },
                  "during contact, friction work > 0"});
}

// The same without friction: only the normal springs and the Verlet-skin search state.
TEST(RestartMatrix, ContactWithoutFriction)
{
    std::string text = anvilCase;
    text.replace(text.find(", friction: 0.3"), 15, "");
    runMatrixRow({"anvil_frictionless", text, 20,
                  [](tlsph::Checkpoint const& c) { return solverFieldNorm(c, "contact_potential") > 0.0; },
                  "during contact"});
}

// A copper column between four mirror planes, piston-driven, with hourglass control: mirror
// particles and the last hourglass force (the hourglass work was 3.2283 instead of 3.2350 after
// a restart, because that force was not restored).
TEST(RestartMatrix, MirrorPlanesWithHourglassControl)
{
    std::string const text =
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
        "time: {end_time: 6.0e-7}\n"
        "output: {interval: 2.0e-7, fields: [velocity, stress]}\n";
    runMatrixRow({"mirror_hourglass", text, 20,
                  [](tlsph::Checkpoint const& c)
                  { return c.counters.hourglassWork != 0.0 && solverFieldNorm(c, "hourglass_force") > 0.0; },
                  "hourglass forces acting"});
}

// Johnson-Cook damage to failure (not spall): a copper bar in 1D strain hit by a piston, with a
// failure strain lowered to 1 % (D1 = 0.01, D2 = 0) so that the compressed material fails.
TEST(RestartMatrix, JohnsonCookDamageToFailure)
{
    std::string const text =
        "problem: dynamics\n"
        "dimension: 1\n"
        "bodies:\n"
        "  - {name: bar, shape: box, min: [-5.0e-5], max: [0.002], spacing: 1.0e-5,\n"
        "     material: {library: ofhc_copper, D1: 0.01, D2: 0.0}}\n"
        "boundary_conditions:\n"
        "  - {name: piston, type: velocity, region: {min: [-1.0], max: [0.0]}, velocity: [300.0]}\n"
        "time: {end_time: 2.0e-7}\n"
        "output: {interval: 1.0e-7, fields: [velocity, damage, failed]}\n";
    runMatrixRow({"jc_damage", text, 40,
                  [](tlsph::Checkpoint const& c) { return failedCount(c) > 0; },
                  "after the first JC-damage failure"});
}

// Brittle fracture by pair breaking: a 1D steel bar pulled at both ends (ramped) with a critical
// stretch of 1e-3. The restart point follows the first broken pair (the mask and the pair damage
// must come back, and the rows that lost pairs get their gradients again).
TEST(RestartMatrix, PairBreakingByCriticalStretch)
{
    std::string const text =
        "problem: dynamics\n"
        "dimension: 1\n"
        "bodies:\n"
        "  - {name: bar, shape: box, min: [0.0], max: [0.1], spacing: 1.0e-3,\n"
        "     material: {strength: elastic, eos: linear, density: 7850.0, youngs_modulus: 2.0e11,\n"
        "                poisson_ratio: 0.3},\n"
        "     pair_failure: {criterion: critical_stretch, critical_stretch: 1.0e-3}}\n"
        "boundary_conditions:\n"
        "  - {name: left, type: velocity, region: {min: [-1.0], max: [0.003]}, velocity: [-0.05],\n"
        "     ramp_time: 2.0e-4}\n"
        "  - {name: right, type: velocity, region: {min: [0.097], max: [1.0]}, velocity: [0.05],\n"
        "     ramp_time: 2.0e-4}\n"
        "time: {end_time: 5.6e-4}\n"
        "output: {interval: 1.0e-4, fields: [velocity, pair_damage]}\n";
    runMatrixRow({"pair_breaking", text, 250,
                  [](tlsph::Checkpoint const& c) { return c.solver.brokenPairs > 0; },
                  "after the first broken pair"});
}

// A running crack in 2D: the Kalthoff-Winkler plate at dx 4 mm (cases/kalthoff_winkler, coarse)
// with its pre-crack and mirror plane. The restart point follows the first pair the run broke:
// the rows that lost pairs keep their reference correction (the default), which the restored
// solver must rebuild from the reference list and the pre-crack alone; the same case with
// `correction_after_break: recomputed` restores the recomputed rows instead.
// The predicate for a case with pre-cracks: the first checkpoint (step 20, before any pair has
// stretched to s_c) holds only the pre-crack's pairs; true once more pairs are broken.
std::function<bool(tlsph::Checkpoint const&)> brokenBeyondTheFirstCheckpoint()
{
    auto first = std::make_shared<long>(-1);
    return [first](tlsph::Checkpoint const& c)
    {
        if (*first < 0)
            *first = c.solver.brokenPairs;
        return c.solver.brokenPairs > *first;
    };
}

std::string crackingPlate(std::string const& afterBreak, std::string const& softening = "")
{
    return "problem: dynamics\n"
           "dimension: 2\n"
           "bodies:\n"
           "  - {name: plate, shape: box, min: [0.0, 0.0], max: [0.1, 0.1], spacing: 4.0e-3,\n"
           "     material: {strength: elastic, eos: linear, density: 8000.0, youngs_modulus: 1.91e11,\n"
           "                poisson_ratio: 0.3},\n"
           "     hourglass: 1.0,\n"
           "     pair_failure: {criterion: critical_stretch, critical_stretch: 4.0e-3,\n"
           "                    correction_after_break: " +
           afterBreak + softening +
           "},\n"
           "     pre_cracks: [{from: [0.0, 0.024], to: [0.05, 0.024]}]}\n"
           "boundary_conditions:\n"
           "  - {type: symmetry_plane, normal: y, position: 0.0}\n"
           "  - {name: impact, type: velocity, region: {min: [0.0, 0.0], max: [4.1e-3, 0.0239]},\n"
           "     velocity: [16.0, 0.0], components: [x]}\n"
           "time: {end_time: 6.0e-5}\n"
           "output: {interval: 2.0e-5, fields: [velocity, pair_damage]}\n";
}

TEST(RestartMatrix, CrackingPlateKeepsTheReferenceCorrection)
{
    runMatrixRow({"cracking_plate_reference", crackingPlate("reference"), 20,
                  brokenBeyondTheFirstCheckpoint(), "after the first pairs broken beyond the pre-crack"});
}

// Cohesive softening (tlsph/PairFailure.hpp): the pairs' integrity phi, partly softened at the
// restart point, and the dissipated energy per particle come back from the checkpoint.
TEST(RestartMatrix, CrackingPlateWithSofteningPairs)
{
    runMatrixRow({"cracking_plate_softening", crackingPlate("reference", ", softening_onset: 0.5"), 20,
                  [first = brokenBeyondTheFirstCheckpoint()](tlsph::Checkpoint const& c)
                  {
                      bool softened = false;
                      for (double phi : c.solver.pairIntegrity)
                          softened = softened || (phi > 0.0 && phi < 1.0);
                      return first(c) && softened;
                  },
                  "after the first pairs broken beyond the pre-crack, with pairs softened"});
}

TEST(RestartMatrix, CrackingPlateRecomputesTheCorrection)
{
    runMatrixRow({"cracking_plate_recomputed", crackingPlate("recomputed"), 20,
                  brokenBeyondTheFirstCheckpoint(), "after the first pairs broken beyond the pre-crack"});
}

// An axisymmetric body (tlsph/step/Axisymmetric.hpp): a coarse copper Taylor bar in (r, z), 6 x 20
// particles, Johnson-Cook strength and hourglass control, on a mirror-plane wall, with the axis as
// the solver's own mirror plane. The restart point is mid-impact, once plastic strain has built up
// near the wall (the hoop terms and the axis mirror must come back from the saved fields alone).
TEST(RestartMatrix, AxisymmetricTaylorBar)
{
    std::string const text =
        "problem: dynamics\n"
        "dimension: 2\n"
        "axisymmetric: true\n"
        "bodies:\n"
        "  - {name: bar, shape: box, min: [0.0, 0.0], max: [0.00381, 0.0127], spacing: 6.35e-4,\n"
        "     material: ofhc_copper, velocity: [0.0, -190.0], hourglass: 0.5}\n"
        "boundary_conditions:\n"
        "  - {name: wall, type: symmetry_plane, normal: y, position: 0.0}\n"
        "time: {end_time: 1.0e-5}\n"
        "output: {interval: 5.0e-6, fields: [velocity, plastic_strain]}\n";
    runMatrixRow({"axisymmetric_taylor", text, 20,
                  [](tlsph::Checkpoint const& c) { return c.counters.time > 3.0e-6; }, "mid-impact"});
}

// Updated Lagrangian (conventional SPH): the neighbour list is searched again every step, so
// the state is the particle fields alone.
TEST(RestartMatrix, UpdatedLagrangian)
{
    std::string const text =
        "problem: dynamics\n"
        "dimension: 1\n"
        "bodies:\n"
        "  - {name: bar, shape: box, min: [-5.0e-4], max: [0.02], spacing: 2.5e-4,\n"
        "     material: steel_elastic, formulation: updated_lagrangian, correction: gradient_correction}\n"
        "boundary_conditions:\n"
        "  - {name: piston, type: velocity, region: {min: [-1.0], max: [0.0]}, velocity: [10.0]}\n"
        "time: {end_time: 2.5e-6}\n"
        "output: {interval: 1.0e-6, fields: [velocity, stress]}\n";
    runMatrixRow({"updated_lagrangian", text, 40,
                  [](tlsph::Checkpoint const& c) { return c.counters.time > 1.0e-6; },
                  "mid-run"});
}
} // namespace

namespace
{
// 1D steel bar, piston 10 m/s (as tests/host_case.cpp).
std::string barCase(double endTime, long checkpointEvery, std::string const& material = "steel_elastic",
                    std::string const& piston = "10.0")
{
    return "problem: dynamics\n"
           "dimension: 1\n"
           "bodies:\n"
           "  - {name: bar, shape: box, min: [-0.0005], max: [0.02], spacing: 0.00025, material: " +
           material +
           "}\n"
           "boundary_conditions:\n"
           "  - {name: piston, type: velocity, region: {min: [-0.0005], max: [0.0]}, velocity: [" +
           piston +
           "]}\n"
           "time: {end_time: " +
           std::to_string(endTime) +
           "}\n"
           "output: {interval: 1.0e-6, fields: [velocity, stress]}\n"
           "checkpoint: {interval: " +
           std::to_string(checkpointEvery) + ", keep: 50}\n";
}

std::string errorOfRun(std::string const& file, std::string const& out, std::string const& restart)
{
    try
    {
        run(file, out, restart);
    }
    catch (std::exception const& e)
    {
        return e.what();
    }
    return "";
}

TEST(Restart, ChangedPhysicsIsRefusedNamingTheKeyAndEndTimeMayChange)
{
    auto const file = writeCase("bar_a", barCase(2.0e-6, 50));
    auto const out = scratch("physics");
    ASSERT_EQ(run(file, out).status, "finished");
    std::string const ck = out + "/" + tlsph::checkpointName(100);
    ASSERT_TRUE(fs::exists(ck));

    // Another piston speed (issue 13: 10 -> 50 m/s was silently ignored).
    auto const faster = writeCase("bar_b", barCase(2.0e-6, 50, "steel_elastic", "50.0"));
    std::string e = errorOfRun(faster, scratch("physics_b"), ck);
    EXPECT_NE(e.find("boundary_conditions[0].velocity[0]: 10 -> 50"), std::string::npos) << e;
    EXPECT_NE(e.find("without --restart"), std::string::npos) << e;
    EXPECT_FALSE(fs::exists(testRoot() / "physics_b")) << "a refused restart left a folder";
    // Another material with the same particle count (issue 13: silently applied).
    auto const copper = writeCase("bar_c", barCase(2.0e-6, 50, "ofhc_copper"));
    e = errorOfRun(copper, scratch("physics_c"), ck);
    EXPECT_NE(e.find("bodies[0].material: steel_elastic -> ofhc_copper"), std::string::npos) << e;
    // A later end time and other output settings are allowed, and continue the same run: the
    // result equals an uninterrupted run to the later end time, bitwise.
    auto longer = barCase(3.0e-6, 50);
    longer.replace(longer.find("interval: 1.0e-6"), 16, "interval: 5.0e-7");
    auto const later = writeCase("bar_d", longer);
    auto const direct = scratch("physics_direct");
    auto const s1 = run(later, direct);
    auto const cont = scratch("physics_cont");
    auto const s2 = run(later, cont, out + "/" + tlsph::latestCheckpoint(out).substr(out.size() + 1));
    ASSERT_EQ(s2.status, "finished");
    EXPECT_EQ(s1.steps, s2.steps);
    expectIdenticalCheckpoints(direct + "/" + tlsph::checkpointName(s1.steps),
                               cont + "/" + tlsph::checkpointName(s2.steps));
}

// Opens a checkpoint and flips one bit of one double of a dataset, or sets an attribute.
void flipBit(std::string const& file, std::string const& dataset, std::size_t index)
{
    hid_t const f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    hid_t const d = H5Dopen2(f, dataset.c_str(), H5P_DEFAULT);
    ASSERT_GE(d, 0);
    hid_t const space = H5Dget_space(d);
    std::vector<double> v(std::size_t(H5Sget_simple_extent_npoints(space)));
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    std::uint64_t bits;
    std::memcpy(&bits, &v[index], 8);
    bits ^= 1ull << 20;
    std::memcpy(&v[index], &bits, 8);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Sclose(space);
    H5Dclose(d);
    H5Fclose(f);
}

// Overwrites one scalar attribute of a checkpoint (HDF5 converts from the native type given).
template <class T>
void setAttribute(std::string const& file, char const* name, hid_t nativeType, T value)
{
    hid_t const f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    hid_t const a = H5Aopen(f, name, H5P_DEFAULT);
    ASSERT_GE(a, 0);
    H5Awrite(a, nativeType, &value);
    H5Aclose(a);
    H5Fclose(f);
}

std::string readError(std::string const& file)
{
    try
    {
        tlsph::readCheckpoint(file);
    }
    catch (std::exception const& e)
    {
        return e.what();
    }
    return "";
}

TEST(Restart, DamagedOrDoctoredCheckpointsAreRefused)
{
    auto const file = writeCase("bar_damage", barCase(1.0e-6, 50));
    auto const out = scratch("damage");
    ASSERT_EQ(run(file, out).status, "finished");
    std::string const good = out + "/" + tlsph::checkpointName(50);
    EXPECT_EQ(readError(good), "");
    // Any byte changed, wherever it is (HDF5's own structures too: libhdf5 1.10 overran a buffer
    // on a fuzzed file), is refused by the seal before HDF5 parses the file.
    std::string const original = slurp(good);
    for (std::size_t at : {std::size_t(600), original.size() / 2, original.size() - 1})
    {
        std::string damaged = original;
        damaged[at] = char(damaged[at] ^ 0x10);
        std::string const bad = out + "/byte_" + std::to_string(at) + ".h5";
        std::ofstream(bad, std::ios::binary) << damaged;
        std::string const e = readError(bad);
        EXPECT_NE(e.find("is damaged: its bytes do not match its seal"), std::string::npos) << at << ": " << e;
    }
    EXPECT_NE(readError(out + "/particles_000000000.h5").find("is not a sealed tlsph checkpoint"), std::string::npos)
        << readError(out + "/particles_000000000.h5");
    for (std::string const set : {"v", "x", "sigma", "solver_hourglass_force"})
    {
        std::string const bad = out + "/bitflip_" + set + ".h5";
        fs::copy_file(good, bad, fs::copy_options::overwrite_existing);
        flipBit(bad, set, 7);
        tlsph::sealCheckpoint(bad); // past the seal: the dataset's own checksum
        std::string const e = readError(bad);
        EXPECT_NE(e.find("dataset '" + set + "' does not match its checksum"), std::string::npos) << e;
    }
    // A changed scalar: the scalars' checksum.
    std::string const bad = out + "/time.h5";
    fs::copy_file(good, bad, fs::copy_options::overwrite_existing);
    setAttribute(bad, "time", H5T_NATIVE_DOUBLE, -1.0);
    EXPECT_NE(readError(bad).find("its bytes do not match its seal"), std::string::npos) << readError(bad);
    tlsph::sealCheckpoint(bad);
    EXPECT_NE(readError(bad).find("scalars (time, step, counters) do not match"), std::string::npos);
    // An edited particle count: refused against the file's rows before anything is allocated
    // (3e6 cost 1.4 GB before the shape check refused it).
    long const rowsInFile = long(tlsph::readCheckpoint(good).rows.total);
    for (long n : {3000000L, 2000000000L, rowsInFile - 1})
    {
        std::string const edited = out + "/particles.h5";
        fs::copy_file(good, edited, fs::copy_options::overwrite_existing);
        setAttribute(edited, "particles", H5T_NATIVE_LONG, n);
        tlsph::sealCheckpoint(edited);
        EXPECT_NE(readError(edited).find("its attribute 'particles' is " + std::to_string(n) +
                                         " but its dataset 'gid' has " + std::to_string(rowsInFile) +
                                         " rows (the file is damaged)"),
                  std::string::npos)
            << readError(edited);
    }
    // A checkpoint written with an impossible time (checksums consistent): refused by value.
    auto ck = tlsph::readCheckpoint(good);
    ck.counters.time = -1.0;
    tlsph::writeCheckpoint(out + "/negative_time.h5", ck);
    EXPECT_NE(readError(out + "/negative_time.h5").find("the time is -1"), std::string::npos);
    ck.counters.time = 1.0e-7;
    ck.counters.dt = std::nan("");
    tlsph::writeCheckpoint(out + "/nan_dt.h5", ck);
    EXPECT_NE(readError(out + "/nan_dt.h5").find("the time step is nan"), std::string::npos)
        << readError(out + "/nan_dt.h5");
}

std::vector<std::string> namesIn(std::string const& dir)
{
    std::vector<std::string> names;
    for (auto const& e : fs::directory_iterator(dir))
        names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

TEST(Restart, OverwriteRemovesAnEarlierRunsFilesAndKeepsTheUsers)
{
    // Issue 13: --overwrite into the folder of an earlier, longer run kept its checkpoints; the
    // rotation deleted the new ones and a later --restart DIR resumed the stale run.
    auto const longer = writeCase("bar_long", barCase(3.0e-6, 50));
    auto const shorter = writeCase("bar_short", barCase(1.0e-6, 50));
    auto const out = scratch("overwrite");
    auto const sLong = run(longer, out);
    ASSERT_EQ(sLong.status, "finished");
    std::ofstream(out + "/notes.txt") << "mine\n";
    auto const sShort = run(shorter, out, "", -1, true);
    ASSERT_EQ(sShort.status, "finished");
    ASSERT_LT(sShort.steps, sLong.steps);
    EXPECT_TRUE(fs::exists(out + "/notes.txt"));
    EXPECT_EQ(slurp(out + "/notes.txt"), "mine\n");
    for (auto const& n : namesIn(out))
        if (n.rfind("checkpoint_", 0) == 0 || n.rfind("particles_", 0) == 0)
        {
            EXPECT_LE(std::stol(n.substr(n.find('_') + 1)), sShort.steps) << n << " is stale";
        }
    EXPECT_EQ(tlsph::latestCheckpoint(out), out + "/" + tlsph::checkpointName(sShort.steps));
}

TEST(Restart, UsersFilesOfSimilarNamesSurviveRestartsInPlaceAndOverwrites)
{
    // Issue 36: a restart in place deleted particles_my_notes.h5 and particles_draft.h5.tmp
    // (tlsph's patterns, not its files) and listed particles_reference_for_paper.h5 in the index;
    // a checkpoint_final.h5 sorted after tlsph's and was taken for the newest checkpoint.
    auto const file = writeCase("bar_users_files", barCase(3.0e-6, 50));
    auto const out = scratch("users_files");
    auto const full = run(file, out);
    ASSERT_EQ(full.status, "finished");
    std::string const middle = out + "/" + tlsph::checkpointName(50), last = out + "/" + tlsph::checkpointName(full.steps);
    ASSERT_TRUE(fs::exists(middle));
    // The user's files: two copies of real tlsph files (a frame and the newest checkpoint) under
    // their own names, and files named like tlsph's temporary and frame files.
    fs::copy_file(out + "/particles_000000000.h5", out + "/particles_reference_for_paper.h5");
    fs::copy_file(last, out + "/checkpoint_final.h5");
    std::map<std::string, std::string> const mine = {{"particles_my_notes.h5", "notes\n"},
                                                     {"particles_draft.h5.tmp", "draft\n"},
                                                     {"checkpoint_000000050.h5.bak", "backup\n"},
                                                     {"particles_1.h5", "short\n"},
                                                     {"notes.txt", "mine\n"}};
    for (auto const& [n, text] : mine)
        std::ofstream(out + "/" + n) << text;
    std::string const reference = slurp(out + "/particles_reference_for_paper.h5"), final = slurp(last);
    auto const expectTheUsersFiles = [&](std::string const& when)
    {
        for (auto const& [n, text] : mine)
            EXPECT_EQ(slurp(out + "/" + n), text) << n << " after " << when;
        EXPECT_EQ(slurp(out + "/particles_reference_for_paper.h5"), reference) << when;
        EXPECT_EQ(slurp(out + "/checkpoint_final.h5"), final) << when;
        std::string const index = slurp(out + "/particles.xdmf");
        EXPECT_EQ(index.find("reference_for_paper"), std::string::npos) << when;
        EXPECT_EQ(index.find("my_notes"), std::string::npos) << when;
    };
    // --restart DIR takes tlsph's newest checkpoint, not the user's copy that sorts after it.
    EXPECT_EQ(tlsph::latestCheckpoint(out), last);

    // A restart in place from the middle: tlsph's later frames and checkpoints are rewritten.
    auto const resumed = run(file, out, middle);
    ASSERT_EQ(resumed.status, "finished");
    EXPECT_EQ(resumed.steps, full.steps);
    expectTheUsersFiles("a restart in place");
    // The manifest lists tlsph's files and nothing of the user's.
    tlsph::OutputManifest const listed(out);
    for (auto const& [n, text] : mine)
        EXPECT_FALSE(listed.lists(n)) << n;
    EXPECT_TRUE(listed.lists("particles_000000000.h5"));
    EXPECT_TRUE(listed.lists(tlsph::checkpointName(full.steps)));
    EXPECT_TRUE(listed.lists("summary.json"));

    // --overwrite removes exactly what the manifest lists, and tlsph's own interrupted writes.
    std::ofstream(out + "/checkpoint_000000999.h5.tmp") << "interrupted\n";
    auto const again = run(writeCase("bar_users_files_short", barCase(1.0e-6, 50)), out, "", -1, true);
    ASSERT_EQ(again.status, "finished");
    expectTheUsersFiles("--overwrite");
    EXPECT_FALSE(fs::exists(last)) << "the earlier run's newest checkpoint is stale";
    EXPECT_FALSE(fs::exists(out + "/checkpoint_000000999.h5.tmp"));
    EXPECT_EQ(tlsph::latestCheckpoint(out), out + "/" + tlsph::checkpointName(again.steps));
}

TEST(Restart, OnlyNamesTlsphAloneWritesCarryAStep)
{
    EXPECT_EQ(tlsph::stepInName("checkpoint_000000050.h5", "checkpoint_", ".h5"), 50);
    EXPECT_EQ(tlsph::stepInName("particles_1234567890.h5", "particles_", ".h5"), 1234567890);
    EXPECT_EQ(tlsph::stepInName("checkpoint_final.h5", "checkpoint_", ".h5"), -1);
    EXPECT_EQ(tlsph::stepInName("checkpoint_50.h5", "checkpoint_", ".h5"), -1);
    EXPECT_EQ(tlsph::stepInName("checkpoint_0000000050.h5", "checkpoint_", ".h5"), -1); // 10 digits, < 1e9
    EXPECT_EQ(tlsph::stepInName("checkpoint_00000005a.h5", "checkpoint_", ".h5"), -1);
    EXPECT_EQ(tlsph::stepInName("checkpoint_000000050.h5.bak", "checkpoint_", ".h5"), -1);
}

int command(std::string const& args, std::string& err, std::string const& prefix = "")
{
    std::string const errFile = (testRoot() / "cmd.err").string();
    int const rc = std::system((prefix + std::string(TLSPH_EXE) + " " + args + " > /dev/null 2> " + errFile).c_str());
    err = slurp(errFile);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(Restart, SigtermFinishesTheStepWritesACheckpointAndResumesBitwise)
{
    auto const file = writeCase("bar_sigterm", barCase(4.0e-5, 0));
    auto const full = scratch("sigterm_full"), part = scratch("sigterm_part");
    std::string err;
    ASSERT_EQ(command("run " + file + " --no-plot --threads 1 --output " + full, err), 0) << err;
    // SIGTERM once the run is stepping (its first frame exists).
    std::string const first = part + "/particles_000000000.h5";
    std::string const script = "( " + std::string(TLSPH_EXE) + " run " + file + " --no-plot --threads 1 --output " +
                               part + " > " + part + ".out 2> " + part + ".err & pid=$!; i=0; while [ ! -e " + first +
                               " ] && [ $i -lt 20000 ]; do sleep 0.001; i=$((i+1)); done; sleep 0.05; kill -TERM $pid; "
                               "wait $pid; echo $? > " + part + ".rc )";
    std::system(("bash -c '" + script + "'").c_str());
    ASSERT_EQ(slurp(part + ".rc"), "143\n") << slurp(part + ".err");
    std::string const e = slurp(part + ".err");
    EXPECT_NE(e.find("interrupted by SIGTERM at step"), std::string::npos) << e;
    EXPECT_NE(e.find("--restart " + part), std::string::npos) << e;
    EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
    EXPECT_NE(slurp(part + "/summary.json").find("\"status\": \"interrupted\""), std::string::npos);
    // Its progress output reached the file line by line (line-buffered, not at exit only).
    EXPECT_NE(slurp(part + ".out").find("output in " + part), std::string::npos);
    auto const interrupted = tlsph::latestCheckpoint(part);
    ASSERT_FALSE(interrupted.empty());
    ASSERT_NE(interrupted, tlsph::latestCheckpoint(full)) << "the run finished before the signal";
    ASSERT_EQ(command("run " + file + " --no-plot --threads 1 --restart " + part, err), 0) << err;
    auto const last = tlsph::latestCheckpoint(full);
    expectIdenticalCheckpoints(last, part + "/" + fs::path(last).filename().string());
    EXPECT_TRUE(slurp(full + "/timeseries.csv") == slurp(part + "/timeseries.csv"));
}

#ifdef TLSPH_MPIEXEC
TEST(Restart, UnderMpirunASignalEndsEveryRankWith128PlusTheSignalAndAResumableCheckpoint)
{
    // The ranks are mpirun's children on one machine; a batch system's time limit signals them
    // all (Slurm signals every task of the step). Each rank finishes the step and the ranks write
    // one checkpoint together; mpirun then reports the ranks' 143.
    auto const file = writeCase("bar_mpi_sigterm", barCase(2.0e-4, 0)); // about 1.5 s on 2 ranks
    auto const full = scratch("mpi_sigterm_full"), part = scratch("mpi_sigterm_part");
    std::string err;
    ASSERT_EQ(command("run " + file + " --no-plot --threads 1 --output " + full, err), 0) << err;
    std::string const first = part + "/particles_000000000.h5";
    std::string const mpirun = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "
                               "OMPI_MCA_rmaps_base_oversubscribe=1 OMP_NUM_THREADS=1 " +
                               std::string(TLSPH_MPIEXEC) + " -n 2 ";
    std::string const script = "( " + mpirun + TLSPH_EXE + " run " + file + " --no-plot --threads 1 --output " + part +
                               " > " + part + ".out 2> " + part + ".err & pid=$!; i=0; while [ ! -e " + first +
                               " ] && [ $i -lt 20000 ]; do sleep 0.001; i=$((i+1)); done; sleep 0.05; "
                               "pkill -TERM -P $pid; wait $pid; echo $? > " + part + ".rc )";
    std::system(("bash -c '" + script + "'").c_str());
    ASSERT_EQ(slurp(part + ".rc"), "143\n") << slurp(part + ".err");
    std::string const e = slurp(part + ".err");
    std::string const said = "tlsph: error: interrupted by SIGTERM at step";
    ASSERT_NE(e.find(said), std::string::npos) << e;
    EXPECT_EQ(e.find(said), e.rfind(said)) << "one message, from rank 0:\n" << e;
    std::string const summary = slurp(part + "/summary.json");
    EXPECT_NE(summary.find("\"status\": \"interrupted\""), std::string::npos) << summary;
    EXPECT_NE(summary.find("\"exit_code\": 143"), std::string::npos) << summary;
    auto const interrupted = tlsph::latestCheckpoint(part);
    ASSERT_FALSE(interrupted.empty());
    ASSERT_NE(fs::path(interrupted).filename(), fs::path(tlsph::latestCheckpoint(full)).filename())
        << "the run finished before the signal";
    // The two ranks' checkpoint continues on one process to the uninterrupted run's end.
    ASSERT_EQ(command("run " + file + " --no-plot --threads 1 --restart " + part, err), 0) << err;
    auto const last = tlsph::latestCheckpoint(full);
    expectIdenticalCheckpoints(last, part + "/" + fs::path(last).filename().string());
}
#endif

TEST(Restart, AFailedWriteStopsTheRunAndLeavesOnlyCompleteFiles)
{
    // A file-size limit (ulimit -f, in KiB) stands for a full disk: the write fails with EFBIG.
    auto text = barCase(2.0e-5, 0);
    text.replace(text.find("interval: 1.0e-6"), 16, "interval: 1.0e-7");
    auto const file = writeCase("bar_full_disk", text);
    auto const out = scratch("full_disk");
    std::string err;
    int const rc = command("run " + file + " --no-plot --threads 1 --output " + out, err, "ulimit -f 48; ");
    EXPECT_EQ(rc, 1) << err;
    EXPECT_NE(err.find("File too large"), std::string::npos) << err;
    EXPECT_NE(err.find(out), std::string::npos) << err;
    for (auto const& n : namesIn(out))
    {
        EXPECT_EQ(n.find(".tmp"), std::string::npos) << n << " left behind";
        if (n.size() > 3 && n.substr(n.size() - 3) == ".h5")
        {
            EXPECT_NO_THROW(tlsph::Hdf5File::openReadOnly(out + "/" + n).dims("x")) << n;
        }
    }
    std::string const csv = slurp(out + "/timeseries.csv");
    ASSERT_FALSE(csv.empty());
    EXPECT_EQ(csv.back(), '\n') << "the time series ends mid-row";
}

// 5,000 particles in 2D: a frame of positions is 184 kB, a checkpoint about 2.5 MB.
std::string plateWithBigCheckpoints()
{
    return "problem: dynamics\n"
           "dimension: 2\n"
           "bodies:\n"
           "  - {name: plate, shape: box, min: [0, 0], max: [0.02, 0.01], spacing: 0.0002, material: steel_elastic}\n"
           "boundary_conditions:\n"
           "  - {name: piston, type: velocity, region: {min: [0, 0], max: [0.0002, 0.01]}, velocity: [10.0, 0]}\n"
           "time: {end_time: 1.0e-6}\n"
           "output: {interval: 1.0e-6, fields: []}\n"
           "checkpoint: {interval: 20, keep: 5}\n";
}

// What a run that could not write its checkpoint leaves: exit 1 (HDF5's clean-up at exit used to
// crash on the broken file: exit 139, no summary), the system's reason, a summary that says so,
// complete files only.
void expectACleanWriteFailure(int rc, std::string const& err, std::string const& out, std::string const& reason)
{
    EXPECT_EQ(rc, 1) << err;
    EXPECT_NE(err.find("could not write checkpoint '" + out + "/checkpoint_000000020.h5'"), std::string::npos) << err;
    EXPECT_NE(err.find("(" + reason + ")"), std::string::npos) << err;
    EXPECT_NE(err.find("the last complete checkpoint is none"), std::string::npos) << err;
    std::string const summary = slurp(out + "/summary.json");
    EXPECT_NE(summary.find("\"status\": \"write_failed\""), std::string::npos) << summary;
    for (auto const& n : namesIn(out))
    {
        EXPECT_EQ(n.find(".tmp"), std::string::npos) << n << " left behind";
        EXPECT_NE(n.rfind("checkpoint_", 0), 0u) << n;
    }
    EXPECT_NO_THROW(tlsph::Hdf5File::openReadOnly(out + "/particles_000000000.h5").dims("x"));
}

TEST(Restart, ACheckpointOverTheFileSizeLimitEndsWithExitOneTheReasonAndASummary)
{
    auto const file = writeCase("plate_fsize", plateWithBigCheckpoints());
    auto const out = scratch("plate_fsize");
    std::string err;
    int const rc = command("run " + file + " --no-plot --threads 1 --output " + out, err, "ulimit -f 1000; ");
    expectACleanWriteFailure(rc, err, out, "File too large");
}

// A 1 MiB tmpfs at a scratch folder named `name`, where this test may mount one (root, in a
// mount namespace of its own); empty where it cannot.
std::string mountSmallDisk(std::string const& name)
{
    auto const disk = scratch(name);
    fs::create_directories(disk);
    if (std::system(("mount -t tmpfs -o size=1m tmpfs " + disk + " 2> /dev/null").c_str()) != 0)
        return "";
    return disk;
}

TEST(Restart, ACheckpointOnAFullDiskEndsWithExitOneTheReasonAndASummary)
{
    auto const disk = mountSmallDisk("full_tmpfs");
    if (disk.empty())
        GTEST_SKIP() << "cannot mount a tmpfs here (not root): the full-disk case is covered by the file-size limit";
    auto const file = writeCase("plate_full", plateWithBigCheckpoints());
    std::string const out = disk + "/out";
    std::string err;
    int const rc = command("run " + file + " --no-plot --threads 1 --output " + out, err);
    expectACleanWriteFailure(rc, err, out, "No space left on device");
    EXPECT_EQ(std::system(("umount " + disk).c_str()), 0);
}

#ifdef TLSPH_MPIEXEC
TEST(Restart, UnderMpirunACheckpointOnAFullDiskEndsWithExitOneAndTheReason)
{
    // MPI-IO reports the short write with no errno: the reason is the disk's free space.
    auto const disk = mountSmallDisk("full_tmpfs_mpi");
    if (disk.empty())
        GTEST_SKIP() << "cannot mount a tmpfs here (not root)";
    auto const file = writeCase("plate_full_mpi", plateWithBigCheckpoints());
    std::string const out = disk + "/out";
    std::string err;
    int const rc = command("run " + file + " --no-plot --threads 1 --output " + out, err,
                           "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
                           "OMP_NUM_THREADS=1 " + std::string(TLSPH_MPIEXEC) + " -n 2 ");
    EXPECT_NE(rc, 0) << err; // mpirun reports a rank's exit 1 as 1
    EXPECT_NE(err.find("could not write checkpoint '" + out + "/checkpoint_000000020.h5'"), std::string::npos) << err;
    EXPECT_NE(err.find("(No space left on device: "), std::string::npos) << err;
    std::string const summary = slurp(out + "/summary.json");
    EXPECT_NE(summary.find("\"status\": \"write_failed\""), std::string::npos) << summary;
    EXPECT_EQ(std::system(("umount " + disk).c_str()), 0);
}
#endif

TEST(Restart, AnOutputFolderOnAReadOnlyDiskIsRefusedWithThePathAndTheReason)
{
    // A read-only tmpfs (permission bits do not stop root; a read-only mount does): an existing
    // empty folder on it, and a folder the run would create there.
    auto const disk = mountSmallDisk("readonly_tmpfs");
    if (disk.empty())
        GTEST_SKIP() << "cannot mount a tmpfs here (not root)";
    fs::create_directories(disk + "/out");
    ASSERT_EQ(std::system(("mount -o remount,ro " + disk).c_str()), 0);
    auto const file = writeCase("bar_readonly", barCase(1.0e-6, 0));
    std::string err;
    EXPECT_EQ(command("run " + file + " --no-plot --threads 1 --output " + disk + "/out", err), 1) << err;
    EXPECT_NE(err.find("'" + disk + "/out/"), std::string::npos) << err;
    EXPECT_NE(err.find("Read-only file system"), std::string::npos) << err;
    EXPECT_EQ(command("run " + file + " --no-plot --threads 1 --output " + disk + "/new", err), 1) << err;
    EXPECT_NE(err.find("could not create the output folder '" + disk + "/new': Read-only file system"),
              std::string::npos) << err;
    EXPECT_EQ(std::system(("umount " + disk).c_str()), 0);
}

TEST(Restart, AZeroTimeStepAtTheStartIsAnErrorBeforeAnyOutput)
{
    // Issue 13: a density of 1e-300 passed `check` with a time step of 0 s, and `run` never
    // advanced time (114 MB of CSV in 60 s).
    auto const file = writeCase("bar_dt0", barCase(1.0e-6, 0, "{library: steel_elastic, density: 1.0e-300}"));
    auto const out = scratch("dt0");
    std::string err;
    EXPECT_EQ(command("check " + file, err), 1) << err;
    EXPECT_NE(err.find("bar_dt0.yaml:4:"), std::string::npos) << err;
    EXPECT_NE(err.find("key 'material'"), std::string::npos) << err;
    EXPECT_NE(err.find("the time step at t = 0 is"), std::string::npos) << err;
    EXPECT_EQ(command("run " + file + " --no-plot --output " + out, err), 1) << err;
    EXPECT_NE(err.find("the time step at t = 0 is"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(out)) << "a run refused before its first step left its folder";
}

TEST(Restart, TimeSeriesAreBitwiseEqualAtOneAndTwoThreadsWithContactAndFriction)
{
    // Issue 13: energies and momenta of a contact case differed at 1e-14 between thread counts.
    auto const file = writeCase("anvil_threads", anvilCase);
    auto const one = scratch("threads_1"), two = scratch("threads_2");
    std::string err;
    ASSERT_EQ(command("run " + file + " --no-plot --threads 1 --output " + one, err), 0) << err;
    ASSERT_EQ(command("run " + file + " --no-plot --threads 2 --output " + two, err), 0) << err;
    std::string const a = slurp(one + "/timeseries.csv"), b = slurp(two + "/timeseries.csv");
    EXPECT_GT(std::count(a.begin(), a.end(), '\n'), 50);
    EXPECT_TRUE(a == b) << "time series differ between 1 and 2 threads";
}
} // namespace
