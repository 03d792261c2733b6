#pragma once
// The moment matrix's inverse through Kokkos Kernels' batched serial LU (KokkosBatched): an
// implementation independent of the closed-form adjugate the solver uses (ClosedFormInverse,
// tlsph/CorrectedGradient.hpp), for tests and the perf harness:
//   computeCorrectedGradient<BatchedLUInverse>(space, list, x, volume, h, options).
// Needs Kokkos Kernels (link Kokkos::kokkoskernels); the tlsph library itself does not.
#include <tlsph/CorrectedGradient.hpp>

#include <KokkosBatched_InverseLU_Decl.hpp>
#include <KokkosBatched_LU_Decl.hpp>
#include <KokkosBatched_LU_Serial_Impl.hpp>
#include <KokkosBatched_SolveLU_Decl.hpp>
#include <Kokkos_Core.hpp>

namespace tlsph
{
struct BatchedLUInverse
{
    // LU factorisation of the active block (no pivoting: det = the product of U's diagonal), then
    // its inverse. Returns the determinant normalised by the block's scale, as ClosedFormInverse.
    KOKKOS_INLINE_FUNCTION static double invert(Mat3 const& m, int activeDim, Mat3& inv)
    {
        int const dim = activeDim < 1 ? 1 : (activeDim > 3 ? 3 : activeDim); // lets the compiler see <= 3
        double a[9], work[9];
        for (int r = 0; r < dim; ++r)
            for (int c = 0; c < dim; ++c)
                a[r * dim + c] = m(r, c);
        double scale = 0.0;
        for (int k = 0; k < dim * dim; ++k)
            scale += a[k] * a[k];
        scale = math::sqrt(scale / dim);
        Kokkos::View<double**, Kokkos::LayoutRight, Kokkos::AnonymousSpace> A(a, dim, dim);
        Kokkos::View<double*, Kokkos::LayoutRight, Kokkos::AnonymousSpace> W(work, dim * dim);
        KokkosBatched::SerialLU<KokkosBatched::Algo::LU::Unblocked>::invoke(A);
        double d = 1.0, s = 1.0;
        for (int k = 0; k < dim; ++k)
        {
            d *= A(k, k);
            s *= scale;
        }
        double const normalised = s > 0.0 ? d / s : 0.0;
        if (!(math::fabs(normalised) > 0.0) || !math::isfinite(normalised))
            return 0.0;
        KokkosBatched::SerialInverseLU<KokkosBatched::Algo::InverseLU::Unblocked>::invoke(A, W);
        inv = Mat3::identity();
        for (int r = 0; r < dim; ++r)
            for (int c = 0; c < dim; ++c)
                inv(r, c) = A(r, c);
        return normalised;
    }
};
} // namespace tlsph
