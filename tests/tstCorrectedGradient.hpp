#include "CorrectionSetup.hpp"
#include "TestHelpers.hpp"

#include <tlsph/BatchedLUInverse.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

namespace
{
using ExecSpace = TEST_EXECSPACE;
using MemSpace = TEST_MEMSPACE;
using tlsph::Correction;
using tlsph::GradientForm;
using Field = std::function<double(double, double, double)>;

struct Errors
{
    double maxAll = 0.0;      // over every particle, boundary included
    double maxBoundary = 0.0; // particles within 2h of the box surface
    double rmsInterior = 0.0; // particles farther than 2h from it
};

Errors gradientErrors(tlsph::test::Cloud<MemSpace> const& c, Correction corr, GradientForm form,
                      Field f, std::function<std::array<double, 3>(double, double, double)> exact)
{
    auto cg = tlsph::test::correct<ExecSpace>(c, corr);
    Kokkos::View<double*, Kokkos::HostSpace> fh("f", c.n);
    for (int i = 0; i < c.n; ++i)
        fh(i) = f(c.xHost(i, 0), c.xHost(i, 1), c.xHost(i, 2));
    auto fd = Kokkos::create_mirror_view_and_copy(MemSpace(), fh);
    auto grad = tlsph::scalarGradient(ExecSpace(), c.list, cg, c.volume, fd, form);
    auto gh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grad);
    Errors e;
    double const band = 2.4 * c.dx;
    int interior = 0;
    for (int i = 0; i < c.n; ++i)
    {
        auto const ex = exact(c.xHost(i, 0), c.xHost(i, 1), c.xHost(i, 2));
        double err = 0.0;
        bool boundary = false;
        for (int d = 0; d < c.dim; ++d)
        {
            err = std::max(err, std::fabs(gh(i, d) - ex[d]));
            boundary |= c.xHost(i, d) < band || c.xHost(i, d) > 1.0 - band;
        }
        for (int d = c.dim; d < 3; ++d)
            EXPECT_EQ(gh(i, d), 0.0); // inactive dimensions stay exactly zero
        e.maxAll = std::max(e.maxAll, err);
        if (boundary)
            e.maxBoundary = std::max(e.maxBoundary, err);
        else
        {
            e.rmsInterior += err * err;
            ++interior;
        }
    }
    e.rmsInterior = interior ? std::sqrt(e.rmsInterior / interior) : 0.0;
    return e;
}

// Linear field f = 3 + 2x - 1.5y + 0.5z (gradient (2, -1.5, 0.5) in the active dimensions).
Field linear() { return [](double x, double y, double z) { return 3.0 + 2.0 * x - 1.5 * y + 0.5 * z; }; }
auto linearGrad()
{
    return [](double, double, double) { return std::array<double, 3>{2.0, -1.5, 0.5}; };
}

void patchTest(int dim, double jitter)
{
    SCOPED_TRACE(std::to_string(dim) + "D, jitter " + std::to_string(jitter));
    int const m = dim == 1 ? 40 : dim == 2 ? 20 : 9;
    auto c = tlsph::test::makeCloud<ExecSpace, MemSpace>(dim, m, jitter);
    auto zero = [](double, double, double) { return std::array<double, 3>{0, 0, 0}; };
    auto constant = [](double, double, double) { return 0.002; };
    double const tol = 1e-10; // round-off: sums of ~60 terms of size ~1/dx, relative to |grad| ~ 1
    // First-order consistent corrections: exact for constant and linear fields, in the
    // difference form, for every particle including boundary and corner particles.
    for (auto corr : {Correction::GradientCorrection, Correction::MixedEulerian, Correction::TotalLagrangian})
    {
        SCOPED_TRACE(tlsph::correctionName(corr));
        EXPECT_LT(gradientErrors(c, corr, GradientForm::Difference, linear(), linearGrad()).maxAll, tol);
        EXPECT_LT(gradientErrors(c, corr, GradientForm::Difference, constant, zero).maxAll, tol);
    }
    // The mixed (Method A) form is exact even without the difference term; B is not.
    EXPECT_LT(gradientErrors(c, Correction::MixedEulerian, GradientForm::Plain, linear(), linearGrad()).maxAll, tol);
    EXPECT_LT(gradientErrors(c, Correction::MixedEulerian, GradientForm::Plain, constant, zero).maxAll, tol);
    EXPECT_GT(gradientErrors(c, Correction::TotalLagrangian, GradientForm::Plain, constant, zero).maxBoundary, 1e-3);
    // Shepard's full derivative is zero-order consistent: constants exact in either form.
    EXPECT_LT(gradientErrors(c, Correction::Shepard, GradientForm::Plain, constant, zero).maxAll, 1e-12);
    // Conventional SPH is visibly wrong near boundaries: at least 20% error in the gradient.
    auto const none = gradientErrors(c, Correction::None, GradientForm::Difference, linear(), linearGrad());
    EXPECT_GT(none.maxBoundary, 0.2 * 2.0);
    // JSB (diagonal of M only) is exact where M is diagonal: in the interior of a regular lattice,
    // and in 1D everywhere; at corners (off-diagonal M) it only improves on conventional SPH.
    auto const jsb = gradientErrors(c, Correction::JohnsonStrykBeissel, GradientForm::Difference, linear(), linearGrad());
    if (jitter == 0.0)
    {
        EXPECT_LT(jsb.rmsInterior, tol);
        if (dim == 1)
        {
            EXPECT_LT(jsb.maxAll, tol);
        }
    }
    // Measured: in 3D, at corners, the diagonal correction is worse than none in the max norm
    // (0.90 vs 0.77 on the lattice): the off-diagonal coupling it ignores dominates there.
    if (dim <= 2)
    {
        EXPECT_LT(jsb.maxBoundary, 0.5 * none.maxBoundary);
    }
}

