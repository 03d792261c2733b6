#pragma once
// Implementation of tlsph::Solver (included by tlsph/Solver.hpp).
#include <tlsph/Solver.hpp>

#include <Kokkos_Timer.hpp>

#include <algorithm>
#include <stdexcept>

namespace tlsph
{
namespace Impl
{
// Fenced, labelled timing of one phase into an accumulator.
template <class ExecutionSpace>
struct PhaseTimer
{
    double& sink;
    Kokkos::Timer timer;
    explicit PhaseTimer(double& s) : sink(s) {}
    ~PhaseTimer()
    {
        ExecutionSpace().fence();
        sink += timer.seconds();
    }
};

KOKKOS_INLINE_FUNCTION bool finite3(double a, double b, double c)
{
    return math::isfinite(a) && math::isfinite(b) && math::isfinite(c);
}
} // namespace Impl

template <class MemorySpace>
Solver<MemorySpace>::Solver(Particles particles, std::vector<BodyModel> const& bodies,
                            SolverSettings const& settings)
    : p_(particles), bodiesHost_(bodies), settings_(settings)
{
    setup();
}

template <class MemorySpace>
void Solver<MemorySpace>::setup()
{
    execution_space space;
    int const n = p_.numOwned;
    int const dim = settings_.dim;
    if (p_.dim != dim)
        throw std::invalid_argument("tlsph::Solver: particle set is " + std::to_string(p_.dim) +
                                    "D but the settings say " + std::to_string(dim) + "D");
    if (bodiesHost_.empty())
        throw std::invalid_argument("tlsph::Solver: no body models");
    int numUL = 0;
    for (auto const& b : bodiesHost_)
        numUL += b.formulation == Formulation::UpdatedLagrangian;
    if (numUL != 0 && numUL != int(bodiesHost_.size()))
        throw std::invalid_argument("tlsph::Solver: total and updated Lagrangian bodies cannot be mixed");
    anyUpdatedLagrangian_ = numUL > 0;

    bodies_ = Kokkos::View<BodyModel*, MemorySpace>("tlsph::Solver::bodies", bodiesHost_.size());
    auto bodiesMirror = Kokkos::create_mirror_view(bodies_);
    for (std::size_t b = 0; b < bodiesHost_.size(); ++b)
        bodiesMirror(b) = bodiesHost_[b];
    Kokkos::deep_copy(bodies_, bodiesMirror);

    // Reference state.
    auto X = p_.X;
    auto x = p_.x;
    auto u = p_.u;
    auto F = p_.F;
    auto rho = p_.rho;
    auto rho0 = p_.rho0;
    auto mass = p_.mass;
    auto V0 = p_.volume0;
    auto T = p_.temperature;
    auto body = p_.body;
    auto bodies = bodies_;
    int const numBodies = int(bodiesHost_.size());
    int badBody = -1;
    Kokkos::parallel_reduce(
        "tlsph::Solver::setup::reference", Kokkos::RangePolicy<execution_space>(space, 0, n),
        KOKKOS_LAMBDA(int i, int& bad) {
            for (int d = 0; d < 3; ++d)
            {
                x(i, d) = X(i, d);
                u(i, d) = 0.0;
                for (int e = 0; e < 3; ++e)
                    F(i, d, e) = d == e ? 1.0 : 0.0;
            }
            int const b = body(i);
            if (b < 0 || b >= numBodies)
            {
                bad = i;
                return;
            }
            rho(i) = rho0(i);
            V0(i) = mass(i) / rho0(i);
            T(i) = bodies(b).material.roomTemperature;
        },
        Kokkos::Max<int>(badBody));
    if (badBody >= 0)
        throw std::invalid_argument("tlsph::Solver: particle " + std::to_string(badBody) +
                                    " has a body index without a body model");

    // Mirror ghosts of the symmetry planes, appended after the owned particles.
    if (!settings_.symmetryPlanes.empty())
    {
        if (anyUpdatedLagrangian_)
            throw std::invalid_argument("tlsph::Solver: symmetry planes (mirror ghosts) need total "
                                        "Lagrangian bodies");
        double maxH = 0.0;
        auto hh = p_.h;
        Kokkos::parallel_reduce(
            "tlsph::Solver::setup::maxH", Kokkos::RangePolicy<execution_space>(space, 0, n),
            KOKKOS_LAMBDA(int i, double& m) { m = hh(i) > m ? hh(i) : m; }, Kokkos::Max<double>(maxH));
        p_ = addMirrorGhosts(p_, settings_.symmetryPlanes, 2.0 * maxH, ghosts_);
    }
    int const nt = p_.numTotal();

    radius_ = Kokkos::View<double*, MemorySpace>("tlsph::Solver::radius", nt);
    auto radius = radius_;
    auto h = p_.h;
    Kokkos::parallel_for(
        "tlsph::Solver::setup::radius", Kokkos::RangePolicy<execution_space>(space, 0, nt),
        KOKKOS_LAMBDA(int i) { radius(i) = 2.0 * h(i); });

    // Sized for ghosts too: F and Fnext_ swap every step.
    Fnext_ = Kokkos::View<double* [3][3], MemorySpace>("tlsph::Solver::Fnext", nt);
    Fdot_ = Kokkos::View<double* [3][3], MemorySpace>("tlsph::Solver::Fdot", nt);
    hourglassPower_ = Kokkos::View<double*, MemorySpace>("tlsph::Solver::hourglassPower", n);
    hourglassForce_ = Kokkos::View<double* [3], MemorySpace>("tlsph::Solver::hourglassForce", n);
    Kokkos::deep_copy(Fnext_, p_.F);

    {
        Impl::PhaseTimer<execution_space> t(timers_.neighbors);
        rebuildUpdatedLagrangian(); // for TL: the one reference build
    }

    // Pair (J, I) of every pair (I, J): the variational force needs g_JI. A ghost J has no row:
    // g_JI is the reflection of g of the pair (source of J, ghost of I with J's reflection).
    auto offsets = list_.offsets;
    auto indices = list_.indices;
    reverse_ = Kokkos::View<PairIndex*, MemorySpace>(
        Kokkos::ViewAllocateWithoutInitializing("tlsph::Solver::reverse"), list_.numPairs());
    reverseReflection_ = Kokkos::View<int*, MemorySpace>("tlsph::Solver::reverseReflection", list_.numPairs());
    auto reverse = reverse_;
    auto reverseRefl = reverseReflection_;
    auto ghostSource = ghosts_.source;
    auto ghostRefl = ghosts_.reflection;
    auto ghostOf = ghosts_.ghostOf;
    int missing = 0;
    Kokkos::parallel_reduce(
        "tlsph::Solver::setup::reverse", Kokkos::RangePolicy<execution_space>(space, 0, n),
        KOKKOS_LAMBDA(int i, int& miss) {
            for (PairIndex p = offsets(i); p < offsets(i + 1); ++p)
            {
                int row = indices(p), target = i, m = 0;
                if (row >= n) // a ghost
                {
                    m = ghostRefl(row - n);
                    target = ghostOf(i, m);
                    row = ghostSource(row - n);
                }
                PairIndex r = -1;
                if (target >= 0)
                    for (PairIndex q = offsets(row); q < offsets(row + 1); ++q)
                        if (indices(q) == target)
                        {
                            r = q;
                            break;
                        }
                reverse(p) = r;
                reverseRefl(p) = m;
                miss += r < 0;
            }
        },
        missing);
    if (missing > 0 && !anyUpdatedLagrangian_)
        throw std::invalid_argument("tlsph::Solver: the reference neighbour list is not symmetric (" +
                                    std::to_string(missing) +
                                    " pairs): particles of one body must share one smoothing length");

    fillReverseGradient();

    // Brittle fracture: pair failure criteria and pre-cracks (tlsph/PairFailure.hpp).
    rowLostPair_ = Kokkos::View<int*, MemorySpace>("tlsph::Solver::rowLostPair", n);
    anyPairFailure_ = false;
    for (auto const& b : bodiesHost_)
        anyPairFailure_ = anyPairFailure_ || b.pairFailure.active();
    if ((anyPairFailure_ || !settings_.preCracks.empty()) && anyUpdatedLagrangian_)
        throw std::invalid_argument("tlsph::Solver: pair failure and pre-cracks need total Lagrangian "
                                    "bodies (a reference pair list)");
    applyPreCracks();

    auto const [count, first] = countSingular(space, grad_);
    if (count > 0)
    {
        auto bh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p_.body);
        auto Xh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p_.X);
        throw std::runtime_error(
            "tlsph::Solver: the correction matrix of " + std::to_string(count) +
            " particle(s) is singular (too few or coplanar neighbours), first: particle " +
            std::to_string(first) + " of body " + std::to_string(bh(first)) + " at X = (" +
            std::to_string(Xh(first, 0)) + ", " + std::to_string(Xh(first, 1)) + ", " +
            std::to_string(Xh(first, 2)) + ")" +
            "; use more particles across the body or a larger smoothing length");
    }
    contact_ = Contact<MemorySpace>(p_, bodiesHost_, settings_.contact, dim); // contact between bodies
    refreshForces();
}

