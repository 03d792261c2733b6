#pragma once
// tlsph::Solver's step (included by tlsph/Solver.hpp): the launches of the phases, whose kernels
// live in tlsph/step/ (kick-drift, kinematics and stress, force and kick), the mirror refreshes,
// the failure and pair-breaking updates between them, the step's one reduction (the next time
// step, carrying the step's problems) and the run loop.
#include <tlsph/Solver.hpp>
#include <tlsph/impl/PhaseTimer.hpp>
#include <tlsph/step/ForceKick.hpp>
#include <tlsph/step/KickDrift.hpp>
#include <tlsph/step/KinematicsStress.hpp>
#include <tlsph/solver/ReferenceState.hpp>
#include <tlsph/step/StepDispatch.hpp>
#include <tlsph/step/StepLaunch.hpp>
#include <tlsph/step/StepLimit.hpp>
#include <tlsph/step/TotalLagrangianForce.hpp>
#include <tlsph/step/UpdatedLagrangian.hpp>

#include <algorithm>
#include <stdexcept>
#include <type_traits>

namespace tlsph
{
template <class MemorySpace>
void Solver<MemorySpace>::kickDrift(double dt, double t, double* maxMove2)
{
    Impl::PhaseTimer<execution_space> timer(timers_.kickDrift, settings_.timePhases);
    double const ramp = settings_.rampTime > 0.0 ? (t < settings_.rampTime ? t / settings_.rampTime : 1.0) : 1.0;
    auto launch = [&](auto dimTag)
    {
        constexpr int Dim = decltype(dimTag)::value;
        KickDrift<Dim, MemorySpace> k;
        k.v = p_.v;
        k.x = p_.x;
        k.u = p_.u;
        k.a = p_.a;
        k.X = p_.X;
        k.prescribedV = p_.prescribedV;
        k.mass = p_.mass;
        k.constraint = p_.constraint;
        k.externalWork = works_.externalWork();
        k.dt = dt;
        k.halfDt = 0.5 * dt;
        k.ramp = ramp;
        for (int c = 0; c < 3; ++c)
            k.bodyForce[c] = settings_.bodyForce[c];
        if (Dim == 3 && packed_.active())
        {
            k.kinematicsBlocks = packed_.data();
            k.kinematicsChunkShift = packed_.chunkShift();
        }
        if (maxMove2)
        {
            k.searchPositions = contact_.searchPositions();
            stepReduce("tlsph::Solver::kickDrift", execution_space(), 0, p_.numOwned, k, Kokkos::Max<double>(*maxMove2));
        }
        else
        {
            stepFor("tlsph::Solver::kickDrift", execution_space(), 0, p_.numOwned, k);
        }
    };
    withDimension(settings_.dim, launch);
}

template <class MemorySpace>
void Solver<MemorySpace>::launchKinematicsStress(double dt, bool movedBlocks)
{
    Impl::PhaseTimer<execution_space> t(timers_.kinematicsStress, settings_.timePhases);
    ParticleStress<MemorySpace> stress(p_, bodies_);
    auto const& list = reference_.list();
    if (reference_.updatedLagrangian())
    {
        UpdatedLagrangianKinematicsStress<MemorySpace> k;
        k.offsets = list.offsets;
        k.indices = list.indices;
        k.g = reference_.gradient().g;
        k.v = p_.v;
        k.volume = reference_.currentVolume();
        k.F = p_.F;
        k.stress = stress;
        k.flags = flags_;
        k.dt = dt;
        stepFor("tlsph::Solver::kinematicsStress", execution_space(), 0, p_.numOwned, k);
        return;
    }
    auto const& cohesive = breaking_.cohesive();
    reference_.withKernels(
        p_,
        [&](auto const& grad)
        {
            using Gradient = std::decay_t<decltype(grad)>;
            // Bodies without cohesive pairs run the kernel that reads nothing more per pair.
            withFlag(cohesive.active(), [&](auto cohesiveTag)
            {
                KinematicsStress<Gradient::dim, Gradient, MemorySpace, decltype(cohesiveTag)::value> k;
                k.rows = list.rows();
                k.indices = list.indices;
                k.grad = grad;
                k.u = p_.u;
                k.v = p_.v;
                k.F = p_.F;
                k.stress = stress;
                k.flags = flags_;
                k.Q = reference_.Q();
                k.r = reference_.r();
                k.axisymmetry = axisymmetry();
                k.dt = dt;
                if constexpr (decltype(k)::packable)
                    if (packed_.active())
                    {
                        // The blocks the kick-drift did not write.
                        packed_.packKinematics(movedBlocks ? p_.numOwned : 0, p_.numTotal(), p_.X, p_.u, p_.v);
                        k.neighbourBlocks = packed_.data();
                        k.kinematicsChunkShift = packed_.chunkShift();
                    }
                if constexpr (decltype(cohesiveTag)::value)
                {
                    k.phi = cohesive.phi();
                    k.dphi = cohesive.dphi();
                    k.rowChanged = cohesive.rowChanged();
                    k.fractureWork = cohesive.fractureWork();
                    k.mass = p_.mass;
                    k.rho0 = p_.rho0;
                }
                stepFor("tlsph::Solver::kinematicsStress", execution_space(), 0, p_.numOwned, k);
            });
        });
}

template <class MemorySpace>
void Solver<MemorySpace>::computeKinematicsStress(double dt, StepStatus& status)
{
    launchKinematicsStress(dt, false);
    auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), flags_.values);
    int const key = h(0);
    h(0) = StepFlags<MemorySpace>::none;
    h(1) = 0;
    Kokkos::deep_copy(flags_.values, h);
    if (key != StepFlags<MemorySpace>::none && status.ok())
        status = problemStatus(key, status);
}

