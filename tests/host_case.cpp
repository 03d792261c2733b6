// problem: dynamics through the case runner: a piston-driven bar against the analytic wave
// (speed, particle velocity, stress), the output files (HDF5 layout, XDMF index, CSV, summary),
// bitwise restart, restart after an interrupted checkpoint write, unstable runs, the command.
#include "CaseModel.hpp"
#include "CaseBuild.hpp"
#include "CaseRun.hpp"
#include "Checkpoint.hpp"
#include "OutputHdf5.hpp"

#include "HostRunHelpers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace
{
using tlsph::test::slurp;
tlsph::RunSummary run(std::string const& caseFile, std::string const& out,
                      std::string const& restart = "", long abortAfter = -1, bool overwrite = false)
{
    return tlsph::test::runQuietly(caseFile, out, restart, abortAfter, overwrite);
}

namespace fs = std::filesystem;

std::string scratch(std::string const& name)
{
    auto const p = fs::path(TLSPH_BINARY_DIR) / "test-output" / "host_case" / name;
    fs::remove_all(p);
    fs::create_directories(p.parent_path());
    return p.string();
}

std::string writeCase(std::string const& name, std::string const& text)
{
    auto const dir = fs::path(TLSPH_BINARY_DIR) / "test-output" / "host_case" / "cases";
    fs::create_directories(dir);
    auto const path = (dir / (name + ".yaml")).string();
    std::ofstream(path) << text;
    return path;
}

// 1D steel bar, 0.05 m, piston 10 m/s; P-wave speed c = sqrt((K + 4G/3)/rho) = 5856.36 m/s.
std::string barCase(std::string const& extra = "", double endTime = 6.0e-6,
                    long checkpointEvery = 0, double length = 0.05)
{
    return "problem: dynamics\n"
           "dimension: 1\n"
           "bodies:\n"
           "  - name: bar\n"
           "    shape: box\n"
           "    min: [-0.0005]\n"
           "    max: [" +
           std::to_string(length) +
           "]\n"
           "    spacing: 0.00025\n"
           "    material: steel_elastic\n"
           "boundary_conditions:\n"
           "  - name: piston\n"
           "    type: velocity\n"
           "    region: {min: [-0.0005], max: [0.0]}\n"
           "    velocity: [10.0]\n"
           "time:\n"
           "  end_time: " +
           std::to_string(endTime) +
           "\n"
           "output:\n"
           "  interval: 1.0e-6\n"
           "  fields: [velocity, stress, pressure, von_mises]\n"
           "checkpoint:\n"
           "  interval: " +
           std::to_string(checkpointEvery) +
           "\n"
           "  keep: 3\n"
           "probes:\n"
           "  - name: v20\n"
           "    quantity: velocity_x\n"
           "    at: [0.015]\n"
           "    arrival_from: [0.0]\n"
           "  - name: s15\n"
           "    quantity: stress_xx\n"
           "    region: {min: [0.0095], max: [0.0105]}\n" +
           extra;
}

std::vector<std::vector<double>> readCsv(std::string const& path, std::vector<std::string>& header)
{
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    header.clear();
    std::stringstream hs(line);
    for (std::string c; std::getline(hs, c, ',');)
        header.push_back(c);
    std::vector<std::vector<double>> rows;
    while (std::getline(in, line))
    {
        std::vector<double> r;
        std::stringstream ss(line);
        for (std::string c; std::getline(ss, c, ',');)
            r.push_back(std::stod(c));
        rows.push_back(r);
    }
    return rows;
}

TEST(CaseRun, PistonBarMatchesTheAnalyticWaveAndWritesItsOutput)
{
    auto const file = writeCase("bar", barCase());
    auto const out = scratch("bar");
    auto const s = run(file, out);
    ASSERT_EQ(s.status, "finished");
    EXPECT_EQ(s.exitCode, 0);
    double const rho = 7850, E = 200e9, nu = 0.3, v0 = 10.0;
    double const c = std::sqrt(E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) / rho);

    std::vector<std::string> h;
    auto const rows = readCsv(out + "/timeseries.csv", h);
    ASSERT_EQ(h[0], "step");
    auto column = [&](std::string const& name) {
        return std::size_t(std::find(h.begin(), h.end(), name) - h.begin());
    };
    std::size_t const iv = column("v20"), is = column("s15"), ip = column("momentum_x");
    ASSERT_LT(iv, h.size());
    ASSERT_LT(is, h.size());
    ASSERT_LT(ip, h.size());
    ASSERT_EQ(h.back(), "s15"); // probes come last
    ASSERT_EQ(long(rows.back()[0]), s.steps);
    // Arrival at x = 0.015: first time v crosses v0/2, against d/c = 2.561 us.
    double arrival = -1;
    for (std::size_t k = 1; k < rows.size(); ++k)
        if (rows[k - 1][iv] < 0.5 * v0 && rows[k][iv] >= 0.5 * v0)
            arrival = rows[k - 1][1] + (0.5 * v0 - rows[k - 1][iv]) /
                                           (rows[k][iv] - rows[k - 1][iv]) *
                                           (rows[k][1] - rows[k - 1][1]);
    double const expectedArrival = 0.015 / c;
    std::printf(
        "[case] arrival at x = 0.015 m: %.4g us, d/c = %.4g us; v = %.4f m/s, sigma = %.4g Pa "
        "(-rho c v0 = %.4g Pa)\n",
        arrival * 1e6, expectedArrival * 1e6, rows.back()[iv], rows.back()[is], -rho * c * v0);
    EXPECT_NEAR(arrival / expectedArrival, 1.0, 0.03);
    EXPECT_NEAR(rows.back()[iv], v0, 0.02 * v0);
    EXPECT_NEAR(rows.back()[is] / (-rho * c * v0), 1.0, 0.02);
    // Momentum = impulse of the piston: rho c v0 t (per unit area), to the front's smearing.
    double const t = rows.back()[1];
    EXPECT_NEAR(rows.back()[ip] / (rho * c * v0 * t), 1.0, 0.03);

    // Particle files: rows in global-id order, attributes time and step.
    auto const n = s.particles;
    EXPECT_EQ(n, 202); // 0.0505 m / 0.25 mm
    auto f = tlsph::Hdf5File::openReadOnly(out + "/particles_000000000.h5");
    EXPECT_EQ(f.longAttribute("step"), 0);
    EXPECT_EQ(f.doubleAttribute("time"), 0.0);
    std::vector<std::int64_t> gid(n);
    f.read("gid", gid.data(), n);
    for (long i = 0; i < n; ++i)
        ASSERT_EQ(gid[i], i);
    std::vector<double> x(3 * n);
    f.read("x", x.data(), 3 * n);
    EXPECT_DOUBLE_EQ(x[0], -0.0005 + 0.000125); // gid 0 = first lattice point
    EXPECT_EQ(f.dims("stress"), (std::vector<std::size_t>{std::size_t(n), 9}));
    // XDMF: one grid per frame, each naming an existing file.
    std::string const xdmf = slurp(out + "/particles.xdmf");
    std::size_t grids = 0, pos = 0;
    while ((pos = xdmf.find("<Time Value=", pos)) != std::string::npos)
    {
        ++grids;
        ++pos;
    }
    std::size_t files = 0;
    for (auto const& e : fs::directory_iterator(out))
        files += e.path().filename().string().rfind("particles_", 0) == 0;
    EXPECT_EQ(grids, files);
    EXPECT_EQ(files, 7u); // t = 0, 1, ..., 6 us
    EXPECT_NE(xdmf.find("TopologyType=\"Polyvertex\""), std::string::npos);
    EXPECT_NE(xdmf.find("particles_000000000.h5:/x"), std::string::npos);
    std::string const summary = slurp(out + "/summary.json");
    EXPECT_NE(summary.find("\"status\": \"finished\""), std::string::npos);
    EXPECT_NE(summary.find("\"particle_steps_per_second\""), std::string::npos);
}