template <class MemorySpace>
void Solver<MemorySpace>::rebuildUpdatedLagrangian()
{
    execution_space space;
    int const n = p_.numOwned;
    SearchOptions so;
    so.dim = settings_.dim;
    so.includeSelf = true;
    so.filter = BodyFilter::SameBody;
    bool const current = anyUpdatedLagrangian_;
    list_ = buildNeighborList(space, current ? p_.x : p_.X, radius_, p_.body, n, p_.numTotal(), so);

    // Volumes: reference V0 for TL, current m / rho for UL.
    Kokkos::View<double*, MemorySpace> volume = p_.volume0;
    if (current)
    {
        volume = Kokkos::View<double*, MemorySpace>("tlsph::Solver::volume", n);
        auto mass = p_.mass;
        auto rho = p_.rho;
        Kokkos::parallel_for(
            "tlsph::Solver::volume", Kokkos::RangePolicy<execution_space>(space, 0, n),
            KOKKOS_LAMBDA(int i) { volume(i) = mass(i) / rho(i); });
    }
    pairMask_ = Kokkos::View<int*, MemorySpace>("tlsph::Solver::pairMask", list_.numPairs());
    Kokkos::deep_copy(pairMask_, 1);
    grad_ = CorrectedGradient<device_type>();
    grad_.g = Kokkos::View<double* [3], MemorySpace>("tlsph::Solver::g", list_.numPairs());
    grad_.w = Kokkos::View<double*, MemorySpace>("tlsph::Solver::w", list_.numPairs());
    grad_.shepard = Kokkos::View<double*, MemorySpace>("tlsph::Solver::shepard", n);
    grad_.B = Kokkos::View<double* [3][3], MemorySpace>("tlsph::Solver::B", n);
    grad_.status = Kokkos::View<int*, MemorySpace>("tlsph::Solver::status", n);
    recomputeGradientRows(std::vector<char>(), current ? p_.x : p_.X, volume);
}

