// No string from a case file or the command line is ever run as a command: a body name and an
// output folder full of shell metacharacters reach the plotting scripts as plain arguments
// (src/Subprocess.hpp). Each payload would create a marker file if any shell parsed it; the test
// asserts that no marker exists, and that the plots were drawn (the names arrived intact).
#include "CaseReader.hpp"
#include "CaseRun.hpp"
#include "Subprocess.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace
{
namespace fs = std::filesystem;

// Every way a shell would run `touch mark_*` from inside a single-quoted, double-quoted or bare word.
std::string const payload = "p'$(touch mark_sq)'\"$(touch mark_dq)\"`touch mark_bt`;touch mark_semi&&touch mark_and|touch mark_pipe";
char const* const markers[] = {"mark_sq", "mark_dq", "mark_bt", "mark_semi", "mark_and", "mark_pipe"};

// The test's own folder is the working directory while a payload is handled: that is where a
// shell's `touch` would write.
class NoShell : public ::testing::Test
{
  protected:
    void SetUp() override
    {
        dir = fs::path(TLSPH_BINARY_DIR) / "test-output" / "host_no_shell";
        fs::remove_all(dir);
        fs::create_directories(dir);
        previous = fs::current_path();
        fs::current_path(dir);
    }
    void TearDown() override { fs::current_path(previous); }

    std::string writeCase(std::string const& bodyName) const
    {
        std::string yamlName;
        for (char ch : bodyName) // a YAML double-quoted scalar
            yamlName += (ch == '"' || ch == '\\') ? std::string("\\") + ch : std::string(1, ch);
        auto const path = (dir / "case.yaml").string();
        std::ofstream(path) << "problem: dynamics\n"
                               "dimension: 1\n"
                               "bodies:\n"
                               "  - {name: \"" << yamlName << "\", shape: box, min: [0.0], max: [0.004],\n"
                               "     spacing: 0.0005, material: steel_elastic}\n"
                               "time: {end_time: 2.0e-7}\n"
                               "output: {interval: 1.0e-7}\n";
        return path;
    }

    void expectNoMarker() const
    {
        for (auto const* m : markers)
            for (auto const& at : fs::recursive_directory_iterator(dir))
                EXPECT_NE(at.path().filename().string(), m) << "a shell ran: " << at.path();
    }

    fs::path dir, previous;
};

bool havePlotting()
{
    return tlsph::runProgram({"/usr/bin/python3", "-I", "-c", "import matplotlib, h5py"}, "") == 0;
}

TEST_F(NoShell, BodyNameWithShellMetacharactersReachesThePictureAsText)
{
    auto const file = writeCase(payload);
    auto const out = (dir / "particles").string();
    std::string const report = tlsph::checkDynamicsCase(tlsph::CaseNode::load(file), 0.0, out, 1);
    expectNoMarker();
    EXPECT_NE(report.find("body '" + payload + "'"), std::string::npos) << report;
    if (!havePlotting())
        GTEST_SKIP() << "no /usr/bin/python3 with matplotlib and h5py: the picture is not drawn";
    EXPECT_TRUE(fs::exists(fs::path(out) / "particles.png")) << report;
}

TEST_F(NoShell, OutputFolderWithShellMetacharactersGetsItsPlots)
{
    auto const file = writeCase("bar");
    auto const out = (dir / payload).string();
    std::ostringstream log;
    tlsph::RunOptions o;
    o.output = out;
    o.plot = true;
    o.progress = false;
    o.log = &log;
    auto const summary = tlsph::runDynamicsCase(tlsph::CaseNode::load(file), o);
    EXPECT_EQ(summary.exitCode, 0) << log.str();
    expectNoMarker();
    if (!havePlotting())
        GTEST_SKIP() << "no /usr/bin/python3 with matplotlib and h5py: no plots are drawn";
    EXPECT_TRUE(fs::exists(fs::path(out) / "energy.png")) << log.str();
}

// The runner itself: arguments arrive one by one, exit codes and signals come back, and a program
// that is not an absolute path is not looked up.
TEST(Subprocess, ArgumentsArriveVerbatimAndStatusComesBack)
{
    auto const dir = fs::path(TLSPH_BINARY_DIR) / "test-output" / "host_no_shell_runner";
    fs::remove_all(dir);
    fs::create_directories(dir);
    auto const log = (dir / "log.txt").string();
    EXPECT_EQ(tlsph::runProgram({"/bin/sh", "-c", "printf '%s|' \"$@\"", "sh", payload, "two words"}, log), 0);
    std::ifstream in(log);
    std::string got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(got, payload + "|two words|");
    EXPECT_EQ(tlsph::runProgram({"/bin/sh", "-c", "exit 7"}, ""), 7);
    EXPECT_EQ(tlsph::runProgram({"/bin/sh", "-c", "kill -TERM $$"}, ""), 128 + 15);
    EXPECT_EQ(tlsph::runProgram({"sh", "-c", "exit 0"}, ""), -1);
    EXPECT_EQ(tlsph::runProgram({"/nonexistent/program"}, ""), -1);
}
} // namespace