template <class MemorySpace>
void Solver<MemorySpace>::forceKick(double dt, double t, bool kick)
{
    Impl::PhaseTimer<execution_space> timer(timers_.forceKick, settings_.timePhases);
    double const ramp = settings_.rampTime > 0.0 ? (t < settings_.rampTime ? t / settings_.rampTime : 1.0) : 1.0;
    auto launch = [&](auto const& forces, auto dimTag)
    {
        constexpr int Dim = decltype(dimTag)::value;
        using Forces = std::decay_t<decltype(forces)>;
        ForceKick<Dim, Forces, MemorySpace> k;
        k.forces = forces;
        k.bodies = bodies_;
        k.body = p_.body;
        k.constraint = p_.constraint;
        k.prescribedV = p_.prescribedV;
        k.mass = p_.mass;
        k.h = p_.h;
        k.rho = p_.rho;
        k.rho0 = p_.rho0;
        k.energy = p_.energy;
        k.v = p_.v;
        k.a = p_.a;
        k.hourglassForce = works_.hourglassForce();
        k.externalWork = works_.externalWork();
        k.hourglassWork = works_.hourglassWork();
        if (contact_.active())
        {
            k.contactForce = contact_.forces();
            k.contactSpringSum = contact_.springSums();
        }
        k.stepLimit = stepLimit_;
        k.dt = dt;
        k.halfDt = 0.5 * dt;
        k.ramp = ramp;
        k.kick = kick;
        for (int c = 0; c < 3; ++c)
            k.bodyForce[c] = c < Dim ? settings_.bodyForce[c] : 0.0;
        stepFor("tlsph::Solver::forceKick", execution_space(), 0, p_.numOwned, k);
    };
    auto const& list = reference_.list();
    if (reference_.updatedLagrangian())
    {
        UpdatedLagrangianForce<MemorySpace> f;
        f.offsets = list.offsets;
        f.indices = list.indices;
        f.g = reference_.gradient().g;
        f.P = p_.P;
        f.mass = p_.mass;
        f.rho = p_.rho;
        withDimension(settings_.dim,
                      [&](auto dimTag)
                      {
                          constexpr int Dim = decltype(dimTag)::value;
                          launch(UpdatedLagrangianForceOf<Dim, decltype(f)>{f}, dimTag);
                      });
        return;
    }
    auto const& cohesive = breaking_.cohesive();
    reference_.withKernels(
        p_,
        [&](auto const& grad)
        {
            using Gradient = std::decay_t<decltype(grad)>;
            constexpr int Dim = Gradient::dim;
            auto launchWith = [&](auto axisymmetricTag, auto cohesiveTag)
            {
                TotalLagrangianForce<Dim, Gradient, MemorySpace, decltype(axisymmetricTag)::value,
                                     decltype(cohesiveTag)::value>
                    f;
                f.rows = list.rows();
                f.indices = list.indices;
                f.grad = grad;
                f.bodies = bodies_;
                f.body = p_.body;
                f.P = p_.P;
                f.F = p_.F;
                f.x = p_.x;
                f.volume0 = p_.volume0;
                f.Q = reference_.Q();
                f.r = reference_.r();
                f.axisymmetry = axisymmetry();
                f.anyHourglass = anyHourglass_;
                f.phi = cohesive.phi();
                if constexpr (decltype(f)::packable)
                    if (packed_.active())
                    {
                        packed_.packForce(p_.numOwned, p_.numTotal(), reference_.Q(), p_.x, p_.X, p_.F, anyHourglass_);
                        f.neighbourBlocks = packed_.data();
                    }
                launch(f, std::integral_constant<int, Dim>());
            };
            // Axisymmetric bodies are 2D: the other dimensions need no axisymmetric kernel.
            bool const axisymmetric = Dim == 2 && settings_.axisymmetric;
            withFlag(axisymmetric,
                     [&](auto axisymmetricTag)
                     {
                         if constexpr (Dim == 2 || !decltype(axisymmetricTag)::value)
                             withFlag(cohesive.active(),
                                      [&](auto cohesiveTag) { launchWith(axisymmetricTag, cohesiveTag); });
                     });
        });
}