template <class MemorySpace>
void Solver<MemorySpace>::recomputeGradientRows(std::vector<char> const& selected,
                                               typename Particles::V::Vector const& x,
                                               typename Particles::V::Scalar const& volume)
{
    // One pass per body, so that each body uses its own kernel and correction. The rows of each
    // body are listed once (bodies never change), so a full recomputation, as conventional SPH
    // does every step, copies nothing between host and device.
    execution_space space;
    int const n = p_.numOwned;
    std::vector<char> const* filter = selected.empty() ? nullptr : &selected;
    std::vector<Kokkos::View<int*, MemorySpace>> selectedRows;
    if (bodyRows_.empty() || filter)
    {
        auto bodyHost = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p_.body);
        std::vector<Kokkos::View<int*, MemorySpace>> lists;
        for (int b = 0; b < int(bodiesHost_.size()); ++b)
        {
            std::vector<int> rows;
            for (int i = 0; i < n; ++i)
                if (bodyHost(i) == b && (!filter || (*filter)[i]))
                    rows.push_back(i);
            Kokkos::View<int*, Kokkos::HostSpace> rh("rows", rows.size());
            for (std::size_t k = 0; k < rows.size(); ++k)
                rh(k) = rows[k];
            lists.push_back(Kokkos::create_mirror_view_and_copy(MemorySpace(), rh));
        }
        if (!filter)
            bodyRows_ = lists;
        else
            selectedRows = lists;
    }
    auto const& lists = filter ? selectedRows : bodyRows_;
    for (int b = 0; b < int(bodiesHost_.size()); ++b)
    {
        auto const& rd = lists[b];
        if (rd.extent(0) == 0)
            continue;
        GradientOptions opt;
        opt.dim = settings_.dim;
        opt.kernel = bodiesHost_[b].kernel;
        opt.correction = bodiesHost_[b].correction;
        grad_.correction = opt.correction;
        updateCorrectedGradient(space, list_, x, volume, p_.h, pairMask_, opt, grad_,
                                Kokkos::View<int const*, device_type>(rd), false);
    }
}

template <class MemorySpace>
void Solver<MemorySpace>::computeKinematics(StepStatus& status)
{
    Impl::PhaseTimer<execution_space> t(timers_.kinematics);
    execution_space space;
    int const n = p_.numOwned;
    auto offsets = list_.offsets;
    auto indices = list_.indices;
    auto g = grad_.g;
    auto u = p_.u;
    auto v = p_.v;
    auto V0 = p_.volume0;
    auto mass = p_.mass;
    auto rho = p_.rho;
    auto F = p_.F;
    auto Fnext = Fnext_;
    auto Fdot = Fdot_;
    bool const updated = anyUpdatedLagrangian_;
    double const dt = dt_;
    auto mask = pairMask_;
    Kokkos::MinLoc<double, int>::value_type worst;
    Kokkos::parallel_reduce(
        "tlsph::Solver::kinematics", Kokkos::RangePolicy<execution_space>(space, 0, n),
        KOKKOS_LAMBDA(int i, Kokkos::MinLoc<double, int>::value_type& w) {
            Mat3 G, Gd; // sums of V (du) x g and V (dv) x g
            for (PairIndex p = offsets(i); p < offsets(i + 1); ++p)
            {
                if (mask(p) == 0)
                    continue; // broken pair
                int const j = indices(p);
                double const vol = updated ? mass(j) / rho(j) : V0(j);
                for (int a = 0; a < 3; ++a)
                {
                    double const du = vol * (u(j, a) - u(i, a));
                    double const dv = vol * (v(j, a) - v(i, a));
                    for (int b = 0; b < 3; ++b)
                    {
                        G(a, b) += du * g(p, b);
                        Gd(a, b) += dv * g(p, b);
                    }
                }
            }
            Mat3 Fn;
            Mat3 Fd;
            if (updated)
            {
                Mat3 const L = -1.0 * Gd; // velocity gradient in the current configuration
                Mat3 const Fo = loadTensor(F, i);
                Fn = Fo + dt * (L * Fo);
                Fd = L; // for UL this holds L itself
            }
            else
            {
                Fn = Mat3::identity() - G; // eq. 57
                Fd = -1.0 * Gd;            // eq. 58
            }
            storeTensor(Fnext, i, Fn);
            storeTensor(Fdot, i, Fd);
            double J = det(Fn);
            if (!math::isfinite(J))
                J = -1e300;
            if (J < w.val)
            {
                w.val = J;
                w.loc = i;
            }
        },
        Kokkos::MinLoc<double, int>(worst));
    if (worst.val <= 0.0)
    {
        status.code = worst.val <= -1e299 ? StepStatus::NotFinite : StepStatus::InvertedParticle;
        status.particle = worst.loc;
        status.value = worst.val;
    }
}