void expectSameState(std::string const& a, std::string const& b)
{
    auto const A = tlsph::readCheckpoint(a), B = tlsph::readCheckpoint(b);
    EXPECT_EQ(A.counters.step, B.counters.step);
    EXPECT_EQ(std::memcmp(&A.counters.time, &B.counters.time, sizeof(double)), 0);
    EXPECT_EQ(std::memcmp(&A.counters.externalWork, &B.counters.externalWork, sizeof(double)), 0);
    auto pa = A.particles;
    auto pb = B.particles;
    int fields = 0;
    tlsph::forEachParticleFieldPair(
        pa, pb,
        [&](char const* name, auto& va, auto& vb)
        {
            ++fields;
            EXPECT_EQ(std::memcmp(va.data(), vb.data(), va.span() * sizeof(*va.data())), 0)
                << "field " << name;
        });
    EXPECT_EQ(fields, 25);
}

TEST(CaseRun, RestartedRunEndsBitwiseIdenticalToTheUninterruptedOne)
{
    auto const file = writeCase("bar_ck", barCase("", 2.5e-6, 60, 0.02));
    auto const full = scratch("full"), part = scratch("part");
    auto const s1 = run(file, full);
    ASSERT_EQ(s1.status, "finished");
    // Interrupted after 150 steps (checkpoints at 60 and 120), then continued in place.
    auto const s2 = run(file, part, "", 150);
    ASSERT_EQ(s2.status, "aborted");
    auto const s3 = run(file, part, part + "/" + tlsph::checkpointName(120));
    ASSERT_EQ(s3.status, "finished");
    EXPECT_EQ(s3.steps, s1.steps);
    EXPECT_EQ(s3.stepsThisRun, s1.steps - 120);
    std::string const last = "/" + tlsph::checkpointName(s1.steps);
    expectSameState(full + last, part + last);
    // The time series and the XDMF index are the same files too.
    EXPECT_EQ(slurp(full + "/timeseries.csv"), slurp(part + "/timeseries.csv"));
    EXPECT_EQ(slurp(full + "/particles.xdmf"), slurp(part + "/particles.xdmf"));
}

