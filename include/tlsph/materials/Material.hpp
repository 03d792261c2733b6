#pragma once
// One material point model: a strength model, an equation of state and a damage model chosen
// by enum, combined in one copyable struct of scalars (no virtual functions, so that it can be
// captured by value in Kokkos kernels on any backend). Built on the host by makeMaterial()
// (tlsph/materials/MaterialParameters.hpp), which validates the constants.
//
// Conventions: Cauchy stress positive in tension, sigma = s - p I with pressure p positive in
// compression; mu = rho/rho0 - 1; internal energy E per unit REFERENCE volume.
//
// Stress update (updateStress), in this order:
//  1. failed point: s = 0, p = max(p_EOS, 0) (no deviator, no tension); nothing else changes;
//  2. objective (Jaumann) trial deviator, forward Euler (the paper's eq. 62):
//       s* = s + dt (2G dev(d) + w s - s w),   w = skew(L), d = sym(L), L = Fdot F^-1
//     (sigma_dot = C:d + W sigma - sigma W; a body in rigid rotation R = exp(W t) carries
//     sigma(t) = R sigma0 R^T: the sign is checked by a test);
//  3. the strength model's return map on s* (elastic: none; EPP, linear hardening and JC: J2
//     radial return), giving d eps_p, and the plastic work rate sigma_y d eps_p / dt per unit
//     current volume (sigma_y the flow stress at the end of the step);
//  4. pressure from the EOS at the end-of-step density ratio and the given energy;
//  5. Johnson-Cook only: temperature += beta sigma_y d eps_p / (rho c_v);
//  6. damage: D += d eps_p / eps_f (JC damage), D = max(D, eps_p / eps_p_max) when a maximum
//     plastic strain is set, D = 1 when a spall criterion is set and the updated stress crosses
//     it (SpallFailure); at D >= 1 the point fails in this step: D = 1, failed = 1, and the
//     failed-point stress of step 1 is returned.
#include <tlsph/SmallMatrix.hpp>
#include <tlsph/materials/ElasticPerfectlyPlastic.hpp>
#include <tlsph/materials/J2.hpp>
#include <tlsph/materials/JohnsonCookDamage.hpp>
#include <tlsph/materials/JohnsonCookStrength.hpp>
#include <tlsph/materials/LinearEOS.hpp>
#include <tlsph/materials/LinearHardeningPlastic.hpp>
#include <tlsph/materials/LinearElastic.hpp>
#include <tlsph/materials/LinearPolynomialEOS.hpp>
#include <tlsph/materials/MaxPlasticStrainFailure.hpp>
#include <tlsph/materials/MieGruneisenEOS.hpp>
#include <tlsph/materials/SpallFailure.hpp>

namespace tlsph
{
enum class StrengthModel
{
    Elastic,                 // linear elastic deviator, no yield
    ElasticPerfectlyPlastic, // J2, constant sigma_y
    JohnsonCook,             // J2, Johnson-Cook flow stress, adiabatic heating
    LinearHardening          // J2, sigma_y = sigma_y0 + H eps_p (bilinear elastic-plastic)
};

enum class EosModel
{
    Linear,           // p = K mu
    LinearPolynomial, // LS-DYNA EOS_LINEAR_POLYNOMIAL
    MieGruneisen      // LS-DYNA EOS_GRUNEISEN
};

enum class DamageModel
{
    None,       // only the optional maximum plastic strain criterion
    JohnsonCook // JC (1985) cumulative damage, plus the optional maximum plastic strain
};

// History variables of one material point.
struct MaterialPointState
{
    double epsP = 0.0;        // equivalent plastic strain
    double epsPRate = 0.0;    // equivalent plastic strain rate of the last step [1/s]
    double temperature = 0.0; // [K]; start from Material::initialState() (room temperature)
    double damage = 0.0;      // D in [0, 1]
    int failed = 0;           // 1 once D >= 1
};

struct Material
{
    double rho0 = 0.0; // reference density [kg/m^3]
    double roomTemperature = 293.15;
    LinearElastic elastic; // G is the shear modulus of the deviatoric update