template <class MemorySpace>
void Solver<MemorySpace>::computeStress(double dt, StepStatus& status)
{
    Impl::PhaseTimer<execution_space> t(timers_.stress);
    execution_space space;
    int const n = p_.numOwned;
    auto bodies = bodies_;
    auto body = p_.body;
    auto F = p_.F;
    auto Fnext = Fnext_;
    auto Fdot = Fdot_;
    auto sigma = p_.sigma;
    auto P = p_.P;
    auto rho = p_.rho;
    auto rho0 = p_.rho0;
    auto mass = p_.mass;
    auto energy = p_.energy;
    auto epsP = p_.epsP;
    auto epsPRate = p_.epsPRate;
    auto temperature = p_.temperature;
    auto damage = p_.damage;
    auto failed = p_.failed;
    auto viscousWork = p_.viscousWork;
    bool const updated = anyUpdatedLagrangian_;
    int bad = n;
    int newly = 0;
    Kokkos::parallel_reduce(
        "tlsph::Solver::stress", Kokkos::RangePolicy<execution_space>(space, 0, n),
        KOKKOS_LAMBDA(int i, int& firstBad, int& newlyFailed) {
            BodyModel const& model = bodies(body(i));
            Mat3 const Fo = loadTensor(F, i);
            Mat3 const Fn = loadTensor(Fnext, i);
            Mat3 const Fd = loadTensor(Fdot, i);
            double const J = det(Fn);
            Mat3 const L = updated ? Fd : Fd * inverse(0.5 * (Fo + Fn));
            Mat3 const d = symmetricPart(L);
            Mat3 const w = skewPart(L);
            double const rhoRatio = 1.0 / J;
            double const r0 = rho0(i);
            double const rhoNew = r0 * rhoRatio;
            Mat3 sig;
            if (model.stressModel == StressModel::NeoHookean)
            {
                sig = neoHookeanStress(Fn, model.material.elastic.G, model.material.bulkModulus());
            }
            else
            {
                MaterialPointState st;
                st.epsP = epsP(i);
                st.epsPRate = epsPRate(i);
                st.temperature = temperature(i);
                st.damage = damage(i);
                st.failed = failed(i);
                double plasticWorkRate = 0.0;
                model.material.updateStress(loadTensor(sigma, i), d, w, rhoRatio, r0 * energy(i), dt,
                                            st, sig, plasticWorkRate);
                epsP(i) = st.epsP;
                epsPRate(i) = st.epsPRate;
                temperature(i) = st.temperature;
                damage(i) = st.damage;
                newlyFailed += st.failed && !failed(i);
                failed(i) = st.failed;
            }
            // Bulk viscosity in compression.
            double const trd = trace(d);
            double q = 0.0;
            if (trd < 0.0 && dt > 0.0)
            {
                double const l = model.spacing;
                double const c = model.material.soundSpeed(rhoRatio, r0 * energy(i));
                q = rhoNew * l * (model.viscosityQuadratic * model.viscosityQuadratic * l * trd * trd -
                                  model.viscosityLinear * c * trd);
            }
            Mat3 eff = sig;
            for (int a = 0; a < 3; ++a)
                eff(a, a) -= q;
            Mat3 Pn;
            double de;
            if (updated)
            {
                Pn = eff; // UL forces use the Cauchy stress
                de = dt * ddot(eff, d) / rhoNew;
            }
            else
            {
                Pn = J * (eff * transpose(inverse(Fn)));
                de = 0.5 * dt / r0 * ddot(loadTensor(P, i) + Pn, Fd);
            }
            energy(i) += de;
            viscousWork(i) += dt * q * (-trd) * mass(i) / rhoNew;
            storeTensor(sigma, i, sig);
            storeTensor(P, i, Pn);
            rho(i) = rhoNew;
            bool ok = true;
            for (int a = 0; a < 3; ++a)
                ok = ok && Impl::finite3(Pn(a, 0), Pn(a, 1), Pn(a, 2));
            if (!ok && i < firstBad)
                firstBad = i;
        },
        Kokkos::Min<int>(bad), Kokkos::Sum<int>(newly));
    newlyFailed_ += newly;
    // The new deformation gradient becomes current.
    std::swap(p_.F, Fnext_);
    if (bad < n && status.ok())
    {
        status.code = StepStatus::NotFinite;
        status.particle = bad;
    }
}

