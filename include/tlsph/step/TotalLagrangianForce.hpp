#pragma once
// The total Lagrangian internal force of a particle, a gather over its reference pairs:
//   f_I = V_I sum_J V_J (P_J g_JI - P_I g_IJ)        variational form (Bonet & Lok 1999)
//   f_I = - V_I sum_J V_J (P_J - P_I) g_IJ             the paper's difference form (eq. 68)
// and Ganzenmueller's (2015) hourglass force
//   f_hg,I = - alpha E / 2 sum_J V_I V_J W(|X_IJ|) / |X_IJ|^2 (eps_I + eps_J) . x_IJ / |x_IJ|^2 x_IJ,
//   eps_I = F_I X_IJ - x_IJ,
// the part of the pair's motion that the deformation gradients do not explain. Templated on the
// dimension and the gradient source (tlsph/PairGradient.hpp, factored: the variational form reads
// Q_J = P_J A_J^T per neighbour, no g_JI); a broken pair's index is -1 - J.
// Axisymmetric 2D bodies (the flag Axisymmetric, so that the plane and 3D kernels stay as they are)
// sum the ring-weighted stress R P over the (r, z) plane, weight the hourglass pairs by their mean
// radius and add the hoop force -A_I P_tt,I (tlsph/step/Axisymmetric.hpp).
// Cohesive pairs (the flag Cohesive; tlsph/PairFailure.hpp) weight every pair term, the
// hourglass one included, by the pair's integrity phi_IJ = phi_JI: the force stays minus the
// derivative of the stored energy of F_I = I - sum_J phi_IJ V_J (u_J - u_I) (x) g_IJ.
#include <tlsph/BodyModel.hpp>
#include <tlsph/NeighborList.hpp>
#include <tlsph/PairGradient.hpp>
#include <tlsph/step/Axisymmetric.hpp>
#include <tlsph/DenseRows.hpp>
#include <tlsph/step/PackedPairSums.hpp>

#include <Kokkos_Core.hpp>

#include <type_traits>

namespace tlsph
{
namespace Impl
{
// The hourglass term's (eps_I + eps_J) . x_IJ / |x_IJ|^2 with eps_I = F_I X_IJ - x_IJ
// (Ganzenmueller 2015: the part of the pair's motion the deformation gradients do not explain),
// from d = X_J - X_I; xc gets x_IJ = x_J - x_I. Zero for coincident particles.
template <int Dim, class Tensors, class Vectors>
KOKKOS_INLINE_FUNCTION double hourglassStretch(double const (&Fi)[Dim][Dim], Tensors const& F, Vectors const& x,
                                               double const (&xi)[Dim], int j, double const (&d)[Dim],
                                               double (&xc)[Dim])
{
    double rc2 = 0.0;
    for (int c = 0; c < Dim; ++c)
    {
        xc[c] = x(j, c) - xi[c];
        rc2 += xc[c] * xc[c];
    }
    if (rc2 <= 0.0)
        return 0.0;
    double delta = 0.0;
    for (int c = 0; c < Dim; ++c)
    {
        double eps = -2.0 * xc[c];
        for (int b = 0; b < Dim; ++b)
            eps += (Fi[c][b] + F(j, c, b)) * d[b];
        delta += eps * xc[c];
    }
    return delta / rc2;
}
} // namespace Impl

template <int Dim, class Gradient, class MemorySpace, bool Axisymmetric = false, bool Cohesive = false>
struct TotalLagrangianForce
{
    PairRows rows; // the reference list's rows (tlsph/NeighborList.hpp)
    DenseScalars<LocalIndex const> indices;
    Gradient grad;
    Kokkos::View<BodyModel const*, MemorySpace> bodies;
    Kokkos::View<int const*, MemorySpace> body;
    DenseTensors<double const> P, F;
    DenseVectors<double const> x;
    DenseScalars<double const> volume0;
    // Factored gradients: Q_J = P_J A_J^T and r_J = P_J c_J (tlsph/PairGradient.hpp).
    DenseTensors<double const> Q;
    DenseVectors<double const> r;
    Axisymmetry axisymmetry;
    bool anyHourglass = false;
    DenseScalars<double const> phi; // Cohesive: the pairs' integrity
    // Host, compressed rows, stored kernel, 3D: the neighbours' blocks for the packed pair sums
    // (tlsph/step/PackedPairSums.hpp); null: the scalar loop.
    double const* neighbourBlocks = nullptr;

