#pragma once
// Running and checking a `problem: dynamics` case: the solver loop with probes, time series,
// particle output, checkpoints, a progress line, summary.json and plots.
#include "CaseReader.hpp"

#include <iosfwd>
#include <string>

namespace tlsph
{
struct RunOptions
{
    std::string output; // output folder ("" = "output", or the checkpoint's folder on restart)
    bool overwrite = false;
    std::string restart; // a checkpoint file, or a folder (its newest complete checkpoint)
    bool plot = true;    // run scripts/plot_timeseries.py at the end when matplotlib is there
    double maxMemory = 0.0;      // bytes the case may need (0: the machine's available memory)
    std::ostream* log = nullptr; // progress and messages (default std::cout)
    bool progress = true;        // progress line / periodic log lines
    long abortAfterSteps =
        -1; // tests: stop dead after this many steps of this run (a simulated kill)
};

struct RunSummary
{
    std::string status;  // finished, max_steps, unstable, aborted
    std::string message; // one line for unstable runs
    int exitCode = 0;    // 0 finished / max_steps, 2 unstable
    long particles = 0, steps = 0, stepsThisRun = 0;
    double finalTime = 0.0, wallTime = 0.0, particleStepsPerSecond = 0.0;
    double energyError = 0.0, maxEnergyError = 0.0;
    std::string outputDirectory;
};

RunSummary runDynamicsCase(CaseNode const& root, RunOptions const& options);
// Validates the case, builds it and summarises it (bodies, particles, neighbours, time step,
// estimated steps, run time and memory) without running it. `maxMemory` as in RunOptions.
std::string checkDynamicsCase(CaseNode const& root, double maxMemory = 0.0);

// Prepares an output folder: an existing, non-empty one needs `overwrite`.
void prepareOutputDirectory(std::string const& dir, bool overwrite);
} // namespace tlsph