template <class MemorySpace>
void Solver<MemorySpace>::computeForces()
{
    Impl::PhaseTimer<execution_space> t(timers_.force);
    execution_space space;
    int const n = p_.numOwned;
    auto offsets = list_.offsets;
    auto indices = list_.indices;
    auto gReverse = gReverse_;
    auto g = grad_.g;
    auto bodies = bodies_;
    auto body = p_.body;
    auto P = p_.P;
    auto F = p_.F;
    auto X = p_.X;
    auto x = p_.x;
    auto v = p_.v;
    auto a = p_.a;
    auto h = p_.h;
    auto V0 = p_.volume0;
    auto mass = p_.mass;
    auto rho = p_.rho;
    auto hgPower = hourglassPower_;
    auto hgForce = hourglassForce_;
    auto mask = pairMask_;
    bool const updated = anyUpdatedLagrangian_;
    int const dim = settings_.dim;
    double const bf[3] = {settings_.bodyForce[0], settings_.bodyForce[1], settings_.bodyForce[2]};
    Kokkos::parallel_for(
        "tlsph::Solver::force", Kokkos::RangePolicy<execution_space>(space, 0, n), KOKKOS_LAMBDA(int i) {
            BodyModel const& model = bodies(body(i));
            Mat3 const Pi = loadTensor(P, i);
            double f[3] = {0.0, 0.0, 0.0};
            double fhg[3] = {0.0, 0.0, 0.0};
            if (updated)
            {
                double const ri2 = rho(i) * rho(i);
                for (PairIndex p = offsets(i); p < offsets(i + 1); ++p)
                {
                    int const j = indices(p);
                    if (j == i)
                        continue;
                    double const rj2 = rho(j) * rho(j);
                    for (int c = 0; c < 3; ++c)
                        for (int b = 0; b < 3; ++b)
                            f[c] -= mass(i) * mass(j) * (Pi(c, b) / ri2 + P(j, c, b) / rj2) * g(p, b);
                }
            }
            else
            {
                bool const variational = model.momentum == MomentumForm::Variational;
                double const alpha = model.hourglass;
                double const E = alpha > 0.0 ? model.youngsModulus() : 0.0;
                SmoothingKernel kernel{model.kernel, dim, h(i)};
                Mat3 const Fi = alpha > 0.0 ? loadTensor(F, i) : Mat3();
                for (PairIndex p = offsets(i); p < offsets(i + 1); ++p)
                {
                    int const j = indices(p);
                    if (j == i || mask(p) == 0)
                        continue;
                    double const vj = V0(j);
                    if (variational)
                    {
                        for (int c = 0; c < 3; ++c)
                            for (int b = 0; b < 3; ++b)
                                f[c] += vj * (P(j, c, b) * gReverse(p, b) - Pi(c, b) * g(p, b));
                    }
                    else
                    {
                        for (int c = 0; c < 3; ++c)
                            for (int b = 0; b < 3; ++b)
                                f[c] -= vj * (P(j, c, b) - Pi(c, b)) * g(p, b);
                    }
                    if (alpha > 0.0)
                    {
                        // Ganzenmueller (2015): penalise the part of the pair's motion that the
                        // particles' deformation gradients do not explain.
                        double X0[3], xc[3];
                        for (int c = 0; c < 3; ++c)
                        {
                            X0[c] = X(j, c) - X(i, c);
                            xc[c] = x(j, c) - x(i, c);
                        }
                        double const r0 = math::sqrt(X0[0] * X0[0] + X0[1] * X0[1] + X0[2] * X0[2]);
                        double const rc = math::sqrt(xc[0] * xc[0] + xc[1] * xc[1] + xc[2] * xc[2]);
                        if (rc <= 0.0)
                            continue;
                        double delta = 0.0;
                        for (int c = 0; c < 3; ++c)
                        {
                            double epsI = -xc[c], epsJ = -xc[c];
                            for (int b = 0; b < 3; ++b)
                            {
                                epsI += Fi(c, b) * X0[b];
                                epsJ += F(j, c, b) * X0[b];
                            }
                            delta += (epsI + epsJ) * xc[c] / rc;
                        }
                        double const mag = -0.5 * alpha * E * V0(i) * vj * kernel.value(r0) / (r0 * r0) * delta;
                        for (int c = 0; c < 3; ++c)
                            fhg[c] += mag * xc[c] / rc;
                    }
                }
                for (int c = 0; c < 3; ++c)
                    f[c] *= V0(i);
            }
            double power = 0.0;
            for (int c = 0; c < 3; ++c)
            {
                a(i, c) = (f[c] + fhg[c]) / mass(i) + (c < dim ? bf[c] : 0.0);
                // Trapezoidal in time with the mid-step velocity, as velocity Verlet's own work:
                // f^n+1 . v^n+1/2 alone drifts by -(dt/2) k v^2 per step for a spring.
                power += 0.5 * (hgForce(i, c) + fhg[c]) * v(i, c);
                hgForce(i, c) = fhg[c];
            }
            hgPower(i) = power;
        });
}

template <class MemorySpace>
void Solver<MemorySpace>::kick(double dt, double t)
{
    Impl::PhaseTimer<execution_space> timer(timers_.integrate);
    auto v = p_.v;
    auto a = p_.a;
    auto mass = p_.mass;
    auto constraint = p_.constraint;
    auto pv = p_.prescribedV;
    double const ramp = settings_.rampTime > 0.0 ? (t < settings_.rampTime ? t / settings_.rampTime : 1.0) : 1.0;
    auto const injected = sum1_(
        "tlsph::Solver::kick", p_.numOwned, KOKKOS_LAMBDA(long i, double* work) {
            int const mask = constraint(i);
            for (int c = 0; c < 3; ++c)
            {
                double const free = v(i, c) + dt * a(i, c);
                if (mask & (1 << c))
                {
                    double const target = pv(i, c) * ramp;
                    // Work of the constraint force f_c = m (target - free) / dt on the particle,
                    // which moves at the prescribed velocity: f_c . v dt. (The kinetic-energy jump
                    // 0.5 m (target^2 - free^2) would miss the (dt a)^2 part: 4.8% of the energy
                    // put into a bar by a piston.)
                    work[0] += mass(i) * (target - free) * target;
                    v(i, c) = target;
                }
                else
                {
                    v(i, c) = free;
                }
            }
        });
    externalWork_ += injected[0];
}

template <class MemorySpace>
void Solver<MemorySpace>::drift(double dt)
{
    Impl::PhaseTimer<execution_space> timer(timers_.integrate);
    auto v = p_.v;
    auto x = p_.x;
    auto X = p_.X;
    auto u = p_.u;
    auto mass = p_.mass;
    int const dim = settings_.dim;
    double const bf[3] = {settings_.bodyForce[0], settings_.bodyForce[1], settings_.bodyForce[2]};
    auto const work = sum1_(
        "tlsph::Solver::drift", p_.numOwned, KOKKOS_LAMBDA(long i, double* wsum) {
            for (int c = 0; c < dim; ++c)
            {
                x(i, c) += dt * v(i, c);
                u(i, c) = x(i, c) - X(i, c);
                wsum[0] += dt * mass(i) * bf[c] * v(i, c);
            }
        });
    externalWork_ += work[0];
}

