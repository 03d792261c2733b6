// Input refused before it costs anything (tests/data/bad_cases holds the case files): the size
// guard (lattice counts, the memory estimate, --max-memory), particle files, probes, the
// command's exit codes and its first line of output.
#include "CaseModel.hpp"
#include "CaseSize.hpp"
#include "CaseBuild.hpp"
#include "MemoryLimit.hpp"

#include <tlsph/Lattice.hpp>
#include <tlsph/MemorySpaces.hpp>

#include "HostRunHelpers.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace
{
using tlsph::test::slurp;
namespace fs = std::filesystem;

std::string scratchDir()
{
    auto const dir = fs::path(TLSPH_BINARY_DIR) / "test-output" / "host_input_checks";
    fs::create_directories(dir);
    return dir.string();
}

std::string writeFile(std::string const& name, std::string const& text)
{
    auto const path = scratchDir() + "/" + name;
    std::ofstream(path) << text;
    return path;
}

// Runs the tlsph command (after `env`, e.g. "env -u OMP_PROC_BIND"); returns its exit code,
// with its stdout and stderr.
int command(std::string const& args, std::string& out, std::string& err,
            std::string const& env = "")
{
    std::string const o = scratchDir() + "/cmd_out.txt", e = scratchDir() + "/cmd_err.txt";
    int const rc = std::system(
        (env + " " + std::string(TLSPH_EXE) + " " + args + " > " + o + " 2> " + e).c_str());
    out = slurp(o);
    err = slurp(e);
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string badCase(std::string const& name)
{
    return std::string(TLSPH_SOURCE_DIR) + "/tests/data/bad_cases/" + name;
}

// A 1D steel bar of `cells` particles.
std::string barCase(long cells)
{
    return "problem: dynamics\n"
           "dimension: 1\n"
           "bodies:\n"
           "  - name: bar\n"
           "    shape: box\n"
           "    min: [0.0]\n"
           "    max: [" +
           std::to_string(cells) +
           ".0e-3]\n"
           "    spacing: 1.0e-3\n"
           "    material: steel_elastic\n"
           "time:\n"
           "  end_time: 1.0e-7\n";
}

TEST(InputChecks, LatticeCountsAreComputedWithoutOverflowAndCapped)
{
    // 3e9 cells in 1D: an int count wrapped around to a handful of points.
    auto const cells = tlsph::latticeCells(1, {0, 0, 0}, {3.0e9, 0, 0}, 1.0);
    EXPECT_EQ(cells[0], 3.0e9);
    EXPECT_THROW(tlsph::latticeBox(1, {0, 0, 0}, {3.0e9, 0, 0}, 1.0), std::length_error);
    // 70000^2 = 4.9e9 in 2D (each direction fits an int, the product does not).
    EXPECT_THROW(tlsph::latticeBox(2, {0, 0, 0}, {7.0e4, 7.0e4, 0}, 1.0), std::length_error);
    EXPECT_THROW(tlsph::latticeBox(3, {0, 0, 0}, {1, 1, 1}, 1e-300), std::length_error);
    auto const pts = tlsph::latticeBox(2, {0, 0, 0}, {3, 2, 0}, 1.0);
    ASSERT_EQ(pts.size(), 6u);
    EXPECT_EQ(pts.back()[0], 2.5);
    EXPECT_EQ(pts.back()[1], 1.5);
}

TEST(InputChecks, ByteSizesTakeSuffixes)
{
    EXPECT_EQ(tlsph::parseByteSize("4096"), 4096.0);
    EXPECT_EQ(tlsph::parseByteSize("8G"), 8.0 * 1024 * 1024 * 1024);
    EXPECT_EQ(tlsph::parseByteSize("512M"), 512.0 * 1024 * 1024);
    EXPECT_EQ(tlsph::parseByteSize("64k"), 64.0 * 1024);
    EXPECT_EQ(tlsph::parseByteSize("1.5GiB"), 1.5 * 1024 * 1024 * 1024);
    EXPECT_EQ(tlsph::parseByteSize("2TB"), 2.0 * 1024 * 1024 * 1024 * 1024);
    for (char const* bad : {"", "abc", "0", "-1G", "8X", "8 G", "8GG", "inf", "nan"})
        EXPECT_THROW(tlsph::parseByteSize(bad), std::invalid_argument) << bad;
}

TEST(InputChecks, BodySizeIsEstimatedFromShapeAndSpacing)
{
    auto const c = tlsph::parseDynamicsCase(tlsph::CaseNode::load(writeFile(
        "shapes.yaml", "problem: dynamics\n"
                       "dimension: 3\n"
                       "bodies:\n"
                       "  - {name: box, shape: box, min: [0, 0, 0], max: [0.01, 0.02, 0.03],\n"
                       "     spacing: 0.001, material: steel_elastic}\n"
                       "  - {name: ball, shape: sphere, center: [1, 0, 0], radius: 0.01,\n"
                       "     spacing: 0.001, material: steel_elastic, h_factor: 1.5}\n"
                       "time: {end_time: 1.0e-6}\n")));
    auto const box = tlsph::estimateBodySize(c, 0);
    EXPECT_EQ(box.latticePoints, 6000.0);
    EXPECT_EQ(box.particles, 6000.0);
    EXPECT_EQ(box.pairsPerParticle, 57.0); // |k| <= 2.4 on the integer lattice
    // The memory model (src/CaseSize.cpp: runBytes; its solver part is held equal to what the solver
    // allocates by SolverBytes.TheEstimateIsWhatTheSolverAllocates): per particle and per pair.
    auto const model = tlsph::runBytes(c);
    EXPECT_DOUBLE_EQ(box.bytesPerParticle, model.perParticle + 57.0 * model.perPair);
    // By hand, an elastic total Lagrangian body: a pair is its neighbour index (4 B) and, where the
    // step reads a stored kernel (the host), its kernel slope (8 B).
    bool const host = Kokkos::SpaceAccessibility<Kokkos::HostSpace, tlsph::DeviceMemorySpace::memory_space>::accessible;
    EXPECT_EQ(model.perPair, host ? 12.0 : 4.0);
    auto const ball = tlsph::estimateBodySize(c, 1);
    EXPECT_EQ(ball.latticePoints, 8000.0); // its bounding box
    EXPECT_NEAR(ball.particles, 8000.0 * 3.14159265358979 / 6.0, 1e-6);
    EXPECT_EQ(ball.pairsPerParticle, 123.0); // |k| <= 3
    // The estimate against what is built: the sphere keeps 4224 of its 8000 lattice points
    // (estimated 4189).
    auto const pb = tlsph::buildParticles(c);
    EXPECT_EQ(pb.size(), 6000u + 4224u);
}

TEST(InputChecks, MemoryLimitRefusesBeforeAllocating)
{
    auto const file = writeFile("bar10000.yaml", barCase(10000));
    auto const c = tlsph::parseDynamicsCase(tlsph::CaseNode::load(file));
    // 10000 particles x (per particle + 5 pairs x per pair) of the memory model (runBytes).
    auto const model = tlsph::runBytes(c);
    std::string const needed = tlsph::formatBytes(10000.0 * (model.perParticle + 5.0 * model.perPair));
    try
    {
        tlsph::buildParticles(c, {1.0e6, "a test limit"});
        FAIL() << "accepted";
    }
    catch (tlsph::CaseError const& e)
    {
        std::string const m = e.what();
        EXPECT_EQ(m.rfind(file +
                              ":8:14: key 'bodies[0].spacing': body 'bar' would have about 1e+04 "
                              "particles (a box of 10 m at spacing 0.001 m) needing about " + needed,
                          0),
                  0u)
            << m;
        EXPECT_NE(m.find("found more than the 976.6 KiB of a test limit"), std::string::npos) << m;
    }
    EXPECT_EQ(tlsph::buildParticles(c, {1.0e8, "a test limit"}).size(), 10000u);
    // A particle file: its rows, reported at its `file` key.
    writeFile("two.csv", "x\n0.0005\n\n0.0015\n");
    auto const csvCase = writeFile("two.yaml", "problem: dynamics\n"
                                               "dimension: 1\n"
                                               "bodies:\n"
                                               "  - {name: pair, shape: file, file: two.csv,\n"
                                               "     spacing: 0.001, material: steel_elastic}\n"
                                               "time: {end_time: 1.0e-6}\n");
    auto const two = tlsph::parseDynamicsCase(tlsph::CaseNode::load(csvCase));
    EXPECT_EQ(tlsph::estimateBodySize(two, 0).particles, 2.0);
    try
    {
        tlsph::buildParticles(two, {1000.0, "a test limit"});
        FAIL() << "accepted";
    }
    catch (tlsph::CaseError const& e)
    {
        EXPECT_EQ(std::string(e.what()).rfind(csvCase + ":4:37: key 'bodies[0].file': body 'pair' "
                                                        "would have about 2 particles (a particle "
                                                        "file of 2 rows)",
                                              0),
                  0u)
            << e.what();
    }

    std::string out, err;
    EXPECT_EQ(command("check " + file + " --max-memory 1M", out, err), 1);
    EXPECT_NE(err.find("needing about " + needed), std::string::npos) << err;
    EXPECT_NE(err.find("the limit --max-memory gives"), std::string::npos) << err;
    EXPECT_EQ(command("check " + file + " --max-memory 1G", out, err), 0) << err;
    EXPECT_EQ(command("check " + file + " --max-memory 1Q", out, err), 1);
    EXPECT_NE(err.find("--max-memory: found '1Q', expected a number of bytes"), std::string::npos)
        << err;
}

TEST(InputChecks, AMeshFillThatNeedsMoreThanTheLimitIsRefusedAtTheSpacing)
{
    // Issue 36: two tiny cubes far apart passed the size check (it scales the bounding box's
    // lattice by the mesh's volume fraction: 2 particles) and the fill then allocated per lattice
    // line of the bounding box (51 GB for 1.3 kB of mesh). Here: two 1 mm cubes at opposite
    // corners of a 1 mm x 1 m x 1 m box, spacing 1 mm: 1000 x 1000 lines of 32 B = 30.5 MiB.
    std::ifstream cube(std::string(TLSPH_SOURCE_DIR) + "/tests/data/meshes/cube.obj");
    std::string line, vertices, faces, shifted, shiftedFaces;
    while (std::getline(cube, line))
    {
        std::istringstream in(line);
        std::string kind;
        in >> kind;
        if (kind == "v")
        {
            double x, y, z;
            in >> x >> y >> z;
            vertices += fmt::format("v {} {} {}\n", 1e-3 * x, 1e-3 * y, 1e-3 * z);
            shifted += fmt::format("v {} {} {}\n", 1e-3 * x, 0.999 + 1e-3 * y, 0.999 + 1e-3 * z);
        }
        else if (kind == "f")
        {
            int a, b, c;
            in >> a >> b >> c;
            faces += fmt::format("f {} {} {}\n", a, b, c);
            shiftedFaces += fmt::format("f {} {} {}\n", a + 8, b + 8, c + 8);
        }
    }
    writeFile("far_cubes.obj", vertices + shifted + faces + shiftedFaces);
    auto const file = writeFile("far_cubes.yaml", "problem: dynamics\n"
                                                  "dimension: 3\n"
                                                  "bodies:\n"
                                                  "  - {name: cubes, shape: mesh, file: far_cubes.obj,\n"
                                                  "     spacing: 0.001, material: steel_elastic}\n"
                                                  "time: {end_time: 1.0e-6}\n");
    auto const c = tlsph::parseDynamicsCase(tlsph::CaseNode::load(file));
    auto const size = tlsph::estimateBodySize(c, 0);
    EXPECT_NEAR(size.particles, 2.0, 1e-4); // the bounding box is 1 mm x (0.999 + 0.001 m)^2
    EXPECT_NEAR(size.fillBytes, 1000.0 * 1000.0 * 32.0, 1e-6);
    try
    {
        tlsph::buildParticles(c, {1.0e7, "a test limit"});
        FAIL() << "accepted";
    }
    catch (tlsph::CaseError const& e)
    {
        std::string const m = e.what();
        EXPECT_EQ(m.rfind(file + ":5:15: key 'bodies[0].spacing': filling the mesh of body 'cubes'", 0), 0u) << m;
        EXPECT_NE(m.find("needs about 30.5 MiB for its 1e+06 lattice lines"), std::string::npos) << m;
    }
    EXPECT_EQ(tlsph::buildParticles(c, {1.0e9, "a test limit"}).size(), 2u);
}

TEST(InputChecks, ABodyWhoseCorrectionIsSingularIsRefusedAtItsKey)
{
    // A strip one particle thick: every particle's neighbours lie on one line, so the 2D gradient
    // correction cannot be inverted. The solver finds it; the message was internal, without the
    // case file's line and key (a fuzzed case found it).
    auto const file = writeFile("strip.yaml", "problem: dynamics\n"
                                              "dimension: 2\n"
                                              "bodies:\n"
                                              "  - {name: strip, shape: box, min: [0.0, 0.0], max: [0.01, 0.001],\n"
                                              "     spacing: 0.001, material: steel_elastic}\n"
                                              "time: {end_time: 1.0e-6}\n");
    for (std::string const& what : {std::string("check "), "run --no-plot --output " + scratchDir() + "/strip_out "})
    {
        std::string out, err;
        EXPECT_EQ(command(what + file, out, err), 1) << what;
        EXPECT_EQ(err.rfind("tlsph: error: " + file + ":4:5: key 'bodies[0]': body 'strip': the correction matrix of "
                            "10 particle(s) is singular",
                            0),
                  0u)
            << err;
        EXPECT_FALSE(fs::exists(scratchDir() + "/strip_out")) << "a refused run left its folder";
    }
}

TEST(InputChecks, ParticleFileStrayPointRuleIsThreeKernelRadii)
{
    // A 2D 4 x 4 cloud at spacing 1 mm, h = 1.2 mm: 3 kernel radii = 7.2 mm. One more point at
    // 7.0 mm from its nearest neighbour is kept, at 7.5 mm it is refused.
    auto build = [&](double gap)
    {
        std::string csv = "x,y\n";
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i)
                csv += std::to_string((i + 0.5) * 1e-3) + "," + std::to_string((j + 0.5) * 1e-3) +
                       "\n";
        csv += std::to_string(3.5e-3 + gap) + ",0.0005\n";
        writeFile("stray.csv", csv);
        auto const file =
            writeFile("stray.yaml", "problem: dynamics\n"
                                    "dimension: 2\n"
                                    "bodies:\n"
                                    "  - {name: cloud, shape: file, file: stray.csv,\n"
                                    "     spacing: 0.001, material: steel_elastic}\n"
                                    "time: {end_time: 1.0e-6}\n");
        return tlsph::buildParticles(tlsph::parseDynamicsCase(tlsph::CaseNode::load(file))).size();
    };
    EXPECT_EQ(build(7.0e-3), 17u);
    try
    {
        build(7.5e-3);
        FAIL() << "accepted";
    }
    catch (tlsph::CaseError const& e)
    {
        EXPECT_NE(std::string(e.what()).find("stray.csv:18: found the point (0.011, 0.0005) with "
                                             "no other point within 3 kernel radii"),
                  std::string::npos)
            << e.what();
    }
}

TEST(InputChecks, CheckAndRunRefuseTheSameProbes)
{
    // Before: `check` said OK to both, `run` failed on the empty region after making its output
    // folder and silently probed the particle 0.49 m away.
    for (char const* name : {"probe_region_empty.yaml", "probe_at_outside_body.yaml"})
    {
        SCOPED_TRACE(name);
        std::string out, err;
        EXPECT_EQ(command("check " + badCase(name), out, err), 1);
        std::string const checkError = err;
        EXPECT_NE(checkError.find("key 'probes[0]."), std::string::npos) << checkError;
        auto const dir = scratchDir() + "/probe_run";
        fs::remove_all(dir);
        EXPECT_EQ(command("run " + badCase(name) + " --no-plot --output " + dir, out, err), 1);
        EXPECT_EQ(err, checkError);
        EXPECT_FALSE(fs::exists(dir)) << "run wrote its output folder before refusing";
    }
}

TEST(InputChecks, BadArgumentsExitWithOneAndOneLine)
{
    // Before: CLI11's own codes 104-109 and a second line, and --threads 0 / -1 meant all cores.
    std::string const good = writeFile("bar10.yaml", barCase(10));
    std::string const dir = std::string(TLSPH_SOURCE_DIR) + "/cases";
    struct Case
    {
        std::string args, reason;
    };
    for (Case const& k : std::vector<Case>{
             {"check " + dir, "case: File is actually a directory: " + dir},
             {"run " + dir + "/no_such_case.yaml", "File does not exist"},
             {"check " + good + " --bogus", "The following argument was not expected: --bogus"},
             {"run", "case is required"},
             {"check " + good + " --threads abc",
              "--threads: found 'abc', expected a whole number of threads from 1 to"},
             {"run " + good + " --threads 0",
              "--threads: found '0', expected a whole number of threads from 1 to"},
             {"check " + good + " --threads -1",
              "--threads: found '-1', expected a whole number of threads from 1 to"},
             {"check " + good + " --threads=2.5",
              "--threads: found '2.5', expected a whole number of threads from 1 to"},
             // More than 4 per usable CPU (99999 threads crashed Kokkos: exit 139).
             {"check " + good + " --threads 99999",
              "--threads: found '99999', expected a whole number of threads from 1 to"},
         })
    {
        SCOPED_TRACE(k.args);
        std::string out, err;
        EXPECT_EQ(command(k.args, out, err), 1);
        EXPECT_EQ(err.rfind("tlsph: error: ", 0), 0u) << err;
        EXPECT_NE(err.find(k.reason), std::string::npos) << err;
        ASSERT_FALSE(err.empty());
        EXPECT_EQ(err.find('\n'), err.size() - 1) << "one line: " << err;
    }
    std::string out, err;
    EXPECT_EQ(command("--help", out, err), 0);
    EXPECT_NE(out.find("Usage"), std::string::npos) << out;
    EXPECT_EQ(command("run --help", out, err), 0);
    EXPECT_NE(out.find("--max-memory"), std::string::npos) << out;
    EXPECT_EQ(command("check " + good + " --threads 1", out, err), 0) << err;
}

TEST(InputChecks, HugeBodiesAreRefusedAtOnce)
{
    // Before: 37 s and 6.9 GB until std::bad_alloc (2e8 particles), or a 24 TB mapping.
    for (char const* name :
         {"huge_body.yaml", "huge_body_index_limit.yaml", "lattice_count_overflow.yaml"})
    {
        SCOPED_TRACE(name);
        std::string out, err;
        auto const t0 = std::chrono::steady_clock::now();
        EXPECT_EQ(command("check " + badCase(name), out, err), 1);
        double const seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        EXPECT_LT(seconds, 10.0);
        EXPECT_NE(err.find("key 'bodies[0].spacing'"), std::string::npos) << err;
        EXPECT_EQ(err.find("bad_alloc"), std::string::npos) << err;
    }
}

TEST(InputChecks, NoKokkosThreadBindingAdviceOnStart)
{
    // Kokkos 3.4 printed four lines about OMP_PROC_BIND (on stdout; later versions on stderr)
    // before every command's own output when the variable is unset.
    std::string out, err;
    ASSERT_EQ(command("--version", out, err, "env -u OMP_PROC_BIND"), 0) << err;
    EXPECT_EQ(out.rfind("tlsph ", 0), 0u) << out;
    EXPECT_EQ(out.find("OMP_PROC_BIND"), std::string::npos) << out;
    EXPECT_EQ(err.find("OMP_PROC_BIND"), std::string::npos) << err;
    EXPECT_EQ(err, "");
}
} // namespace

