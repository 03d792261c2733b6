#include "CaseRun.hpp"

#include "AtomicFile.hpp"
#include "CaseModel.hpp"
#include "CaseSize.hpp"
#include "CaseBuild.hpp"
#include "CaseSolverTypes.hpp"
#include "CaseParticles.hpp"
#include "CasePhysics.hpp"
#include "Checkpoint.hpp"
#include "OutputParticles.hpp"
#include "RunRanks.hpp"
#include "Subprocess.hpp"
#include "TimeSeriesFile.hpp"

#include <tlsph/BodySetupError.hpp>
#include <tlsph/Decomposition.hpp>
#ifdef TLSPH_HAVE_MPI
#include <tlsph/RankParticles.hpp>
#endif
#include <tlsph/Solver.hpp>

#include <Kokkos_Timer.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <utility>

#include <csignal>
#include <cstring>

#include <signal.h>
#include <unistd.h>

namespace tlsph
{
namespace fs = std::filesystem;

void checkOutputDirectory(std::string const& dir, bool overwrite)
{
    fs::path const p(dir);
    if (!fs::exists(p))
        return;
    if (!fs::is_directory(p))
        throw std::runtime_error("output path '" + dir + "' exists and is not a folder");
    if (!fs::is_empty(p) && !overwrite)
        throw std::runtime_error("output folder '" + dir +
                                 "' exists and is not empty; choose another or pass --overwrite");
}

std::vector<std::string> prepareOutputDirectory(OutputManifest& manifest, bool overwrite)
{
    checkOutputDirectory(manifest.folder(), overwrite);
    std::vector<std::string> kept;
    if (fs::exists(manifest.folder()))
        kept = manifest.removeAll();
    std::error_code ec;
    fs::create_directories(manifest.folder(), ec);
    if (ec)
        throw IoError("could not create the output folder '" + manifest.folder() + "': " + ec.message());
    return kept;
}

namespace
{
using DeviceMemory = DeviceMemorySpace;
using CaseSolver = Solver<DeviceMemory>;

std::string const timeseriesFile = "timeseries.csv";

std::string human(double seconds)
{
    if (!std::isfinite(seconds))
        return "?";
    if (seconds < 60)
        return fmt::format("{:.1f} s", seconds);
    if (seconds < 3600)
        return fmt::format("{}m{:02d}s", int(seconds / 60), int(seconds) % 60);
    return fmt::format("{}h{:02d}m", int(seconds / 3600), (int(seconds) / 60) % 60);
}

std::string bytes(double b)
{
    char const* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
    int u = 0;
    while (b >= 1024 && u < 4)
    {
        b /= 1024;
        ++u;
    }
    return fmt::format("{:.1f} {}", b, units[u]);
}

// What the probes read, per particle.
struct ProbeState
{
    std::vector<int> local; // local indices of the probe's particles on this rank
    long count = 0;         // the probe's particles on all ranks
};

class ProbeReader
{
  public:
    ProbeReader(DynamicsCase const& c, std::vector<ProbeSelection> const& selections, CaseSolver const& solver,
                RunRanks const& ranks)
        : case_(c), ranks_(ranks)
    {
        // Owned particles only: mirror and halo particles carry their source's global id. On many
        // ranks a probe's particles are spread over them: each rank reads its own.
        auto const& ps = std::as_const(solver).particles();
        auto gid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.gid);
        auto X = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.X);
        auto body = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ps.body);
        for (std::size_t k = 0; k < c.probes.size(); ++k)
        {
            auto const& p = c.probes[k];
            ProbeState s;
            for (int i = 0; i < ps.numOwned; ++i)
                if (selections[k].holds(p, {X(i, 0), X(i, 1), X(i, 2)}, body(i), gid(i), c.dim))
                    s.local.push_back(i);
            s.count = p.atPoint ? 1 : selections[k].count;
            probes_.push_back(s);
        }
    }

    // Every probe's value (the mean over its particles); on many ranks a collective call.
    std::vector<double> read(CaseSolver const& solver) const
    {
        std::vector<double> out;
        if (case_.probes.empty())
            return out;
        auto const& p = std::as_const(solver).particles();
        auto v = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.v);
        auto u = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.u);
        auto a = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.a);
        auto x = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.x);
        auto s = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.sigma);
        auto rho = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.rho);
        auto e = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.energy);
        auto ep = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.epsP);
        auto T = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.temperature);
        auto D = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.damage);
        for (std::size_t k = 0; k < case_.probes.size(); ++k)
        {
            std::string const& q = case_.probes[k].quantity;
            double sum = 0.0;
            for (int i : probes_[k].local)
                sum += quantity(q, i, v, u, a, x, s, rho, e, ep, T, D);
            out.push_back(sum);
        }
        ranks_.sum(out);
        for (std::size_t k = 0; k < out.size(); ++k)
            out[k] /= double(probes_[k].count);
        return out;
    }

  private:
    template <class V, class S, class R>
    static double quantity(std::string const& q, int i, V const& v, V const& u, V const& a,
                           V const& x, S const& s, R const& rho, R const& e, R const& ep,
                           R const& T, R const& D)
    {
        auto comp = [&](char c) { return c == 'x' ? 0 : c == 'y' ? 1 : 2; };
        if (q.rfind("velocity_", 0) == 0)
            return v(i, comp(q.back()));
        if (q.rfind("displacement_", 0) == 0)
            return u(i, comp(q.back()));
        if (q.rfind("acceleration_", 0) == 0)
            return a(i, comp(q.back()));
        if (q.rfind("position_", 0) == 0)
            return x(i, comp(q.back()));
        if (q.rfind("stress_", 0) == 0)
            return s(i, comp(q[7]), comp(q[8]));
        if (q == "pressure")
            return -(s(i, 0, 0) + s(i, 1, 1) + s(i, 2, 2)) / 3.0;
        if (q == "von_mises")
        {
            Mat3 const d = deviator(loadTensor(s, i));
            return std::sqrt(1.5 * ddot(d, d));
        }
        if (q == "density")
            return rho(i);
        if (q == "specific_energy")
            return e(i);
        if (q == "plastic_strain")
            return ep(i);
        if (q == "temperature")
            return T(i);
        if (q == "damage")
            return D(i);
        throw std::runtime_error("unknown probe quantity '" + q + "'");
    }

    DynamicsCase const& case_;
    RunRanks const& ranks_;
    std::vector<ProbeState> probes_;
};

double energyError(EnergyBalance const& e, double e0)
{
    double const scale =
        std::max({std::fabs(e0), e.kinetic + e.internal, std::fabs(e.external), 1e-300});
    return std::fabs(e.total() - e0) / scale;
}

std::string csvHeader(DynamicsCase const& c)
{
    std::string h = "step,time,dt,kinetic,internal,viscous,hourglass,contact,friction,fracture,external,total,energy_error,"
                    "momentum_x,momentum_y,momentum_z,angular_x,angular_y,angular_z";
    for (auto const& p : c.probes)
        h += "," + p.name;
    return h;
}