// The same with mirror particles: a 3D column of copper (JC, so history variables matter)
// between four symmetry planes, pushed by a piston. Restoring a checkpoint must leave the
// mirror particles intact (they are refreshed from their sources, not saved).
TEST(CaseRun, RestartWithSymmetryPlanesEndsBitwiseIdentical)
{
    std::string const text = "problem: dynamics\n"
                             "dimension: 3\n"
                             "bodies:\n"
                             "  - {name: column, shape: box, min: [-2.0e-4, 0.0, 0.0], max: [2.0e-3, 5.0e-4, 5.0e-4],\n"
                             "     spacing: 1.0e-4, material: ofhc_copper}\n"
                             "boundary_conditions:\n"
                             "  - {name: piston, type: velocity, region: {min: [-1.0, -1.0, -1.0], max: [0.0, 1.0, 1.0]},\n"
                             "     velocity: [100.0, 0.0, 0.0], components: [x]}\n"
                             "  - {type: symmetry_plane, normal: y, position: 0.0}\n"
                             "  - {type: symmetry_plane, normal: y, position: 5.0e-4}\n"
                             "  - {type: symmetry_plane, normal: z, position: 0.0}\n"
                             "  - {type: symmetry_plane, normal: z, position: 5.0e-4}\n"
                             "time: {end_time: 1.0e-6}\n"
                             "output: {interval: 1.0e-7, fields: [velocity, stress]}\n"
                             "checkpoint: {interval: 40, keep: 3}\n"
                             "probes:\n"
                             "  - {name: sxx, quantity: stress_xx, region: {min: [4.0e-4, 0.0, 0.0], max: [6.0e-4, 5.0e-4, 5.0e-4]}}\n";
    auto const file = writeCase("column_ck", text);
    auto const full = scratch("column_full"), part = scratch("column_part");
    auto const s1 = run(file, full);
    ASSERT_EQ(s1.status, "finished");
    ASSERT_GT(s1.steps, 90);
    auto const s2 = run(file, part, "", 90);
    ASSERT_EQ(s2.status, "aborted");
    auto const s3 = run(file, part, part + "/" + tlsph::checkpointName(80));
    ASSERT_EQ(s3.status, "finished");
    EXPECT_EQ(s3.steps, s1.steps);
    expectSameState(full + "/" + tlsph::checkpointName(s1.steps), part + "/" + tlsph::checkpointName(s1.steps));
    EXPECT_EQ(slurp(full + "/timeseries.csv"), slurp(part + "/timeseries.csv"));
}