TEST(TLSPH_SUITE(CorrectedGradient), PatchTestLattice1D) { patchTest(1, 0.0); }
TEST(TLSPH_SUITE(CorrectedGradient), PatchTestLattice2D) { patchTest(2, 0.0); }
TEST(TLSPH_SUITE(CorrectedGradient), PatchTestLattice3D) { patchTest(3, 0.0); }
TEST(TLSPH_SUITE(CorrectedGradient), PatchTestJittered1D) { patchTest(1, 0.2); }
TEST(TLSPH_SUITE(CorrectedGradient), PatchTestJittered2D) { patchTest(2, 0.2); }
TEST(TLSPH_SUITE(CorrectedGradient), PatchTestJittered3D) { patchTest(3, 0.2); }

TEST(TLSPH_SUITE(CorrectedGradient), QuadraticFieldConvergesAtFirstOrderWithBoundaries)
{
    // f = sin-free quadratic x^2 + xy - 0.5 y^2 in 2D, jittered: the B-corrected gradient is exact
    // for linear fields, so its error is O(dx) (set by the field's curvature) at boundary
    // particles; measured order from dx = 1/10 -> 1/20 -> 1/40.
    Field f = [](double x, double y, double) { return x * x + x * y - 0.5 * y * y; };
    auto ex = [](double x, double y, double) { return std::array<double, 3>{2 * x + y, x - y, 0.0}; };
    double prevAll = 0, prevInt = 0;
    for (int m : {10, 20, 40})
    {
        auto c = tlsph::test::makeCloud<ExecSpace, MemSpace>(2, m, 0.2, 11);
        auto e = gradientErrors(c, Correction::TotalLagrangian, GradientForm::Difference, f, ex);
        auto none = gradientErrors(c, Correction::None, GradientForm::Difference, f, ex);
        if (prevAll > 0)
        {
            double const orderAll = std::log2(prevAll / e.maxAll);
            double const orderInt = std::log2(prevInt / e.rmsInterior);
            std::printf("[convergence] m=%d max error %.3e (order %.2f), interior rms %.3e (order %.2f), "
                        "uncorrected max %.3e\n", m, e.maxAll, orderAll, e.rmsInterior, orderInt, none.maxAll);
            EXPECT_GT(orderAll, 0.8);
            EXPECT_LT(orderAll, 1.5);
            EXPECT_GT(orderInt, 0.8);
            EXPECT_GT(none.maxAll, 0.3); // the uncorrected form does not converge at the boundary
        }
        prevAll = e.maxAll;
        prevInt = e.rmsInterior;
    }
}

TEST(TLSPH_SUITE(CorrectedGradient), CoplanarNeighboursAreDetectedNotInverted)
{
    // A 3D search over particles that all lie in the plane z = 0: M has a zero zz entry.
    auto c = tlsph::test::makeCloud<ExecSpace, MemSpace>(2, 8, 0.0);
    c.dim = 3;
    auto cg = tlsph::test::correct<ExecSpace>(c, Correction::TotalLagrangian);
    auto [count, first] = tlsph::countSingular(ExecSpace(), cg);
    EXPECT_EQ(count, c.n);
    EXPECT_EQ(first, 0);
    auto g = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), cg.g);
    for (int p = 0; p < int(g.extent(0)); ++p)
        for (int a = 0; a < 3; ++a)
            ASSERT_TRUE(std::isfinite(g(p, a)));
    // The same cloud treated as 2D is regular.
    c.dim = 2;
    auto ok = tlsph::test::correct<ExecSpace>(c, Correction::TotalLagrangian);
    auto const regular = tlsph::countSingular(ExecSpace(), ok);
    EXPECT_EQ(regular.first, 0);
    EXPECT_EQ(regular.second, -1);
}

