#pragma once
// The physics one body uses, as a copyable struct read inside kernels (one entry per body).
#include <tlsph/Correction.hpp>
#include <tlsph/PairFailure.hpp>
#include <tlsph/SmoothingKernel.hpp>
#include <tlsph/materials/Material.hpp>

namespace tlsph
{
enum class Formulation
{
    TotalLagrangian,  // reference neighbourhood and gradients, fixed (the paper's method)
    UpdatedLagrangian // conventional SPH: current neighbourhood, searched again every step
};

enum class StressModel
{
    Hypoelastic, // the material's rate form: Jaumann update, plasticity, EOS (paper eq. 62)
    NeoHookean   // compressible neo-Hookean hyperelasticity from F: exactly objective, elastic
};

enum class MomentumForm
{
    Variational, // m_I a_I = V_I sum_J V_J (P_J g_JI - P_I g_IJ): conserves momentum exactly
    Difference   // paper eq. 68: a_I = -(1/rho0_I) sum_J V_J (P_J - P_I) g_IJ
};

struct BodyModel
{
    Material material;
    Formulation formulation = Formulation::TotalLagrangian;
    StressModel stressModel = StressModel::Hypoelastic;
    MomentumForm momentum = MomentumForm::Variational;
    KernelType kernel = KernelType::CubicSpline;
    Correction correction = Correction::TotalLagrangian;
    double spacing = 0.0; // particle spacing dx [m]: the viscosity length
    // Bulk (von Neumann-Richtmyer) viscosity q = rho l (Cq^2 l tr(d)^2 - Cl c tr(d)), tr(d) < 0.
    double viscosityQuadratic = 1.5; // Cq (LS-DYNA default)
    double viscosityLinear = 0.06;   // Cl (LS-DYNA default)
    // Hourglass control (Ganzenmueller 2015), dimensionless coefficient alpha (0: off).
    double hourglass = 0.0;
    // Brittle fracture: when a reference pair of this body breaks (tlsph/PairFailure.hpp).
    PairFailure pairFailure;

    // Young's modulus, for the hourglass force.
    KOKKOS_INLINE_FUNCTION double youngsModulus() const
    {
        double const K = material.bulkModulus(), G = material.elastic.G;
        return 9.0 * K * G / (3.0 * K + G);
    }
};

// Compressible neo-Hookean Cauchy stress: sigma = G/J (b - I) + lambda ln(J)/J I, b = F F^T.
KOKKOS_INLINE_FUNCTION Mat3 neoHookeanStress(Mat3 const& F, double G, double K)
{
    double const J = det(F);
    double const lambda = K - 2.0 * G / 3.0;
    Mat3 s = (G / J) * (F * transpose(F) - Mat3::identity());
    double const vol = lambda * math::log(J) / J;
    s(0, 0) += vol;
    s(1, 1) += vol;
    s(2, 2) += vol;
    return s;
}
} // namespace tlsph
