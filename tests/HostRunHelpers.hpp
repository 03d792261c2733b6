#pragma once
// Shared by the host tests that run cases through the runner: a file's bytes, and a run without
// plots or progress lines (the log is kept in memory).
#include "CaseReader.hpp"
#include "CaseRun.hpp"

#include <fstream>
#include <sstream>
#include <string>

namespace tlsph::test
{
inline std::string slurp(std::string const& path)
{
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// abortAfter >= 0: stop dead after that many steps of this run (a simulated kill).
// alone: under mpirun, this process runs the whole case by itself (RunOptions::alone).
inline RunSummary runQuietly(std::string const& caseFile, std::string const& out,
                             std::string const& restart = "", long abortAfter = -1,
                             bool overwrite = false, bool alone = false)
{
    std::ostringstream log;
    RunOptions o;
    o.output = out;
    o.restart = restart;
    o.plot = false;
    o.progress = false;
    o.log = &log;
    o.abortAfterSteps = abortAfter;
    o.overwrite = overwrite;
    o.alone = alone;
    return runDynamicsCase(CaseNode::load(caseFile), o);
}
} // namespace tlsph::test