    // Whether this instantiation can take the packed pair sums (the solver sets neighbourBlocks
    // only where it can).
    static constexpr bool packable =
        Dim == 3 && !Axisymmetric && !Cohesive && std::is_same<Gradient, StoredKernel<3, MemorySpace>>::value;

    // The stress the pair sums carry: P_J, or R_J P_J for axisymmetric bodies.
    KOKKOS_INLINE_FUNCTION double flux(int j, int c, int b) const
    {
        if constexpr (Axisymmetric)
            return axisymmetry.ring(j) * P(j, c, b);
        else
            return P(j, c, b);
    }

    // Row i's pair sums: f (the difference form's, or the variational form's neighbour part),
    // gsum = sum_J V_J gradW (variational) and the hourglass force fhg.
    template <bool Variational, bool Hourglass>
    KOKKOS_INLINE_FUNCTION void pairSums(int i, typename Gradient::Row const& row, double const (&Pi)[Dim][Dim],
                                         double const (&Fi)[Dim][Dim], double const (&xi)[Dim], double hgScale,
                                         double (&f)[Dim], double (&gsum)[Dim], double (&fhg)[Dim]) const
    {
#ifdef TLSPH_PACKED_PAIR_SUMS
        if constexpr (Variational && packable)
            if (neighbourBlocks != nullptr)
            {
                packedPairSums<Hourglass>(i, rows.begin(i), rows.end(i), indices.data, grad.slope.data,
                                          grad.hgWeight.data, neighbourBlocks, f, gsum, fhg);
                if constexpr (Hourglass)
                    for (int c = 0; c < Dim; ++c)
                        fhg[c] *= hgScale;
                return;
            }
#endif
        PairIndex const end = rows.end(i);
        int const stride = rows.stride();
        for (PairIndex p = rows.begin(i); p < end; p += stride)
        {
            int const j = indices(p);
            if (j < 0 || j == i)
                continue; // broken, or the self pair
            double scale = 1.0;
            if constexpr (Cohesive)
                scale = phi(p);
            auto const q = grad.pair(row, p, j, scale); // V_J gradW (times phi)
            if constexpr (Variational)
            {
                for (int c = 0; c < Dim; ++c)
                {
                    double qg = 0.0;
                    for (int b = 0; b < Dim; ++b)
                        qg += Q(j, c, b) * q.gw[b];
                    f[c] -= qg;
                }
                for (int b = 0; b < Dim; ++b)
                    gsum[b] += q.gw[b];
            }
            else
            {
                // The pair's term summed apart and added to f once: a sum into f[c] per
                // component would chain Dim dependent additions per pair.
                double gij[Dim]; // V_J g_IJ
                grad.gIJ(i, q, grad.shepardTerm ? scale * grad.kernelValue(row, p, j) : 0.0, gij);
                for (int c = 0; c < Dim; ++c)
                {
                    double t = 0.0;
                    for (int b = 0; b < Dim; ++b)
                        t += (flux(j, c, b) - Pi[c][b]) * gij[b];
                    f[c] -= t;
                }
            }
            if constexpr (Hourglass)
            {
                double xc[Dim];
                double mag = scale * grad.hourglassWeight(p, j, q) * Impl::hourglassStretch<Dim>(Fi, F, x, xi, j, q.d, xc);
                if constexpr (Axisymmetric)
                    mag *= 0.5 * (axisymmetry.ring(i) + math::fabs(axisymmetry.ring(j))); // per radian
                for (int c = 0; c < Dim; ++c)
                    fhg[c] += mag * xc[c];
            }
        }
        if constexpr (Hourglass)
            for (int c = 0; c < Dim; ++c)
                fhg[c] *= hgScale; // -alpha E V_I / 2, once per row
    }