TEST(TLSPH_SUITE(CorrectedGradient), TotalLagrangianShepardFactorCancelsInGradient)
{
    // C_I cancels in g = B^T gradW / C_I: Method B and the plain B correction give the same g.
    auto c = tlsph::test::makeCloud<ExecSpace, MemSpace>(3, 7, 0.2);
    auto b = tlsph::test::correct<ExecSpace>(c, Correction::TotalLagrangian);
    auto gc = tlsph::test::correct<ExecSpace>(c, Correction::GradientCorrection);
    auto gb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), b.g);
    auto gg = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), gc.g);
    double maxDiff = 0, maxG = 0;
    for (int p = 0; p < int(gb.extent(0)); ++p)
        for (int a = 0; a < 3; ++a)
        {
            maxDiff = std::max(maxDiff, std::fabs(gb(p, a) - gg(p, a)));
            maxG = std::max(maxG, std::fabs(gg(p, a)));
        }
    EXPECT_LT(maxDiff, 1e-12 * maxG);
    // ...but the Shepard factor is not 1 at the boundary (it matters for interpolated values).
    auto S = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), b.shepard);
    EXPECT_LT(S(0), 0.6); // a corner particle sees about 1/8 of the kernel plus itself
    auto hash = tlsph::test::bitwiseHash(gb);
    tlsph::test::recordDeterminism("CorrectedGradient.jittered3D", hash);
}
} // namespace

namespace
{
TEST(TLSPH_SUITE(CorrectedGradient), KokkosBatchedInverseMatchesClosedForm)
{
    // Two independent inversions of every moment matrix: closed-form adjugate vs KokkosBatched LU.
    for (int dim : {1, 2, 3})
    {
        auto c = tlsph::test::makeCloud<ExecSpace, MemSpace>(dim, dim == 3 ? 7 : 15, 0.2);
        tlsph::GradientOptions opt;
        opt.dim = dim;
        opt.correction = Correction::TotalLagrangian;
        auto a = tlsph::computeCorrectedGradient(ExecSpace(), c.list, c.x, c.volume, c.h, opt);
        auto b = tlsph::computeCorrectedGradient<tlsph::BatchedLUInverse>(ExecSpace(), c.list, c.x, c.volume, c.h, opt);
        auto ga = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), a.g);
        auto gb = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), b.g);
        double diff = 0, scale = 0;
        for (int p = 0; p < int(ga.extent(0)); ++p)
            for (int k = 0; k < 3; ++k)
            {
                diff = std::max(diff, std::fabs(ga(p, k) - gb(p, k)));
                scale = std::max(scale, std::fabs(ga(p, k)));
            }
        EXPECT_LT(diff, 1e-12 * scale) << dim << "D";
        EXPECT_GT(scale, 0.0);
    }
}
} // namespace

#include <tlsph/GradientOperator.hpp>

namespace
{
TEST(TLSPH_SUITE(CorrectedGradient), SparseMatrixGradientMatchesTheCsrGather)
{
    // The TL gradient of a smooth field on a jittered 3D block: KokkosSparse spmv against the
    // hand-written CSR kernel (two independent implementations of the same operator).
    auto c = tlsph::test::makeCloud<ExecSpace, MemSpace>(3, 8, 0.2);
    auto cg = tlsph::test::correct<ExecSpace>(c, Correction::TotalLagrangian);
    Kokkos::View<double*, Kokkos::HostSpace> fh("f", c.n);
    for (int i = 0; i < c.n; ++i)
        fh(i) = std::sin(3 * c.xHost(i, 0)) * std::cos(2 * c.xHost(i, 1)) + c.xHost(i, 2) * c.xHost(i, 2);
    auto f = Kokkos::create_mirror_view_and_copy(MemSpace(), fh);
    auto gather = tlsph::scalarGradient(ExecSpace(), c.list, cg, c.volume, f, GradientForm::Difference);
    auto sparse = tlsph::sparseScalarGradient(ExecSpace(), c.list, cg, c.volume, f, 3);
    auto a = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), gather);
    auto b = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sparse);
    double diff = 0, scale = 0;
    for (int i = 0; i < c.n; ++i)
        for (int k = 0; k < 3; ++k)
        {
            diff = std::max(diff, std::fabs(a(i, k) - b(i, k)));
            scale = std::max(scale, std::fabs(a(i, k)));
        }
    EXPECT_GT(scale, 1.0);
    EXPECT_LT(diff, 1e-12 * scale);
}
} // namespace
