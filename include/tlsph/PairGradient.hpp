#pragma once
// The corrected gradient of a reference pair, g_IJ and g_JI, as the total Lagrangian step's
// neighbour loops read it. Two sources with one interface (tlsph/CorrectedGradient.hpp defines
// g_IJ = B_I^T t_IJ, t_IJ the kernel gradient with the body's correction):
//
//   RecomputedGradient  g_IJ evaluated in the loop from the reference positions X_I, X_J and
//                       per-row matrices (factored, below): the pair costs its 4-byte index and a
//                       kernel evaluation (the default).
//   StoredGradient      g_IJ and g_JI read from per-pair arrays filled once in double: 52 bytes
//                       per pair (index, two vectors) and no kernel evaluation.
//
// perf/README.md measures the two; tests/tstSolverPatch.hpp runs the patch tests with each.
#include <tlsph/Correction.hpp>
#include <tlsph/CorrectedGradient.hpp>
#include <tlsph/SmoothingKernel.hpp>
#include <tlsph/step/DenseRows.hpp>

#include <Kokkos_Core.hpp>

namespace tlsph
{
enum class PairGradientSource
{
    Automatic, // stored where the step runs on the host, recomputed on a GPU (perf/README.md)
    Recomputed,
    Stored
};

// g_IJ from the reference configuration, per pair, in registers, in factored form. Every
// correction's gradient is
//   g_IJ = A_I^T gradW_IJ - W_IJ c_I,   A_I = B_I / S_I (S_I = 1 without Shepard normalisation),
//                                      c_I = B_I^T grad S_I / S_I^2 (Shepard and Method A; else 0),
// so a loop sums over the pairs with the raw kernel gradient and applies A_I and c_I once per
// row: sum_J a_J (outer) g_IJ = [sum_J a_J (outer) gradW_IJ] A_I - [sum_J W_IJ a_J] (outer) c_I.
// The variational force needs g_JI = -A_J^T gradW_IJ - W_IJ c_J (a body's pairs share h), so
// with the per-particle Q_J = P_J A_J^T and r_J = P_J c_J (after the stress update)
//   P_J g_JI - P_I g_IJ = -(Q_I + Q_J) gradW_IJ + W_IJ (r_I - r_J).
// A pair then costs its index and one kernel evaluation, with no per-pair 3x3 work.
template <int Dim, class MemorySpace>
struct RecomputedGradient
{
    static constexpr int dim = Dim;
    static constexpr bool factored = true;
    DenseVectors<double const> X;
    Kokkos::View<double const*, MemorySpace> h;
    Kokkos::View<int const*, MemorySpace> body;
    Kokkos::View<GradientOptions const*, MemorySpace> options; // per body: kernel, correction
    // Per row, ghosts included (mirrors of their sources): A_I and c_I.
    DenseTensors<double const> A;
    DenseVectors<double const> c;
    bool shepardTerm = false; // some body's c_I is not zero

    struct Row
    {
        double X[Dim];
        double h, invH, sigma;
        KernelType kernel;
    };

    KOKKOS_INLINE_FUNCTION Row row(int i) const
    {
        Row r;
        r.kernel = options(body(i)).kernel;
        r.h = h(i);
        r.invH = 1.0 / r.h;
        r.sigma = SmoothingKernel{r.kernel, Dim, r.h}.sigma();
        for (int a = 0; a < Dim; ++a)
            r.X[a] = X(i, a);
        return r;
    }

    // The reference separation d = X_J - X_I, its length, the raw kernel value W(|d|) and its
    // gradient with respect to X_J.
    struct Pair
    {
        double d[Dim];
        double r0, w;
        double gw[Dim];
    };

    KOKKOS_INLINE_FUNCTION Pair pair(Row const& r, int j, bool /*full*/ = true) const
    {
        Pair q;
        double r2 = 0.0;
        for (int a = 0; a < Dim; ++a)
        {
            q.d[a] = X(j, a) - r.X[a];
            r2 += q.d[a] * q.d[a];
        }
        q.r0 = math::sqrt(r2);
        double f, df;
        SmoothingKernel{r.kernel, Dim, r.h}.shape(q.r0 * r.invH, f, df);
        q.w = r.sigma * f;
        double const s = q.r0 > 0.0 ? r.sigma * df * r.invH / q.r0 : 0.0;
        for (int a = 0; a < Dim; ++a)
            q.gw[a] = s * q.d[a];
        return q;
    }

    // W(|X_IJ|) / |X_IJ|^2, the hourglass term's weight of the pair.
    KOKKOS_INLINE_FUNCTION double hourglassWeight(PairIndex, Pair const& q) const { return q.w / (q.r0 * q.r0); }

