#pragma once
// Total Lagrangian kinematics and stress in one pass over the rows (one kernel per step):
//   F^n+1 = I - sum_J V_J (u_J - u_I) (outer) g_IJ                  (eq. 57)
//   Fdot  =   - sum_J V_J (v_J - v_I) (outer) g_IJ                  (eq. 58)
// then the particle's stress update (tlsph/step/StressUpdate.hpp) from F^n, F^n+1 and Fdot.
// F is updated in place: the loop reads only the neighbours' displacements and velocities,
// so neither F^n+1 nor Fdot is stored. Broken pairs carry a negative index (-1 - J).
// Templated on the dimension (no work on inactive components) and the gradient source
// (tlsph/PairGradient.hpp). Problems go to StepFlags, not to a reduction. Axisymmetric 2D
// bodies add the hoop stretch F_tt = r / R and its rate, and carry R P in the factors Q, r
// (tlsph/step/Axisymmetric.hpp).
// Cohesive pairs (the flag Cohesive, so that the plain kernels read nothing more per pair;
// tlsph/PairFailure.hpp): each pair weighted by its integrity phi, and the change of phi over the
// step in the rate. With phi^n+1 = phi^n + dphi and du^n+1 = du^n + dt dv,
//   F^n+1 - F^n = - sum_J V_J [phi_mid dt dv + dphi du_mid] (x) g,   phi_mid = phi^n+1 - dphi / 2,
//   du_mid = du^n+1 - dt dv / 2,
// exactly, so Fdot = Fdot_v + Fdot_phi with Fdot_phi = - sum_J (dphi / dt) V_J du_mid (x) g. The
// stress update sees both (the released pair's share of the stress goes), and the dissipated
// energy D_I += - m_I dt / (2 rho0_I) (P^n + P^n+1) : Fdot_phi (the trapezoid of the internal
// energy's own rule, eq. 56) is the part of that work that leaves the stored energy.
#include <tlsph/NeighborList.hpp>
#include <tlsph/PairGradient.hpp>
#include <tlsph/step/Axisymmetric.hpp>
#include <tlsph/DenseRows.hpp>
#include <tlsph/step/PackedPairSums.hpp>
#include <tlsph/step/StepFlags.hpp>
#include <tlsph/step/StressUpdate.hpp>

#include <Kokkos_Core.hpp>

#include <type_traits>

namespace tlsph
{
template <int Dim, class Gradient, class MemorySpace, bool Cohesive = false>
struct KinematicsStress
{
    PairRows rows; // the reference list's rows (tlsph/NeighborList.hpp)
    DenseScalars<LocalIndex const> indices;
    Gradient grad;
    DenseVectors<double const> u, v;
    typename Views<MemorySpace>::Tensor F;
    ParticleStress<MemorySpace> stress;
    StepFlags<MemorySpace> flags;
    // Factored gradients: Q_I = P_I A_I^T and r_I = P_I c_I for the force (tlsph/PairGradient.hpp).
    typename Views<MemorySpace>::Tensor Q;
    typename Views<MemorySpace>::Vector r;
    Axisymmetry axisymmetry;
    double dt = 0.0;
    // Cohesive: phi^n+1 and dphi per pair, whether a row has any dphi != 0, the dissipated
    // energy per particle.
    DenseScalars<double const> phi, dphi;
    DenseScalars<int const> rowChanged;
    DenseScalars<double> fractureWork;
    DenseScalars<double const> mass, rho0;
    // Host, compressed rows, stored kernel, 3D: the kinematics' blocks for the packed pair sums
    // (tlsph/step/PackedPairSums.hpp); null: the scalar loop.
    double const* neighbourBlocks = nullptr;
    int kinematicsChunkShift = 0; // their layout (tlsph/step/PackedPairSums.hpp)

    static constexpr bool packable = Dim == 3 && !Cohesive && std::is_same<Gradient, StoredKernel<3, MemorySpace>>::value;

    // The pair weights: phi^n+1 for F, phi_mid for the velocity rate, and dphi / dt for the phi
    // rate (0 with dt = 0: no history). A broken pair (index -1 - J) counts in the step its phi
    // fell to 0. Returns whether the pair contributes.
    KOKKOS_INLINE_FUNCTION bool weights(PairIndex p, bool changes, int& j, double& wF, double& wV, double& wR) const
    {
        wF = wV = 1.0;
        wR = 0.0;
        if constexpr (Cohesive)
        {
            double const change = changes ? dphi(p) : 0.0;
            if (j < 0)
            {
                if (change == 0.0)
                    return false;
                j = -1 - j;
            }
            wF = phi(p);
            wV = wF - 0.5 * change;
            wR = changes ? change / dt : 0.0;
            return true;
        }
        else
        {
            return j >= 0;
        }
    }