// A script of tlsph's: TLSPH_PLOT_SCRIPT's folder, the installed share/tlsph, or the source tree.
std::string findScript(std::string const& name)
{
    std::vector<fs::path> candidates;
    if (char const* env = std::getenv("TLSPH_PLOT_SCRIPT"))
        candidates.push_back(fs::path(env).parent_path() / name);
    std::error_code ec;
    auto const exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec)
        candidates.push_back(exe.parent_path().parent_path() / "share" / "tlsph" / name);
    // The source tree this was built from.
    candidates.push_back(fs::path(__FILE__).parent_path().parent_path() / "scripts" / name);
    for (auto const& c : candidates)
        if (fs::exists(c))
            return c.string();
    return "";
}

// The plotting scripts run under /usr/bin/python3 in isolated mode (-I: no PYTHON* variables, no
// user site, neither the working folder nor the script's folder on sys.path), started without a
// shell: a body name or a folder name is one argument, whatever characters it holds.
bool pythonHas(char const* modules)
{
    return runProgram({"/usr/bin/python3", "-I", "-c", std::string("import ") + modules}, "") == 0;
}

// Lists in the manifest those of a plot script's `outputs` that it wrote (made or changed since
// `before`): a user's file of the same name that the script left alone stays the user's.
void listPlotOutputs(OutputManifest& manifest, std::vector<std::string> const& outputs,
                     fs::file_time_type before)
{
    std::error_code ec;
    for (auto const& n : outputs)
    {
        auto const t = fs::last_write_time(manifest.path(n), ec);
        if (!ec && t >= before)
            manifest.add(n);
    }
}

std::string plotTimeSeries(OutputManifest& manifest)
{
    std::string const& dir = manifest.folder();
    std::string const script = findScript("plot_timeseries.py");
    if (script.empty())
        return "plots skipped: scripts/plot_timeseries.py not found (set TLSPH_PLOT_SCRIPT)";
    if (!pythonHas("matplotlib"))
        return "plots skipped: /usr/bin/python3 with matplotlib is not available";
    auto const before = fs::file_time_type::clock::now() - std::chrono::seconds(2);
    int const rc = runProgram({"/usr/bin/python3", "-I", script, dir}, dir + "/plot.log");
    listPlotOutputs(manifest, {"plot.log", "energy.png", "momentum.png", "probes.png"}, before);
    if (rc != 0)
        return "plots failed: see " + dir + "/plot.log";
    return "plots: " + dir + "/*.png";
}

// particles.png of `tlsph check --write-particles`: scripts/plot_particles.py.
std::string plotParticles(OutputManifest& manifest, DynamicsCase const& c)
{
    std::string const& dir = manifest.folder();
    std::string const script = findScript("plot_particles.py");
    if (script.empty())
        return "picture skipped: scripts/plot_particles.py not found";
    if (!pythonHas("matplotlib, h5py"))
        return "picture skipped: /usr/bin/python3 with matplotlib and h5py is not available";
    std::vector<std::string> argv = {"/usr/bin/python3", "-I", script, dir};
    for (auto const& b : c.bodies)
        argv.push_back(b.name);
    auto const before = fs::file_time_type::clock::now() - std::chrono::seconds(2);
    int const rc = runProgram(argv, dir + "/plot.log");
    listPlotOutputs(manifest, {"plot.log", "particles.png"}, before);
    if (rc != 0)
        return "picture failed: see " + dir + "/plot.log";
    return "picture: " + dir + "/particles.png";
}

// The checkpoints the manifest lists, oldest first.
std::vector<std::string> listedCheckpoints(OutputManifest const& manifest)
{
    std::vector<std::string> files;
    for (auto const& n : manifest.names())
        if (stepInName(n, "checkpoint_", ".h5") >= 0)
            files.push_back(n);
    std::sort(files.begin(), files.end()); // zero-padded steps
    return files;
}

void pruneCheckpoints(OutputManifest& manifest, int keep)
{
    auto files = listedCheckpoints(manifest);
    files.resize(files.size() > std::size_t(keep) ? files.size() - std::size_t(keep) : 0); // the oldest
    manifest.remove(files);
}

// The solver built from the case's particles: a set-up error that a body's particles cause is
// reported at that body's key (on another rank's body: at the bodies).
template <class Make>
CaseSolver solverOf(DynamicsCase const& c, Make&& make)
{
    try
    {
        return make();
    }
    catch (BodySetupError const& e)
    {
        if (e.body() >= 0 && e.body() < int(c.bodies.size()))
        {
            auto const& b = c.bodies[std::size_t(e.body())];
            throw CaseError(fmt::format("{}: key '{}': body '{}': {}", b.where, b.path, b.name, e.what()));
        }
        throw CaseError(fmt::format("{}: key 'bodies': {}", c.bodies.front().where, e.what()));
    }
}

double pWaveSpeed(BodyModel const& b)
{
    return std::sqrt((b.material.bulkModulus() + 4.0 * b.material.shearModulus() / 3.0) /
                     b.material.rho0);
}

// Gravity that moves a particle from rest by more than the smallest smoothing length in the
// first step (g dt^2 > h): no step size the CFL condition gives can follow it (gravity 1e308
// was accepted and the run died at step 1).
void checkGravity(DynamicsCase const& c, double dt)
{
    double const g = std::hypot(c.gravity[0], c.gravity[1], c.gravity[2]); // 1e308 squared is inf
    if (g == 0.0)
        return;
    double h = std::numeric_limits<double>::infinity();
    for (auto const& b : c.bodies)
        h = std::min(h, b.hFactor * b.spacing);
    if (std::isfinite(g) && g * dt * dt <= h)
        return;
    throw CaseError(fmt::format("{}: key 'gravity': found |g| = {:.4g} m/s^2, which moves a particle by g dt^2 = "
                                "{:.4g} m in the first step (dt = {:.4g} s); expected |g| <= h / dt^2 = {:.4g} m/s^2 "
                                "(h = {:.4g} m, the smallest smoothing length)",
                                c.gravityWhere, g, g * dt * dt, dt, h / (dt * dt), h));
}

// A step that no run can use, before the first step: zero, not finite, below the case's
// dt_floor, or so small that end_time needs more than 1e12 steps (a density of 1e-300 gave
// dt = 0 and a run that never advanced).
void checkInitialTimeStep(DynamicsCase const& c, CaseSolver const& solver, RunRanks const& ranks = RunRanks())
{
    double const dt = solver.stableTimeStep();
    double const maxSteps = 1e12;
    if (dt > 0.0 && std::isfinite(dt) && dt >= c.dtFloor && c.endTime / dt <= maxSteps)
    {
        checkGravity(c, dt);
        return;
    }
    int const i = solver.timeStepParticle(); // on many ranks: on the rank that owns it, else -1
    std::string who = "the contact springs";
    std::string where = c.file;
    if (i >= 0 && i < std::as_const(solver).particles().numOwned)
    {
        auto body = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), std::as_const(solver).particles().body);
        auto const& b = c.bodies[std::size_t(body(i))];
        who = fmt::format("particle {} of body '{}' (material '{}', density {:.4g} kg/m^3, P-wave "
                          "speed {:.4g} m/s)",
                          i, b.name, b.materialParameters.name, b.model.material.rho0,
                          pWaveSpeed(b.model));
        where = b.where + ": key 'material'";
    }
    std::string expected = c.dtFloor > 0.0 ? fmt::format("a step of at least time.dt_floor = {:.4g} s", c.dtFloor)
                                           : "a positive time step";
    std::string const message = fmt::format("{}: the time step at t = 0 is {:.4g} s, set by {}; expected {} "
                                            "that reaches end_time = {:.4g} s in at most {:.0e} steps",
                                            where, dt, who, expected, c.endTime, maxSteps);
    // Every rank throws; the message of the rank that holds the particle.
    std::string const located = ranks.firstError(i >= 0 ? message : "");
    throw CaseError(located.empty() ? message : located);
}

