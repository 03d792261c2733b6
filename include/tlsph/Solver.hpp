#pragma once
// The explicit solid-dynamics solver: Total Lagrangian SPH (and conventional, updated-Lagrangian
// SPH for comparison) with velocity-Verlet (kick-drift-kick) time integration.
//
// One total Lagrangian step, from (x^n, v^n, a^n, sigma^n) and dt = CFL min_I h_I / (c_I + |v_I|)
// of that state, is four kernels and one synchronisation:
//   kick-drift         v^n+1/2 = v^n + dt/2 a^n (constraints at t + dt/2), x^n+1 = x^n + dt v^n+1/2
//                      (tlsph/step/KickDrift.hpp)
//   kinematics-stress  F^n+1, Fdot from the reference neighbourhood (eq. 57-58); L = Fdot
//                      (F^n+1/2)^-1, d = sym L, w = skew L; stress update; P = J sigma F^-T;
//                      e += dt/(2 rho0) (P^n + P^n+1) : Fdot (eq. 56)   (tlsph/step/KinematicsStress.hpp)
//   force-kick         a^n+1 from the momentum equation, v^n+1 = v^n+1/2 + dt/2 a^n+1
//                      (constraints at t + dt), each particle's next limit (tlsph/step/ForceKick.hpp)
//   step limit         the next dt reduced with the step's problems (tlsph/step/StepLimit.hpp):
//                      the one wait for the host.
// Mirror planes, contact and pair failure add their own kernels between these. Energies and
// momenta are per-particle accumulators summed in a fixed order only when asked for. Every
// neighbour loop is a gather (sum in registers, one write per particle): no atomics on sums, so
// a run is bitwise reproducible at any thread count.
//
// The solver composes feature modules (tlsph/solver/), each owning its views, its set-up and its
// part of the checkpoint: the reference gradient, pair breaking (with the cohesive pairs), the
// work accounts, the packed pair loops; mirror ghosts (tlsph/MirrorGhosts.hpp) and contact
// (tlsph/Contact.hpp) beside them. It keeps the particles, the counters and the step's order.
//
// Updated Lagrangian bodies (conventional SPH, the paper's Eulerian forms, kept for comparison)
// run in this solver: the reference-gradient module searches the current neighbours and
// recomputes g every step, and the kinematics and the force take their own kernels
// (tlsph/step/UpdatedLagrangian.hpp); everything else (the kick-drift, the stress update, the
// limits, the outputs, the checkpoint) is shared. A solver of its own would repeat all of that
// for two kernels. They run on one rank, without mirror planes, pair failure or axisymmetry.
#include <tlsph/BodyModel.hpp>
#include <tlsph/Contact.hpp>
#include <tlsph/CorrectedGradient.hpp>
#include <tlsph/DeterministicSum.hpp>
#include <tlsph/MirrorGhosts.hpp>
#include <tlsph/NeighborList.hpp>
#include <tlsph/ParticleSet.hpp>
#include <tlsph/SmallMatrix.hpp>
#include <tlsph/SolverRanks.hpp>
#include <tlsph/SolverSettings.hpp>
#include <tlsph/SolverState.hpp>
#include <tlsph/StepStatus.hpp>
#include <tlsph/step/Axisymmetric.hpp>
#include <tlsph/step/StepFlags.hpp>
#include <tlsph/solver/PackedPairLoops.hpp>
#include <tlsph/solver/PairBreaking.hpp>
#include <tlsph/solver/ReferenceGradient.hpp>
#include <tlsph/solver/WorkAccounts.hpp>

#include <Kokkos_Core.hpp>

#include <string>
#include <vector>

namespace tlsph
{
struct EnergyBalance
{
    double kinetic = 0.0;
    double internal = 0.0;    // sum m e (strain, plastic and viscous heat)
    double viscous = 0.0;     // of which artificial-viscosity work
    double hourglass = 0.0;   // work done by hourglass forces (energy taken out: positive)
    double external = 0.0;    // work done on the system by constraints and body forces
    double contact = 0.0;     // penalty potential of the contact springs
    double friction = 0.0;    // work dissipated by contact friction (energy taken out: positive)
    double fracture = 0.0;    // energy dissipated by softening and breaking pairs (tlsph/PairFailure.hpp)
    double total() const { return kinetic + internal + hourglass + contact + friction + fracture - external; }
};

// The solver's own scalars beside the particle fields. The two works are sums of per-particle
// accumulators (in the solver state, tlsph/SolverState.hpp): here for the record and as a check.
struct SolverCounters
{
    double time = 0.0;
    double dt = 0.0;
    double firstDt = 0.0;
    long step = 0;
    double hourglassWork = 0.0;
    double externalWork = 0.0;
    // The time-step limit (before the CFL factor) of the current state, as the last step's
    // reduction measured it (0: not measured, the next step measures it), and its particle: the
    // next step uses it as it is, so a restart takes the same step to the bit.
    double nextStepLimit = 0.0;
    int nextStepParticle = -1;
};

struct MomentumBalance
{
    double linear[3] = {0.0, 0.0, 0.0};
    double angular[3] = {0.0, 0.0, 0.0};
};

template <class MemorySpace>
class Solver
{
  public:
    using memory_space = MemorySpace;
    using execution_space = typename MemorySpace::execution_space;
    // Views carry this device type (MemorySpace may be a memory space or a Kokkos::Device).
    using device_type = Kokkos::Device<execution_space, typename MemorySpace::memory_space>;
    using Particles = ParticleSet<MemorySpace>;