    KOKKOS_INLINE_FUNCTION void operator()(int i) const
    {
        auto const row = grad.row(i);
        double G[Dim][Dim] = {}, Gd[Dim][Dim] = {}; // sums of V (du) x g and V (dv) x g
        double Gr[Dim][Dim] = {};                   // cohesive: sum of (dphi / dt) V du_mid x g
        bool changes = false; // cohesive: this row's phi changed in this step (dt = 0: no history)
        if constexpr (Cohesive)
            changes = dt > 0.0 && rowChanged(i) != 0;
        double ui[Dim], vi[Dim];
        for (int a = 0; a < Dim; ++a)
        {
            ui[a] = u(i, a);
            vi[a] = v(i, a);
        }
        PairIndex const end = rows.end(i);
        int const stride = rows.stride();
        // Sums with the raw kernel gradient, the row's correction applied once after the loop.
        double H[Dim][Dim] = {}, Hd[Dim][Dim] = {}, hw[Dim] = {}, hwd[Dim] = {};
        double Hr[Dim][Dim] = {}, hwr[Dim] = {};
        bool packed = false;
#ifdef TLSPH_PACKED_PAIR_SUMS
        if constexpr (packable)
            if (neighbourBlocks != nullptr)
            {
                packedKinematicsSums(i, rows.begin(i), end, indices.data, grad.slope.data, neighbourBlocks,
                                     kinematicsChunkShift, H, Hd);
                packed = true;
            }
#endif
        for (PairIndex p = rows.begin(i); p < end && !packed; p += stride)
        {
            int j = indices(p);
            double wF, wV, wR;
            if (j == i || !weights(p, changes, j, wF, wV, wR))
                continue; // broken, or the self pair (no contribution)
            auto const q = grad.pair(row, p, j, 1.0); // V_J gradW
            for (int a = 0; a < Dim; ++a)
            {
                double const du = u(j, a) - ui[a];
                double const dv = v(j, a) - vi[a];
                for (int b = 0; b < Dim; ++b)
                {
                    H[a][b] += wF * du * q.gw[b];
                    Hd[a][b] += wV * dv * q.gw[b];
                }
                if (Cohesive && changes)
                {
                    double const duMid = wR * (du - 0.5 * dt * dv);
                    for (int b = 0; b < Dim; ++b)
                        Hr[a][b] += duMid * q.gw[b];
                }
            }
        }
        // The sums with W (a Shepard term: Shepard and mixed corrections only) in a pass of their
        // own, so that the first keeps its sums in registers (measured: perf/LOG.md).
        if (grad.shepardTerm)
            for (PairIndex p = rows.begin(i); p < end; p += stride)
            {
                int j = indices(p);
                double wF, wV, wR;
                if (j == i || !weights(p, changes, j, wF, wV, wR))
                    continue;
                double const w = grad.kernelValue(row, p, j); // V_J W
                for (int a = 0; a < Dim; ++a)
                {
                    double const du = u(j, a) - ui[a];
                    double const dv = v(j, a) - vi[a];
                    hw[a] += wF * du * w;
                    hwd[a] += wV * dv * w;
                    if (Cohesive && changes)
                        hwr[a] += wR * (du - 0.5 * dt * dv) * w;
                }
            }
        for (int a = 0; a < Dim; ++a)
            for (int b = 0; b < Dim; ++b)
            {
                double const cb = grad.shepardTerm ? grad.c(i, b) : 0.0; // c is empty without one
                G[a][b] = -hw[a] * cb;
                Gd[a][b] = -hwd[a] * cb;
                if constexpr (Cohesive)
                    Gr[a][b] = -hwr[a] * cb;
                for (int k = 0; k < Dim; ++k)
                {
                    double const A = grad.A(i, k, b);
                    G[a][b] += H[a][k] * A;
                    Gd[a][b] += Hd[a][k] * A;
                    if constexpr (Cohesive)
                        Gr[a][b] += Hr[a][k] * A;
                }
            }
        Mat3 Fn = Mat3::identity(), Fd, Fr;
        for (int a = 0; a < Dim; ++a)
            for (int b = 0; b < Dim; ++b)
            {
                Fn(a, b) -= G[a][b];
                Fd(a, b) = -Gd[a][b];
                if constexpr (Cohesive)
                {
                    Fr(a, b) = -Gr[a][b];
                    Fd(a, b) += Fr(a, b);
                }
            }
        if constexpr (Dim == 2)
            if (axisymmetry.on)
                axisymmetry.hoopKinematics(i, ui[0], vi[0], Fn, Fd);
        if constexpr (Cohesive)
        {
            Mat3 const Pold = loadTensor(stress.P, i);
            finishParticleStep(i, loadTensor(F, i), Fn, Fd, false, dt, F, stress, flags);
            // The trapezoid of the internal energy (StressUpdate.hpp), on Fdot_phi alone; in
            // axisymmetric bodies m = rho0 R A carries the ring weight as the energy's does.
            if (changes)
                fractureWork(i) -= 0.5 * dt * mass(i) / rho0(i) * ddot(Pold + loadTensor(stress.P, i), Fr);
        }
        else
        {
            finishParticleStep(i, loadTensor(F, i), Fn, Fd, false, dt, F, stress, flags);
        }
        tlsph::factorStress(i, stress.P, grad.A, grad.c, Q, r);
        if constexpr (Dim == 2)
            if (axisymmetry.on) // the force's factors carry R P (tlsph/step/Axisymmetric.hpp)
                axisymmetry.ringWeightFactors(i, Q, r);
    }
};
} // namespace tlsph