    // g_IJ itself (the difference form of the momentum equation needs it per pair).
    KOKKOS_INLINE_FUNCTION void gIJ(int i, Pair const& q, double g[Dim]) const
    {
        for (int b = 0; b < Dim; ++b)
        {
            g[b] = -q.w * c(i, b);
            for (int k = 0; k < Dim; ++k)
                g[b] += A(i, k, b) * q.gw[k];
        }
    }
};

// Q_I = P_I A_I^T and r_I = P_I c_I of particle i: what the factored variational force reads.
template <class StressView, class AView, class CView, class QView, class RView>
KOKKOS_INLINE_FUNCTION void factorStress(int i, StressView const& P, AView const& A, CView const& c, QView const& Q,
                                         RView const& r)
{
    for (int a = 0; a < 3; ++a)
    {
        double ra = 0.0;
        for (int b = 0; b < 3; ++b)
        {
            double q = 0.0;
            for (int k = 0; k < 3; ++k)
                q += P(i, a, k) * A(i, b, k);
            Q(i, a, b) = q;
            ra += P(i, a, b) * c(i, b);
        }
        r(i, a) = ra;
    }
}

// A_I and c_I of the factored form from the rows' B_I, S_I and grad S_I (above).
template <class MemorySpace, class Gradient, class BodyView, class OptionsView>
void factorRowCorrections(Gradient const& grad, BodyView const& body, OptionsView const& options,
                          Kokkos::View<double* [3][3], MemorySpace> A, Kokkos::View<double* [3], MemorySpace> c)
{
    using exec = typename MemorySpace::execution_space;
    auto S = grad.shepard;
    auto gS = grad.gradShepard;
    auto B = grad.B;
    Kokkos::parallel_for(
        "tlsph::PairGradient::factorRows", Kokkos::RangePolicy<exec>(exec(), 0, A.extent(0)), KOKKOS_LAMBDA(int i) {
            Correction const corr = options(body(i)).correction;
            double s = usesShepard(corr) ? S(i) : 1.0;
            if (!(s > 0.0))
                s = 1.0; // an empty row (CorrectedGradient's fallback)
            bool const gradTerm = corr == Correction::Shepard || corr == Correction::MixedEulerian;
            for (int a = 0; a < 3; ++a)
            {
                double ca = 0.0;
                for (int b = 0; b < 3; ++b)
                {
                    A(i, a, b) = B(i, a, b) / s;
                    ca += B(i, b, a) * gS(i, b);
                }
                c(i, a) = gradTerm ? ca / (s * s) : 0.0;
            }
        });
}

// g_IJ and g_JI read from arrays filled once (per pair, in row I's order).
template <int Dim, class MemorySpace>
struct StoredGradient
{
    static constexpr int dim = Dim;
    static constexpr bool factored = false;
    static constexpr bool shepardTerm = false; // g is read whole: no separate Shepard term
    DenseVectors<double const> X;
    Kokkos::View<double const*, MemorySpace> h;
    Kokkos::View<int const*, MemorySpace> body;
    Kokkos::View<GradientOptions const*, MemorySpace> options;
    DenseVectors<double const> g;        // g_IJ
    DenseVectors<double const> gReverse; // g_JI
    DenseScalars<double const> hgWeight; // W(|X_IJ|) / |X_IJ|^2 (hourglass control)

    struct Row
    {
        double X[Dim];
        double h, sigma;
        KernelType kernel;
    };
    struct Pair
    {
        double d[Dim];
        double r0, w;
    };

    KOKKOS_INLINE_FUNCTION Row row(int i) const
    {
        Row r;
        r.kernel = options(body(i)).kernel;
        r.h = h(i);
        r.sigma = SmoothingKernel{r.kernel, Dim, r.h}.sigma();
        for (int a = 0; a < Dim; ++a)
            r.X[a] = X(i, a);
        return r;
    }

    // Only the hourglass term needs the separation: `full` = false skips it. Its weight
    // W(|X_IJ|) / |X_IJ|^2 is stored per pair too (when some body has hourglass control).
    KOKKOS_INLINE_FUNCTION Pair pair(Row const& r, int j, bool full = true) const
    {
        Pair q;
        q.r0 = 0.0;
        q.w = 0.0;
        if (!full)
            return q;
        for (int a = 0; a < Dim; ++a)
            q.d[a] = X(j, a) - r.X[a];
        return q;
    }

    KOKKOS_INLINE_FUNCTION double hourglassWeight(PairIndex p, Pair const&) const { return hgWeight(p); }

    KOKKOS_INLINE_FUNCTION void gIJ(Row const&, PairIndex p, Pair const&, double out[Dim]) const
    {
        for (int a = 0; a < Dim; ++a)
            out[a] = g(p, a);
    }
    KOKKOS_INLINE_FUNCTION void gJI(Row const&, PairIndex p, int, Pair const&, double out[Dim]) const
    {
        for (int a = 0; a < Dim; ++a)
            out[a] = gReverse(p, a);
    }
};

} // namespace tlsph