TEST(InputChecks, TinyOutputIntervalsWriteEveryStepWithoutOverflow)
{
    // end_time / interval = 2e294: the frame index overflowed a long, so no frame after the first
    // was written, and `check` announced -9223372036854775807 frames. A frame a step, at most.
    std::string text = barCase(10) + "  max_steps: 12\n"
                                           "output:\n"
                                           "  interval: 1.0e-300\n"
                                           "  timeseries_interval: 1.0e-300\n";
    text.replace(text.find("end_time: 1.0e-7"), 16, "end_time: 1.0e-5");
    auto const file = writeFile("tiny_interval.yaml", text);
    std::string out, err;
    ASSERT_EQ(command("check " + file, out, err), 0) << err;
    auto const at = out.find(" frames of ");
    ASSERT_NE(at, std::string::npos) << out;
    auto const start = out.rfind(' ', at - 1) + 1;
    long const announced = std::stol(out.substr(start, at - start));
    EXPECT_GE(announced, 2);
    EXPECT_LE(announced, 13); // the first frame and one a step of at most 12 steps
    auto const dir = scratchDir() + "/tiny_interval_run";
    fs::remove_all(dir);
    auto const summary = tlsph::test::runQuietly(file, dir);
    ASSERT_EQ(summary.exitCode, 0) << summary.message;
    ASSERT_GT(summary.steps, 1);
    std::string const json = slurp(dir + "/summary.json");
    EXPECT_NE(json.find("\"output_frames\": " + std::to_string(summary.steps + 1) + ","), std::string::npos) << json;
}