    // Internal and hourglass forces of particle i.
    KOKKOS_INLINE_FUNCTION void operator()(int i, double fOut[Dim], double fhgOut[Dim]) const
    {
        // Sums in locals, not through the output pointers: the compiler kept those in memory (a
        // store and a reload per pair; the gain measured within noise, perf/LOG.md).
        double f[Dim], fhg[Dim];
        BodyModel const& model = bodies(body(i));
        bool const variational = model.momentum == MomentumForm::Variational;
        double const alpha = anyHourglass ? model.hourglass : 0.0;
        double const hgScale = alpha > 0.0 ? -0.5 * alpha * model.youngsModulus() * volume0(i) : 0.0;
        auto const row = grad.row(i);
        double Pi[Dim][Dim], Fi[Dim][Dim], xi[Dim];
        for (int c = 0; c < Dim; ++c)
        {
            xi[c] = x(i, c);
            f[c] = fhg[c] = 0.0;
            for (int b = 0; b < Dim; ++b)
            {
                Pi[c][b] = flux(i, c, b);
                Fi[c][b] = alpha > 0.0 ? F(i, c, b) : 0.0;
            }
        }
        // Factored variational form (tlsph/PairGradient.hpp): sum_J V_J gradW, sum_J V_J W and
        // sum_J V_J W r_J, applied with Q_I and r_I after the loop.
        double gsum[Dim] = {}, rsum[Dim] = {}, wsum = 0.0;
        bool const shepardTerm = grad.shepardTerm;
        PairIndex const end = rows.end(i);
        int const stride = rows.stride();
        // The momentum form and the hourglass term as compile-time choices of the pair loop:
        // a loop without branches keeps its sums in registers (measured: perf/LOG.md).
        if (variational)
        {
            if (alpha > 0.0)
                pairSums<true, true>(i, row, Pi, Fi, xi, hgScale, f, gsum, fhg);
            else
                pairSums<true, false>(i, row, Pi, Fi, xi, hgScale, f, gsum, fhg);
        }
        else
        {
            if (alpha > 0.0)
                pairSums<false, true>(i, row, Pi, Fi, xi, hgScale, f, gsum, fhg);
            else
                pairSums<false, false>(i, row, Pi, Fi, xi, hgScale, f, gsum, fhg);
        }
        if (variational && shepardTerm)
        {
            // The sums with W in a pass of their own (Shepard and mixed corrections only), as in
            // the kinematics: the first pass keeps its sums in registers.
            for (PairIndex p = rows.begin(i); p < end; p += stride)
            {
                int const j = indices(p);
                if (j < 0 || j == i)
                    continue;
                double w = grad.kernelValue(row, p, j); // V_J W
                if constexpr (Cohesive)
                    w *= phi(p);
                for (int c = 0; c < Dim; ++c)
                    rsum[c] -= w * r(j, c);
                wsum += w;
            }
        }
        if (variational)
            for (int c = 0; c < Dim; ++c)
            {
                double qg = 0.0;
                for (int b = 0; b < Dim; ++b)
                    qg += Q(i, c, b) * gsum[b];
                f[c] -= qg;
                if (shepardTerm)
                    f[c] += r(i, c) * wsum + rsum[c];
            }
        if constexpr (Axisymmetric)
            f[0] -= P(i, 2, 2); // the hoop force over A_I (the factor of the next lines)
        for (int c = 0; c < Dim; ++c)
        {
            fOut[c] = f[c] * volume0(i);
            fhgOut[c] = fhg[c];
        }
    }

};

// The updated Lagrangian force in the same interface (no hourglass term).
template <int Dim, class UpdatedForce>
struct UpdatedLagrangianForceOf
{
    UpdatedForce force;
    KOKKOS_INLINE_FUNCTION void operator()(int i, double f[Dim], double fhg[Dim]) const
    {
        double f3[3];
        force(i, f3);
        for (int c = 0; c < Dim; ++c)
        {
            f[c] = f3[c];
            fhg[c] = 0.0;
        }
    }
};
} // namespace tlsph
