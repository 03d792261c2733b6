#pragma once
// The per-particle stress update of a step, shared by the total and the updated Lagrangian
// kernels: from F^n, F^n+1 and Fdot (TL) or L (UL) to the Cauchy stress (Jaumann rate with the
// material's strength, EOS and failure, or neo-Hookean), the bulk viscosity, the stress the
// momentum equation uses (P = J sigma F^-T for TL, sigma for UL), the density and the energy
// (eq. 56, trapezoidal in P for TL).
#include <tlsph/BodyModel.hpp>
#include <tlsph/ParticleSet.hpp>
#include <tlsph/SmallMatrix.hpp>
#include <tlsph/step/StepFlags.hpp>

#include <Kokkos_Core.hpp>

namespace tlsph
{
template <class MemorySpace>
struct ParticleStress
{
    Kokkos::View<BodyModel const*, MemorySpace> bodies;
    Kokkos::View<int const*, MemorySpace> body;
    typename Views<MemorySpace>::Tensor sigma, P;
    typename Views<MemorySpace>::Scalar rho, rho0, mass, energy, epsP, epsPRate, temperature, damage,
        viscousWork;
    typename Views<MemorySpace>::Int failed;

    ParticleStress() = default;
    ParticleStress(ParticleSet<MemorySpace> const& p, Kokkos::View<BodyModel*, MemorySpace> models)
        : bodies(models), body(p.body), sigma(p.sigma), P(p.P), rho(p.rho), rho0(p.rho0), mass(p.mass),
          energy(p.energy), epsP(p.epsP), epsPRate(p.epsPRate), temperature(p.temperature),
          damage(p.damage), viscousWork(p.viscousWork), failed(p.failed)
    {
    }

    // Updates particle i over dt; J = det(Fn). `updated`: Fd holds L itself and the forces use
    // sigma. Returns whether the new stress is finite; `newlyFailed` is set when the particle
    // failed now.
    KOKKOS_INLINE_FUNCTION bool operator()(int i, Mat3 const& Fo, Mat3 const& Fn, double J, Mat3 const& Fd,
                                           bool updated, double dt, bool& newlyFailed) const
    {
        BodyModel const& model = bodies(body(i));
        Mat3 const L = updated ? Fd : Fd * inverse(0.5 * (Fo + Fn));
        Mat3 const d = symmetricPart(L);
        Mat3 const w = skewPart(L);
        double const rhoRatio = 1.0 / J;
        double const r0 = rho0(i);
        double const rhoNew = r0 * rhoRatio;
        Mat3 sig;
        newlyFailed = false;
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
            model.material.updateStress(loadTensor(sigma, i), d, w, rhoRatio, r0 * energy(i), dt, st, sig,
                                        plasticWorkRate);
            epsP(i) = st.epsP;
            epsPRate(i) = st.epsPRate;
            temperature(i) = st.temperature;
            damage(i) = st.damage;
            newlyFailed = st.failed && !failed(i);
            failed(i) = st.failed;
        }
        // Bulk viscosity in compression.
        double const trd = trace(d);
        double q = 0.0;
        if (trd < 0.0 && dt > 0.0)
        {
            double const l = model.spacing;
            double const c = model.material.soundSpeed(rhoRatio, r0 * energy(i));
            q = rhoNew * l *
                (model.viscosityQuadratic * model.viscosityQuadratic * l * trd * trd - model.viscosityLinear * c * trd);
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
            Pn = eff * cofactor(Fn); // J sigma F^-T
            // ddot(P^n + P^n+1, Fd) term by term from the view (the same operations in the same
            // order): a Mat3 of P^n + P^n+1 on the stack, read back whole, stalled the forwarding
            // of the stores that had just written it.
            double work = 0.0;
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b)
                    work += (P(i, a, b) + Pn(a, b)) * Fd(a, b);
            de = 0.5 * dt / r0 * work;
        }
        energy(i) += de;
        viscousWork(i) += dt * q * (-trd) * mass(i) / rhoNew;
        storeTensor(sigma, i, sig);
        storeTensor(P, i, Pn);
        rho(i) = rhoNew;
        bool ok = true;
        for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
                ok = ok && math::isfinite(Pn(a, b));
        return ok;
    }
};

// The end of both kinematics kernels: stores F^n+1, reports a non-finite or inverted F (the
// particle's stress is then left alone), else updates the stress and reports a non-finite stress
// or a failure. `rate` is Fdot (TL) or L (UL, `updated`).
template <class MemorySpace, class TensorView>
KOKKOS_INLINE_FUNCTION void finishParticleStep(int i, Mat3 const& Fo, Mat3 const& Fn, Mat3 const& rate, bool updated,
                                               double dt, TensorView const& F, ParticleStress<MemorySpace> const& stress,
                                               StepFlags<MemorySpace> const& flags)
{
    storeTensor(F, i, Fn);
    double const J = det(Fn);
    if (!math::isfinite(J))
    {
        flags.report(i, StepFlags<MemorySpace>::NotFinite);
        return;
    }
    if (J <= 0.0)
    {
        flags.report(i, StepFlags<MemorySpace>::Inverted);
        return;
    }
    bool failedNow = false;
    if (!stress(i, Fo, Fn, J, rate, updated, dt, failedNow))
        flags.report(i, StepFlags<MemorySpace>::NotFinite);
    if (failedNow)
        flags.failedNow();
}
} // namespace tlsph