// A checkpoint must hold the particles this case builds: same ids, bodies, reference positions,
// masses, densities, smoothing lengths and constraints.
void checkSameReference(HostParticles const& built, HostParticles const& saved,
                        std::string const& file)
{
    auto a = built;
    auto b = saved;
    forEachParticleFieldPair(
        a, b,
        [&](char const* name, auto& va, auto& vb)
        {
            std::string const n = name;
            if (n != "gid" && n != "body" && n != "X" && n != "mass" && n != "rho0" && n != "h" &&
                n != "constraint" && n != "prescribedV")
                return;
            // saved: these rows first (and more after them)
            std::size_t const row = va.span() / std::size_t(std::max(a.numOwned, LocalIndex(1)));
            for (std::size_t k = 0; k < va.span(); ++k)
                if (std::memcmp(va.data() + k, vb.data() + k, sizeof(*va.data())) != 0)
                    throw std::runtime_error(fmt::format(
                        "checkpoint '{}' does not belong to this case: field '{}' of particle {} "
                        "differs from what the case builds (another geometry, material or particle "
                        "file)",
                        file, n, a.gid(k / row)));
        });
}

// SIGINT and SIGTERM while a run is going: the loop finishes its step, writes a checkpoint and
// the summary, and the run ends with 128 + the signal. A second signal acts at once (the default
// action). SIGXFSZ is ignored, so that a file-size limit makes a write fail with EFBIG, which is
// reported, instead of killing the process.
volatile std::sig_atomic_t receivedSignal = 0;

extern "C" void onStopSignal(int sig)
{
    receivedSignal = sig;
    std::signal(sig, SIG_DFL);
}

class SignalGuard
{
  public:
    SignalGuard()
    {
        receivedSignal = 0;
        struct sigaction a = {};
        a.sa_handler = onStopSignal;
        sigemptyset(&a.sa_mask);
        sigaction(SIGINT, &a, &oldInt_);
        sigaction(SIGTERM, &a, &oldTerm_);
        struct sigaction ignore = {};
        ignore.sa_handler = SIG_IGN;
        sigemptyset(&ignore.sa_mask);
        sigaction(SIGXFSZ, &ignore, &oldXfsz_);
    }
    ~SignalGuard()
    {
        sigaction(SIGINT, &oldInt_, nullptr);
        sigaction(SIGTERM, &oldTerm_, nullptr);
        sigaction(SIGXFSZ, &oldXfsz_, nullptr);
    }
    SignalGuard(SignalGuard const&) = delete;
    SignalGuard& operator=(SignalGuard const&) = delete;
    int received() const { return receivedSignal; }

  private:
    struct sigaction oldInt_, oldTerm_, oldXfsz_;
};

// Removes an output folder this run created, unless the run got as far as its first step: a
// run that fails before it leaves nothing behind.
class NewFolderGuard
{
  public:
    explicit NewFolderGuard(std::string dir) : dir_(std::move(dir)), created_(!dir_.empty() && !fs::exists(dir_)) {}
    ~NewFolderGuard()
    {
        if (created_ && !keep_)
        {
            std::error_code ignored;
            fs::remove_all(dir_, ignored);
        }
    }
    NewFolderGuard(NewFolderGuard const&) = delete;
    NewFolderGuard& operator=(NewFolderGuard const&) = delete;
    void keep() { keep_ = true; }

  private:
    std::string dir_;
    bool created_;
    bool keep_ = false;
};

void say(std::ostream& log, std::string const& line)
{
    log << line << std::flush; // line-buffered, also when redirected to a file
}

// The parts of a run's output, each with its role on many ranks (RunRanks): rank 0 writes the
// lines and the small files, every rank takes part in the sums and writes its block of the rows
// of the particle files. Every call that writes is collective.

// timeseries.csv: a row of the energies, momenta and probe values (sums over the ranks) at a
// step, written by rank 0; keeps the energy reference and the largest energy error so far.
class RunTimeSeries
{
  public:
    RunTimeSeries(RunRanks const& ranks, OutputManifest& manifest, std::string const& header, bool resume,
                  long step, double initialEnergy, double maxError)
        : ranks_(ranks), initialEnergy_(initialEnergy), maxError_(maxError), lastStep_(step)
    {
        ranks.onRootAgreed([&] {
            std::string const path = manifest.path(timeseriesFile);
            file_.emplace(resume ? TimeSeriesFile::resume(path, header, step) : TimeSeriesFile::create(path, header));
            manifest.add(timeseriesFile);
        });
    }
    // The row of the solver's step; returns its energy error.
    double write(CaseSolver const& solver, ProbeReader const& probes)
    {
        auto const e = solver.energy();
        auto const m = solver.momentum();
        double const err = energyError(e, initialEnergy_);
        maxError_ = std::max(maxError_, err);
        std::string row = fmt::format(
            "{},{:.12g},{:.6g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.12g},{:.6g}",
            solver.stepCount(), solver.time(), solver.lastDt(), e.kinetic, e.internal, e.viscous, e.hourglass,
            e.contact, e.friction, e.fracture, e.external, e.total(), err);
        for (int d = 0; d < 3; ++d)
            row += fmt::format(",{:.12g}", m.linear[d]);
        for (int d = 0; d < 3; ++d)
            row += fmt::format(",{:.12g}", m.angular[d]);
        for (double v : probes.read(solver))
            row += fmt::format(",{:.12g}", v);
        ranks_.onRootAgreed([&] { file_->append(row); });
        lastStep_ = solver.stepCount();
        return err;
    }
    void flush()
    {
        ranks_.onRootAgreed([&] { file_->flush(); });
    }
    double initialEnergy() const { return initialEnergy_; }
    double maxError() const { return maxError_; }
    long lastStep() const { return lastStep_; }

  private:
    RunRanks const& ranks_;
    std::optional<TimeSeriesFile> file_; // rank 0's
    double initialEnergy_, maxError_;
    long lastStep_;
};