TEST(CaseRun, RestartSkipsAnInterruptedCheckpointWriteAndADamagedFile)
{
    auto const file = writeCase("bar_kill", barCase("", 2.5e-6, 60, 0.02));
    auto const full = scratch("kill_full"), part = scratch("kill_part");
    auto const s1 = run(file, full);
    ASSERT_EQ(run(file, part, "", 130).status, "aborted"); // checkpoints 60, 120
    // A kill while writing checkpoint 180 leaves its temporary file, cut short.
    std::string const good = slurp(part + "/" + tlsph::checkpointName(120));
    std::ofstream(part + "/" + tlsph::checkpointName(180) + ".tmp", std::ios::binary)
        << good.substr(0, good.size() / 2);
    // And a file with a final name but damaged contents (a failing disk, a copy cut short).
    std::ofstream(part + "/" + tlsph::checkpointName(125), std::ios::binary)
        << good.substr(0, good.size() / 3);
    std::vector<std::string> skipped;
    EXPECT_EQ(tlsph::latestCheckpoint(part, &skipped), part + "/" + tlsph::checkpointName(120));
    EXPECT_EQ(skipped.size(), 2u);
    EXPECT_THROW(tlsph::readCheckpoint(part + "/" + tlsph::checkpointName(125)),
                 std::runtime_error);
    fs::remove(part + "/" + tlsph::checkpointName(125));
    auto const s3 = run(file, part, part); // the folder: its newest complete checkpoint
    ASSERT_EQ(s3.status, "finished");
    expectSameState(full + "/" + tlsph::checkpointName(s1.steps),
                    part + "/" + tlsph::checkpointName(s3.steps));
}

TEST(CaseRun, UnstableRunStopsWithParticleBodyAndStepAndKeepsTheLastGoodOutput)
{
    // A piston at 20 km/s, faster than the wave (5.9 km/s): it runs into the particles ahead of
    // it and inverts them. The run must stop there and leave the earlier frames readable.
    auto text = barCase("", 6.0e-6, 0, 0.02);
    text.replace(text.find("velocity: [10.0]"), 16, "velocity: [20000.0]");
    text.replace(text.find("interval: 1.0e-6"), 16, "interval: 1.0e-8");
    auto const file = writeCase("bar_unstable", text);
    auto const out = scratch("unstable");
    auto const s = run(file, out);
    std::printf("[case] %s\n", s.message.c_str());
    ASSERT_EQ(s.status, "unstable");
    EXPECT_EQ(s.exitCode, 2);
    EXPECT_NE(s.message.find("particle"), std::string::npos);
    EXPECT_NE(s.message.find("of body 0 'bar'"), std::string::npos);
    EXPECT_NE(s.message.find("at step"), std::string::npos);
    EXPECT_EQ(s.message.find('\n'), std::string::npos);
    std::size_t frames = 0;
    for (auto const& e : fs::directory_iterator(out))
        if (e.path().filename().string().rfind("particles_", 0) == 0)
        {
            ++frames;
            auto f = tlsph::Hdf5File::openReadOnly(e.path().string());
            std::vector<double> v(3 * s.particles);
            f.read("velocity", v.data(), v.size());
            for (double x : v)
                ASSERT_TRUE(std::isfinite(x)) << e.path(); // only good states were written
        }
    EXPECT_GE(frames, 1u);
    EXPECT_NE(slurp(out + "/summary.json").find("\"status\": \"unstable\""), std::string::npos);
}

