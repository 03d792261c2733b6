#pragma once
// The corrected gradient of a reference pair, g_IJ and g_JI, as the total Lagrangian step's
// neighbour loops read it (tlsph/CorrectedGradient.hpp defines g_IJ = B_I^T t_IJ, t_IJ the kernel
// gradient with the body's correction). Both sources apply it in factored form (below): a loop
// sums with the raw kernel gradient gradW_IJ = s_IJ (X_J - X_I), s_IJ = W'(r_IJ) / r_IJ, and applies
// the row's correction once. They differ in where s_IJ (and W_IJ) come from:
//
//   RecomputedGradient  the kernel evaluated in the loop from X_I and X_J: a pair costs its
//                       4-byte index and a kernel evaluation (a square root, a division).
//   StoredKernel        V_J s_IJ read from a per-pair array filled once with the same arithmetic
//                       (8 bytes a pair; V_J W_IJ too where a Shepard term needs it, and the
//                       hourglass weight V_J W_IJ / r_IJ^2 where some body has hourglass
//                       control): no kernel evaluation, and the recomputed source's result to
//                       round-off.
//
// perf/LOG.md measures the two (and the g_IJ, g_JI vectors stored per pair before, 48 bytes a
// pair); tests/tstSolverPatch.hpp runs the patch tests with each and compares them.
#include <tlsph/Correction.hpp>
#include <tlsph/CorrectedGradient.hpp>
#include <tlsph/SmoothingKernel.hpp>
#include <tlsph/SolverSettings.hpp>
#include <tlsph/DenseRows.hpp>

#include <Kokkos_Core.hpp>

namespace tlsph
{

// The reference kernel of a row: what its pairs' W and gradW need.
template <int Dim>
struct KernelRow
{
    double X[Dim];
    double h, invH, sigma;
    KernelType kernel;

    // W(r0) and the slope s = sigma W'(r0 / h) / (h r0), so that gradW_IJ = s (X_J - X_I); s = 0
    // for coincident particles. The stored and the recomputed sources both call this.
    KOKKOS_INLINE_FUNCTION void evaluate(double r0, double& w, double& s) const
    {
        double f, df;
        SmoothingKernel{kernel, Dim, h}.shape(r0 * invH, f, df);
        w = sigma * f;
        s = r0 > 0.0 ? sigma * df * invH / r0 : 0.0;
    }
};

// What both sources share: the rows' factored corrections and the pair's geometry. Every
// correction's gradient is
//   g_IJ = A_I^T gradW_IJ - W_IJ c_I,   A_I = B_I / S_I (S_I = 1 without Shepard normalisation),
//                                      c_I = B_I^T grad S_I / S_I^2 (Shepard and Method A; else 0),
// so a loop sums over the pairs with the raw kernel gradient and applies A_I and c_I once per
// row: sum_J a_J (outer) g_IJ = [sum_J a_J (outer) gradW_IJ] A_I - [sum_J W_IJ a_J] (outer) c_I.
// The variational force needs g_JI = -A_J^T gradW_IJ - W_IJ c_J (a body's pairs share h), so
// with the per-particle Q_J = P_J A_J^T and r_J = P_J c_J (after the stress update)
//   P_J g_JI - P_I g_IJ = -(Q_I + Q_J) gradW_IJ + W_IJ (r_I - r_J).
// A pair then costs its index and its kernel slope, with no per-pair 3x3 work, and no g_JI is
// kept: a row whose correction changes (after a pair breaks) changes Q_J alone.
template <int Dim, class MemorySpace>
struct FactoredGradient
{
    static constexpr int dim = Dim;
    DenseVectors<double const> X;
    Kokkos::View<double const*, MemorySpace> h;
    Kokkos::View<int const*, MemorySpace> body;
    Kokkos::View<GradientOptions const*, MemorySpace> options; // per body: kernel, correction
    // Per row, ghosts included (mirrors of their sources): A_I and c_I.
    DenseTensors<double const> A;
    DenseVectors<double const> c;
    DenseScalars<double const> volume; // V_J, the reference volumes (constant over a run)
    bool shepardTerm = false;          // some body's c_I is not zero