// The particle frames (OutputParticles.hpp): every rank writes its block of the rows; rank 0
// keeps the list of frames and the XDMF index (a restart in place adopts the frames up to its
// step there).
class RunFrames
{
  public:
    RunFrames(RunRanks const& ranks, OutputManifest& manifest, std::vector<std::string> const& fields, bool adopt,
              long step, std::size_t particles)
        : ranks_(ranks), out_(manifest, fields), rows_(ranks.block(particles)), particles_(particles)
    {
        if (ranks.root() && adopt)
            out_.adoptExisting(step);
        // Every rank takes the same branches on it (they write collectively).
        lastStep_ = ranks.fromRoot(out_.frames().empty() ? -1 : out_.frames().back().step);
    }
    void write(CaseSolver const& solver)
    {
        out_.write(block(solver), rows_, solver.stepCount(), solver.time(), ranks_);
        lastStep_ = solver.stepCount();
    }
    // This rank's rows of a particle file: the particles of every rank with global ids in its block.
    Rows rows() const { return rows_; }
    HostParticles block(CaseSolver const& solver) const
    {
        return ranks_.toBlock(ownedOnHost(solver.particles()), particles_);
    }
    long lastStep() const { return lastStep_; } // -1: none
    std::size_t count() const { return out_.frames().size(); } // rank 0's

  private:
    RunRanks const& ranks_;
    ParticleOutput out_;
    Rows rows_;
    std::size_t particles_;
    long lastStep_ = -1;
};

// The checkpoints (Checkpoint.hpp): every rank writes its block of the rows; rank 0 keeps the
// newest `keep`.
class RunCheckpoints
{
  public:
    RunCheckpoints(RunRanks const& ranks, OutputManifest& manifest, int keep, std::string caseFile,
                   std::string physics)
        : ranks_(ranks), manifest_(manifest), keep_(keep), caseFile_(std::move(caseFile)), physics_(std::move(physics))
    {
    }
    void write(CaseSolver const& solver, RunFrames const& frames, RunTimeSeries& series)
    {
        series.flush(); // the rows up to the checkpoint are on disk with it
        Checkpoint ck;
        ck.rows = frames.rows();
        ck.particles = frames.block(solver);
        ck.counters = solver.counters();
        ck.solver = ranks_.toBlock(solver.state(), ck.rows.total);
        ck.extras = {{"initial_energy", series.initialEnergy()}, {"max_energy_error", series.maxError()}};
        ck.caseFile = caseFile_;
        ck.physics = physics_;
        writeCheckpoint(path(solver.stepCount()), ck, ranks_);
        last_ = path(solver.stepCount()); // a failed write throws before: last_ stays complete
        ranks_.onRootAgreed([&] {
            manifest_.add(checkpointName(solver.stepCount()));
            pruneCheckpoints(manifest_, keep_);
        });
    }
    bool wrote(long step) const { return last_ == path(step); }
    std::string const& last() const { return last_; }

  private:
    std::string path(long step) const { return manifest_.path(checkpointName(step)); }
    RunRanks const& ranks_;
    OutputManifest& manifest_;
    int keep_;
    std::string caseFile_, physics_;
    std::string last_;
};

// Progress lines, rank 0's: one line rewritten in place on a terminal, else a line every tenth of
// the run (and every 30 s).
class RunProgress
{
  public:
    RunProgress(bool on, bool terminal, std::ostream& log, double endTime, double startTime)
        : on_(on), terminal_(terminal), log_(log), endTime_(endTime), startTime_(startTime)
    {
    }
    void show(CaseSolver const& solver, double energyError, bool force)
    {
        if (!on_)
            return;
        double const el = wall_.seconds();
        double const frac = std::min(1.0, solver.time() / endTime_);
        double const eta =
            solver.time() > startTime_ ? el / (solver.time() - startTime_) * (endTime_ - solver.time()) : NAN;
        std::string const line = fmt::format("step {} | t {:.4e} s ({:5.1f}%) | dt {:.3e} s | "
                                             "elapsed {} | ETA {} | energy error {:.2e}",
                                             solver.stepCount(), solver.time(), 100 * frac, solver.lastDt(), human(el),
                                             human(eta), energyError);
        if (terminal_)
        {
            if (force || el - lastPrint_ > 0.2)
            {
                std::cout << "\r" << line << "   " << std::flush;
                lastPrint_ = el;
            }
        }
        else if ((force && solver.stepCount() != lastPrintedStep_) || frac >= nextFraction_ || el - lastPrint_ > 30.0)
        {
            say(log_, line + "\n");
            lastPrint_ = el;
            lastPrintedStep_ = solver.stepCount(); // the closing call does not repeat the last line
            while (nextFraction_ <= frac)
                nextFraction_ += 0.1;
        }
    }
    void finish() const
    {
        if (terminal_)
            std::cout << "\n";
    }
    double elapsed() const { return wall_.seconds(); }

  private:
    bool on_, terminal_;
    std::ostream& log_;
    double endTime_, startTime_;
    Kokkos::Timer wall_;
    double lastPrint_ = -1e9;
    long lastPrintedStep_ = -1;
    double nextFraction_ = 0.1;
};
} // namespace

namespace
{
// A restart: the checkpoint's state in the solver, each rank its own rows and its halo's, fetched
// from the ranks whose blocks of the file hold them (collective). Refuses a checkpoint of other
// physics or of other particles. Returns the checkpoint's counters and the runner's scalars.
Checkpoint restoreCheckpoint(std::string const& restartFile, DynamicsCase const& c, std::string const& physics,
                             long n, CaseSolver& solver, RunRanks const& ranks)
{
    auto ck = readCheckpoint(restartFile, ranks); // each rank its block of the rows
    auto const changes = physicsDifferences(ck.physics, physics);
    if (!changes.empty())
    {
        std::string list;
        for (std::size_t k = 0; k < changes.size() && k < 8; ++k)
            list += (k ? "; " : "") + changes[k];
        if (changes.size() > 8)
            list += fmt::format("; and {} more", changes.size() - 8);
        std::string may;
        for (auto const& k : restartMayChange())
            may += (may.empty() ? "" : ", ") + k;
        throw std::runtime_error(fmt::format(
            "checkpoint '{}' was written for other physics than '{}' sets: {}. A restart may "
            "change only {}; run the changed case from the start (without --restart)",
            restartFile, c.file, list, may));
    }
    if (long(ck.rows.total) != n)
        throw std::runtime_error(fmt::format("checkpoint '{}' holds {} particles, the case builds {}", restartFile,
                                             ck.rows.total, n));
    // Every rank its own rows and its halo's, from the ranks whose blocks hold them; its owned
    // rows are compared with what it built.
    auto const& built = std::as_const(solver).particles();
    std::size_t const rowsHere =
        std::size_t(built.numOwned + (ranks.many() ? solver.ranks().halo().particles : 0));
    auto const gid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), built.gid);
    std::vector<GlobalId> const wanted(gid.data(), gid.data() + rowsHere);
    auto const saved = ranks.fetch(ck.particles, ck.rows, wanted);
    std::string refused;
    try
    {
        checkSameReference(ownedOnHost(built), saved, restartFile);
    }
    catch (std::exception const& e)
    {
        refused = e.what();
    }
    refused = ranks.firstError(refused);
    if (!refused.empty())
        throw std::runtime_error(refused);
    restoreRows(saved, solver.particles());
    std::vector<long> state(wanted.begin(), wanted.end());
    std::sort(state.begin(), state.end());
    auto const savedState = ranks.fetch(ck.solver, ck.rows, state);
    solver.restoreCounters(ck.counters);
    try
    {
        solver.restoreState(savedState);
    }
    catch (std::exception const& e)
    {
        throw std::runtime_error("checkpoint '" + restartFile + "': " + e.what());
    }
    ck.particles = HostParticles(); // the rows are in the solver now
    ck.solver = SolverState();
    return ck;
}
} // namespace