    StrengthModel strengthModel = StrengthModel::Elastic;
    ElasticPerfectlyPlastic epp;
    LinearHardeningPlastic linearHardening;
    JohnsonCookStrength johnsonCook;

    EosModel eosModel = EosModel::Linear;
    LinearEOS linearEos;
    LinearPolynomialEOS polynomialEos;
    MieGruneisenEOS mieGruneisen;

    DamageModel damageModel = DamageModel::None;
    JohnsonCookDamage johnsonCookDamage;
    MaxPlasticStrainFailure maxPlasticStrain;
    SpallFailure spall;

    KOKKOS_INLINE_FUNCTION double shearModulus() const { return elastic.G; }
    // Whether a material point can fail (damage, plastic strain or spall criterion).
    KOKKOS_INLINE_FUNCTION bool canFail() const
    {
        return damageModel != DamageModel::None || maxPlasticStrain.active() || spall.active();
    }

    // Reference (mu = 0, E = 0) bulk modulus of the EOS: K, C1 or rho0 C0^2.
    KOKKOS_INLINE_FUNCTION double bulkModulus() const
    {
        switch (eosModel)
        {
        case EosModel::LinearPolynomial:
            return polynomialEos.referenceBulkModulus();
        case EosModel::MieGruneisen:
            return mieGruneisen.referenceBulkModulus();
        default:
            return linearEos.referenceBulkModulus();
        }
    }

    KOKKOS_INLINE_FUNCTION MaterialPointState initialState() const
    {
        MaterialPointState s;
        s.temperature = roomTemperature;
        return s;
    }

    // EOS pressure at rho/rho0 = rhoRatio and internal energy E per unit reference volume.
    KOKKOS_INLINE_FUNCTION double pressure(double rhoRatio, double energy) const
    {
        double const mu = rhoRatio - 1.0;
        switch (eosModel)
        {
        case EosModel::LinearPolynomial:
            return polynomialEos.pressure(mu, energy);
        case EosModel::MieGruneisen:
            return mieGruneisen.pressure(mu, energy);
        default:
            return linearEos.pressure(mu, energy);
        }
    }

    // Isentropic bulk modulus K_s = rho dp/drho|_s = (1 + mu) dp/dmu|_E + p dp/dE / (1 + mu)
    // (de = p/rho^2 drho along an isentrope, E = rho0 e).
    KOKKOS_INLINE_FUNCTION double isentropicBulkModulus(double rhoRatio, double energy) const
    {
        double const mu = rhoRatio - 1.0;
        double dpdmu = 0.0, dpdE = 0.0;
        switch (eosModel)
        {
        case EosModel::LinearPolynomial:
            polynomialEos.derivatives(mu, energy, dpdmu, dpdE);
            break;
        case EosModel::MieGruneisen:
            mieGruneisen.derivatives(mu, energy, dpdmu, dpdE);
            break;
        default:
            linearEos.derivatives(mu, energy, dpdmu, dpdE);
            break;
        }
        double k = rhoRatio * dpdmu;
        if (dpdE != 0.0) // the linear EOS has none: no second pressure and division
            k += pressure(rhoRatio, energy) * dpdE / rhoRatio;
        return k;
    }

    // Sound speed for the time step, c = sqrt((K + 4G/3) / rho), rho = rho0 rhoRatio, with
    // K = max(reference bulk modulus, isentropic tangent bulk modulus at (rhoRatio, energy)):
    // equal to sqrt((K0 + 4G/3)/rho0) at the reference state, never below the reference
    // stiffness, and stiffening with compression (shock states) so that the CFL step stays safe.
    KOKKOS_INLINE_FUNCTION double soundSpeed(double rhoRatio, double energy = 0.0) const
    {
        double const k0 = bulkModulus();
        double const ks = isentropicBulkModulus(rhoRatio, energy);
        double const k = ks > k0 ? ks : k0;
        return math::sqrt((k + 4.0 * elastic.G / 3.0) / (rho0 * rhoRatio));
    }