    // particles: positions X (= x), velocities, masses, rho0, h, body, constraints filled in;
    // bodies: one model per body index. On many ranks (tlsph/RankParticles.hpp), `particles`
    // holds this rank's owned particles and then its halo, described by `halo`: every rank
    // constructs its solver with the same case, and every call below that returns a global
    // quantity (energies, momenta, time step, status, broken pairs) returns it on every rank.
    Solver(Particles particles, std::vector<BodyModel> const& bodies, SolverSettings const& settings,
           RankHalo const& halo = RankHalo());

    // Advances one step; returns its status (Ok, or what went wrong, where and when).
    StepStatus step();
    // Advances until time >= endTime or `maxSteps` steps, stopping at the first bad status.
    StepStatus run(double endTime, long maxSteps);

    double time() const { return time_; }
    // The other ranks of a many-rank run (one rank: ranks().distributed() is false).
    SolverRanks<MemorySpace> const& ranks() const { return ranks_; }
    // Rows of the reference list: the owned particles, and on many ranks the halo's first layer.
    LocalIndex numRows() const { return numRows_; }
    long stepCount() const { return step_; }
    double lastDt() const { return dt_; }
    // Owned particles [0, numOwned), on many ranks the halo, then the mirror ghosts of the
    // symmetry planes (if any).
    // Mutable access means the state may change: the next step recomputes its time step.
    Particles& particles()
    {
        dtNextValid_ = false;
        return p_;
    }
    Particles const& particles() const { return p_; }
    MirrorGhosts<MemorySpace> const& ghosts() const { return ghosts_; }
    // The reference pairs; a broken pair's index is -1 - J.
    NeighborList<device_type> const& referenceList() const { return reference_.list(); }
    // Contact between bodies: forces of the last evaluation [N], candidate list, statistics.
    Contact<MemorySpace> const& contact() const { return contact_; }
    typename Views<MemorySpace>::Vector contactForces() const { return contact_.forces(); }
    CorrectedGradient<device_type> const& gradient() const { return reference_.gradient(); }
    SolverSettings const& settings() const { return settings_; }
    // Bytes of every view the solver holds: particle fields (ghosts included), the reference
    // pairs and gradients, the solver's own state, the mirror map and the contact.
    double allocatedBytes() const;
    // Whether the host's packed pair loops run (tlsph/step/PackedPairSums.hpp, settings().packedPairSums).
    bool packedPairLoops() const { return packed_.active(); }

    SolverCounters counters() const;
    // Restart: the particle fields are restored by the caller (same particle order), then this,
    // then restoreState (which checks the works against the restored accumulators).
    void restoreCounters(SolverCounters const& c);

    // Everything else a restart needs (tlsph/SolverState.hpp), owned rows in global-id order.
    SolverState state() const;
    // Restart: after the particle fields (same case, same particle order) and the counters,
    // restores the broken pairs (and recomputes the corrected gradients of their rows), the last
    // hourglass force and the contact state; refreshes the mirror particles. Throws
    // std::runtime_error naming what does not fit this solver.
    void restoreState(SolverState const& s);

    // Per-pair mask of the reference list (1 intact, 0 broken), made on request, and the count of
    // broken pairs.
    Kokkos::View<int*, MemorySpace> pairMask() const { return reference_.pairMask(); }
    long brokenPairs() const { return ranks_.sum(breaking_.brokenHere()); }
    // The pairs' integrity phi in the order of the reference list (tlsph/PairFailure.hpp); empty
    // when no body is cohesive.
    Kokkos::View<double*, MemorySpace> pairIntegrity() const { return breaking_.cohesive().phi(); }

    EnergyBalance energy() const;
    MomentumBalance momentum() const;
    double stableTimeStep() const;
    // The owned particle that set the CFL step of the last stableTimeStep() (-1 before any).
    int timeStepParticle() const { return timeStepParticle_; }

    // Driving the state from outside (patch and objectivity tests):
    // prescribes x = A X + b for every particle (v = 0) and updates F, stress and forces from it;
    void imposeAffineDeformation(Mat3 const& A, Vec3 const& b);
    // recomputes F, stress (without advancing history: dt = 0) and accelerations;
    void refreshForces();
    // updates F and the stress from the current x, u and v over dt (0: no history), without the
    // forces; a problem (NaN, an inverted particle) goes to `status`.
    void computeKinematicsStress(double dt, StepStatus& status);