namespace
{
// summary.json of a finished (or stopped) run: rank 0's.
void writeRunSummary(std::string const& dir, DynamicsCase const& c, RunSummary const& summary, long n,
                     std::string const& restartFile, EnergyBalance const& finalEnergy, CaseSolver const& solver,
                     int ranks, std::size_t frames)
{
    nlohmann::json j;
    j["case"] = fs::absolute(c.file).string();
    j["status"] = summary.status;
    j["exit_code"] = summary.exitCode;
    if (!summary.message.empty())
        j["message"] = summary.message;
    j["dimension"] = c.dim;
    j["particles"] = n;
    j["bodies"] = nlohmann::json::array();
    for (auto const& b : c.bodies)
        j["bodies"].push_back(b.name);
    j["steps"] = summary.steps;
    j["steps_this_run"] = summary.stepsThisRun;
    j["restarted_from"] = restartFile;
    j["final_time"] = summary.finalTime;
    j["end_time"] = c.endTime;
    j["wall_time_s"] = summary.wallTime;
    j["particle_steps_per_second"] = summary.particleStepsPerSecond;
    j["energy_error"] = summary.energyError;
    j["max_energy_error"] = summary.maxEnergyError;
    j["energy_error_definition"] =
        "|E - E0| / max(|E0|, kinetic + internal, |external work|), E = kinetic + "
        "internal + hourglass + contact + friction + fracture - external";
    {
        auto const& e = finalEnergy; // the final terms of the balance [J]
        j["energy"] = {{"kinetic", e.kinetic},     {"internal", e.internal}, {"hourglass", e.hourglass},
                       {"contact", e.contact},     {"friction", e.friction}, {"fracture", e.fracture},
                       {"external", e.external}};
    }
    j["threads"] = Kokkos::DefaultExecutionSpace().concurrency();
    j["ranks"] = ranks;
    j["execution_space"] = Kokkos::DefaultExecutionSpace::name();
    j["output_frames"] = frames;
    if (c.contact.present)
        j["contact"] = c.contact.enabled ? "particle_to_particle" : "disabled";
    auto const& tm = solver.timers();
    // The reference build always; the phases only when they were timed (fenced: slower).
    j["timers_s"] = {{"neighbors", tm.neighbors}};
    if (solver.settings().timePhases)
        j["timers_s"].update({{"kick_drift", tm.kickDrift}, {"kinematics_stress", tm.kinematicsStress},
                              {"force_kick", tm.forceKick}, {"contact", tm.contact}, {"ghosts", tm.ghosts},
                              {"pair_breaking", tm.pairBreaking}});
    writeFileAtomically((fs::path(dir) / "summary.json").string(), j.dump(2) + "\n");
}
} // namespace

namespace
{
// The particles of a run: all of them on one rank; on many (under mpirun), each rank its part and
// what lies near it (tlsph/RankParticles.hpp). The one place where the set-up differs by ranks.
class RunParticles
{
  public:
    RunParticles(DynamicsCase const& c, MemoryLimit const& limit, RunRanks const& ranks)
        : whole_{ParticleBuilder(c.dim), 0, {}}
    {
#ifdef TLSPH_HAVE_MPI
        if (ranks.many())
        {
            near_ = rankCaseParticles(c, limit, ranks);
            return;
        }
#endif
        whole_ = buildWholeCase(c, limit);
    }
    std::vector<ProbeSelection> const& probes(RunRanks const& ranks) const
    {
#ifdef TLSPH_HAVE_MPI
        if (ranks.many())
            return near_.probes;
#endif
        (void)ranks;
        return whole_.probes;
    }
    // The solver of this rank's particles, which it takes over (a set-up error at its body's key).
    CaseSolver solver(DynamicsCase const& c, RunRanks const& ranks)
    {
        return solverOf(c,
                        [&]()
                        {
#ifdef TLSPH_HAVE_MPI
                            if (ranks.many()) // each rank its part of the particles and its halo
                            {
                                auto const part = rankParticles<DeviceMemory>(near_.particles, near_.part,
                                                                              solverSettings(c), ranks.comm());
                                near_.particles = ParticleSet<Kokkos::HostSpace>(); // the solver holds its copy
                                return CaseSolver(part.particles, bodyModels(c), solverSettings(c), part.halo);
                            }
#endif
                            (void)ranks;
                            auto const all = whole_.particles.build<DeviceMemory>();
                            whole_.particles = ParticleBuilder(c.dim);
                            return CaseSolver(all, bodyModels(c), solverSettings(c));
                        });
    }
    // Many ranks: the line that says how the particles were shared (collective); one rank: "".
    std::string sharing(CaseSolver const& solver, RunRanks const& ranks, long n) const
    {
        if (!ranks.many())
            return {};
        long const owned = solver.particles().numOwned;
        long const halo = solver.particles().numGhost;
        long mostHeld = 0;
#ifdef TLSPH_HAVE_MPI
        mostHeld = long(near_.mostHeld);
#endif
        // What each rank built: a share of the particles for the cuts, then its part and a 4 h layer.
        long const held = long(ranks.max(double(mostHeld))), most = long(ranks.max(double(owned)));
        long const fewest = -long(ranks.max(-double(owned))), widest = long(ranks.max(double(halo)));
        return fmt::format("{} ranks: {} to {} particles each, halo and mirror particles at most {}; no rank "
                           "built more than {} of the {} particles\n",
                           ranks.size(), fewest, most, widest, held, n);
    }