    // Current flow stress of a point (0 for a failed point, a very large value for elastic).
    KOKKOS_INLINE_FUNCTION double yieldStress(MaterialPointState const& state) const
    {
        if (state.failed)
            return 0.0;
        switch (strengthModel)
        {
        case StrengthModel::ElasticPerfectlyPlastic:
            return epp.yieldStress;
        case StrengthModel::LinearHardening:
            return linearHardening.flowStress(state.epsP);
        case StrengthModel::JohnsonCook:
            return johnsonCook.flowStress(state.epsP, state.epsPRate, state.temperature);
        default:
            return 1.0e300;
        }
    }

    // Advance the Cauchy stress over dt (see the header comment for the steps).
    //   sigmaOld: Cauchy stress at the start; d, w: rate of deformation sym(L) and spin skew(L);
    //   rhoRatio = rho/rho0 at the end of the step; energy = internal energy per unit reference
    //   volume; plasticWorkRate: sigma_y d eps_p / dt per unit current volume (0 if dt <= 0).
    KOKKOS_INLINE_FUNCTION void updateStress(Mat3 const& sigmaOld, Mat3 const& d, Mat3 const& w,
                                             double rhoRatio, double energy, double dt,
                                             MaterialPointState& state, Mat3& sigmaNew,
                                             double& plasticWorkRate) const
    {
        plasticWorkRate = 0.0;
        double p = pressure(rhoRatio, energy);
        if (state.failed)
        {
            state.epsPRate = 0.0;
            sigmaNew = assembleStress(Mat3(), p > 0.0 ? p : 0.0);
            return;
        }
        double const G = elastic.G;
        // s* = s + dt (2G dev(d) + w s - s w), with w s - s w = M + M^T, M = w s (s symmetric, w
        // skew): one product, and s* symmetric by construction (its upper triangle mirrored).
        Mat3 const s = deviator(sigmaOld);
        Mat3 const dd = deviator(d);
        Mat3 const M = spinProduct(w, s);
        Mat3 sNew;
        for (int a = 0; a < 3; ++a)
            for (int b = a; b < 3; ++b)
            {
                sNew(a, b) = s(a, b) + dt * (2.0 * G * dd(a, b) + (M(a, b) + M(b, a)));
                sNew(b, a) = sNew(a, b);
            }

        double dEpsP = 0.0;
        double sigmaY = 0.0;
        switch (strengthModel)
        {
        case StrengthModel::ElasticPerfectlyPlastic:
            dEpsP = epp.returnMap(sNew, G);
            sigmaY = epp.yieldStress;
            break;
        case StrengthModel::LinearHardening:
            dEpsP = linearHardening.returnMap(sNew, G, state.epsP, sigmaY);
            break;
        case StrengthModel::JohnsonCook:
            dEpsP = johnsonCook.returnMap(sNew, G, state.epsP, state.temperature, dt, state.epsPRate * dt, sigmaY);
            break;
        default:
            break;
        }

        double const dWp = sigmaY * dEpsP; // per unit current volume
        state.epsP += dEpsP;
        state.epsPRate = dt > 0.0 ? dEpsP / dt : 0.0;
        plasticWorkRate = dt > 0.0 ? dWp / dt : 0.0;
        if (strengthModel == StrengthModel::JohnsonCook)
            state.temperature += johnsonCook.temperatureIncrement(dWp, rho0 * rhoRatio);

        if (damageModel == DamageModel::JohnsonCook)
            state.damage += johnsonCookDamage.increment(dEpsP, p, vonMises(sNew), state.epsPRate,
                                                        state.temperature);
        if (maxPlasticStrain.active())
        {
            double const dm = maxPlasticStrain.damage(state.epsP);
            state.damage = dm > state.damage ? dm : state.damage;
        }
        if (spall.active() && spall.fails(sNew, p))
            state.damage = 1.0;
        if (state.damage >= 1.0)
        {
            state.damage = 1.0;
            state.failed = 1;
            sNew = Mat3();
            p = p > 0.0 ? p : 0.0;
        }
        sigmaNew = assembleStress(sNew, p);
    }
};
} // namespace tlsph