    using Row = KernelRow<Dim>;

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

    // The reference separation d = X_J - X_I, the raw kernel value W(|d|) and |d|^2 (recomputed
    // source only: its hourglass weight; kernelValue() gives V_J W to both), and V_J gradW_IJ, the
    // kernel's gradient with respect to X_J times the neighbour's volume (every loop weights
    // its pairs by it: one multiply per pair, or none when stored) and the `scale` pair() was
    // given (a cohesive pair's integrity; 1 otherwise).
    struct Pair
    {
        double d[Dim];
        double w, r2;
        double gw[Dim];
    };

    KOKKOS_INLINE_FUNCTION void separation(Row const& r, int j, Pair& q) const
    {
        for (int a = 0; a < Dim; ++a)
            q.d[a] = X(j, a) - r.X[a];
    }

    // g_IJ itself (the difference form of the momentum equation needs it per pair), with w = W_IJ
    // where a Shepard term needs it.
    KOKKOS_INLINE_FUNCTION void gIJ(int i, Pair const& q, double w, double g[Dim]) const
    {
        for (int b = 0; b < Dim; ++b)
        {
            g[b] = shepardTerm ? -w * c(i, b) : 0.0; // c is empty without a Shepard term
            for (int k = 0; k < Dim; ++k)
                g[b] += A(i, k, b) * q.gw[k];
        }
    }
};

// The kernel evaluated per pair in the loop.
template <int Dim, class MemorySpace>
struct RecomputedGradient : FactoredGradient<Dim, MemorySpace>
{
    using Base = FactoredGradient<Dim, MemorySpace>;
    using typename Base::Pair;
    using typename Base::Row;

    KOKKOS_INLINE_FUNCTION Pair pair(Row const& r, PairIndex, int j, double scale) const
    {
        Pair q;
        this->separation(r, j, q);
        q.r2 = 0.0;
        for (int a = 0; a < Dim; ++a)
            q.r2 += q.d[a] * q.d[a];
        double s;
        r.evaluate(math::sqrt(q.r2), q.w, s);
        s = this->volume(j) * s * scale;
        for (int a = 0; a < Dim; ++a)
            q.gw[a] = s * q.d[a];
        return q;
    }

    // V_J W(|X_IJ|) / |X_IJ|^2, the hourglass term's weight of the pair (as fillPairKernel stores it).
    KOKKOS_INLINE_FUNCTION double hourglassWeight(PairIndex, int j, Pair const& q) const
    {
        return this->volume(j) * (q.r2 > 0.0 ? q.w / q.r2 : 0.0);
    }

    // V_J W_IJ alone (the Shepard term's pass).
    KOKKOS_INLINE_FUNCTION double kernelValue(Row const& r, PairIndex p, int j) const
    {
        return this->volume(j) * pair(r, p, j, 1.0).w;
    }
};

// The kernel's slope (and value) read per pair, filled once by fillPairKernel.
template <int Dim, class MemorySpace>
struct StoredKernel : FactoredGradient<Dim, MemorySpace>
{
    using Base = FactoredGradient<Dim, MemorySpace>;
    using typename Base::Pair;
    using typename Base::Row;
    DenseScalars<double const> slope;    // V_J s_IJ
    DenseScalars<double const> value;    // V_J W_IJ (only with a Shepard term)
    DenseScalars<double const> hgWeight; // V_J W_IJ / |X_IJ|^2 (only with hourglass control)

    KOKKOS_INLINE_FUNCTION Pair pair(Row const& r, PairIndex p, int j, double scale) const
    {
        Pair q;
        this->separation(r, j, q);
        double const s = scale * slope(p);
        q.w = 0.0; // kernelValue(), where a Shepard term needs it
        for (int a = 0; a < Dim; ++a)
            q.gw[a] = s * q.d[a];
        return q;
    }