    // Seconds per phase, fenced, when settings().timePhases is on (the reference build always).
    struct Timers
    {
        double neighbors = 0, kickDrift = 0, kinematicsStress = 0, forceKick = 0, contact = 0, ghosts = 0,
               pairBreaking = 0, halo = 0; // halo: the exchanges with other ranks
    };
    Timers const& timers() const { return timers_; }
    // Turns the fenced phase timings on or off (settings().timePhases).
    void setPhaseTiming(bool on)
    {
        settings_.timePhases = on;
        contact_.setTiming(on);
    }

  private:
    void setup();
    void setupContactRows(); // the contact's row keys and halo
    Kokkos::View<long long*, MemorySpace> rowKeys() const { return mirrorRowKeys(p_, ghosts_); }
    Axisymmetry axisymmetry() const; // what the 2D kernels read of it (off unless axisymmetric)
    int pairSliceWidth() const;      // the reference list's slice width (settings, or automatic)
    // The step's phases (tlsph/step/), by dimension and gradient source.
    void kickDrift(double dt, double t, double* maxMove2);
    // Problems go to flags_. movedBlocks: the kick-drift wrote the owned particles' kinematics
    // blocks (packed pair loops) since their u and v last changed.
    void launchKinematicsStress(double dt, bool movedBlocks);
    void refreshGhostStressState(); // F, P, failed (and Q, r) of the mirror particles
    // Forces and (kick) the second half kick, with each particle's next limit in stepLimit_.
    void forceKick(double dt, double t, bool kick);
    // The next step's limit (before CFL) with its particle, and the first problem StepFlags held
    // (StepFlags::none if none): the step's one wait for the host (tlsph/step/StepLimit.hpp).
    std::pair<Kokkos::MinLoc<double, int>::value_type, int> reduceStepLimit();
    StepStatus problemStatus(int key, StepStatus status) const;
    void fillHostDetails(StepStatus& status) const;
    // Many ranks: the halo's rows of what the next kernel reads, after the drift (motion) and
    // after the stress update (stress state, with the failures of halo particles flagged).
    void exchangeMotion();
    void exchangeStressState(bool flagFailures = true);
    // The step's global reduction; a report made on the rank that found it, on every rank.
    StepReduction reduceStep(Kokkos::MinLoc<double, int>::value_type const& limit, bool problem) const;
    StepStatus shareStatus(StepStatus status, int from) const;

    Particles p_;
    SolverRanks<MemorySpace> ranks_;
    LocalIndex numRows_ = 0; // rows of the reference list (owned, and the halo's first layer)
    std::vector<BodyModel> bodiesHost_;
    Kokkos::View<BodyModel*, MemorySpace> bodies_;
    SolverSettings settings_;
    // The feature modules (tlsph/solver/): each owns its views and its part of the checkpoint.
    MirrorGhosts<MemorySpace> ghosts_;
    ReferenceGradient<MemorySpace> reference_; // the list, corrections, factors, stored kernel
    PairBreaking<MemorySpace> breaking_;       // broken and cohesive pairs, their rows, fracture work
    PackedPairLoops<MemorySpace> packed_;      // the host's neighbour blocks (when they apply)
    WorkAccounts<MemorySpace> works_; // hourglass and external work per particle, the last hourglass force
    Contact<MemorySpace> contact_;
    bool anyHourglass_ = false;
    StepFlags<MemorySpace> flags_;
    Kokkos::View<double*, MemorySpace> stepLimit_; // per owned particle, the force-kick's next limit
    mutable int timeStepParticle_ = -1;            // the particle that set the last CFL step
    double time_ = 0.0;
    double dt_ = 0.0;
    double firstDt_ = 0.0;
    long step_ = 0;
    double dtNext_ = 0.0; // the limit of the current state (before CFL), from the last step
    int dtNextParticle_ = -1;
    mutable StepReduction dtNextReduction_; // with the rank of its particle
    bool dtNextValid_ = false;
    SolverCounters restoredCounters_; // checked against the accumulators in restoreState
    bool countersRestored_ = false;
    Timers timers_;
    // Sums of energies, works and momenta, independent of the thread count.
    DeterministicSum<2, MemorySpace> sum2_;
    DeterministicSum<3, MemorySpace> sum3_;
    DeterministicSum<6, MemorySpace> sum6_;
};
} // namespace tlsph

#include <tlsph/impl/SolverSetup_impl.hpp>
#include <tlsph/impl/SolverStep_impl.hpp>
#include <tlsph/impl/SolverBalance_impl.hpp>
#include <tlsph/impl/SolverState_impl.hpp>