  private:
    CaseParticles whole_;
#ifdef TLSPH_HAVE_MPI
    RankCaseParticles near_;
#endif
};

// Where a run reads its restart from and writes its outputs.
struct RunFolder
{
    std::string restartFile;      // empty: a new run
    std::string dir;              // the output folder
    bool continueInPlace = false; // a restart that writes on in its checkpoint's folder
};

RunFolder runFolder(RunOptions const& options, RunRanks const& ranks, std::ostream& log)
{
    RunFolder f;
    if (!options.restart.empty())
    {
        if (fs::is_directory(options.restart))
        {
            std::vector<std::string> skipped;
            f.restartFile = latestCheckpoint(options.restart, &skipped, ranks);
            for (auto const& sk : skipped)
                say(log, "restart: skipping " + sk + "\n");
            if (f.restartFile.empty())
                throw std::runtime_error("no complete checkpoint in '" + options.restart + "'");
        }
        else
            f.restartFile = options.restart;
    }
    f.dir = options.output;
    if (f.dir.empty())
        f.dir = f.restartFile.empty() ? "output" : fs::absolute(f.restartFile).parent_path().string();
    f.continueInPlace = !f.restartFile.empty() && fs::exists(f.dir) &&
                        fs::equivalent(fs::absolute(f.dir), fs::absolute(f.restartFile).parent_path());
    if (!f.continueInPlace)
        checkOutputDirectory(f.dir, options.overwrite);
    return f;
}

// Rank 0: the output folder made ready (a new one emptied of tlsph's files, or a continued one
// rid of the checkpoints after the restart step).
void prepareFolder(RunFolder const& folder, OutputManifest& manifest, long restartStep, bool overwrite,
                   std::ostream& log)
{
    if (folder.continueInPlace)
    {
        // Checkpoints after the restart step belong to the abandoned continuation: the rerun
        // writes them again (and the rotation must not keep them instead of the new ones).
        std::vector<std::string> later;
        for (auto const& name : listedCheckpoints(manifest))
            if (stepInName(name, "checkpoint_", ".h5") > restartStep)
            {
                later.push_back(name);
                say(log, "restart: removed " + manifest.path(name) + " (after the restart step)\n");
            }
        manifest.remove(later);
    }
    else
        for (auto const& f : prepareOutputDirectory(manifest, overwrite))
            say(log, fmt::format("note: '{}' in the output folder was not written by tlsph and stays\n", f));
}

// probes.json: each probe's name, quantity and kind, and for the plots its expected value and the
// arrival time of the P wave from the point it names.
void writeProbesFile(OutputManifest& manifest, DynamicsCase const& c, std::vector<ProbeSelection> const& selections)
{
    nlohmann::json pj = nlohmann::json::array();
    for (std::size_t k = 0; k < c.probes.size(); ++k)
    {
        auto const& p = c.probes[k];
        nlohmann::json j = {{"name", p.name}, {"quantity", p.quantity}};
        j["kind"] = p.atPoint ? "nearest particle" : "region average";
        if (p.expected)
            j["expected"] = *p.expected;
        if (p.arrivalFrom)
        {
            Point3 at = p.point;
            if (!p.atPoint)
                for (int d = 0; d < 3; ++d)
                    at[d] = 0.5 * (std::max(p.region.lo[d], -1e300) + std::min(p.region.hi[d], 1e300));
            double dist2 = 0.0;
            for (int d = 0; d < c.dim; ++d)
                dist2 += (at[d] - (*p.arrivalFrom)[d]) * (at[d] - (*p.arrivalFrom)[d]);
            int const b = selections[k].firstBody;
            double const cp = pWaveSpeed(c.bodies[b].model);
            j["arrival_time"] = std::sqrt(dist2) / cp;
            j["wave_speed"] = cp;
        }
        pj.push_back(j);
    }
    writeFileAtomically(manifest.path("probes.json"), pj.dump(2) + "\n");
    manifest.add("probes.json");
}

// The message of a step that went wrong: what, where (particle, body, rank) and the last good output.
std::string instabilityMessage(StepStatus const& st, DynamicsCase const& c, long lastGoodStep)
{
    std::string const bodyName = st.body >= 0 && st.body < int(c.bodies.size()) ? c.bodies[st.body].name : "?";
    std::string what;
    switch (st.code)
    {
    case StepStatus::NotFinite:
        what = "NaN or Inf in the state";
        break;
    case StepStatus::InvertedParticle:
        what = fmt::format("inverted particle (det F = {:.4g})", st.value);
        break;
    case StepStatus::TimeStepCollapse:
        what = fmt::format("time step collapsed to {:.4g} s", st.value);
        break;
    default:
        what = st.describe();
    }
    return fmt::format("run went unstable at step {} (t = {:.6g} s): {}, particle {} (global id {}{}) "
                       "of body {} '{}'; the last good output is step {}",
                       st.step, st.time, what, st.particle, st.gid, st.rank >= 0 ? fmt::format(", rank {}", st.rank) : "",
                       st.body, bodyName, lastGoodStep);
}

// What a run writes as it steps.
struct RunWriters
{
    ProbeReader& probes;
    RunFrames& frames;
    RunTimeSeries& series;
    RunCheckpoints& checkpoints;
    RunProgress& progress;
};

// The loop: steps the solver to the case's end (or its step limit, a signal, an unstable step),
// writing the time series, the frames and the checkpoints at their intervals, then the final
// ones. Sets the summary's status, message and exit code; returns false for a simulated kill
// (options.abortAfterSteps), which writes nothing more.
bool stepToEnd(DynamicsCase const& c, RunOptions const& options, RunRanks const& ranks, SignalGuard const& signals,
               RunFolder const& folder, CaseSolver& solver, RunWriters& w, RunSummary& summary)
{
    // The interval an instant falls in, as a double: t / interval above 2^63 (an interval of
    // 1e-300) overflowed a long, and no frame after the first was written; in double every step
    // falls in a new interval, so a tiny interval writes every step.
    auto index = [](double t, double interval) { return interval > 0.0 ? std::floor(t / interval) : 0.0; };
    double lastOutput = index(solver.time(), c.output.interval);
    double lastRow = index(solver.time(), c.output.timeseriesInterval);
    double lastErr = 0.0;
    long const stepStart = solver.stepCount();
    summary.status = "finished";
    try
    {
        while (solver.time() < c.endTime && solver.stepCount() < c.maxSteps)
        {
            if (options.abortAfterSteps >= 0 && solver.stepCount() - stepStart >= options.abortAfterSteps)
            {
                w.series.flush();
                summary.status = "aborted";
                summary.steps = solver.stepCount();
                summary.outputDirectory = folder.dir;
                return false; // a simulated kill: nothing else is written
            }
            StepStatus const st = solver.step();
            if (!st.ok())
            {
                summary.status = "unstable";
                summary.message = instabilityMessage(st, c, w.frames.lastStep());
                summary.exitCode = 2;
                break;
            }
            long const step = solver.stepCount();
            if (c.output.timeseriesInterval <= 0.0 || index(solver.time(), c.output.timeseriesInterval) > lastRow)
            {
                lastErr = w.series.write(solver, w.probes);
                lastRow = index(solver.time(), c.output.timeseriesInterval);
            }
            if (index(solver.time(), c.output.interval) > lastOutput)
            {
                w.frames.write(solver);
                lastOutput = index(solver.time(), c.output.interval);
            }
            if (c.checkpoint.interval > 0 && step % c.checkpoint.interval == 0)
                w.checkpoints.write(solver, w.frames, w.series);
            w.progress.show(solver, lastErr, false);
            // mpirun forwards a signal to every rank, not at the same instant: they agree on it.
            int const sig = ranks.many() ? ranks.max(signals.received()) : signals.received();
            if (sig != 0)
            {
                summary.status = "interrupted";
                summary.exitCode = 128 + sig;
                summary.message = fmt::format("interrupted by {} at step {} (t = {:.6g} s)",
                                              sig == SIGINT ? "SIGINT" : "SIGTERM", step, solver.time());
                break;
            }
        }
        if (summary.status != "unstable")
        {
            if (summary.status == "finished" && solver.time() < c.endTime)
                summary.status = "max_steps";
            if (w.series.lastStep() != solver.stepCount())
                lastErr = w.series.write(solver, w.probes);
            if (w.frames.lastStep() != solver.stepCount())
                w.frames.write(solver);
            if (!w.checkpoints.wrote(solver.stepCount()))
                w.checkpoints.write(solver, w.frames, w.series);
            if (summary.status == "interrupted")
                summary.message += fmt::format("; wrote {}; resume with: tlsph run {} --restart {}",
                                               w.checkpoints.last(), c.file, folder.dir);
        }
        w.series.flush();
    }
    catch (IoError const& e)
    {
        // A write that failed (a full disk, a file-size limit, a folder made read-only): the run
        // stops at once. Every file with its final name is whole (each is written under a
        // temporary name, the time series cut back to its last complete row).
        summary.status = "write_failed";
        summary.exitCode = 1;
        std::string const last = !w.checkpoints.last().empty() ? w.checkpoints.last()
                                 : !folder.restartFile.empty() ? folder.restartFile
                                                               : std::string("none");
        summary.message = fmt::format("{}; the last complete checkpoint is {}", e.what(), last);
    }
    w.progress.show(solver, lastErr, true);
    w.progress.finish();
    summary.stepsThisRun = solver.stepCount() - stepStart;
    return true;
}

// The end of a run: the summary's numbers (collective), and on rank 0 summary.json, the closing
// line and the plot of the time series.
void finishRun(DynamicsCase const& c, RunOptions const& options, RunRanks const& ranks, RunFolder const& folder,
               CaseSolver const& solver, RunWriters const& w, OutputManifest& manifest, long n, std::ostream& log,
               RunSummary& summary)
{
    double const elapsed = w.progress.elapsed();
    summary.particles = n;
    summary.steps = solver.stepCount();
    summary.finalTime = solver.time();
    summary.wallTime = elapsed;
    summary.particleStepsPerSecond = elapsed > 0 ? double(n) * summary.stepsThisRun / elapsed : 0.0;
    auto const finalEnergy = solver.energy(); // a collective call
    summary.energyError = energyError(finalEnergy, w.series.initialEnergy());
    summary.maxEnergyError = std::max(w.series.maxError(), summary.energyError);
    summary.outputDirectory = folder.dir;
    if (!ranks.root())
        return;
    try
    {
        writeRunSummary(folder.dir, c, summary, n, folder.restartFile, finalEnergy, solver, ranks.size(),
                        w.frames.count());
        manifest.add("summary.json");
    }
    catch (IoError const& e)
    {
        if (summary.status != "write_failed")
            throw;
        summary.message += fmt::format("; no summary.json either: {}", e.what());
    }
    say(log, fmt::format("{}: {} steps ({} this run) to t = {:.6g} s in {} ({:.3g} particle-steps/s), energy error "
                         "{:.2e} (max {:.2e})\n",
                         summary.status, summary.steps, summary.stepsThisRun, summary.finalTime, human(elapsed),
                         summary.particleStepsPerSecond, summary.energyError, summary.maxEnergyError));
    if (c.output.plot && options.plot && summary.status != "interrupted" && summary.status != "write_failed")
        say(log, plotTimeSeries(manifest) + "\n");
}
} // namespace