TEST(InputChecks, GravityThatOutrunsTheFirstStepIsRefusedAtItsKey)
{
    // gravity 1e308 was accepted and the run died at step 1. The bar's first step is about
    // 0.3 x 1.2 mm / 5.9 km/s = 6e-8 s: g dt^2 > h = 1.2 mm from about 3e11 m/s^2 on.
    for (char const* g : {"1.0e308", "1.0e13"})
    {
        SCOPED_TRACE(g);
        auto const file = writeFile("gravity_huge.yaml", barCase(10) + "gravity: [" + g + "]\n");
        std::string out, err;
        EXPECT_EQ(command("check " + file, out, err), 1);
        EXPECT_NE(err.find(file + ":12:10: key 'gravity': found |g| = " + std::string(g == std::string("1.0e308") ? "1e+308" : "1e+13")), std::string::npos) << err;
        EXPECT_NE(err.find("expected |g| <= h / dt^2"), std::string::npos) << err;
        auto const dir = scratchDir() + "/gravity_run";
        fs::remove_all(dir);
        std::string runErr;
        EXPECT_EQ(command("run " + file + " --no-plot --output " + dir, out, runErr), 1);
        EXPECT_EQ(runErr, err);
        EXPECT_FALSE(fs::exists(dir)) << "run wrote its output folder before refusing";
    }
    // Earth's gravity on the same bar runs.
    auto const file = writeFile("gravity_earth.yaml", barCase(10) + "gravity: [-9.81]\n");
    std::string out, err;
    EXPECT_EQ(command("check " + file, out, err), 0) << err;
}