template <class MemorySpace>
std::pair<Kokkos::MinLoc<double, int>::value_type, int> Solver<MemorySpace>::reduceStepLimit()
{
    Impl::PhaseTimer<execution_space> timer(timers_.forceKick, settings_.timePhases);
    StepLimitReduction<MemorySpace> r;
    r.stepLimit = stepLimit_;
    r.flags = flags_;
    Kokkos::MinLoc<double, int>::value_type limit;
    stepReduce("tlsph::Solver::stepLimit", execution_space(), 0, p_.numOwned, r, Kokkos::MinLoc<double, int>(limit));
    int const problem = limit.val == r.problemLimit ? limit.loc : StepFlags<MemorySpace>::none;
    return {limit, problem};
}

template <class MemorySpace>
double Solver<MemorySpace>::stableTimeStep() const
{
    auto bodies = bodies_;
    auto body = p_.body;
    auto h = p_.h;
    auto v = p_.v;
    auto rho = p_.rho;
    auto rho0 = p_.rho0;
    auto energy = p_.energy;
    Kokkos::View<double*, MemorySpace> springs = contact_.active() ? contact_.springSums() : Kokkos::View<double*, MemorySpace>();
    Kokkos::MinLoc<double, int>::value_type limit;
    stepReduce(
        "tlsph::Solver::stableTimeStep", execution_space(), 0, p_.numOwned,
        KOKKOS_LAMBDA(int i, Kokkos::MinLoc<double, int>::value_type& m) {
            double dt = Impl::particleStepLimit(bodies, body, h, v, rho, rho0, energy, i);
            if (dt > 0.0 && springs.extent(0) > 0)
                dt = Impl::contactStepLimit(springs(i), dt);
            if (dt < m.val)
            {
                m.val = dt;
                m.loc = i;
            }
        },
        Kokkos::MinLoc<double, int>(limit));
    StepReduction const all = reduceStep(limit, false);
    dtNextReduction_ = all;
    timeStepParticle_ = all.limitRank == ranks_.rank() ? limit.loc : -1;
    return settings_.cfl * all.limit;
}

template <class MemorySpace>
StepReduction Solver<MemorySpace>::reduceStep(Kokkos::MinLoc<double, int>::value_type const& limit,
                                              bool problem) const
{
    StepReduction mine;
    mine.limit = limit.val;
    if (problem)
        mine.problemRank = ranks_.rank();
    return ranks_.reduce(mine);
}

template <class MemorySpace>
StepStatus Solver<MemorySpace>::shareStatus(StepStatus status, int from) const
{
    if (!ranks_.distributed())
        return status;
    ranks_.broadcast(status, from);
    status.rank = from;
    return status;
}

