#pragma once
// 2D axisymmetric bodies: coordinates (r, z) = (x, y), the body a solid of revolution about the
// axis r = 0, every extensive quantity per radian. What the 2D total Lagrangian kernels do for it:
//
//   masses per radian           m_I = rho0 R_I A_I (A_I = dx^2 on a lattice, R_I = X_I,r the
//                               reference radius); the particle set's volume0 holds the areas A_I,
//                               so the corrected gradients and F are those of the (r, z) plane;
//   hoop stretch                F_tt,I = r_I / R_I = 1 + u_I,r / R_I, its rate Fdot_tt = v_I,r / R_I
//                               (the third diagonal entry of F, which is 1 in plane strain);
//   force                       f_I = A_I sum_J A_J (R_J P_J g_JI - R_I P_I g_IJ) - A_I P_tt,I e_r,
//                               the plane form with the ring-weighted stress R P, and the hoop force.
//
// Derivation. The internal energy per radian is E = sum_I V0_I W(F_I), V0_I = R_I A_I, with the
// in-plane block of F_I = I - sum_J A_J (u_J - u_I) (outer) g_IJ (eq. 57) and F_tt,I = r_I / R_I.
// The force on particle K is f_K = -dE/dx_K = -sum_I V0_I P_I : dF_I/dx_K (P = dW/dF, the first
// Piola-Kirchhoff stress). The in-plane block gives the variational form of Bonet & Lok (1999,
// CMAME 180:97), f_K = A_K sum_J A_J (R_J P_J g_JK - R_K P_K g_KJ): the plane one with R P in
// place of P. The hoop entry depends on particle K's own radius only, dF_tt,I / dx_K,r =
// delta_IK / R_K, which adds -V0_K P_tt,K / R_K = -A_K P_tt,K to f_K,r (no division by a radius).
// The energy equation (eq. 56, P : Fdot with Fdot_tt = v_r / R) is the rate of the same E. This
// is the total Lagrangian form of the cylindrical SPH of Petschek & Libersky (1993, J. Comput.
// Phys. 109:76): the divergence of r sigma over the (r, z) plane and the hoop stress over r (as in
// Garcia-Senz, Relano, Cabezon & Bravo 2009, MNRAS 392:346, with masses per radian).
//
// The axis is a mirror plane x = 0 (tlsph/MirrorGhosts.hpp): the image of a particle carries -u_r,
// -v_r, the same hoop stress and the radius -R, so R P is odd across the axis like the radial flux
// it is, and a uniform stress with P_rr = P_tt is in equilibrium to round-off up to the axis (a
// mirror weighted by +R instead, as the energy above would have it, leaves a force of the order of
// |P| / (rho dx) on the particles within a kernel radius of the axis). With -R the pairs with a
// mirror particle are not those of dE/dx_K, so the energy is conserved up to the work of those
// pairs, whose ring weights |R| < 2h are small: measured in tests/tstAxisymmetric.hpp. No particle
// lies on the axis: lattice points sit at R >= dx/2 (the cell centres), the hoop stretch divides by
// that, and a particle pushed onto or across the axis (r <= 0) has det F <= 0 and stops the run.
#include <tlsph/SmallMatrix.hpp>
#include <tlsph/DenseRows.hpp>

#include <Kokkos_Core.hpp>

namespace tlsph
{
struct Axisymmetry
{
    bool on = false;              // the case is axisymmetric (2D only)
    DenseVectors<double const> X; // reference positions: X_r is the ring weight R (-R on a mirror particle)

    KOKKOS_INLINE_FUNCTION double ring(int j) const { return X(j, 0); }

    // The factored force's Q_I = P_I A_I^T and r_I = P_I c_I carry R_I P_I (tlsph/PairGradient.hpp):
    // scales the plain factors of particle i, after each tlsph::factorStress of an axisymmetric
    // body (the stress update, and the rows a break recomputes).
    template <class TensorView, class VectorView>
    KOKKOS_INLINE_FUNCTION void ringWeightFactors(int i, TensorView const& Q, VectorView const& r) const
    {
        double const R = X(i, 0);
        bool const withR = r.extent(0) > 0; // r is empty without a Shepard term
        for (int a = 0; a < 3; ++a)
        {
            if (withR)
                r(i, a) *= R;
            for (int b = 0; b < 3; ++b)
                Q(i, a, b) *= R;
        }
    }

    // F_tt = r / R and Fdot_tt = v_r / R of particle i from its radial displacement and velocity.
    KOKKOS_INLINE_FUNCTION void hoopKinematics(int i, double ur, double vr, Mat3& F, Mat3& Fdot) const
    {
        double const R = X(i, 0);
        F(2, 2) = 1.0 + ur / R;
        Fdot(2, 2) = vr / R;
    }
};
} // namespace tlsph