TEST(InputChecks, CaseFilesAreRegularBoundedAndWithoutAliases)
{
    std::string out, err;
    // Twelve nested levels of ten aliases each, in 1 kB: 10^12 values once expanded (the key
    // checks hung). Level k holds 10^(k+1) values: the budget, 1e6, passes at level 5, on its line.
    std::string bomb = barCase(10) + "x0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
    for (int k = 1; k <= 12; ++k)
    {
        std::string const a = "*a" + std::to_string(k - 1);
        bomb += "x" + std::to_string(k) + ": &a" + std::to_string(k) + " [" + a;
        for (int r = 1; r < 10; ++r)
            bomb += ", " + a;
        bomb += "]\n";
    }
    auto const aliases = writeFile("aliases.yaml", bomb);
    EXPECT_LT(bomb.size(), 1200u);
    EXPECT_EQ(command("check " + aliases, out, err), 1);
    EXPECT_NE(err.find(aliases + ":17:"), std::string::npos) << err;
    EXPECT_NE(err.find("found YAML aliases (*name) that expand the case to more than 1e6 values"), std::string::npos)
        << err;
    // A pipe blocked for ever; a folder; more than 16 MiB.
    auto const fifo = scratchDir() + "/case_fifo.yaml";
    fs::remove(fifo);
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_EQ(command("check " + fifo, out, err), 1);
    EXPECT_NE(err.find(fifo + ": the case file is not a regular file"), std::string::npos) << err;
    fs::remove(fifo);
    EXPECT_EQ(command("check " + scratchDir(), out, err), 1);
    EXPECT_NE(err.find("is actually a directory"), std::string::npos) << err;
    auto const big = writeFile("big.yaml", barCase(10));
    fs::resize_file(big, (16u << 20) + 1);
    EXPECT_EQ(command("check " + big, out, err), 1);
    EXPECT_NE(err.find(big + ": the case file has 16777217 bytes, expected at most 16777216"), std::string::npos)
        << err;
    fs::remove(big);
}