TEST(CaseRun, ShapesFillTheirVolume)
{
    // Particle counts of primitives against their volumes / dx^3, and a CSV body.
    auto const csv =
        (fs::path(TLSPH_BINARY_DIR) / "test-output" / "host_case" / "cases" / "points.csv")
            .string();
    fs::create_directories(fs::path(csv).parent_path());
    std::ofstream(csv) << "x,y,z,volume\n0.5,0,0,1e-9\n0.501,0,0,2e-9\n";
    auto const file = writeCase(
        "shapes", "dimension: 3\n"
                  "bodies:\n"
                  "  - {name: s, shape: sphere, center: [0, 0, 0], radius: 0.01, spacing: "
                  "0.0005, material: steel_elastic}\n"
                  "  - {name: c, shape: cylinder, center: [0.1, 0, 0], axis: x, radius: "
                  "0.005, length: 0.02, spacing: 0.0005, material: steel_elastic}\n"
                  "  - {name: b, shape: box, min: [0.2, 0, 0], max: [0.21, 0.005, 0.002], "
                  "spacing: 0.0005, material: steel_elastic}\n"
                  "  - {name: f, shape: file, file: points.csv, spacing: 0.001, material: "
                  "steel_elastic}\n"
                  "time: {end_time: 1e-6}\n");
    auto const c = tlsph::parseDynamicsCase(tlsph::CaseNode::load(file));
    auto const pb = tlsph::buildParticles(c);
    std::size_t count[4] = {0, 0, 0, 0};
    double mass[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < pb.size(); ++i)
    {
        ++count[pb.body[i]];
        mass[pb.body[i]] += pb.mass[i];
    }
    double const dx3 = std::pow(0.0005, 3);
    double const sphere = 4.0 / 3.0 * M_PI * 1e-6 / dx3, cylinder = M_PI * 25e-6 * 0.02 / dx3;
    std::printf("[case] sphere %zu particles (volume/dx^3 %.0f), cylinder %zu (%.0f), box %zu\n",
                count[0], sphere, count[1], cylinder, count[2]);
    EXPECT_NEAR(count[0] / sphere, 1.0, 0.03);
    EXPECT_NEAR(count[1] / cylinder, 1.0, 0.03);
    EXPECT_EQ(count[2], 20u * 10u * 4u);
    EXPECT_EQ(count[3], 2u);
    EXPECT_NEAR(mass[3], 7850 * 3e-9, 1e-18);
    EXPECT_NEAR(mass[2], 7850 * 0.01 * 0.005 * 0.002, 1e-12);
}

int command(std::string const& args, std::string& err)
{
    auto const errFile = scratch("cmd_err.txt");
    int const rc =
        std::system((std::string(TLSPH_EXE) + " " + args + " > /dev/null 2> " + errFile).c_str());
    err = slurp(errFile);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(CaseRun, CommandExitCodesAndOneLineReasons)
{
    std::string err;
    auto const good = writeCase("cmd_bar", barCase("", 1.0e-6, 0, 0.02));
    EXPECT_EQ(command("check " + good, err), 0) << err;
    auto const bad = std::string(TLSPH_SOURCE_DIR) + "/tests/data/bad_cases/unknown_top_key.yaml";
    EXPECT_EQ(command("check " + bad, err), 1);
    EXPECT_NE(err.find("unknown_top_key.yaml:11:1: unknown key 'tiem' (did you mean 'time'?)"),
              std::string::npos)
        << err;
    auto const out = scratch("cmd_out");
    EXPECT_EQ(command("run " + good + " --no-plot --output " + out, err), 0) << err;
    EXPECT_EQ(command("run " + good + " --no-plot --output " + out, err), 1); // not empty
    EXPECT_NE(err.find("--overwrite"), std::string::npos) << err;
    EXPECT_EQ(command("run " + good + " --no-plot --overwrite --output " + out, err), 0) << err;
    EXPECT_EQ(
        command("run " + good + " --no-plot --output " + out + " --overwrite --restart " + out,
                err),
        0)
        << err;
}
} // namespace

