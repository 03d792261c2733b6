// Perf harness: TL-SPH steps of a 3D elastic block as the particle count grows.
//
//   tlsph_perf [--particles N[,N...]] [--steps S] [--repeat R] [--threads T] [--peer]
//              [--gradient stored|recomputed] [--slice-width C] [--pair-loops packed|scalar]
//              [--order cells|morton|lattice] [--contact] [--mesh-fill TRIANGLES,PARTICLES]
//   mpirun -np R tlsph_perf [--particles N[,N...]] ...   (the step on R ranks, one line per rank)
//
// --mesh-fill: the time to fill a closed triangle mesh (a UV sphere of about TRIANGLES
// triangles) with about PARTICLES particles (shape: mesh), and to check the mesh.
//
// --contact: instead, the contact search frequency on a plate impact (a 16 x 16 x 4 steel flyer
// at 200 m/s on a 26 x 26 x 6 aluminium target, 5080 particles, 3D): search every step against
// a Verlet skin of 0.1, 0.25 and 0.5 dx, with the time per step of each part.
//
// --repeat R: each size measured R times from the same start, on a solver set up anew each time;
// the CSV line takes the fastest pass, a comment line lists every pass and the median.
//
// --pair-loops scalar: the portable pair loops on the host too, for comparison with the packed
// ones (tlsph/step/PackedPairSums.hpp), which the stored 3D step takes by default.
//
// For each N: a cubic lattice block of about N particles (spacing dx = 1 mm, h = 1.2 dx, cubic
// spline, Method B correction, variational momentum), S time steps after one warm-up step.
// With KOKKOS_PROFILE_LIBRARY (Kokkos 3) or KOKKOS_TOOLS_LIBS (4, 5) naming
// perf/libtlsph_kokkos_counters.so (perf/counters), the launches, fences, allocations and
// copies per step of the timed steps go to stderr.
// Prints one CSV line per N:
//   particles,neighbours_per_particle,steps,seconds,particle_steps_per_second,interactions_per_second
// then a per-kernel breakdown, the memory per particle, and the bandwidth the step reaches
// against a STREAM-like triad measured on the same execution space.
#include "MeshFill.hpp"
#include "CaseBuild.hpp"
#include "OutputHdf5.hpp"
#include "RunRanks.hpp"

#include <tlsph/BatchedLUInverse.hpp>
#include <tlsph/KokkosCompat.hpp>
#include <tlsph/Lattice.hpp>
#ifdef TLSPH_HAVE_MPI
#include <tlsph/RankParticles.hpp>
#include <mpi.h>
#endif
#include <tlsph/ParticleBuilder.hpp>
#include <tlsph/Solver.hpp>
#include <tlsph/materials/MaterialParameters.hpp>

