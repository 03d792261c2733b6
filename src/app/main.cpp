// The tlsph command: run or check a case file, print the build.
//   tlsph run CASE [--output DIR] [--threads N] [--overwrite] [--restart FILE|DIR]
//             [--max-memory BYTES] [--no-plot] [--phase-timers]
//   tlsph check CASE [--threads N] [--max-memory BYTES] [--write-particles DIR] [--ranks N]
//   tlsph --version
//   mpirun -np N tlsph run CASE ...   (many ranks: each writes its rows of the frames and checkpoints, rank 0 the lines)
// Exit codes: 0 success, 1 bad input or I/O error (one line on stderr), 2 the run went unstable.
#include "../CaseReader.hpp"
#include "../CaseRun.hpp"
#include "../GradientStudy.hpp"
#include "../MemoryLimit.hpp"
#include "../OutputHdf5.hpp"
#include "../RunRanks.hpp"

#include <tlsph/BuildInfo.hpp>
#include <tlsph/DeviceShapedHost.hpp>
#include <tlsph/KokkosCompat.hpp>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include <sched.h>

#ifdef TLSPH_HAVE_MPI
#include <mpi.h>
#endif

#if defined(KOKKOS_ENABLE_OPENMP)
#include <omp.h>
#endif

namespace
{
// Kokkos' OpenMP backend prints a four-line advice on every start when OMP_PROC_BIND is unset.
// The OpenMP runtime read its environment when it was loaded, before main, so setting a binding
// here would bind nothing: Kokkos is told the policy the runtime actually has (unbound threads,
// unless OMP_PLACES asked for binding). To bind threads, set OMP_PROC_BIND=spread
// OMP_PLACES=threads before starting tlsph.
void describeThreadBinding()
{
#if defined(KOKKOS_ENABLE_OPENMP)
    if (std::getenv("OMP_PROC_BIND") != nullptr)
        return;
    char const* const policies[] = {"false", "true", "master", "close", "spread"};
    int const policy = int(omp_get_proc_bind());
    setenv("OMP_PROC_BIND", policy >= 0 && policy <= 4 ? policies[policy] : "true", 0);
#endif
}

// MPI for the whole command when a launcher started it (mpirun, srun: their environment names
// the job's ranks); a plain start is one rank without MPI, so that a plain run needs no MPI
// runtime (an Open MPI singleton start forks a server, which a file-size limit or a container
// may not allow). An error on some ranks only (most are
// seen by every rank at once: a bad case file) must not leave the others waiting: the ranks that
// fail meet in a barrier of their own communicator; if every rank arrives, rank 0 prints the
// message and all exit with 1; if not within a few seconds, the failing rank prints it with its
// rank and aborts the job.
struct MpiSession
{
    MpiSession(int& argc, char**& argv)
    {
#ifdef TLSPH_HAVE_MPI
        if (!tlsph::startedByMpiLauncher())
            return;
        tlsph::startHdf5(); // before MPI_Init (OutputHdf5.hpp)
        MPI_Init(&argc, &argv);
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        MPI_Comm_size(MPI_COMM_WORLD, &size);
        MPI_Comm_dup(MPI_COMM_WORLD, &errors);
#else
        (void)argc;
        (void)argv;
#endif
    }
    ~MpiSession()
    {
#ifdef TLSPH_HAVE_MPI
        if (errors == MPI_COMM_NULL)
            return;
        MPI_Comm_free(&errors);
        MPI_Finalize();
#endif
    }
    bool root() const { return rank == 0; }
    // Prints `line` once and returns 1 (or aborts the job, see above).
    int fail(std::string const& line) const
    {
#ifdef TLSPH_HAVE_MPI
        if (size > 1)
        {
            MPI_Request everyone;
            MPI_Ibarrier(errors, &everyone);
            int done = 0;
            for (int k = 0; k < 500 && !done; ++k)
            {
                MPI_Test(&everyone, &done, MPI_STATUS_IGNORE);
                if (!done)
                    std::this_thread::sleep_for(std::chrono::milliseconds(10));
            }
            if (!done)
            {
                std::cerr << line << " (rank " << rank << " of " << size << ")\n" << std::flush;
                MPI_Abort(MPI_COMM_WORLD, 1);
            }
        }
#endif
        if (root())
            std::cerr << line << "\n";
        return 1;
    }
    int rank = 0;
    int size = 1;
#ifdef TLSPH_HAVE_MPI
    MPI_Comm errors = MPI_COMM_NULL;
#endif
};

struct KokkosSession
{
    explicit KokkosSession(int threads)
    {
        describeThreadBinding();
        tlsph::initializeKokkos(threads);
        tlsph::enableDeviceShapedChecks();
    }
    ~KokkosSession() { Kokkos::finalize(); }
};

int runCase(MpiSession const& mpi, std::string const& caseFile, tlsph::RunOptions const& options, int threads,
            bool checkOnly, int ranks = 1)
{
    auto const root = tlsph::CaseNode::load(caseFile);
    std::string const problem =
        root.getChoice("problem", {"dynamics", "gradient_1d"}, std::string("dynamics"));
    KokkosSession kokkos(threads);
    if (problem == "gradient_1d")
    {
        auto const result = tlsph::runGradientStudy(root);
        if (checkOnly)
        {
            std::cout << fmt::format("{}: gradient_1d study, {} pair values, {} gradients: OK\n",
                                     caseFile, result.pairs.size(), result.gradients.size());
            return 0;
        }
        std::string const output = options.output.empty() ? "output" : options.output;
        tlsph::OutputManifest manifest(output);
        tlsph::prepareOutputDirectory(manifest, options.overwrite);
        std::cout << tlsph::formatGradientStudy(result);
        tlsph::writeGradientStudy(result, output);
        manifest.add("pairs.csv");
        manifest.add("gradients.csv");
        std::cout << "\nwrote " << output << "/pairs.csv and " << output << "/gradients.csv\n";
        return 0;
    }
    if (checkOnly)
    {
        std::cout << tlsph::checkDynamicsCase(root, options.maxMemory, options.output, ranks);
        return 0;
    }
    auto const summary = tlsph::runDynamicsCase(root, options);
    if (summary.exitCode != 0 && mpi.root())
        std::cerr << "tlsph: error: " << summary.message << "\n";
    return summary.exitCode;
}
} // namespace

