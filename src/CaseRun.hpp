#pragma once
// Running and checking a `problem: dynamics` case: the solver loop with probes, time series,
// particle output, checkpoints, a progress line, summary.json and plots.
#include "OutputManifest.hpp"
#include "CaseReader.hpp"

#include <iosfwd>
#include <string>
#include <vector>

namespace tlsph
{
struct RunOptions
{
    std::string output; // output folder ("" = "output", or the checkpoint's folder on restart)
    bool overwrite = false;
    std::string restart; // a checkpoint file, or a folder (its newest complete checkpoint)
    bool plot = true;    // run scripts/plot_timeseries.py at the end when matplotlib is there
    bool phaseTimers = false; // fenced per-phase timings into summary.json (slows the step a little)
    double maxMemory = 0.0;      // bytes the case may need (0: the machine's available memory)
    std::ostream* log = nullptr; // progress and messages (default std::cout)
    bool progress = true;        // progress line / periodic log lines
    long abortAfterSteps =
        -1; // tests: stop dead after this many steps of this run (a simulated kill)
    // Under mpirun, every rank takes its part of the particles (rank 0 writes the files); with
    // `alone` this process runs the whole case by itself (tests compare the two).
    bool alone = false;
};

struct RunSummary
{
    std::string status;  // finished, max_steps, unstable, interrupted, write_failed, aborted
    std::string message; // one line for unstable and interrupted runs
    int exitCode = 0;    // 0 finished / max_steps, 2 unstable, 128 + signal interrupted
    long particles = 0, steps = 0, stepsThisRun = 0;
    double finalTime = 0.0, wallTime = 0.0, particleStepsPerSecond = 0.0;
    double energyError = 0.0, maxEnergyError = 0.0;
    std::string outputDirectory;
};

RunSummary runDynamicsCase(CaseNode const& root, RunOptions const& options);
// Validates the case, builds it and summarises it (bodies, particles, neighbours, time step,
// estimated steps, run time and memory) without running it. `maxMemory` as in RunOptions.
// With `writeParticles` (a folder that must not exist or be empty) it also writes the initial
// particles there, as a run's first frame (particles_000000000.h5, particles.xdmf), and
// particles.png: three orthogonal views of the cloud coloured by body. With `ranks` > 1 it also
// partitions the particles over that many ranks both ways (tlsph/Decomposition.hpp) and prints
// each rank's particles, halo and pairs.
std::string checkDynamicsCase(CaseNode const& root, double maxMemory = 0.0,
                              std::string const& writeParticles = "", int ranks = 1);

// Refuses an output folder that exists and is not empty unless `overwrite` (nothing is created).
void checkOutputDirectory(std::string const& dir, bool overwrite);
// Creates the manifest's output folder; with `overwrite`, first removes the files the folder's
// manifest lists (an earlier run's checkpoints, frames, index, time series, summary, plots). Other
// files stay: their names are returned, so that the user can be told.
std::vector<std::string> prepareOutputDirectory(OutputManifest& manifest, bool overwrite);
} // namespace tlsph