#include <Kokkos_Core.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#if defined(KOKKOS_ENABLE_OPENMP)
#include <omp.h>
#endif

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace
{
using ExecSpace = Kokkos::DefaultExecutionSpace;
using MemSpace = ExecSpace::memory_space;

// Triad a = b + s c over n doubles: GB/s moved (3 x 8 bytes per element).
double triadBandwidth(long n)
{
    Kokkos::View<double*, MemSpace> a("tlsph::perf::a", n), b("tlsph::perf::b", n), c("tlsph::perf::c", n);
    Kokkos::deep_copy(b, 1.0);
    Kokkos::deep_copy(c, 2.0);
    double best = 0.0;
    for (int rep = 0; rep < 5; ++rep)
    {
        ExecSpace().fence();
        Kokkos::Timer t;
        Kokkos::parallel_for(
            "tlsph::perf::triad", Kokkos::RangePolicy<ExecSpace>(0, n),
            KOKKOS_LAMBDA(long i) { a(i) = b(i) + 0.5 * c(i); });
        ExecSpace().fence();
        best = std::max(best, 24.0 * n / t.seconds() / 1e9);
    }
    return best;
}

// The round trip of one cache line between the first two threads of Kokkos' OpenMP backend, in
// ns: the same OpenMP runtime and binding as the step's kernels, up to 200,000 trips of an atomic
// counter (at most about half a second: threads that share one CPU hand over at the scheduler's
// pace). Cores that share a cache answer in about 100 ns, cores on two dies in 300 ns or more; on
// a virtual machine whose vCPUs move between such placements this tells which one a run got
// (perf/LOG.md). Negative where there is no second host thread or CPU.
double coreRoundTripNs()
{
#if defined(KOKKOS_ENABLE_OPENMP)
    if (!std::is_same<Kokkos::DefaultHostExecutionSpace, Kokkos::OpenMP>::value ||
        tlsph::concurrency(Kokkos::DefaultHostExecutionSpace()) < 2 || std::thread::hardware_concurrency() < 2)
        return -1.0;
    constexpr int maxTrips = 200000;
    constexpr int stop = -1;
    alignas(64) std::atomic<int> turn{0}; // thread 0 sets 2k + 1, thread 1 answers 2k + 2
    double seconds = -1.0;
    int trips = 0;
#pragma omp parallel num_threads(2)
    {
        if (omp_get_thread_num() == 1)
        {
            for (int k = 0;; ++k)
            {
                int t = 0;
                while ((t = turn.load(std::memory_order_acquire)) != 2 * k + 1 && t != stop)
                {
                }
                if (t == stop)
                    break;
                turn.store(2 * k + 2, std::memory_order_release);
            }
        }
        else if (omp_get_num_threads() >= 2) // the runtime may give fewer threads than asked
        {
            Kokkos::Timer timer;
            while (trips < maxTrips && (trips % 64 != 0 || timer.seconds() < 0.5))
            {
                turn.store(2 * trips + 1, std::memory_order_release);
                while (turn.load(std::memory_order_acquire) != 2 * trips + 2)
                {
                }
                ++trips;
            }
            seconds = timer.seconds();
            turn.store(stop, std::memory_order_release);
        }
    }
    return trips > 0 ? seconds * 1e9 / trips : -1.0;
#else
    return -1.0;
#endif
}

template <class View>
double bytes(View const& v)
{
    return double(v.span()) * sizeof(typename View::value_type);
}

// The two problems: an elastic steel block with a gentle velocity field (no hourglass control),
// or the peer benchmark (perf/in.cube, LAMMPS smd/tlsph): copper, elastic-perfectly plastic at
// 90 MPa, linear EOS, linear bulk viscosity 1, hourglass control 10, a linear velocity field of
// 50 m/s across the block, CFL 0.1.
enum class Problem
{
    Elastic,
    Peer
};

struct PerfProblem
{
    tlsph::ParticleBuilder pb{3};
    tlsph::BodyModel body;
    tlsph::SolverSettings settings;
};

// A cubic lattice block of about `target` particles (spacing 1 mm, h = 1.2 dx).
// The data layout and the loops: the pair list's slice width (0: automatic), whether the host
// takes the packed pair sums (tlsph/step/PackedPairSums.hpp) where they apply, and the order the
// particles are stored in: by cells, x fastest (what every case gets: tlsph/SpaceFillingCurve.hpp),
// along a Morton curve, or as the lattice was listed (x fastest, the cells' order by another road).
enum class ParticleOrder
{
    Cells,
    Morton,
    Lattice
};

struct Layout
{
    int sliceWidth = 0;
    bool packed = true;
    ParticleOrder order = ParticleOrder::Cells;
};

template <class MemorySpace>
tlsph::ParticleSet<MemorySpace> buildParticles(tlsph::ParticleBuilder const& pb, ParticleOrder order)
{
    if (order == ParticleOrder::Morton)
        return pb.buildInOrder<MemorySpace>(tlsph::mortonOrder(pb.X));
    return pb.build<MemorySpace>(order == ParticleOrder::Cells);
}

PerfProblem perfProblem(long target, tlsph::PairGradientSource source, Problem problem, Layout layout)
{
    PerfProblem out;
    int const m = std::max(2, int(std::lround(std::cbrt(double(target)))));
    double const dx = 1e-3;
    bool const peer = problem == Problem::Peer;
    double const rho = peer ? 8960.0 : 7850.0;
    auto& pb = out.pb;
    pb.addBody(tlsph::latticeBox(3, {0, 0, 0}, {m * dx, m * dx, m * dx}, dx), 0, dx, rho, 1.2);
    tlsph::MaterialParameters mp;
    mp.name = peer ? "peer_copper" : "perf_steel";
    mp.strength = peer ? "elastic_perfectly_plastic" : "elastic";
    mp.eos = "linear";
    mp.values = {{"density", rho}, {"youngs_modulus", peer ? 124e9 : 200e9}, {"poisson_ratio", peer ? 0.34 : 0.3}};
    if (peer)
        mp.values["yield_stress"] = 90e6;
    auto& body = out.body;
    body.material = tlsph::makeMaterial(mp);
    body.spacing = dx;
    if (peer)
    {
        body.viscosityLinear = 1.0;
        body.viscosityQuadratic = 0.0;
        body.hourglass = 10.0;
    }
    for (std::size_t i = 0; i < pb.size(); ++i)
        pb.v[i] = peer ? std::array<double, 3>{50.0 * (pb.X[i][0] / (m * dx) - 0.5), 0.0, 0.0}
                       : std::array<double, 3>{1.0 * std::sin(pb.X[i][1] / (m * dx) * M_PI), 0.0, 0.0};
    auto& s = out.settings;
    s.dim = 3;
    s.cfl = peer ? 0.1 : s.cfl;
    s.pairGradient = source;
    s.pairSliceWidth = layout.sliceWidth;
    s.packedPairSums = layout.packed;
    return out;
}

#ifdef TLSPH_HAVE_MPI
// Under mpirun: the block cut over the ranks (tlsph/RankParticles.hpp). Rank 0 prints the CSV line
// of all particles (the slowest rank's time) and a line per rank: its particles and halo, its
// particle-steps/s, the bytes it sends per step and its time in the halo exchanges.
void runRanks(long target, int steps, tlsph::PairGradientSource source, Problem problem, Layout layout)
{
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    auto const pr = perfProblem(target, source, problem, layout);
    auto const part = tlsph::distributeParticles<MemSpace>(pr.pb.build<Kokkos::HostSpace>(), pr.settings, MPI_COMM_WORLD);
    tlsph::Solver<MemSpace> solver(part.particles, {pr.body}, pr.settings, part.halo);
    long const owned = solver.particles().numOwned;
    long const n = long(pr.pb.size());
    long pairs = 0;
    {
        // The owned rows' pairs (the list also holds the halo's first-layer rows).
        auto const list = tlsph::hostCopy(solver.referenceList());
        auto const rows = list.rows();
        for (tlsph::LocalIndex i = 0; i < tlsph::LocalIndex(owned); ++i)
            pairs += rows.count(i);
        MPI_Allreduce(MPI_IN_PLACE, &pairs, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    }
    solver.step(); // warm-up
    ExecSpace().fence();
    MPI_Barrier(MPI_COMM_WORLD);
    Kokkos::Timer timer;
    double const sentBefore = solver.ranks().bytesSent();
    auto status = solver.run(1e30, steps);
    ExecSpace().fence();
    double mine = timer.seconds(), seconds = 0.0;
    MPI_Allreduce(&mine, &seconds, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    double const sentPerStep = (solver.ranks().bytesSent() - sentBefore) / steps;
    if (!status.ok() && rank == 0)
        fmt::print(stderr, "run stopped: {}\n", status.describe());
    // Again with the fenced phase timers: the time in the exchanges.
    solver.setPhaseTiming(true);
    auto const t0 = solver.timers();
    solver.run(1e30, steps);
    solver.setPhaseTiming(false);
    double const halo = (solver.timers().halo - t0.halo) / steps;
    if (rank == 0)
        fmt::print("{},{:.2f},{},{:.4f},{:.4e},{:.4e}\n", n, double(pairs) / n, steps, seconds,
                   double(n) * steps / seconds, double(pairs) * steps / seconds);
    struct Line
    {
        double owned, halo, firstLayer, rate, sent, haloTime, step;
    } line{double(owned), double(part.halo.particles), double(part.halo.rows), double(owned) * steps / mine,
           sentPerStep, halo, mine / steps};
    std::vector<Line> all(static_cast<std::size_t>(size));
    MPI_Gather(&line, sizeof(Line), MPI_BYTE, all.data(), sizeof(Line), MPI_BYTE, 0, MPI_COMM_WORLD);
    if (rank == 0)
        for (int r = 0; r < size; ++r)
        {
            auto const& l = all[std::size_t(r)];
            fmt::print("#   rank {}: {:.0f} particles, halo {:.0f} ({:.1f} %; first layer {:.0f}), {:.3e} particle-steps/s, "
                       "{:.1f} kB sent per step, halo exchange {:.2e} s of a {:.2e} s step ({:.1f} %)\n",
                       r, l.owned, l.halo, 100.0 * l.halo / l.owned, l.firstLayer, l.rate, l.sent / 1e3, l.haloTime,
                       l.step, 100.0 * l.haloTime / l.step);
        }
}
#endif

void runOne(long target, int steps, tlsph::PairGradientSource source, Problem problem, Layout layout, int repeat)
{
    auto const pr = perfProblem(target, source, problem, layout);
    auto const& pb = pr.pb;
    auto const& body = pr.body;
    auto const& s = pr.settings;
    bool const peer = problem == Problem::Peer;
    double const dx = 1e-3;
    // --repeat R: the same S steps from the same start R times, each on a solver set up anew;
    // the CSV line takes the fastest pass (a shared or virtual machine's runs can spread by several
    // percent: perf/LOG.md), the line after it lists them all.
    std::unique_ptr<tlsph::Solver<MemSpace>> built;
    std::vector<double> passes;
    for (int pass = 0; pass < repeat; ++pass)
    {
        built.reset(); // one solver's memory at a time
        built = std::make_unique<tlsph::Solver<MemSpace>>(buildParticles<MemSpace>(pb, layout.order),
                                                          std::vector<tlsph::BodyModel>{body}, s);
        built->step(); // warm-up
        ExecSpace().fence();
        Kokkos::Timer timer;
        // Counted by perf/counters (a Kokkos Tools library) when it is loaded: launches, fences,
        // allocations and copies per step (of the first pass).
        // (The const particles(): the mutable one marks the state changed, and the next step would
        // measure its limit again, a reduction the run does not make.)
        if (pass == 0)
            Kokkos::Profiling::pushRegion(fmt::format("tlsph::count:{}:plain TL step, {} particles", steps,
                                                      std::as_const(*built).particles().numOwned));
        auto status = built->run(1e30, steps);
        if (pass == 0)
            Kokkos::Profiling::popRegion();
        ExecSpace().fence();
        passes.push_back(timer.seconds());
        if (!status.ok())
            fmt::print(stderr, "run stopped: {}\n", status.describe());
    }
    auto& solver = *built;
    long const n = solver.particles().numOwned;
    long const pairs = solver.referenceList().numPairsInRows();
    double const neighbourBuild = solver.timers().neighbors;
    double const seconds = *std::min_element(passes.begin(), passes.end());
    // The same number of steps again with fenced phase timers, for the breakdown only.
    solver.setPhaseTiming(true);
    auto const t0 = solver.timers();
    solver.run(1e30, steps);
    solver.setPhaseTiming(false);
    auto const t1 = solver.timers();
    double const ps = double(n) * steps / seconds;
    double const is = double(pairs) * steps / seconds;
    fmt::print("{},{:.2f},{},{:.4f},{:.4e},{:.4e}\n", n, double(pairs) / n, steps, seconds, ps, is);
    if (repeat > 1)
    {
        std::vector<double> sorted = passes;
        std::sort(sorted.begin(), sorted.end());
        fmt::print("#   {} passes [s]: {:.4f}; fastest {:.4f}, median {:.4f}\n", repeat, fmt::join(passes, ", "),
                   sorted.front(), sorted[sorted.size() / 2]);
    }

    // The neighbour search alone (cell list + CSR count, scan, fill) on the reference positions.
    double searchTime = 0.0;
    {
        auto const& q = solver.particles();
        Kokkos::View<double*, MemSpace> radius("tlsph::perf::radius", n);
        Kokkos::deep_copy(radius, 2.4 * dx);
        tlsph::SearchOptions so;
        so.dim = 3;
        ExecSpace().fence();
        Kokkos::Timer ts;
        auto const list = tlsph::buildNeighborList(ExecSpace(), q.X, radius, q.body, n, n, so);
        ExecSpace().fence();
        searchTime = ts.seconds();
        if (list.numPairs() != pairs)
            fmt::print(stderr, "search found {} pairs, the solver's list {}\n", list.numPairs(), pairs);
    }

    // The corrected-gradient precomputation, timed with both inverses: what recomputing it every
    // step (instead of storing g per pair) would add to the step.
    double gradientTime[2];
    auto timeGradient = [&](auto inverseTag)
    {
        using Inverse = decltype(inverseTag);
        tlsph::GradientOptions opt;
        opt.dim = 3;
        opt.correction = tlsph::Correction::TotalLagrangian;
        auto const& q = solver.particles();
        auto cg = tlsph::computeCorrectedGradient<Inverse>(ExecSpace(), solver.referenceList(), q.X, q.volume0, q.h,
                                                           opt); // warm-up
        ExecSpace().fence();
        Kokkos::Timer tg;
        for (int rep = 0; rep < 3; ++rep)
            tlsph::updateCorrectedGradient<Inverse>(ExecSpace(), solver.referenceList(), q.X, q.volume0, q.h, opt, cg,
                                                    Kokkos::View<int const*, tlsph::Solver<MemSpace>::device_type>(),
                                                    false);
        ExecSpace().fence();
        return tg.seconds() / 3;
    };
    gradientTime[0] = timeGradient(tlsph::ClosedFormInverse());
    gradientTime[1] = timeGradient(tlsph::BatchedLUInverse());

    double const mem = solver.allocatedBytes(); // every view the solver holds
    // Streaming traffic model per step (perf/LOG.md, "A model of the step on a GPU"): per pair
    // the index twice (8 B), and with stored kernels the slope s_IJ in kinematics and force (16 B;
    // + 8 B hourglass weight); per particle ~1.37 kB of its own fields read and written over the
    // three kernels. Gathered neighbour fields are assumed cached.
    bool const stored = solver.settings().pairGradient == tlsph::PairGradientSource::Stored;
    double const perPair = 8.0 + (stored ? 16.0 + (peer ? 8.0 : 0.0) : 0.0);
    double const trafficGB = (perPair * pairs + 1370.0 * n) * steps / 1e9;
    fmt::print("#   breakdown [s]: neighbours(build, once) {:.4f}, kick-drift {:.4f}, kinematics-stress {:.4f}, "
               "force-kick {:.4f}\n",
               neighbourBuild, t1.kickDrift - t0.kickDrift, t1.kinematicsStress - t0.kinematicsStress,
               t1.forceKick - t0.forceKick);
    fmt::print("#   memory {:.0f} bytes/particle; modelled traffic {:.2f} GB/s; pair loops {}\n", mem / n,
               trafficGB / seconds, solver.packedPairLoops() ? "packed" : "scalar");
    fmt::print("#   neighbour search alone (cell list + CSR): {:.4f} s\n", searchTime);
    fmt::print("#   corrected gradient (C, B, g per pair): closed-form inverse {:.4f} s, KokkosBatched LU {:.4f} s; "
               "one step {:.4f} s\n",
               gradientTime[0], gradientTime[1], seconds / steps);
}

tlsph::BodyModel elasticModel(double rho, double E, double nu, double dx)
{
    tlsph::MaterialParameters mp;
    mp.name = "perf_elastic";
    mp.strength = "elastic";
    mp.eos = "linear";
    mp.values = {{"density", rho}, {"youngs_modulus", E}, {"poisson_ratio", nu}};
    tlsph::BodyModel body;
    body.material = tlsph::makeMaterial(mp);
    body.spacing = dx;
    return body;
}

void runContactBench(int steps)
{
    double const dx = 1e-3, v = 200.0;
    tlsph::ParticleBuilder pb(3);
    pb.addBody(tlsph::latticeBox(3, {-13 * dx, -13 * dx, -6 * dx}, {13 * dx, 13 * dx, 0}, dx), 0, dx, 2700, 1.2);
    pb.addBody(tlsph::latticeBox(3, {-8 * dx, -8 * dx, 1.02 * dx}, {8 * dx, 8 * dx, 5.02 * dx}, dx), 1, dx, 7850,
               1.2, {0, 0, -v});
    fmt::print("skin_dx,particles,steps,searches,seconds_per_step,search_seconds_per_step,force_seconds_per_step\n");
    for (double skin : {0.0, 0.1, 0.25, 0.5})
    {
        tlsph::SolverSettings s;
        s.dim = 3;
        s.contact.all = true;
        s.contact.skin = skin * dx;
        tlsph::Solver<MemSpace> solver(pb.build<MemSpace>(),
                                       {elasticModel(2700, 70e9, 0.33, dx), elasticModel(7850, 200e9, 0.3, dx)}, s);
        auto const c0 = solver.contact().statistics();
        ExecSpace().fence();
        Kokkos::Timer timer;
        Kokkos::Profiling::pushRegion(
            fmt::format("tlsph::count:{}:contact step, skin {} dx", steps, skin));
        auto const status = solver.run(1e30, steps);
        Kokkos::Profiling::popRegion();
        ExecSpace().fence();
        double const total = timer.seconds();
        if (!status.ok())
            fmt::print(stderr, "run stopped: {}\n", status.describe());
        auto const c1 = solver.contact().statistics();
        fmt::print("{},{},{},{},{:.4e},{:.4e},{:.4e}\n", skin, solver.particles().numOwned, steps,
                   c1.searches - c0.searches, total / steps, (c1.searchSeconds - c0.searchSeconds) / steps,
                   (c1.forceSeconds - c0.forceSeconds) / steps);
    }
}

// shape: mesh fill speed: a UV sphere of radius 1 with about `triangles` triangles, filled at
// the spacing that gives about `particles` particles (tlsph::fillMesh).
void runMeshFill(long triangles, long particles)
{
    long const nu = std::max(8L, long(std::sqrt(double(triangles))));
    long const nv = std::max(4L, triangles / (2 * nu) + 1);
    tlsph::TriangleMesh m;
    double const pi = 3.14159265358979323846;
    m.vertices.push_back({0.0, 0.0, 1.0});
    for (long j = 1; j < nv; ++j)
        for (long i = 0; i < nu; ++i)
        {
            double const th = pi * double(j) / double(nv), ph = 2.0 * pi * double(i) / double(nu);
            m.vertices.push_back({std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)});
        }
    m.vertices.push_back({0.0, 0.0, -1.0});
    auto ring = [&](long j, long i) { return std::size_t(1 + (j - 1) * nu + (i % nu)); };
    std::size_t const south = m.vertices.size() - 1;
    for (long i = 0; i < nu; ++i)
    {
        m.triangles.push_back({0, ring(1, i), ring(1, i + 1)});
        for (long j = 1; j + 1 < nv; ++j)
        {
            m.triangles.push_back({ring(j, i), ring(j + 1, i), ring(j + 1, i + 1)});
            m.triangles.push_back({ring(j, i), ring(j + 1, i + 1), ring(j, i + 1)});
        }
        m.triangles.push_back({ring(nv - 1, i), south, ring(nv - 1, i + 1)});
    }
    double const volume = tlsph::meshVolume(m);
    double const dx = std::cbrt(volume / double(particles));
    Kokkos::Timer check;
    auto const defects = tlsph::meshDefects(m);
    double const checkSeconds = check.seconds();
    tlsph::MeshFillStatistics st;
    auto const pts = tlsph::fillMesh(m, dx, 0.0, 1, &st);
    fmt::print("triangles,particles,lattice_points,lines,dx,fill_seconds,particles_per_second,check_seconds,closed\n");
    fmt::print("{},{},{},{},{:.5g},{:.3f},{:.4e},{:.3f},{}\n", m.triangles.size(), pts.size(),
               st.latticePoints, st.lines, dx, st.seconds, double(pts.size()) / st.seconds,
               checkSeconds, defects.ok() ? 1 : 0);
    fmt::print("# N dx^3 / V_mesh = {:.5f}\n", double(pts.size()) * dx * dx * dx / volume);
}

std::vector<long> parseList(std::string const& s)
{
    std::vector<long> out;
    std::stringstream in(s);
    for (std::string item; std::getline(in, item, ',');)
        out.push_back(std::stol(item));
    return out;
}
} // namespace

int main(int argc, char* argv[])
{
#ifdef TLSPH_HAVE_MPI
    // MPI only under a launcher (as the tlsph command); under mpirun -np N: the step on N ranks.
    bool const mpi = tlsph::startedByMpiLauncher();
    if (mpi)
    {
        tlsph::startHdf5(); // before MPI_Init (OutputHdf5.hpp)
        MPI_Init(&argc, &argv);
    }
    int worldSize = 1;
    if (mpi)
        MPI_Comm_size(MPI_COMM_WORLD, &worldSize);
    bool const ranks = worldSize > 1; // (runRanks)
    struct Finalize
    {
        bool on;
        ~Finalize()
        {
            if (on)
                MPI_Finalize();
        }
    } finalizeMpi{mpi};
#endif
    std::vector<long> sizes = {1000, 8000, 64000, 216000, 1000000};
    int steps = 20;
    int threads = 0;
    int repeat = 1;
    bool contact = false;
    std::vector<long> meshFill;
    auto source = tlsph::PairGradientSource::Automatic; // as the solver: stored on the host, recomputed on a GPU
    Layout layout;
    auto problem = Problem::Elastic;
    for (int i = 1; i < argc; ++i)
    {
        std::string const a = argv[i];
        auto next = [&]() -> std::string {
            if (i + 1 >= argc)
            {
                fmt::print(stderr, "tlsph_perf: {} needs a value\n", a);
                std::exit(2);
            }
            return argv[++i];
        };
        if (a == "--particles")
            sizes = parseList(next());
        else if (a == "--steps")
            steps = std::stoi(next());
        else if (a == "--threads")
            threads = std::stoi(next());
        else if (a == "--repeat")
        {
            repeat = std::stoi(next());
            if (repeat < 1)
            {
                fmt::print(stderr, "tlsph_perf: --repeat needs a count of at least 1, not {}\n", repeat);
                return 2;
            }
        }
        else if (a == "--contact")
            contact = true;
        else if (a == "--peer")
            problem = Problem::Peer;
        else if (a == "--gradient")
        {
            std::string const g = next();
            if (g != "recomputed" && g != "stored")
            {
                fmt::print(stderr, "tlsph_perf: --gradient is 'recomputed' or 'stored', not '{}'\n", g);
                return 2;
            }
            source = g == "stored" ? tlsph::PairGradientSource::Stored : tlsph::PairGradientSource::Recomputed;
        }
        else if (a == "--slice-width")
            layout.sliceWidth = std::stoi(next());
        else if (a == "--order")
        {
            std::string const o = next();
            if (o != "cells" && o != "morton" && o != "lattice")
            {
                fmt::print(stderr, "tlsph_perf: --order is 'cells', 'morton' or 'lattice', not '{}'\n", o);
                return 2;
            }
            layout.order = o == "cells" ? ParticleOrder::Cells
                           : o == "morton" ? ParticleOrder::Morton
                                           : ParticleOrder::Lattice;
        }
        else if (a == "--pair-loops")
        {
            std::string const l = next();
            if (l != "packed" && l != "scalar")
            {
                fmt::print(stderr, "tlsph_perf: --pair-loops is 'packed' or 'scalar', not '{}'\n", l);
                return 2;
            }
            layout.packed = l == "packed";
        }
        else if (a == "--mesh-fill")
        {
            auto const v = parseList(next());
            meshFill = {v.at(0), v.at(1)};
        }
        else if (a == "-h" || a == "--help")
        {
            fmt::print("usage: tlsph_perf [--particles N[,N...]] [--steps S] [--repeat R] [--threads T] [--peer] "
                       "[--gradient stored|recomputed] [--slice-width C] [--pair-loops packed|scalar] [--order cells|morton|lattice] [--contact] "
                       "[--mesh-fill TRIANGLES,PARTICLES]\n");
            return 0;
        }
        else
        {
            fmt::print(stderr, "tlsph_perf: unknown option '{}' (try --help)\n", a);
            return 2;
        }
    }
#ifdef TLSPH_HAVE_MPI
    if (ranks && repeat > 1)
    {
        fmt::print(stderr, "tlsph_perf: --repeat is for one rank (the many-rank run measures one pass)\n");
        return 2;
    }
#endif
    tlsph::initializeKokkos(threads);
    {
        fmt::print("# tlsph perf: {} with concurrency {}\n", ExecSpace::name(), tlsph::concurrency(ExecSpace()));
        if (contact)
        {
            runContactBench(steps);
            Kokkos::finalize();
            return 0;
        }
        if (!meshFill.empty())
        {
            runMeshFill(meshFill[0], meshFill[1]);
            Kokkos::finalize();
            return 0;
        }
#ifdef TLSPH_HAVE_MPI
        if (ranks)
        {
            int rank = 0;
            MPI_Comm_rank(MPI_COMM_WORLD, &rank);
            if (rank == 0)
                fmt::print("# {} ranks\nparticles,neighbours_per_particle,steps,seconds,particle_steps_per_second,"
                           "interactions_per_second\n",
                           worldSize);
            for (long n : sizes)
                runRanks(n, steps, source, problem, layout);
            Kokkos::finalize();
            return 0;
        }
#endif
        fmt::print("# triad bandwidth {:.1f} GB/s\n", triadBandwidth(20000000));
        if (double const trip = coreRoundTripNs(); trip > 0.0)
            fmt::print("# core-to-core round trip (threads 0 and 1) {:.0f} ns\n", trip);
        fmt::print("particles,neighbours_per_particle,steps,seconds,particle_steps_per_second,interactions_per_second\n");
        for (long n : sizes)
            runOne(n, steps, source, problem, layout, repeat);
    }
    Kokkos::finalize();
    return 0;
}
