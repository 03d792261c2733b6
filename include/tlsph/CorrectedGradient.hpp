#pragma once
// Per-pair corrected kernel values and gradient vectors g_IJ over a CSR neighbour list.
//
// In the Total Lagrangian form this is computed once from the reference configuration and
// reused every step (and again, row by row, when pairs break). Conventional SPH recomputes it
// from current positions.
//
// For each row I (a gather: everything in registers, one write per pair, no atomics):
//   S_I = sum_J V_J W_IJ,  gradS_I = sum_J V_J gradW_IJ           (Shepard ingredients)
//   t_IJ = gradW_IJ | (gradW S - W gradS)/S^2 | gradW / C_I      (by correction)
//   M_I = - sum_J V_J (x_J - x_I) (outer) t_IJ,   B_I = M_I^-1 (active dim x dim block)
//   g_IJ = B_I^T t_IJ  (or t_IJ / diag(M) for JSB, or t_IJ uncorrected)
// A moment matrix whose normalised determinant is below `singularTolerance` (too few or
// coplanar neighbours) is not inverted: that row falls back to the uncorrected t_IJ and is
// flagged in `status` (documented fallback; `countSingular` reports it).
#include <tlsph/Correction.hpp>
#include <tlsph/NeighborList.hpp>
#include <tlsph/SmallMatrix.hpp>
#include <tlsph/SmoothingKernel.hpp>

#include <Kokkos_Core.hpp>

#include <algorithm>

namespace tlsph
{
enum class RowStatus : int
{
    Ok = 0,
    SingularMoment = 1, // moment matrix not invertible: uncorrected gradient used
    EmptyShepard = 2    // Shepard sum not positive (isolated particle)
};

template <class MemorySpace>
struct CorrectedGradient
{
    using memory_space = MemorySpace;
    Correction correction = Correction::None;
    typename Views<MemorySpace>::Vector g;     // per pair: corrected gradient vector g_IJ (may be empty)
    Kokkos::View<double*, MemorySpace> w;         // per pair: (normalised) kernel value (may be empty)
    Kokkos::View<double*, MemorySpace> shepard;   // per row: S_I (C_I of the reference configuration)
    typename Views<MemorySpace>::Vector gradShepard; // per row: grad S_I
    // per row: B_I, with g_IJ = B_I^T t_IJ (identity where not used; diagonal for JSB)
    typename Views<MemorySpace>::Tensor B;
    Kokkos::View<int*, MemorySpace> status;       // per row: RowStatus
};

struct GradientOptions
{
    KernelType kernel = KernelType::CubicSpline;
    int dim = 3;
    Correction correction = Correction::TotalLagrangian;
    double singularTolerance = 1e-8;
};

namespace Impl
{
// Inverse of the active dim x dim block of m (the rest is identity). Returns the block's
// determinant normalised by its scale, so that a well-conditioned M ~ I gives ~1.
KOKKOS_INLINE_FUNCTION double invertActiveBlock(Mat3 m, int dim, Mat3& inv)
{
    for (int a = dim; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            m(a, b) = m(b, a) = (a == b ? 1.0 : 0.0);
    double scale = 0.0;
    for (int a = 0; a < dim; ++a)
        for (int b = 0; b < dim; ++b)
            scale += m(a, b) * m(a, b);
    scale = math::sqrt(scale / dim);
    double const d = det(m);
    double s = 1.0;
    for (int a = 0; a < dim; ++a)
        s *= scale;
    double const normalised = s > 0.0 ? d / s : 0.0;
    if (math::fabs(normalised) > 0.0)
        inv = inverse(m, d);
    return normalised;
}
} // namespace Impl

// How the moment matrix is inverted: a policy with invert(M, dim, inv) returning the normalised
// determinant (above). The closed-form adjugate is the solver's (measured faster: perf/LOG.md);
// tlsph/BatchedLUInverse.hpp holds Kokkos Kernels' batched LU as an independent implementation
// and test oracle.
struct ClosedFormInverse
{
    KOKKOS_INLINE_FUNCTION static double invert(Mat3 const& m, int dim, Mat3& inv)
    {
        return Impl::invertActiveBlock(m, dim, inv);
    }
};

namespace Impl
{
template <class PositionView, class VolumeView, class HView, class Inverse>
struct CorrectedGradientFunctor
{
    using device_type = typename PositionView::device_type;
    PairRows rows;
    Kokkos::View<LocalIndex const*, device_type> indices; // a broken pair holds -1 - J
    PositionView x;
    VolumeView volume;
    HView h;
    Kokkos::View<int const*, device_type> selected; // per row, 1 = recompute (else keep); empty = all rows
    // Per body options (body(i) picks them); empty: `opt` for every row.
    Kokkos::View<GradientOptions const*, device_type> bodyOptions;
    Kokkos::View<int const*, device_type> body;
    CorrectedGradient<device_type> out;
    GradientOptions opt;
    bool frozenShepard; // TotalLagrangian recomputation keeps the reference C_I

