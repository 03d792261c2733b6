#pragma once
// Johnson-Cook (1983) strength, paper eq. 70-71:
//   sigma_y = (A + B eps_p^n) (1 + C ln epsdot*) (1 - T*^m),
//   epsdot* = epsdot_p / epsdot0, ln epsdot* clamped at 0 (no softening below epsdot0),
//   T* = (T - T_room) / (T_melt - T_room), clamped to [0, 1] (no strengthening below T_room,
//   sigma_y = 0 at and above T_melt).
// Adiabatic heating from plastic work: dT = beta * dW_p / (rho c_v), dW_p = sigma_y d eps_p per
// unit current volume, rho the current density, beta the Taylor-Quinney coefficient.
//
// The return map is a J2 radial return in which sigma_y depends on the plastic strain
// increment through hardening and rate: it solves
//   f(x) = q_trial - 3 G x - sigma_y(eps_p + x, x / dt, T) = 0,   x = d eps_p,
// (backward Euler in eps_p and its rate, temperature held at its start-of-step value) with a
// bracketed Newton iteration. f is strictly decreasing for B, C >= 0, f(0) > 0 on yield and
// f((q_trial - A theta) / 3G) <= 0 (theta the thermal factor), so the root is bracketed and
// unique. The iteration starts from the caller's guess where it lies inside the bracket (the last
// step's increment: the plastic rate changes little from step to step), else from the upper end
// (q_trial - sigma_y(eps_p, 0, T)) / 3G.
#include <tlsph/materials/J2.hpp>

namespace tlsph
{
struct JohnsonCookStrength
{
    double A = 0.0;        // initial yield stress [Pa]
    double B = 0.0;        // hardening modulus [Pa]
    double n = 1.0;        // hardening exponent
    double C = 0.0;        // strain-rate coefficient
    double m = 1.0;        // thermal softening exponent
    double epsdot0 = 1.0;  // reference plastic strain rate [1/s]
    double Troom = 293.15; // room (reference) temperature [K]
    double Tmelt = 1.0e30; // melt temperature [K]
    double beta = 0.9;     // Taylor-Quinney coefficient
    double cv = 1.0;       // specific heat [J/(kg K)]

    KOKKOS_INLINE_FUNCTION double homologousTemperature(double T) const
    {
        double const t = (T - Troom) / (Tmelt - Troom);
        return t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
    }

    KOKKOS_INLINE_FUNCTION double hardening(double epsP) const
    {
        return A + B * math::pow(epsP > 0.0 ? epsP : 0.0, n);
    }

    KOKKOS_INLINE_FUNCTION double rateFactor(double epsPRate) const
    {
        double const r = epsPRate / epsdot0;
        return r > 1.0 ? 1.0 + C * math::log(r) : 1.0;
    }

    KOKKOS_INLINE_FUNCTION double thermalFactor(double T) const
    {
        double const t = homologousTemperature(T);
        return t > 0.0 ? 1.0 - math::pow(t, m) : 1.0;
    }

    KOKKOS_INLINE_FUNCTION double flowStress(double epsP, double epsPRate, double T) const
    {
        return hardening(epsP) * rateFactor(epsPRate) * thermalFactor(T);
    }

    // Temperature rise for plastic work dWp per unit current volume at current density rho.
    KOKKOS_INLINE_FUNCTION double temperatureIncrement(double dWp, double rho) const
    {
        return beta * dWp / (rho * cv);
    }