RunSummary runDynamicsCase(CaseNode const& root, RunOptions const& options)
{
    // Under mpirun every rank runs this: rank 0 writes the files and the lines (RunRanks).
    RunRanks const ranks(options.alone);
    std::ostream silent(nullptr);
    std::ostream& log = !ranks.root() ? silent : options.log ? *options.log : std::cout;
    SignalGuard signals; // from the start: a signal during the setup stops after the first step
    auto const c = parseDynamicsCase(root);
    RunParticles particles(c, memoryLimit(options.maxMemory), ranks);
    RunFolder const folder = runFolder(options, ranks, log);

    // Everything that can refuse the case happens before the output folder is touched.
    CaseSolver solver = particles.solver(c, ranks);
    solver.setPhaseTiming(options.phaseTimers);
    auto const& probeSelections = particles.probes(ranks);
    ProbeReader probes(c, probeSelections, solver, ranks);
    long const n = ranks.sum(long(std::as_const(solver).particles().numOwned));
    std::string const physics = casePhysics(root, c);
    double e0 = solver.energy().total();
    double maxError = 0.0;
    if (folder.restartFile.empty())
        checkInitialTimeStep(c, solver, ranks);
    else
    {
        auto const ck = restoreCheckpoint(folder.restartFile, c, physics, n, solver, ranks);
        e0 = ck.extras.count("initial_energy") ? ck.extras.at("initial_energy") : e0;
        maxError = ck.extras.count("max_energy_error") ? ck.extras.at("max_energy_error") : 0.0;
        say(log, fmt::format("restart from {} (step {}, t = {:.6g} s)\n", folder.restartFile, ck.counters.step,
                             ck.counters.time));
    }

    // Rank 0 makes, prepares and keeps the folder (the other ranks' guards hold no folder).
    NewFolderGuard folderGuard(ranks.root() ? folder.dir : std::string());
    OutputManifest manifest(folder.dir); // rank 0's is the one kept
    ranks.onRootAgreed([&] { prepareFolder(folder, manifest, solver.stepCount(), options.overwrite, log); });
    RunFrames frames(ranks, manifest, c.output.fields, folder.continueInPlace, solver.stepCount(), std::size_t(n));
    RunTimeSeries series(ranks, manifest, csvHeader(c), folder.continueInPlace, solver.stepCount(), e0, maxError);
    RunCheckpoints checkpoints(ranks, manifest, c.checkpoint.keep, fs::absolute(c.file).string(), physics);
    ranks.onRootAgreed([&] { writeProbesFile(manifest, c, probeSelections); });
    if (folder.restartFile.empty())
    {
        series.write(solver, probes);
        frames.write(solver);
    }
    series.flush();
    folderGuard.keep();
    say(log, fmt::format("{}: {} bod{}, {} particles, {}D; output in {}\n", c.file, c.bodies.size(),
                         c.bodies.size() == 1 ? "y" : "ies", n, c.dim, folder.dir));
    if (std::string const sharing = particles.sharing(solver, ranks, n); !sharing.empty()) // collective
        say(log, sharing);

    // Under mpirun a rank's stdout is a terminal of Open MPI's even when mpirun's own is a file: the
    // line-per-tenth form there.
    bool const terminal = !ranks.many() && options.progress && isatty(fileno(stdout)) && options.log == nullptr;
    RunProgress progress(options.progress && ranks.root(), terminal, log, c.endTime, solver.time());
    RunWriters writers{probes, frames, series, checkpoints, progress};
    RunSummary summary;
    if (stepToEnd(c, options, ranks, signals, folder, solver, writers, summary))
        finishRun(c, options, ranks, folder, solver, writers, manifest, n, log, summary);
    return summary;
}