    KOKKOS_INLINE_FUNCTION bool active(PairIndex p) const { return indices(p) >= 0; }

    KOKKOS_INLINE_FUNCTION void operator()(int i) const
    {
        if (selected.extent(0) > 0 && selected(i) != 1)
            return;
        GradientOptions const opt = bodyOptions.extent(0) > 0 ? bodyOptions(body(i)) : this->opt;
        SmoothingKernel kernel{opt.kernel, opt.dim, h(i)};
        Correction const c = opt.correction;
        PairIndex const begin = rows.begin(i), end = rows.end(i);
        int const stride = rows.stride();

        double S = 0.0, gS[3] = {0.0, 0.0, 0.0};
        for (PairIndex p = begin; p < end; p += stride)
        {
            if (!active(p))
                continue;
            int const j = indices(p);
            double d[3] = {x(j, 0) - x(i, 0), x(j, 1) - x(i, 1), x(j, 2) - x(i, 2)};
            double w, gw[3];
            kernel.evaluate(d, w, gw);
            S += volume(j) * w;
            for (int a = 0; a < 3; ++a)
                gS[a] += volume(j) * gw[a];
        }
        int status = int(RowStatus::Ok);
        if (usesShepard(c))
        {
            if (c == Correction::TotalLagrangian && frozenShepard)
                S = out.shepard(i);
            else
                out.shepard(i) = S;
            if (!(S > 0.0))
            {
                status = int(RowStatus::EmptyShepard);
                S = 1.0;
            }
        }
        else
        {
            out.shepard(i) = S;
        }
        for (int a = 0; a < 3; ++a)
            out.gradShepard(i, a) = gS[a];

        // t_IJ, recomputed on the fly in each pass (cheaper than storing it).
        auto base = [&](PairIndex p, double d[3], double& w, double t[3]) {
            int const j = indices(p);
            d[0] = x(j, 0) - x(i, 0);
            d[1] = x(j, 1) - x(i, 1);
            d[2] = x(j, 2) - x(i, 2);
            double gw[3];
            kernel.evaluate(d, w, gw);
            if (c == Correction::Shepard || c == Correction::MixedEulerian)
            {
                for (int a = 0; a < 3; ++a)
                    t[a] = (gw[a] * S - w * gS[a]) / (S * S);
                w /= S;
            }
            else if (c == Correction::TotalLagrangian)
            {
                for (int a = 0; a < 3; ++a)
                    t[a] = gw[a] / S;
                w /= S;
            }
            else
            {
                for (int a = 0; a < 3; ++a)
                    t[a] = gw[a];
            }
        };

        Mat3 Bi = Mat3::identity();
        double diag[3] = {1.0, 1.0, 1.0};
        bool const needM = usesMomentMatrix(c) || c == Correction::JohnsonStrykBeissel;
        if (needM)
        {
            Mat3 M;
            for (PairIndex p = begin; p < end; p += stride)
            {
                if (!active(p))
                    continue;
                double d[3], w, t[3];
                base(p, d, w, t);
                double const vj = volume(indices(p));
                for (int a = 0; a < 3; ++a)
                    for (int b = 0; b < 3; ++b)
                        M(a, b) -= vj * d[a] * t[b];
            }
            if (c == Correction::JohnsonStrykBeissel)
            {
                for (int a = 0; a < opt.dim; ++a)
                {
                    if (math::fabs(M(a, a)) > opt.singularTolerance)
                        diag[a] = 1.0 / M(a, a);
                    else
                        status = int(RowStatus::SingularMoment);
                }
            }
            else
            {
                Mat3 inv = Mat3::identity();
                double const nd = Inverse::invert(M, opt.dim, inv);
                if (math::fabs(nd) > opt.singularTolerance && math::isfinite(nd))
                    Bi = inv;
                else
                    status = int(RowStatus::SingularMoment);
            }
        }
        if (c == Correction::JohnsonStrykBeissel)
            for (int a = 0; a < 3; ++a)
                Bi(a, a) = diag[a];
        storeTensor(out.B, i, Bi);
        out.status(i) = status;
        if (out.g.extent(0) == 0)
            return; // g recomputed where it is used (tlsph/PairGradient.hpp)

        bool const withW = out.w.extent(0) > 0;
        for (PairIndex p = begin; p < end; p += stride)
        {
            if (!active(p))
            {
                out.g(p, 0) = out.g(p, 1) = out.g(p, 2) = 0.0;
                if (withW)
                    out.w(p) = 0.0;
                continue;
            }
            double d[3], w, t[3];
            base(p, d, w, t);
            for (int a = 0; a < 3; ++a)
            {
                // g_a = sum_b t_b B_ba (B^T t)
                double const ga = c == Correction::JohnsonStrykBeissel
                                      ? t[a] * diag[a]
                                      : t[0] * Bi(0, a) + t[1] * Bi(1, a) + t[2] * Bi(2, a);
                out.g(p, a) = ga;
            }
            if (withW)
                out.w(p) = w;
        }
    }
};
} // namespace Impl

// Recomputes rows (those `selected` marks with 1, all when it is empty) in place, e.g. after pairs
// broke (a broken pair's index is -1 - J). With frozenShepard, TotalLagrangian keeps its
// reference-configuration C_I. bodyOptions (with body): each row's body's options, else `opt`.
template <class Inverse = ClosedFormInverse, class ExecutionSpace, class PositionView, class VolumeView,
          class HView>
void updateCorrectedGradient(ExecutionSpace const& space,
                             NeighborList<typename PositionView::device_type> const& list,
                             PositionView const& x, VolumeView const& volume, HView const& h,
                             GradientOptions const& opt,
                             CorrectedGradient<typename PositionView::device_type>& out,
                             Kokkos::View<int const*, typename PositionView::device_type> selected,
                             bool frozenShepard,
                             Kokkos::View<GradientOptions const*, typename PositionView::device_type> bodyOptions = {},
                             Kokkos::View<int const*, typename PositionView::device_type> body = {})
{
    Impl::CorrectedGradientFunctor<PositionView, VolumeView, HView, Inverse> f;
    f.rows = list.rows();
    f.indices = list.indices;
    f.x = x;
    f.volume = volume;
    f.h = h;
    f.selected = selected;
    f.bodyOptions = bodyOptions;
    f.body = body;
    f.out = out;
    f.opt = opt;
    f.frozenShepard = frozenShepard;
    Kokkos::parallel_for("tlsph::CorrectedGradient::compute",
                         Kokkos::RangePolicy<ExecutionSpace>(space, 0, list.numRows()), f);
}

// Allocates the per-row data (numRows rows, or `rows` if larger: room for mirror rows) and, with
// `perPair`, the per-pair g and w.
template <class MemorySpace>
CorrectedGradient<MemorySpace> allocateCorrectedGradient(Correction c, long rows, long pairs, bool perPair)
{
    CorrectedGradient<MemorySpace> out;
    out.correction = c;
    if (perPair)
    {
        out.g = typename Views<MemorySpace>::Vector(
            Kokkos::ViewAllocateWithoutInitializing("tlsph::CorrectedGradient::g"), pairs);
        out.w = Kokkos::View<double*, MemorySpace>(
            Kokkos::ViewAllocateWithoutInitializing("tlsph::CorrectedGradient::w"), pairs);
    }
    out.shepard = Kokkos::View<double*, MemorySpace>("tlsph::CorrectedGradient::shepard", rows);
    out.gradShepard = typename Views<MemorySpace>::Vector("tlsph::CorrectedGradient::gradShepard", rows);
    out.B = typename Views<MemorySpace>::Tensor("tlsph::CorrectedGradient::B", rows);
    out.status = Kokkos::View<int*, MemorySpace>("tlsph::CorrectedGradient::status", rows);
    return out;
}

// Allocates and fills the corrected gradient for every row of `list` (a broken pair's index is
// -1 - J).
//   x: positions (reference for TL); volume: V_J; h: smoothing length per particle.
template <class Inverse = ClosedFormInverse, class ExecutionSpace, class PositionView, class VolumeView,
          class HView>
CorrectedGradient<typename PositionView::device_type>
computeCorrectedGradient(ExecutionSpace const& space,
                         NeighborList<typename PositionView::device_type> const& list,
                         PositionView const& x, VolumeView const& volume, HView const& h,
                         GradientOptions const& opt)
{
    using MemorySpace = typename PositionView::device_type;
    static_assert(accessible<ExecutionSpace, MemorySpace>(), "data not accessible from the space");
    auto out = allocateCorrectedGradient<MemorySpace>(opt.correction, list.numRows(), list.numPairs(), true);
    updateCorrectedGradient<Inverse>(space, list, x, volume, h, opt, out, Kokkos::View<int const*, MemorySpace>(), false);
    return out;
}

// Number of rows whose correction fell back (status != Ok), and the first such row (or -1): of
// the first `rows` rows (< 0: all; a rank counts its owned rows, not the halo rows it keeps).
template <class ExecutionSpace, class MemorySpace>
std::pair<int, int> countSingular(ExecutionSpace const& space, CorrectedGradient<MemorySpace> const& cg, int rows = -1)
{
    auto status = cg.status;
    int count = 0, first = 0;
    int const n = rows < 0 ? int(status.extent(0)) : std::min(rows, int(status.extent(0)));
    if (n == 0)
        return {0, -1};
    Kokkos::parallel_reduce(
        "tlsph::CorrectedGradient::countSingular", Kokkos::RangePolicy<ExecutionSpace>(space, 0, n),
        KOKKOS_LAMBDA(int i, int& c, int& f) {
            if (status(i) != 0)
            {
                ++c;
                f = i < f ? i : f;
            }
        },
        Kokkos::Sum<int>(count), Kokkos::Min<int>(first));
    return {count, count > 0 ? first : -1};
}
} // namespace tlsph