template <class MemorySpace>
void Solver<MemorySpace>::exchangeMotion()
{
    if (!ranks_.distributed())
        return;
    // x and v (the detachment rule also reads the pair damage of the rows' neighbours); u = x - X
    // is formed here with the bits of the owner's kick-drift.
    ranks_.exchange(p_.x, p_.v, breaking_.pairCriteria() ? p_.pairDamage : typename Particles::V::Scalar());
    formDisplacement(p_, p_.numOwned, ghosts_.numSources);
}

template <class MemorySpace>
void Solver<MemorySpace>::exchangeStressState(bool flagFailures)
{
    if (!ranks_.distributed())
        return;
    // Only what the next kernels read of a neighbour: P (the force), F (hourglass control),
    // Q and r (the factored force of recomputed gradients), the failure flags (pairs of failed
    // particles break) and the Cauchy stress (the pair-stress criteria).
    using Tensor = typename Particles::V::Tensor;
    ranks_.exchange(p_.P, anyHourglass_ ? p_.F : Tensor(),
                    breaking_.failureModels() ? p_.failed : typename Particles::V::Int(),
                    breaking_.pairCriteria() ? p_.sigma : Tensor(), reference_.Q(), reference_.r());
    breaking_.flagHaloFailures(p_, flags_, flagFailures);
}

template <class MemorySpace>
void Solver<MemorySpace>::refreshForces()
{
    StepStatus status;
    exchangeMotion();
    refreshGhostMotion(ghosts_, p_);
    computeKinematicsStress(0.0, status);
    exchangeStressState();
    refreshGhostStressState();
    contact_.apply(p_, 0.0); // contact between bodies
    forceKick(0.0, time_, false);
    dtNextValid_ = false; // the state was set from outside: the next step measures its limit
}

template <class MemorySpace>
void Solver<MemorySpace>::refreshGhostStressState()
{
    refreshGhostStress(ghosts_, p_);
    reference_.refreshGhostFactors(ghosts_, settings_.axisymmetric);
}

template <class MemorySpace>
void Solver<MemorySpace>::imposeAffineDeformation(Mat3 const& A, Vec3 const& b)
{
    auto X = p_.X;
    auto x = p_.x;
    auto u = p_.u;
    auto v = p_.v;
    stepFor(
        "tlsph::Solver::imposeAffineDeformation", execution_space(), 0, p_.numOwned,
        KOKKOS_LAMBDA(int i) {
            Vec3 const Xi = loadVector(X, i);
            Vec3 xi = A * Xi;
            for (int c = 0; c < 3; ++c)
            {
                xi[c] += b[c];
                x(i, c) = xi[c];
                u(i, c) = xi[c] - Xi[c];
                v(i, c) = 0.0;
            }
        });
    refreshForces();
}

template <class MemorySpace>
void Solver<MemorySpace>::fillHostDetails(StepStatus& status) const
{
    if (status.particle < 0 || status.particle >= p_.numOwned)
        return;
    std::pair<std::size_t, std::size_t> const one(std::size_t(status.particle), std::size_t(status.particle) + 1);
    auto bh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(p_.body, one));
    auto gh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(p_.gid, one));
    status.body = bh(0);
    status.gid = gh(0);
}

template <class MemorySpace>
StepStatus Solver<MemorySpace>::problemStatus(int key, StepStatus status) const
{
    status.particle = key / 2;
    if (key % 2 == int(StepFlags<MemorySpace>::Inverted))
    {
        status.code = StepStatus::InvertedParticle;
        std::pair<std::size_t, std::size_t> const one(std::size_t(status.particle), std::size_t(status.particle) + 1);
        auto Fh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(),
                                                      Kokkos::subview(p_.F, one, Kokkos::ALL, Kokkos::ALL));
        Mat3 m;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                m(a, b) = Fh(0, a, b);
        status.value = det(m);
    }
    else
    {
        status.code = StepStatus::NotFinite;
    }
    fillHostDetails(status);
    return status;
}