    // s: trial deviator in, returned deviator out. Returns d eps_p; sigmaY receives the flow
    // stress at the end of the step (the radius the deviator was returned to; 0 when the step
    // is elastic). guess: a first d eps_p to try (ignored outside the bracket).
    //
    // The bracket starts as [0, (q - A theta) / 3G]: sigma_y >= A theta for any x >= 0 (B, C >= 0),
    // so f <= 0 at its upper end without evaluating the hardening's pow. Whether the step yields
    // at all (f(0) > 0, the flow stress at zero increment) is only evaluated when two iterates
    // have shown f <= 0 and none f > 0. The iteration stops on |f| <= 1e-14 q, or when a Newton
    // step dx is below 1e-5 of the iterate: its end point and the linearised flow stress
    // sy + dsy dx then satisfy q - 3G x - sy = 0 in the linear model, and the curve is within
    // |sigma_y''| dx^2 / 2 of it: about C sy (dx / x)^2 / 2 (the rate term's curvature
    // C sy / x^2 dominates), below 1e-11 of sy for C <= 0.2 (OFHC copper, C = 0.025: 1.3e-12).
    // Against a 1e-7 test this saves a hardening evaluation in most plastic steps (Taylor bar:
    // kinematics-stress 6.8 -> 6.5 s, every field and probe within 5e-12 of its magnitude).
    KOKKOS_INLINE_FUNCTION double returnMap(Mat3& s, double G, double epsP, double T, double dt, double guess,
                                            double& sigmaY) const
    {
        double const q = vonMises(s);
        sigmaY = 0.0;
        // For m >= 1, theta = 1 - T*^m >= 1 - T* (T* in [0, 1]; a pow rounds T*^m to at most T*),
        // so below A (1 - T*) the step is elastic without the thermal pow: a heated point that
        // unloads (the Taylor bar's foot after impact) skips it, with the same result.
        if (m >= 1.0 && q <= A * (1.0 - homologousTemperature(T)))
            return 0.0;
        double const theta = thermalFactor(T);
        if (q <= A * theta)
            return 0.0; // below the initial yield stress: elastic without the hardening's pow
        if (theta <= 0.0)
        { // molten: no strength
            s = 0.0 * s;
            return q / (3.0 * G);
        }
        double const invDt = dt > 0.0 ? 1.0 / dt : 0.0;
        double lo = 0.0;
        double hi = (q - A * theta) / (3.0 * G);
        bool yields = false; // f(0) > 0 shown
        int nonPositive = 0; // iterates with f <= 0 while yields is false
        double x = guess;
        if (!(guess > lo && guess < hi))
        {
            double const sy0 = hardening(epsP) * theta; // rate factor 1 at zero plastic rate
            if (q <= sy0)
                return 0.0;
            yields = true;
            hi = (q - sy0) / (3.0 * G);
            x = hi;
        }
        double dxOld = hi - lo;
        double dx = dxOld;
        double sy = 0.0;
        bool syAtX = false; // sy belongs to the final x
        for (int it = 0; it < 200; ++it)
        {
            double const e = epsP + x;
            double const h = hardening(e);
            double const rate = x * invDt;
            double const r = rateFactor(rate);
            sy = h * r * theta;
            double const f = q - 3.0 * G * x - sy;
            if (f > 0.0)
            {
                lo = x;
                yields = true;
            }
            else
            {
                hi = x;
                // A guess past the root gives f <= 0, and the Newton step from it lands left of the
                // root where f is convex (f'' = -sigma_y'' >= 0: hardening and rate terms concave,
                // away from the rate factor's kink at epsdot0): a second f <= 0 without a positive
                // one is the first sign of an elastic step. Where f is not convex the test may run
                // when it was not needed (one pow more); the bracket holds either way.
                if (!yields && ++nonPositive == 2)
                {
                    if (q <= hardening(epsP) * theta)
                        return 0.0; // f(0) <= 0: elastic
                    yields = true;
                }
            }
            if (math::fabs(f) <= 1.0e-14 * q || hi - lo <= 1.0e-15 * hi)
            {
                syAtX = true;
                break;
            }
            // df/dx = -3G - d sigma_y / dx
            double dsy = 0.0;
            if (e > 0.0 && B != 0.0)
                dsy += n * (h - A) / e * r * theta; // B n e^(n-1) from h = A + B e^n: no second pow
            if (rate > epsdot0 && x > 0.0)
                dsy += h * C / x * theta;
            double const df = -3.0 * G - dsy;
            double const xNewton = x - f / df;
            bool const outside = !(xNewton > lo && xNewton < hi);
            bool const slow = math::fabs(2.0 * f) > math::fabs(dxOld * df);
            dxOld = dx;
            if (outside || slow)
            {
                double const xm = 0.5 * (lo + hi);
                dx = xm - x;
                x = xm;
            }
            else
            {
                dx = xNewton - x;
                x = xNewton;
                if (math::fabs(dx) <= 1.0e-5 * x)
                {
                    sy += dsy * dx; // the linearised flow stress at the Newton end point
                    syAtX = true;
                    break;
                }
            }
            if (math::fabs(dx) <= 1.0e-16 * hi)
                break;
        }
        // The flow stress at the final iterate, so that the returned radius and d eps_p agree.
        if (!syAtX)
            sy = hardening(epsP + x) * rateFactor(x * invDt) * theta; // flowStress without a second thermal pow
        sigmaY = sy;
        s = (sy / q) * s;
        return x;
    }
};
} // namespace tlsph