template <class MemorySpace>
double Solver<MemorySpace>::stableTimeStep() const
{
    execution_space space;
    auto bodies = bodies_;
    auto body = p_.body;
    auto h = p_.h;
    auto v = p_.v;
    auto rho = p_.rho;
    auto rho0 = p_.rho0;
    auto energy = p_.energy;
    Kokkos::MinLoc<double, int>::value_type limit;
    Kokkos::parallel_reduce(
        "tlsph::Solver::stableTimeStep", Kokkos::RangePolicy<execution_space>(space, 0, p_.numOwned),
        KOKKOS_LAMBDA(int i, Kokkos::MinLoc<double, int>::value_type& m) {
            Material const& mat = bodies(body(i)).material;
            double const ratio = rho(i) / rho0(i);
            double const c = mat.soundSpeed(ratio, rho0(i) * energy(i));
            double const speed = math::sqrt(v(i, 0) * v(i, 0) + v(i, 1) * v(i, 1) + v(i, 2) * v(i, 2));
            double dt = h(i) / (c + speed);
            if (!math::isfinite(dt))
                dt = -1.0; // NaN state: report this particle
            if (dt < m.val)
            {
                m.val = dt;
                m.loc = i;
            }
        },
        Kokkos::MinLoc<double, int>(limit));
    double const dtMin = limit.val;
    timeStepParticle_ = limit.loc;
    double const dtContact = contact_.stableTimeStep(p_, settings_.cfl); // contact between bodies
    return std::min(settings_.cfl * dtMin, dtContact);
}

template <class MemorySpace>
void Solver<MemorySpace>::fillReverseGradient()
{
    if (anyUpdatedLagrangian_)
        return;
    if (gReverse_.extent(0) != std::size_t(list_.numPairs()))
        gReverse_ = Kokkos::View<double* [3], MemorySpace>(
            Kokkos::ViewAllocateWithoutInitializing("tlsph::Solver::gReverse"), list_.numPairs());
    auto gr = gReverse_;
    auto g = grad_.g;
    auto reverse = reverse_;
    auto refl = reverseReflection_;
    Kokkos::parallel_for(
        "tlsph::Solver::fillReverseGradient",
        Kokkos::RangePolicy<execution_space>(execution_space(), 0, list_.numPairs()), KOKKOS_LAMBDA(int p) {
            PairIndex const r = reverse(p);
            for (int b = 0; b < 3; ++b)
                gr(p, b) = r >= 0 ? Impl::mirrorSign(refl(p), b) * g(r, b) : 0.0;
        });
}

template <class MemorySpace>
long Solver<MemorySpace>::breakFailedPairs()
{
    newlyFailed_ = 0;
    if (anyUpdatedLagrangian_)
        return 0; // UL neighbourhoods are searched again every step
    execution_space space;
    int const n = p_.numOwned;
    auto offsets = list_.offsets;
    auto indices = list_.indices;
    auto mask = pairMask_;
    auto failed = p_.failed;
    auto rowLost = rowLostPair_;
    long broken = 0;
    Kokkos::parallel_reduce(
        "tlsph::Solver::breakFailedPairs", Kokkos::RangePolicy<execution_space>(space, 0, n),
        KOKKOS_LAMBDA(int i, long& count) {
            int changed = 0;
            for (PairIndex p = offsets(i); p < offsets(i + 1); ++p)
            {
                int const j = indices(p);
                if (j != i && mask(p) != 0 && (failed(i) != 0 || failed(j) != 0))
                {
                    mask(p) = 0; // the same rule breaks (J, I) in row J
                    changed = 1;
                    ++count;
                }
            }
            rowLost(i) = changed;
        },
        broken);
    brokenPairs_ += broken;
    if (broken == 0)
        return 0;
    updateRowsThatLostPairs();
    return broken;
}

template <class MemorySpace>
long Solver<MemorySpace>::breakStretchedPairs()
{
    if (!anyPairFailure_)
        return 0;
    execution_space space;
    int const n = p_.numOwned;
    auto offsets = list_.offsets;
    auto indices = list_.indices;
    auto mask = pairMask_;
    auto rowLost = rowLostPair_;
    auto bodies = bodies_;
    auto body = p_.body;
    auto x = p_.x;
    auto X = p_.X;
    auto ghostSource = ghosts_.source;
    auto ghostRefl = ghosts_.reflection;
    auto ghostCentre = ghosts_.centre;
    auto damage = p_.pairDamage;
    long broken = 0;
    Kokkos::parallel_reduce(
        "tlsph::Solver::breakStretchedPairs", Kokkos::RangePolicy<execution_space>(space, 0, n),
        KOKKOS_LAMBDA(int i, long& count) {
            PairFailure const criterion = bodies(body(i)).pairFailure;
            int changed = 0;
            if (criterion.active())
                for (PairIndex p = offsets(i); p < offsets(i + 1); ++p)
                {
                    int const j = indices(p);
                    if (j == i || mask(p) == 0)
                        continue;
                    int const jOwned = j < n ? j : ghostSource(j - n);
                    if (damage(i) >= criterion.detachDamage || damage(jOwned) >= criterion.detachDamage)
                    {
                        mask(p) = 0; // a detached particle: the damage of both ends, same in row J
                        changed = 1;
                        ++count;
                        continue;
                    }
                    // x_J - x_I and X_J - X_I, formed so that the reverse pair (J, I) gets the
                    // negated bits: for a mirror particle J' of source S across a plane through c,
                    // the reflected components are 2c - (x_I + x_S), which the reverse pair
                    // (S, mirror of I) forms from the same sum.
                    double dx[3], dX[3];
                    if (j < n)
                        for (int a = 0; a < 3; ++a)
                        {
                            dx[a] = x(j, a) - x(i, a);
                            dX[a] = X(j, a) - X(i, a);
                        }
                    else
                    {
                        int const k = j - n, src = ghostSource(k), m = ghostRefl(k);
                        for (int a = 0; a < 3; ++a)
                            if ((m >> a) & 1)
                            {
                                double const twoC = 2.0 * ghostCentre(k, a);
                                dx[a] = twoC - (x(i, a) + x(src, a));
                                dX[a] = twoC - (X(i, a) + X(src, a));
                            }
                            else
                            {
                                dx[a] = x(src, a) - x(i, a);
                                dX[a] = X(src, a) - X(i, a);
                            }
                    }
                    if (criterion.breaks(pairStretch(dx, dX)))
                    {
                        mask(p) = 0;
                        changed = 1;
                        ++count;
                    }
                }
            rowLost(i) = changed;
        },
        broken);
    if (broken == 0)
        return 0;
    brokenPairs_ += broken;
    updateRowsThatLostPairs();
    return broken;
}