template <class MemorySpace>
StepStatus Solver<MemorySpace>::step()
{
    StepStatus status;
    double dt = settings_.fixedDt;
    if (dt <= 0.0)
    {
        if (dtNextValid_)
        {
            dt = settings_.cfl * dtNext_;
            timeStepParticle_ = dtNextParticle_;
        }
        else
        {
            dt = stableTimeStep();
        }
    }
    if (firstDt_ == 0.0)
        firstDt_ = dt;
    double const floor = settings_.dtFloor > 0.0 ? settings_.dtFloor : 1e-6 * firstDt_;
    status.step = step_;
    status.time = time_;
    if (!(dt > 0.0) || !(dt >= floor))
    {
        status.code = math::isfinite(dt) && dt > 0.0 ? StepStatus::TimeStepCollapse : StepStatus::NotFinite;
        status.value = dt;
        status.particle = timeStepParticle_; // the particle that limits the step (on its rank)
        fillHostDetails(status);
        return shareStatus(status, dtNextReduction_.limitRank);
    }
    dt_ = dt;
    double maxMove2 = 0.0;
    kickDrift(dt, time_ + 0.5 * dt, contact_.active() ? &maxMove2 : nullptr);
    {
        Impl::PhaseTimer<execution_space> t(timers_.halo, settings_.timePhases);
        exchangeMotion();
    }
    if (reference_.updatedLagrangian())
    {
        Impl::PhaseTimer<execution_space> t(timers_.neighbors, settings_.timePhases);
        reference_.searchCurrent(p_, ghosts_);
    }
    {
        Impl::PhaseTimer<execution_space> t(timers_.ghosts, settings_.timePhases);
        refreshGhostMotion(ghosts_, p_);
    }
    if (breaking_.pairCriteria()) // brittle fracture: before F is formed from the pairs that remain
    {
        Impl::PhaseTimer<execution_space> t(timers_.pairBreaking, settings_.timePhases);
        breaking_.breakStretchedPairs(p_, bodies_, ghosts_, reference_, axisymmetry());
    }
    launchKinematicsStress(dt, true);
    {
        Impl::PhaseTimer<execution_space> t(timers_.halo, settings_.timePhases);
        exchangeStressState();
    }
    {
        Impl::PhaseTimer<execution_space> t(timers_.ghosts, settings_.timePhases);
        refreshGhostStressState();
    }
    if (breaking_.failureModels() && !reference_.updatedLagrangian())
    {
        // Particles that failed in this stress update lose their pairs before the force. The
        // kernels read the failure count on the device and return at once when it is zero:
        // nothing comes back to the host.
        Impl::PhaseTimer<execution_space> t(timers_.pairBreaking, settings_.timePhases);
        breaking_.breakFailedPairs(p_, bodies_, flags_, ghosts_, reference_, axisymmetry());
    }
    {
        Impl::PhaseTimer<execution_space> t(timers_.contact, settings_.timePhases);
        contact_.apply(p_, dt, maxMove2); // contact between bodies: its forces, for the force kernel
    }
    forceKick(dt, time_ + dt, true);
    auto const [limit, problem] = reduceStepLimit();
    // The step's one wait for the host: on many ranks also its one global reduction.
    StepReduction const all = reduceStep(limit, problem != StepFlags<MemorySpace>::none);
    if (all.problemRank != StepReduction::noProblem)
    {
        status.step = step_ + 1;
        status.time = time_ + dt;
        dtNextValid_ = false;
        return shareStatus(problem != StepFlags<MemorySpace>::none ? problemStatus(problem, status) : status,
                           all.problemRank);
    }
    dtNext_ = all.limit;
    dtNextParticle_ = all.limitRank == ranks_.rank() ? limit.loc : -1;
    dtNextReduction_ = all;
    dtNextValid_ = true;
    time_ += dt;
    ++step_;
    status.step = step_;
    status.time = time_;
    return status;
}

template <class MemorySpace>
StepStatus Solver<MemorySpace>::run(double endTime, long maxSteps)
{
    StepStatus status;
    status.step = step_;
    status.time = time_;
    for (long s = 0; s < maxSteps && time_ < endTime; ++s)
    {
        status = step();
        if (!status.ok())
            return status;
    }
    return status;
}

} // namespace tlsph