std::string checkDynamicsCase(CaseNode const& root, double maxMemory,
                              std::string const& writeParticles, int ranks)
{
    auto const c = parseDynamicsCase(root);
    auto const pb = buildParticles(c, memoryLimit(maxMemory));
    std::vector<long> perBody(c.bodies.size(), 0), constrained(c.bodies.size(), 0);
    for (std::size_t i = 0; i < pb.size(); ++i)
    {
        ++perBody[pb.body[i]];
        constrained[pb.body[i]] += pb.constraint[i] != 0;
    }
    std::string out = fmt::format("{}: dynamics, {}D, {} bod{}\n", c.file, c.dim, c.bodies.size(),
                                  c.bodies.size() == 1 ? "y" : "ies");
    for (std::size_t b = 0; b < c.bodies.size(); ++b)
    {
        auto const& body = c.bodies[b];
        double mass = 0.0;
        for (std::size_t i = 0; i < pb.size(); ++i)
            if (pb.body[i] == int(b))
                mass += pb.mass[i];
        out += fmt::format(
            "  body '{}': {} of {} particles (spacing {:.4g} m, h = {} dx), material '{}' ({}, {} "
            "EOS), P-wave speed {:.5g} m/s, mass {:.5g} kg{}, {} constrained\n",
            body.name, body.shape, perBody[b], body.spacing, body.hFactor,
            body.materialParameters.name, body.materialParameters.strength,
            body.materialParameters.eos, pWaveSpeed(body.model), mass,
            c.dim == 3   ? ""
            : c.dim == 2 ? " per m"
                         : " per m^2",
            constrained[b]);
    }
    CaseSolver solver =
        solverOf(c, [&] { return CaseSolver(pb.build<DeviceMemory>(), bodyModels(c), solverSettings(c)); });
    checkInitialTimeStep(c, solver);
    std::string written;
    if (!writeParticles.empty())
    {
        OutputManifest manifest(writeParticles);
        prepareOutputDirectory(manifest, false);
        ParticleOutput frame(manifest, c.output.fields);
        frame.write(hostCopyInGidOrder(std::as_const(solver).particles()), 0, 0.0);
        written = fmt::format("  initial particles: {}/particles_000000000.h5 and particles.xdmf; {}\n",
                              writeParticles, plotParticles(manifest, c));
    }
    auto const hostList = hostCopy(solver.referenceList());
    auto const rows = hostList.rows();
    long const n = std::as_const(solver).particles().numOwned;
    long minN = 1L << 40, maxN = 0, pairs = 0;
    for (long i = 0; i < n; ++i)
    {
        long const k = rows.count(tlsph::LocalIndex(i));
        minN = std::min(minN, k);
        maxN = std::max(maxN, k);
        pairs += k;
    }
    std::string partitions;
    if (ranks > 1)
    {
        // The reference configuration over `ranks` parts, both ways (tlsph/Decomposition.hpp).
        auto const list = hostCopy(solver.referenceList());
        auto const X = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), std::as_const(solver).particles().X);
        auto const source =
            Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), std::as_const(solver).ghosts().source);
        std::vector<std::array<double, 3>> position(static_cast<std::size_t>(n));
        std::vector<double> weight(static_cast<std::size_t>(n));
        for (long i = 0; i < n; ++i)
        {
            position[std::size_t(i)] = {X(i, 0), X(i, 1), X(i, 2)};
            weight[std::size_t(i)] = double(rows.count(tlsph::LocalIndex(i)));
        }
        std::vector<int> const ghostSource(source.data(), source.data() + source.extent(0));
        if (long(ranks) > n)
            throw std::invalid_argument(fmt::format("{}: --ranks {} is more ranks than the case's {} particles",
                                                    c.file, ranks, n));
        // The bisection a run makes (CaseParticles.hpp: by the pairs of each row, ties by global
        // id), and Morton ranges.
        auto const gidView = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), std::as_const(solver).particles().gid);
        std::vector<GlobalId> const gid(gidView.data(), gidView.data() + n);
        for (auto const method : {PartitionMethod::MortonRanges, PartitionMethod::CoordinateBisection})
        {
            auto const part = partitionParticles(position, weight, ranks, c.dim, method, gid);
            auto halos = partHalos(part, ranks, list, ghostSource);
            for (int r = 0; r < ranks; ++r) // what a run holds: the halo's second layer too
            {
                auto const layout = rankLayout(part, r, list, ghostSource, 2);
                halos[std::size_t(r)].solverHalo = long(layout.gid.size()) - long(layout.numOwned);
            }
            partitions += describePartition(halos, method);
        }
    }
    double const dt = solver.stableTimeStep();
    double const steps = std::min(double(c.maxSteps), std::ceil(c.endTime / dt));
    // Time a few steps on this throwaway solver.
    int const timed = 3;
    Kokkos::Timer t;
    for (int k = 0; k < timed; ++k)
        if (!solver.step().ok())
            break;
    double const perStep = t.seconds() / timed;
    // Memory: what this solver allocated, and the runner's host copies of the particles.
    long const ghosts = std::as_const(solver).particles().numGhost;
    double const memory = solver.allocatedBytes() + hostCopyBytesPerParticle(c.dim) * double(n + ghosts);
    double frameBytes = double(n) * (8 + 4 + 24);
    for (auto const& f : c.output.fields)
        frameBytes +=
            double(n) * (f == "stress" || f == "pk1_stress" || f == "deformation_gradient" ? 72
                         : (f == "velocity" || f == "displacement" || f == "acceleration" ||
                            f == "reference_position")
                             ? 24
                             : 8);
    // At most one frame a step (and the first), whatever the interval.
    double const nFrames = std::min(std::floor(c.endTime / c.output.interval), std::ceil(steps)) + 1.0;
    out += fmt::format("  particles: {}, {} boundary condition(s), {} probe(s)\n", n,
                       c.boundaries.size(), c.probes.size());
    if (ghosts > 0)
        out += fmt::format("  mirror particles of the symmetry planes: {}\n", ghosts);
    out += fmt::format("  neighbours per particle (self included): mean {:.1f}, min {}, max {}\n",
                       double(pairs) / double(n), minN, maxN);
    out += fmt::format(
        "  time step at t = 0: {:.4g} s (CFL {}); end time {:.4g} s: about {:.0f} steps{}\n", dt,
        c.cfl, c.endTime, steps, steps >= double(c.maxSteps) ? " (capped by max_steps)" : "");
    out += fmt::format(
        "  estimated run time: {} on {} thread(s) ({:.3g} s per step, from {} timed steps)\n",
        human(perStep * steps), Kokkos::DefaultExecutionSpace().concurrency(), perStep, timed);
    out += fmt::format(
        "  memory: {} for the solver state and the host's copies; output: {:.0f} frames of {} ({} in all)\n",
        bytes(memory), nFrames, bytes(frameBytes), bytes(frameBytes * nFrames));
    if (c.contact.present)
        out += c.contact.enabled ? "  contact: particle_to_particle penalty\n"
                                 : "  contact: disabled\n";
    out += partitions;
    out += written;
    out += "OK\n";
    return out;
}
} // namespace tlsph