    KOKKOS_INLINE_FUNCTION double hourglassWeight(PairIndex p, int, Pair const&) const { return hgWeight(p); }
    KOKKOS_INLINE_FUNCTION double kernelValue(Row const&, PairIndex p, int) const { return value(p); }
};

// The stored source's per-pair slope V_J s_IJ, the kernel value V_J W_IJ (`value` not empty: a
// Shepard term) and the hourglass weight V_J W_IJ / |X_IJ|^2 (`hgWeight` not empty), of rows
// [0, rows): the reference geometry and volumes never change, so once. Broken pairs (index
// -1 - J) get theirs too.
template <int Dim, class ExecSpace, class MemorySpace>
void fillPairKernel(ExecSpace const& space, FactoredGradient<Dim, MemorySpace> const& grad, PairRows const& rows,
                    Kokkos::View<LocalIndex const*, MemorySpace> const& indices, int rowCount,
                    Kokkos::View<double*, MemorySpace> const& slope, Kokkos::View<double*, MemorySpace> const& value,
                    Kokkos::View<double*, MemorySpace> const& hgWeight)
{
    bool const withSlope = slope.extent(0) > 0, withValue = value.extent(0) > 0, withWeight = hgWeight.extent(0) > 0;
    Kokkos::parallel_for(
        "tlsph::PairGradient::fillPairKernel", Kokkos::RangePolicy<ExecSpace>(space, 0, rowCount),
        KOKKOS_LAMBDA(int i) {
            auto const r = grad.row(i);
            for (PairIndex p = rows.begin(i); p < rows.end(i); p += rows.stride())
            {
                int const k = indices(p), j = k < 0 ? -1 - k : k;
                typename FactoredGradient<Dim, MemorySpace>::Pair q;
                grad.separation(r, j, q);
                double r2 = 0.0;
                for (int a = 0; a < Dim; ++a)
                    r2 += q.d[a] * q.d[a];
                double w, s;
                r.evaluate(math::sqrt(r2), w, s);
                double const vj = grad.volume(j);
                if (withSlope)
                    slope(p) = vj * s;
                if (withValue)
                    value(p) = vj * w;
                if (withWeight)
                    hgWeight(p) = vj * (r2 > 0.0 ? w / r2 : 0.0);
            }
        });
}

// Q_I = P_I A_I^T and r_I = P_I c_I of particle i: what the factored variational force reads
// (r_I only where it is kept: an empty r, and c, without a Shepard term).
template <class StressView, class AView, class CView, class QView, class RView>
KOKKOS_INLINE_FUNCTION void factorStress(int i, StressView const& P, AView const& A, CView const& c, QView const& Q,
                                         RView const& r)
{
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
        {
            double q = 0.0;
            for (int k = 0; k < 3; ++k)
                q += P(i, a, k) * A(i, b, k);
            Q(i, a, b) = q;
        }
    if (r.extent(0) > 0)
        for (int a = 0; a < 3; ++a)
        {
            double ra = 0.0;
            for (int b = 0; b < 3; ++b)
                ra += P(i, a, b) * c(i, b);
            r(i, a) = ra;
        }
}

// A_I and c_I of the factored form from the rows' B_I, S_I and grad S_I (above): of the rows that
// `selected` marks with 1 (updateCorrectedGradient's selection) and of every particle past its
// extent (ghosts, whose B_I was refreshed from their sources); of all when it is empty.
template <class MemorySpace, class Gradient, class BodyView, class OptionsView>
void factorRowCorrections(Gradient const& grad, BodyView const& body, OptionsView const& options,
                          typename Views<MemorySpace>::Tensor A, typename Views<MemorySpace>::Vector c,
                          Kokkos::View<int const*, MemorySpace> selected = {})
{
    using exec = typename MemorySpace::execution_space;
    auto S = grad.shepard;
    auto gS = grad.gradShepard;
    auto B = grad.B;
    int const selectable = int(selected.extent(0));
    bool const withC = c.extent(0) > 0; // else no body takes a Shepard term: c is zero
    Kokkos::parallel_for(
        "tlsph::PairGradient::factorRows", Kokkos::RangePolicy<exec>(exec(), 0, A.extent(0)), KOKKOS_LAMBDA(int i) {
            if (i < selectable && selected(i) != 1)
                return;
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
                if (withC)
                    c(i, a) = gradTerm ? ca / (s * s) : 0.0;
            }
        });
}

} // namespace tlsph