template <class MemorySpace>
long Solver<MemorySpace>::applyPreCracks()
{
    if (settings_.preCracks.empty())
        return 0;
    if (settings_.dim != 2)
        throw std::invalid_argument("tlsph::Solver: pre-cracks are cuts in the plane (2D); this problem is " +
                                    std::to_string(settings_.dim) + "D");
    int const n = p_.numOwned;
    auto const host = Kokkos::HostSpace();
    auto X = Kokkos::create_mirror_view_and_copy(host, p_.X);
    auto body = Kokkos::create_mirror_view_and_copy(host, p_.body);
    auto offsets = Kokkos::create_mirror_view_and_copy(host, list_.offsets);
    auto indices = Kokkos::create_mirror_view_and_copy(host, list_.indices);
    auto reverse = Kokkos::create_mirror_view_and_copy(host, reverse_);
    auto mask = Kokkos::create_mirror_view_and_copy(host, pairMask_);
    Kokkos::View<int*, Kokkos::HostSpace> refl("refl", ghosts_.numGhost);
    Kokkos::View<double* [3], Kokkos::HostSpace> centre("centre", ghosts_.numGhost);
    if (!ghosts_.empty())
    {
        Kokkos::deep_copy(refl, ghosts_.reflection);
        Kokkos::deep_copy(centre, ghosts_.centre);
    }
    for (auto const& c : settings_.preCracks)
        if (c.body < 0 || c.body >= int(bodiesHost_.size()))
            throw std::invalid_argument("tlsph::Solver: a pre-crack names body " + std::to_string(c.body) +
                                        ", which has no body model");
    Kokkos::View<int*, Kokkos::HostSpace> lost("lost", n);
    long broken = 0;
    auto breakPair = [&](PairIndex p)
    {
        if (p < 0 || mask(p) == 0)
            return;
        mask(p) = 0;
        ++broken;
        int const row = int(std::upper_bound(offsets.data(), offsets.data() + n + 1, p) - offsets.data()) - 1;
        lost(row) = 1;
    };
    for (int i = 0; i < n; ++i)
        for (PairIndex p = offsets(i); p < offsets(i + 1); ++p)
        {
            int const j = indices(p);
            if (j == i || mask(p) == 0)
                continue;
            double const a[2] = {X(i, 0), X(i, 1)}, b[2] = {X(j, 0), X(j, 1)};
            int const k = j - n, m = j >= n ? refl(k) : 0;
            bool crosses = false;
            for (auto const& c : settings_.preCracks)
            {
                if (c.body != body(i))
                    continue;
                crosses = crosses || segmentsCross(a, b, c.from, c.to);
                if (m != 0) // the whole body holds the cut's mirror image too
                {
                    double from[2], to[2];
                    for (int d = 0; d < 2; ++d)
                    {
                        from[d] = Impl::mirrorCoordinate(m, d, centre(k, d), c.from[d]);
                        to[d] = Impl::mirrorCoordinate(m, d, centre(k, d), c.to[d]);
                    }
                    crosses = crosses || segmentsCross(a, b, from, to);
                }
            }
            if (crosses)
            {
                breakPair(p);
                breakPair(reverse(p)); // (J, I) too, whatever the rounding of its own test
            }
        }
    Kokkos::deep_copy(pairMask_, mask);
    Kokkos::deep_copy(rowLostPair_, lost);
    brokenPairs_ += broken;
    if (broken > 0)
        updateRowsThatLostPairs();
    return broken;
}

template <class MemorySpace>
void Solver<MemorySpace>::updateRowsThatLostPairs()
{
    int const n = p_.numOwned;
    auto lostHost = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rowLostPair_);
    std::vector<char> selected(n);
    for (int i = 0; i < n; ++i)
        selected[i] = lostHost(i) != 0;
    // Rows that lost a pair get new C_I, B_I and g from their remaining reference pairs.
    recomputeGradientRows(selected, p_.X, p_.volume0);
    fillReverseGradient();
    updatePairDamage();
}