int main(int argc, char* argv[])
{
    MpiSession const mpi(argc, argv);
    CLI::App app{"tlsph: Total Lagrangian SPH for impact and fracture of solids.\n"
                 "Exit codes: 0 success, 1 bad input or I/O error, 2 the run went unstable."};
    app.require_subcommand(0, 1);
    bool version = false;
    app.add_flag("--version", version, "Print the versions of tlsph and its libraries, and exit");

    std::string caseFile;
    tlsph::RunOptions options;
    int threads = 0;
    std::string maxMemory;
    std::string const maxMemoryHelp =
        "Refuse a case estimated to need more memory than BYTES (suffixes K, M, G, T: e.g. 8G; "
        "default: the machine's available memory)";
    auto* run = app.add_subcommand("run", "Run a case file (see docs/case-format.md)");
    run->add_option("case", caseFile, "Case file (YAML)")->required()->check(CLI::ExistingFile);
    run->add_option("-o,--output", options.output,
                    "Output folder (default: output; on --restart, the checkpoint's folder)");
    // At most 4 threads per CPU this process may use (oversubscribing is for tests; a huge count
    // would only exhaust the machine).
    cpu_set_t cpus;
    int const usableCpus = sched_getaffinity(0, sizeof(cpus), &cpus) == 0 ? CPU_COUNT(&cpus) : 1;
    long const maxThreads = 4L * std::max(usableCpus, 1);
    CLI::Validator const positiveThreads(
        [maxThreads, usableCpus](std::string& text)
        {
            std::size_t end = 0;
            long value = 0;
            try
            {
                value = std::stol(text, &end);
            }
            catch (std::exception const&)
            {
                end = 0;
            }
            return end == text.size() && value >= 1 && value <= maxThreads
                       ? std::string()
                       : "found '" + text.substr(0, 40) + "', expected a whole number of threads from 1 to " +
                             std::to_string(maxThreads) + " (4 per CPU this process may use: " +
                             std::to_string(usableCpus) + ")";
        },
        "N >= 1");
    run->add_option("-t,--threads", threads, "Host threads (default: OMP_NUM_THREADS or all cores)")
        ->check(positiveThreads);
    run->add_flag("--overwrite", options.overwrite,
                  "Allow writing into an existing, non-empty output folder");
    run->add_option(
        "--restart", options.restart,
        "Continue from a checkpoint file, or from the newest complete checkpoint in a folder");
    run->add_flag(
        "--no-plot", [&](std::int64_t) { options.plot = false; },
        "Do not draw the time-series plots");
    run->add_option("--max-memory", maxMemory, maxMemoryHelp);
    run->add_flag("--phase-timers", options.phaseTimers,
                  "Time each phase of the step (fenced) into summary.json's timers_s");
    auto* check =
        app.add_subcommand("check", "Validate a case file and summarise it without running");
    check->add_option("case", caseFile, "Case file (YAML)")->required()->check(CLI::ExistingFile);
    check->add_option("-t,--threads", threads, "Host threads for the timing estimate")
        ->check(positiveThreads);
    check->add_option("--max-memory", maxMemory, maxMemoryHelp);
    check->add_option("--write-particles", options.output,
                      "Write the initial particles of every body into this new folder (HDF5 + XDMF, "
                      "as a run's first frame) with particles.png, three views coloured by body");
    int ranks = 1;
    check->add_option("--ranks", ranks,
                      "Also partition the particles over N ranks (Morton ranges and coordinate bisection) and "
                      "print each rank's particles, halo and pairs")
        ->check(CLI::PositiveNumber);

    try
    {
        app.parse(argc, argv);
    }
    catch (CLI::ParseError const& e)
    {
        if (e.get_exit_code() == 0) // --help
            return app.exit(e);
        // Bad arguments are bad input: exit code 1 and one line, as for a bad case file.
        return mpi.fail(std::string("tlsph: error: ") + e.what() + " (see tlsph --help)");
    }
    try
    {
        if (!maxMemory.empty())
        {
            try
            {
                options.maxMemory = tlsph::parseByteSize(maxMemory);
            }
            catch (std::invalid_argument const& e)
            {
                throw std::invalid_argument(std::string("--max-memory: ") + e.what());
            }
        }
        if (version)
        {
            KokkosSession kokkos(1);
            std::cout << tlsph::formatBuildInfo(tlsph::buildInfo());
            return 0;
        }
        if (run->parsed())
            return runCase(mpi, caseFile, options, threads, false);
        if (check->parsed())
            return runCase(mpi, caseFile, options, threads, true, ranks);
        std::cout << app.help();
        return 0;
    }
    catch (std::exception const& e)
    {
        return mpi.fail(std::string("tlsph: error: ") + e.what());
    }
}