namespace
{
TEST(CaseRun, RunKilledWithSigkillRestartsFromItsLastCheckpointBitwise)
{
    // A real kill: the tlsph process is sent SIGKILL as soon as its second checkpoint exists
    // (whatever it is writing then), restarted from the folder, and must end bitwise identical to
    // an uninterrupted run.
    auto const file = writeCase("bar_sigkill", barCase("", 4.0e-5, 200, 0.2));
    auto const full = scratch("sigkill_full"), part = scratch("sigkill_part");
    std::string err;
    ASSERT_EQ(command("run " + file + " --no-plot --threads 1 --output " + full, err), 0) << err;
    std::string const finalCheckpoint = tlsph::latestCheckpoint(full);
    std::string const name = fs::path(finalCheckpoint).filename().string();
    std::string const second = part + "/" + tlsph::checkpointName(400);
    std::string const script = "( " + std::string(TLSPH_EXE) + " run " + file + " --no-plot --threads 1 --output " +
                               part + " > /dev/null 2>&1 & pid=$!; i=0; while [ ! -e " + second +
                               " ] && [ $i -lt 20000 ]; do sleep 0.001; i=$((i+1)); done; kill -9 $pid; wait $pid; "
                               "echo $? > " + part + ".rc )";
    std::system(("bash -c '" + script + "'").c_str());
    EXPECT_EQ(slurp(part + ".rc"), "137\n") << "the run was not killed (it may have finished first)";
    ASSERT_FALSE(fs::exists(part + "/" + name)) << "the killed run reached the end";
    ASSERT_TRUE(fs::exists(second));
    ASSERT_EQ(command("run " + file + " --no-plot --threads 1 --overwrite --output " + part + " --restart " + part, err), 0)
        << err;
    expectSameState(finalCheckpoint, part + "/" + name);
}
} // namespace

namespace
{
// A library material can switch its damage model off: `damage: none` drops the library's JC
// damage constants (D1..D5) with it, and keeps everything else (here: JC strength, MG EOS).
TEST(CaseRun, LibraryMaterialCanDropItsDamageModel)
{
    auto const file = writeCase("no_damage", "problem: dynamics\n"
                                             "dimension: 1\n"
                                             "bodies:\n"
                                             "  - {name: bar, shape: box, min: [0.0], max: [0.01], spacing: 0.001,\n"
                                             "     material: {library: ofhc_copper, damage: none}}\n"
                                             "time: {end_time: 1.0e-6}\n");
    auto const c = tlsph::parseDynamicsCase(tlsph::CaseNode::load(file));
    auto const& m = c.bodies.at(0).model.material;
    EXPECT_EQ(m.damageModel, tlsph::DamageModel::None);
    EXPECT_EQ(m.strengthModel, tlsph::StrengthModel::JohnsonCook);
    EXPECT_EQ(m.eosModel, tlsph::EosModel::MieGruneisen);
    EXPECT_EQ(m.johnsonCook.A, 90.0e6); // paper section 5.4: A = 90 MPa
}
} // namespace

// `tlsph check --ranks 2` on a uniform 1D bar: each rank's halo is the particles within one
// support radius of the cut, and the solver's two-layer halo (the rows the first layer's rows
// reach too) holds exactly twice as many, in both partitions.
TEST(CaseCheck, RanksReportTheSolversTwoLayerHalo)
{
    auto const file = writeCase("check_ranks", "problem: dynamics\n"
                                                "dimension: 1\n"
                                                "bodies:\n"
                                                "  - {name: bar, shape: box, min: [0.0], max: [0.01], spacing: 1.0e-4,\n"
                                                "     material: ofhc_copper}\n"
                                                "time: {end_time: 1.0e-7}\n");
    std::string const report = tlsph::checkDynamicsCase(tlsph::CaseNode::load(file), 0.0, "", 2);
    int lines = 0;
    for (std::size_t at = report.find("rank "); at != std::string::npos; at = report.find("rank ", at + 1))
    {
        long rank = -1, owned = 0, halo = 0, two = 0;
        auto const line = report.substr(at, report.find('\n', at) - at);
        ASSERT_EQ(std::sscanf(line.c_str(), "rank %ld: %ld particles, %ld halo", &rank, &owned, &halo), 3) << line;
        auto const t = line.find(", ", line.find("halo)"));
        ASSERT_NE(t, std::string::npos) << line;
        ASSERT_EQ(std::sscanf(line.c_str() + t, ", %ld in the solver's two layers", &two), 1) << line;
        EXPECT_GT(halo, 0) << line;
        EXPECT_EQ(two, 2 * halo) << line;
        ++lines;
    }
    EXPECT_EQ(lines, 4) << "two ranks, two partitions:\n" << report;
}