template <class MemorySpace>
void Solver<MemorySpace>::updatePairDamage()
{
    auto offsets = list_.offsets;
    auto indices = list_.indices;
    auto mask = pairMask_;
    auto damage = p_.pairDamage;
    Kokkos::parallel_for(
        "tlsph::Solver::pairDamage", Kokkos::RangePolicy<execution_space>(execution_space(), 0, p_.numOwned),
        KOKKOS_LAMBDA(int i) {
            int pairs = 0, broken = 0;
            for (PairIndex p = offsets(i); p < offsets(i + 1); ++p)
                if (indices(p) != i)
                {
                    ++pairs;
                    broken += mask(p) == 0;
                }
            damage(i) = pairs > 0 ? double(broken) / double(pairs) : 0.0;
        });
}

template <class MemorySpace>
void Solver<MemorySpace>::refreshForces()
{
    StepStatus status;
    double const saved = dt_;
    dt_ = 0.0;
    refreshGhostMotion(ghosts_, p_);
    computeKinematics(status);
    computeStress(0.0, status);
    refreshGhostStress(ghosts_, p_);
    dt_ = saved;
    computeForces();
    contact_.apply(p_, 0.0); // contact between bodies
}

template <class MemorySpace>
void Solver<MemorySpace>::imposeAffineDeformation(Mat3 const& A, Vec3 const& b)
{
    auto X = p_.X;
    auto x = p_.x;
    auto u = p_.u;
    auto v = p_.v;
    Kokkos::parallel_for(
        "tlsph::Solver::imposeAffineDeformation",
        Kokkos::RangePolicy<execution_space>(execution_space(), 0, p_.numOwned), KOKKOS_LAMBDA(int i) {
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
StepStatus Solver<MemorySpace>::step()
{
    StepStatus status;
    double dt = settings_.fixedDt;
    if (dt <= 0.0)
    {
        Impl::PhaseTimer<execution_space> t(timers_.timestep);
        dt = stableTimeStep();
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
        status.particle = timeStepParticle_; // the particle that limits the step
        if (status.particle >= 0 && status.particle < p_.numOwned)
        {
            auto bh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p_.body);
            auto gh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p_.gid);
            status.body = bh(status.particle);
            status.gid = gh(status.particle);
        }
        return status;
    }
    dt_ = dt;
    kick(0.5 * dt, time_ + 0.5 * dt);
    drift(dt);
    if (anyUpdatedLagrangian_)
    {
        Impl::PhaseTimer<execution_space> t(timers_.neighbors);
        rebuildUpdatedLagrangian();
    }
    refreshGhostMotion(ghosts_, p_);
    breakStretchedPairs(); // brittle fracture: before F is formed from the pairs that remain
    computeKinematics(status);
    if (status.ok())
        computeStress(dt, status);
    refreshGhostStress(ghosts_, p_);
    if (status.ok() && newlyFailed_ > 0)
        breakFailedPairs();
    if (!status.ok())
    {
        status.step = step_ + 1;
        status.time = time_ + dt;
        auto bh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p_.body);
        auto gh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p_.gid);
        if (status.particle >= 0)
        {
            status.body = bh(status.particle);
            status.gid = gh(status.particle);
        }
        return status;
    }
    computeForces();
    contact_.apply(p_, dt); // contact between bodies: adds its accelerations
    kick(0.5 * dt, time_ + dt);
    {
        auto hg = hourglassPower_;
        auto const power = sum1_(
            "tlsph::Solver::hourglassWork", p_.numOwned,
            KOKKOS_LAMBDA(long i, double* s) { s[0] += hg(i); });
        hourglassWork_ -= dt * power[0];
    }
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

template <class MemorySpace>
EnergyBalance Solver<MemorySpace>::energy() const
{
    auto v = p_.v;
    auto mass = p_.mass;
    auto e = p_.energy;
    auto vw = p_.viscousWork;
    auto const sums = sum3_(
        "tlsph::Solver::energy", p_.numOwned, KOKKOS_LAMBDA(long i, double* s) {
            s[0] += 0.5 * mass(i) * (v(i, 0) * v(i, 0) + v(i, 1) * v(i, 1) + v(i, 2) * v(i, 2));
            s[1] += mass(i) * e(i);
            s[2] += vw(i);
        });
    EnergyBalance b;
    b.kinetic = sums[0];
    b.internal = sums[1];
    b.viscous = sums[2];
    b.hourglass = hourglassWork_;
    b.external = externalWork_;
    b.contact = contact_.potentialEnergy();
    b.friction = contact_.frictionWork();
    return b;
}

template <class MemorySpace>
MomentumBalance Solver<MemorySpace>::momentum() const
{
    auto v = p_.v;
    auto x = p_.x;
    auto mass = p_.mass;
    MomentumBalance m;
    auto const sums = sum6_(
        "tlsph::Solver::momentum", p_.numOwned, KOKKOS_LAMBDA(long i, double* s) {
            double const mi = mass(i);
            s[0] += mi * v(i, 0);
            s[1] += mi * v(i, 1);
            s[2] += mi * v(i, 2);
            s[3] += mi * (x(i, 1) * v(i, 2) - x(i, 2) * v(i, 1));
            s[4] += mi * (x(i, 2) * v(i, 0) - x(i, 0) * v(i, 2));
            s[5] += mi * (x(i, 0) * v(i, 1) - x(i, 1) * v(i, 0));
        });
    for (int d = 0; d < 3; ++d)
    {
        m.linear[d] = sums[d];
        m.angular[d] = sums[3 + d];
    }
    return m;
}
} // namespace tlsph
