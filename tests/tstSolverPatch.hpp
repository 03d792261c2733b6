// Total Lagrangian kinematics and forces against exact answers: affine patch test, conservation.
#include "KokkosEventCounts.hpp"
#include "SolverSetup.hpp"
#include "TestHelpers.hpp"

#include <tlsph/step/PackedPairSums.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <tuple>
#include <vector>

namespace
{
using ExecSpace = TEST_EXECSPACE;
using MemSpace = TEST_MEMSPACE;
using namespace tlsph;
using tlsph::test::host;

Solver<MemSpace> makeBlockSolver(double jitter, MomentumForm form, StressModel stress, int m = 6,
                                 std::array<double, 3> velocity = {0, 0, 0},
                                 PairGradientSource source = PairGradientSource::Automatic)
{
    double const dx = 0.1;
    ParticleBuilder pb(3);
    pb.addBody(latticeBox(3, {0, 0, 0}, {m * dx, m * dx, m * dx}, dx, jitter, 3), 0, dx, 1000.0, 1.3,
               velocity);
    BodyModel body = tlsph::test::elasticBody(1000.0, 1e9, 0.3, dx, stress);
    body.momentum = form;
    SolverSettings s;
    s.dim = 3;
    s.pairGradient = source;
    return Solver<MemSpace>(pb.build<MemSpace>(), {body}, s);
}

// Both sources of g_IJ (tlsph/PairGradient.hpp), each to the same tolerance.
PairGradientSource const sources[] = {PairGradientSource::Stored, PairGradientSource::Recomputed};
char const* sourceName(PairGradientSource s) { return s == PairGradientSource::Stored ? "stored" : "recomputed"; }

Mat3 affineA()
{
    Mat3 A;
    double const a[3][3] = {{1.1, 0.05, 0.0}, {0.02, 0.95, 0.03}, {0.0, -0.04, 1.05}};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            A(i, j) = a[i][j];
    return A;
}

TEST(TLSPH_SUITE(SolverPatch), AffineDeformationGivesExactFEverywhere)
{
    for (auto const source : sources)
    {
        SCOPED_TRACE(sourceName(source));
        auto solver = makeBlockSolver(0.2, MomentumForm::Difference, StressModel::NeoHookean, 6, {0, 0, 0}, source);
        Mat3 const A = affineA();
        solver.imposeAffineDeformation(A, Vec3{{0.1, 0.2, 0.3}});
        auto F = host(solver.particles().F);
        double worst = 0.0;
        for (int i = 0; i < solver.particles().numOwned; ++i)
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b)
                    worst = std::max(worst, std::fabs(F(i, a, b) - A(a, b)));
        EXPECT_LT(worst, 1e-12) << "boundary and corner particles included";

        // Uniform F -> uniform P: the difference form (eq. 68) gives zero force on every particle.
        auto acc = host(solver.particles().a);
        auto P = host(solver.particles().P);
        double const scale = std::fabs(P(0, 0, 0)) / (1000.0 * 0.1); // |P| / (rho dx): a typical acceleration
        ASSERT_GT(scale, 1e3);
        double worstA = 0.0;
        for (int i = 0; i < solver.particles().numOwned; ++i)
            for (int c = 0; c < 3; ++c)
                worstA = std::max(worstA, std::fabs(acc(i, c)));
        EXPECT_LT(worstA, 1e-10 * scale);
    }
}

TEST(TLSPH_SUITE(SolverPatch), MixedCorrectionGivesExactFEverywhere)
{
    // The mixed normalised-corrected gradient is exact for linear fields, so an affine motion
    // gives F = A on every particle. At the boundary that needs the Shepard term's c_I
    // (g_IJ = A_I gradW_IJ - c_I W_IJ): the solver keeps c_I and r_I only where a body takes such a
    // term (Solver::setup), and a kinematics without them is off by O(1) at the surface.
    for (auto const source : sources)
    {
        SCOPED_TRACE(sourceName(source));
        double const dx = 0.1;
        int const m = 6;
        ParticleBuilder pb(3);
        pb.addBody(latticeBox(3, {0, 0, 0}, {m * dx, m * dx, m * dx}, dx, 0.2, 3), 0, dx, 1000.0, 1.3);
        BodyModel body = tlsph::test::elasticBody(1000.0, 1e9, 0.3, dx, StressModel::NeoHookean);
        body.correction = Correction::MixedEulerian;
        SolverSettings s;
        s.dim = 3;
        s.pairGradient = source;
        Solver<MemSpace> solver(pb.build<MemSpace>(), {body}, s);
        Mat3 const A = affineA();
        solver.imposeAffineDeformation(A, Vec3{{0.1, 0.2, 0.3}});
        auto F = host(solver.particles().F);
        double worst = 0.0;
        for (int i = 0; i < solver.particles().numOwned; ++i)
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b)
                    worst = std::max(worst, std::fabs(F(i, a, b) - A(a, b)));
        EXPECT_LT(worst, 1e-12) << "boundary and corner particles included";
    }
}

TEST(TLSPH_SUITE(SolverPatch), VariationalFormHasZeroInteriorForceOnALattice)
{
    for (auto const source : sources)
    {
        SCOPED_TRACE(sourceName(source));
        auto solver = makeBlockSolver(0.0, MomentumForm::Variational, StressModel::NeoHookean, 7, {0, 0, 0}, source);
        solver.imposeAffineDeformation(affineA(), Vec3{{0, 0, 0}});
        auto acc = host(solver.particles().a);
        auto X = host(solver.particles().X);
        auto P = host(solver.particles().P);
        double const scale = std::fabs(P(0, 0, 0)) / (1000.0 * 0.1);
        double interior = 0.0, boundary = 0.0;
        double const band = 2.0 * 1.3 * 0.1; // the kernel support
        for (int i = 0; i < solver.particles().numOwned; ++i)
        {
            bool inside = true;
            for (int c = 0; c < 3; ++c)
                inside = inside && X(i, c) > band && X(i, c) < 0.7 - band;
            double const mag = std::sqrt(acc(i, 0) * acc(i, 0) + acc(i, 1) * acc(i, 1) + acc(i, 2) * acc(i, 2));
            (inside ? interior : boundary) = std::max(inside ? interior : boundary, mag);
        }
        EXPECT_LT(interior, 1e-9 * scale);
        // At the free surface the variational form carries the traction jump: forces of order |P|/(rho dx).
        EXPECT_GT(boundary, 0.1 * scale);
    }
}

TEST(TLSPH_SUITE(SolverPatch), LinearMomentumIsConservedToRoundOff)
{
    for (auto const source : sources)
    {
        SCOPED_TRACE(sourceName(source));
        auto solver = makeBlockSolver(0.2, MomentumForm::Variational, StressModel::Hypoelastic, 5, {0, 0, 0}, source);
        // Random initial velocities (a violent, non-affine start).
        auto v = host(solver.particles().v);
        std::mt19937 gen(3);
        std::uniform_real_distribution<double> u(-5.0, 5.0);
        for (int i = 0; i < solver.particles().numOwned; ++i)
            for (int c = 0; c < 3; ++c)
                v(i, c) = u(gen);
        Kokkos::deep_copy(solver.particles().v, v);
        auto const m0 = solver.momentum();
        double mv = 0.0; // sum of |m v|: the scale of round-off
        auto mass = host(solver.particles().mass);
        for (int i = 0; i < solver.particles().numOwned; ++i)
            mv += mass(i) * 5.0;
        auto status = solver.run(1.0, 200);
        ASSERT_TRUE(status.ok()) << status.describe();
        auto const m1 = solver.momentum();
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(m1.linear[c], m0.linear[c], 1e-13 * mv) << "component " << c;
        auto vEnd = host(solver.particles().v);
        tlsph::test::recordDeterminism(std::string("SolverPatch.momentum.") + sourceName(source), tlsph::test::bitwiseHash(vEnd));
    }
}

TEST(TLSPH_SUITE(SolverPatch), AngularMomentumOfASpinningBodyIsConserved)
{
    for (auto const source : sources)
    {
        SCOPED_TRACE(sourceName(source));
        // A free block spinning about z at 200 rad/s (rim speed 20 m/s), neo-Hookean (objective):
        // the discrete equations conserve angular momentum; 1000 velocity-Verlet steps.
        auto solver = makeBlockSolver(0.1, MomentumForm::Variational, StressModel::NeoHookean, 5, {0, 0, 0}, source);
        auto v = host(solver.particles().v);
        auto X = host(solver.particles().X);
        double const w = 200.0, c0 = 0.25;
        for (int i = 0; i < solver.particles().numOwned; ++i)
        {
            v(i, 0) = -w * (X(i, 1) - c0);
            v(i, 1) = w * (X(i, 0) - c0);
            v(i, 2) = 0.0;
        }
        Kokkos::deep_copy(solver.particles().v, v);
        auto const L0 = solver.momentum();
        auto status = solver.run(1.0, 1000);
        ASSERT_TRUE(status.ok()) << status.describe();
        EXPECT_EQ(solver.stepCount(), 1000);
        auto const L1 = solver.momentum();
        double const ref = std::fabs(L0.angular[2]);
        ASSERT_GT(ref, 0.0);
        for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(L1.angular[c], L0.angular[c], 1e-10 * ref) << "component " << c;
        // It really turned: more than a tenth of a revolution.
        EXPECT_GT(solver.time() * w, 0.2 * M_PI);
    }
}

TEST(TLSPH_SUITE(SolverPatch), UnstableRunsStopWithTheParticleAndStep)
{
    // A time step far above the stable one with a strong compression inverts particles.
    auto solver = makeBlockSolver(0.0, MomentumForm::Variational, StressModel::Hypoelastic, 5);
    auto X = host(solver.particles().X);
    auto v = host(solver.particles().v);
    double const dt = 1e-3;
    for (int i = 0; i < solver.particles().numOwned; ++i)
        v(i, 0) = -4.0 * X(i, 0) / dt; // x -> X - 2X (after the half kick... ) : F_xx < 0
    Kokkos::deep_copy(solver.particles().v, v);
    SolverSettings s = solver.settings();
    auto status = [&] {
        // settings are fixed at construction: build a new solver with a fixed step
        ParticleBuilder pb(3);
        double const dx = 0.1;
        pb.addBody(latticeBox(3, {0, 0, 0}, {0.5, 0.5, 0.5}, dx), 0, dx, 1000.0, 1.3);
        for (std::size_t i = 0; i < pb.size(); ++i)
            pb.v[i][0] = -4.0 * pb.X[i][0] / dt;
        s.fixedDt = dt;
        Solver<MemSpace> bad(pb.build<MemSpace>(), {tlsph::test::elasticBody(1000, 1e9, 0.3, dx)}, s);
        return bad.step();
    }();
    EXPECT_EQ(status.code, StepStatus::InvertedParticle) << status.describe();
    EXPECT_EQ(status.step, 1);
    EXPECT_GE(status.particle, 0);
    EXPECT_LE(status.value, 0.0);
    EXPECT_EQ(status.body, 0);
    EXPECT_NE(status.describe().find("particle"), std::string::npos);

    // A NaN velocity is reported with its particle.
    auto v2 = host(solver.particles().v);
    Kokkos::deep_copy(v2, 0.0);
    v2(17, 1) = std::nan("");
    Kokkos::deep_copy(solver.particles().v, v2);
    auto gid = host(solver.particles().gid);
    auto nanStatus = solver.step();
    EXPECT_NE(nanStatus.code, StepStatus::Ok) << nanStatus.describe();
}
} // namespace

namespace
{
TEST(TLSPH_SUITE(SolverPatch), CollapsingTimeStepNamesTheLimitingParticle)
{
    // One particle moving at 1e9 m/s sets a CFL step below a floor of 1e-9 s.
    double const dx = 0.1;
    ParticleBuilder pb(3);
    pb.addBody(latticeBox(3, {0, 0, 0}, {0.5, 0.5, 0.5}, dx), 0, dx, 1000.0, 1.3);
    pb.v[42][2] = 1e9;
    SolverSettings s;
    s.dim = 3;
    s.dtFloor = 1e-9;
    Solver<MemSpace> solver(pb.build<MemSpace>(), {tlsph::test::elasticBody(1000, 1e9, 0.3, dx)}, s);
    auto const status = solver.step();
    EXPECT_EQ(status.code, StepStatus::TimeStepCollapse) << status.describe();
    EXPECT_EQ(status.gid, 42); // global id = insertion order, whatever the Morton reordering
    EXPECT_EQ(status.body, 0);
    EXPECT_NEAR(status.value, 0.3 * 1.3 * dx / 1e9, 1e-3 * 0.3 * 1.3 * dx / 1e9); // CFL h / (c + |v|), c << |v|
}
} // namespace

namespace
{
// A block whose every particle is prescribed the same velocity moves rigidly: no stress, no
// force, so the constraints' work is exactly the kinetic energy they give it (hand calculation:
// 0.5 M V^2), whether the velocity jumps to V at the start or ramps to it. The half kicks' works
// telescope to 0.5 m V^2 per particle (tlsph/step/ConstraintWork.hpp); booked as impulse times
// the new velocity, the jump gave m V^2 and the ramp the upper sum of its steps.
TEST(TLSPH_SUITE(SolverPatch), PrescribedVelocitiesDoTheWorkOfTheKineticEnergyTheyGive)
{
    for (double ramp : {0.0, 3e-4}) // a ramp over about 9 steps (dt = 3.4e-5 s)
    {
        double const dx = 0.1, V = 3.0;
        ParticleBuilder pb(3);
        pb.addBody(latticeBox(3, {0, 0, 0}, {0.4, 0.4, 0.4}, dx, 0.0, 1), 0, dx, 1000.0, 1.3);
        for (std::size_t i = 0; i < pb.size(); ++i)
            pb.constrain(i, 0b111, {V, -0.5 * V, 0.25 * V});
        SolverSettings s;
        s.dim = 3;
        s.rampTime = ramp;
        Solver<MemSpace> solver(pb.build<MemSpace>(), {tlsph::test::elasticBody(1000.0, 1e9, 0.3, dx)}, s);
        StepStatus const st = solver.run(1e-3, 1000);
        ASSERT_TRUE(st.ok()) << st.describe();
        double mass = 0.0;
        auto const m = host(solver.particles().mass);
        for (int i = 0; i < solver.particles().numOwned; ++i)
            mass += m(i);
        double const expected = 0.5 * mass * V * V * (1.0 + 0.25 + 0.0625);
        auto const e = solver.energy();
        std::printf("[constraint work] ramp %.0e s, %ld steps: external work %.9g J, kinetic %.9g J, 0.5 M V^2 %.9g J\n",
                    ramp, solver.stepCount(), e.external, e.kinetic, expected);
        EXPECT_NEAR(e.kinetic / expected, 1.0, 1e-12);
        EXPECT_NEAR(e.external / expected, 1.0, 1e-12);
        EXPECT_LT(std::fabs(e.internal), 1e-12 * expected); // rigid: no strain energy
    }
}

TEST(TLSPH_SUITE(SolverPatch), HourglassControlIsZeroForAffineMotionAndItsWorkIsAccounted)
{
    double const dx = 0.1;
    auto build = [&](double alpha, bool jitter, MomentumForm form) {
        ParticleBuilder pb(3);
        pb.addBody(latticeBox(3, {0, 0, 0}, {0.6, 0.6, 0.6}, dx, jitter ? 0.2 : 0.0, 5), 0, dx, 1000.0, 1.3);
        BodyModel b = tlsph::test::elasticBody(1000.0, 1e9, 0.3, dx, StressModel::NeoHookean);
        b.momentum = form;
        b.hourglass = alpha;
        SolverSettings s;
        s.dim = 3;
        return Solver<MemSpace>(pb.build<MemSpace>(), {b}, s);
    };
    // Affine motion is explained exactly by F: the hourglass force vanishes (difference form:
    // zero total force on every particle, as without hourglass control).
    auto solver = build(1.0, true, MomentumForm::Difference);
    solver.imposeAffineDeformation(affineA(), Vec3{{0.01, 0, 0}});
    auto acc = host(solver.particles().a);
    auto P = host(solver.particles().P);
    double const scale = std::fabs(P(0, 0, 0)) / (1000.0 * dx);
    double worst = 0.0;
    for (int i = 0; i < solver.particles().numOwned; ++i)
        for (int c = 0; c < 3; ++c)
            worst = std::max(worst, std::fabs(acc(i, c)));
    EXPECT_LT(worst, 1e-10 * scale);

    // A non-affine (random) velocity field: hourglass forces do work, and the energy balance
    // kinetic + internal + hourglass work stays closed.
    auto noisy = build(0.5, true, MomentumForm::Variational);
    auto v = host(noisy.particles().v);
    std::mt19937 gen(4);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < noisy.particles().numOwned; ++i)
        for (int c = 0; c < 3; ++c)
            v(i, c) = u(gen);
    Kokkos::deep_copy(noisy.particles().v, v);
    auto const e0 = noisy.energy();
    auto const hst = noisy.run(1.0, 300);
    ASSERT_TRUE(hst.ok()) << hst.describe();
    auto const e1 = noisy.energy();
    std::printf("[hourglass] 300 steps: hourglass work %.3e J of E0 = %.3e J, energy error %.2e\n", e1.hourglass,
                e0.total(), std::fabs(e1.total() - e0.total()) / e0.total());
    EXPECT_GT(std::fabs(e1.hourglass), 1e-3 * e0.total()); // it acted
    EXPECT_LT(std::fabs(e1.total() - e0.total()), 0.02 * e0.total());
}
} // namespace

namespace
{
// The largest |a_m - b_m| and the largest |a_m| of two runs' values.
std::pair<double, double> largestDifference(std::vector<double> const& a, std::vector<double> const& b)
{
    double diff = 0.0, scale = 0.0;
    for (std::size_t m = 0; m < a.size(); ++m)
    {
        diff = std::max(diff, std::fabs(a[m] - b[m]));
        scale = std::max(scale, std::fabs(a[m]));
    }
    return {diff, scale};
}

TEST(TLSPH_SUITE(SolverPatch), StoredAndRecomputedKernelsGiveTheSameMotion)
{
    // The stored source keeps per pair the kernel slope (and value) that the recomputed one
    // evaluates in the loop, with the same arithmetic (tlsph/PairGradient.hpp), and both apply
    // the rows' factors: a 2D and a 3D run with hourglass control and a mirror plane ends with the
    // same motion and stress to round-off. (Not always to the bit: the two kernels are separate
    // instantiations, and with FMA contraction the compiler may fuse a*b + c*d either way; the
    // mixed correction's G = H A - hw c does differ in the last bits in one of them.) Method B (no
    // Shepard term), and the Shepard and mixed corrections, whose Shepard term (W_IJ per pair)
    // has a pass of its own in both loops; the variational form with each, and the difference
    // form (eq. 68, which reads g_IJ per pair) over 20 steps (it goes unstable in this free block
    // within 30).
    for (int dim : {2, 3})
        for (Correction correction : {Correction::TotalLagrangian, Correction::Shepard, Correction::MixedEulerian})
            for (MomentumForm form : {MomentumForm::Variational, MomentumForm::Difference})
            {
                SCOPED_TRACE(std::to_string(dim) + "D, " + correctionName(correction) + ", " +
                             (form == MomentumForm::Variational ? "variational" : "difference"));
                double const dx = 0.1;
                std::vector<double> result[2];
                for (int k = 0; k < 2; ++k)
                {
                    ParticleBuilder pb(dim);
                    std::array<double, 3> hi = {0.6, 0.5, dim == 3 ? 0.4 : 0.0};
                    pb.addBody(latticeBox(dim, {0, 0, 0}, hi, dx, 0.1, 7), 0, dx, 1000.0, 1.3);
                    for (std::size_t i = 0; i < pb.size(); ++i)
                        pb.v[i] = {2.0 * std::sin(3.0 * pb.X[i][1]), -1.0 * pb.X[i][0], 0.0};
                    BodyModel body = tlsph::test::elasticBody(1000.0, 1e9, 0.3, dx);
                    body.momentum = form;
                    body.correction = correction;
                    body.hourglass = 1.0;
                    SolverSettings s;
                    s.dim = dim;
                    s.symmetryPlanes = {{0, 0.0}};
                    s.pairGradient = sources[k];
                    Solver<MemSpace> solver(pb.build<MemSpace>(), {body}, s);
                    auto const status = solver.run(1.0, form == MomentumForm::Variational ? 100 : 20);
                    ASSERT_TRUE(status.ok()) << status.describe();
                    auto v = host(solver.particles().v);
                    auto sigma = host(solver.particles().sigma);
                    for (int i = 0; i < solver.particles().numOwned; ++i)
                        for (int c = 0; c < dim; ++c)
                            result[k].insert(result[k].end(), {v(i, c), sigma(i, c, 0)});
                }
                // v and sigma_x. in one list: the scale is the stress's, velocities compared alone
                std::vector<double> v[2], sig[2];
                for (int k = 0; k < 2; ++k)
                    for (std::size_t n = 0; n < result[k].size(); ++n)
                        (n % 2 == 0 ? v : sig)[k].push_back(result[k][n]);
                auto const [dv, vScale] = largestDifference(v[0], v[1]);
                auto const [ds, sScale] = largestDifference(sig[0], sig[1]);
                ASSERT_GT(vScale, 0.1) << "the block moves";
                // Round-off growth over the run: measured up to 1.3e-12 of the scale (3D, Method B).
                EXPECT_LE(dv, 1e-10 * vScale);
                EXPECT_LE(ds, 1e-10 * sScale);
                std::printf("[gradient source] %dD %s %s: stored vs recomputed |dv| %.1e of %.2f m/s, |dsigma| "
                            "%.1e of %.2e Pa\n",
                            dim, correctionName(correction).c_str(),
                            form == MomentumForm::Variational ? "variational" : "difference", dv, vScale, ds, sScale);
            }
}

// A plate (2D) or slab (3D) pulled apart by a velocity field while its pairs break (critical
// stretch 0.01), next to the mirror plane y = 0, with hourglass control: the two tests below.
Solver<MemSpace> breakingPlate(int dim, PairGradientSource source, CorrectionAfterBreak afterBreak,
                               double softeningOnset, int sliceWidth, bool packedPairSums = true,
                               bool reverseOrder = false)
{
    double const dx = 0.1;
    ParticleBuilder pb(dim);
    std::array<double, 3> const hi = {0.8, 0.5, dim == 3 ? 0.3 : 0.0};
    pb.addBody(latticeBox(dim, {0, 0, 0}, hi, dx, 0.1, 7), 0, dx, 1000.0, 1.3);
    for (std::size_t i = 0; i < pb.size(); ++i)
        pb.v[i] = {40.0 * pb.X[i][0] * pb.X[i][0], -5.0 * pb.X[i][1], 0.0};
    BodyModel body = tlsph::test::elasticBody(1000.0, 1e9, 0.3, dx);
    body.hourglass = 1.0;
    body.pairFailure.criterion = PairFailureCriterion::CriticalStretch;
    body.pairFailure.criticalStretch = 0.01;
    body.pairFailure.detachDamage = 0.5;
    body.pairFailure.afterBreak = afterBreak;
    body.pairFailure.softeningOnset = softeningOnset;
    SolverSettings s;
    s.dim = dim;
    s.symmetryPlanes = {{1, 0.0}};
    s.pairGradient = source;
    s.pairSliceWidth = sliceWidth;
    s.packedPairSums = packedPairSums;
    if (!reverseOrder)
        return Solver<MemSpace>(pb.build<MemSpace>(), {body}, s);
    auto order = cellLineOrder(pb.X, pb.body, orderingGrid(pb.X, pb.h, pb.body)); // build()'s order,
    std::reverse(order.begin(), order.end());                                     // backwards
    return Solver<MemSpace>(pb.buildInOrder<MemSpace>(order), {body}, s);
}

TEST(TLSPH_SUITE(SolverPatch), StoredAndRecomputedKernelsAgreeWhilePairsBreak)
{
    // Rows that lose pairs get new C, B and factors A, c (CorrectionAfterBreak::Recomputed), and
    // the variational force reads the neighbour's renewed Q_J = P_J A_J^T: nothing per pair is
    // refilled, and the stored source keeps its slopes (the reference geometry). A row whose
    // factors were left stale would make the two sources differ. Pairs break here during the run
    // (critical stretch), next to a mirror plane; with the reference correction kept (the
    // default) no row changes. Both give the same motion to round-off (Method B: here the same bits).
    for (auto const afterBreak : {CorrectionAfterBreak::Recomputed, CorrectionAfterBreak::Reference})
    {
        SCOPED_TRACE(afterBreak == CorrectionAfterBreak::Recomputed ? "recomputed rows" : "reference rows");
        std::vector<double> result[2];
        long broken[2] = {0, 0};
        for (int k = 0; k < 2; ++k)
        {
            auto solver = breakingPlate(2, sources[k], afterBreak, 1.0, 0);
            auto const status = solver.run(1.0, 150);
            ASSERT_TRUE(status.ok()) << status.describe();
            broken[k] = solver.brokenPairs();
            auto v = host(solver.particles().v);
            for (int i = 0; i < solver.particles().numOwned; ++i)
                for (int c = 0; c < 2; ++c)
                    result[k].push_back(v(i, c));
        }
        EXPECT_GT(broken[0], 20);
        EXPECT_EQ(broken[0], broken[1]);
        auto const [diff, scale] = largestDifference(result[0], result[1]);
        ASSERT_GT(scale, 0.1);
        EXPECT_LE(diff, 1e-10 * scale);
    }
}

TEST(TLSPH_SUITE(SolverPatch), SlicedAndCompressedRowsGiveTheSameBits)
{
    // The sliced layout of the reference list (tlsph/NeighborList.hpp: the GPU's default) visits
    // each row's pairs in the same order as the compressed rows (the CPU's): every sum, and so
    // every bit of the run, is the same. Pairs break during the run (critical stretch, rows
    // recomputed: the refactored rows' Q, r) next to a mirror plane, with hourglass
    // control, in 2D and 3D, with both gradient sources, at slice widths 5 (slices that end in
    // padding and a short last slice) and 32. The last run restarts the width-1 run's state on a
    // sliced solver halfway: the saved broken pairs are in row order, so they restore on any layout.
    // Both ways a row handles a break: recomputed rows, and cohesive pairs (reference rows, pairs
    // softening over a stretch range: their integrity phi is per pair slot too).
    // The compressed rows run the scalar loops here (packedPairSums off): the packed ones sum in
    // another order (the next test).
    for (int dim : {2, 3})
        for (auto const source : sources)
            for (auto const afterBreak : {CorrectionAfterBreak::Recomputed, CorrectionAfterBreak::Reference})
        {
            SCOPED_TRACE(std::to_string(dim) + "D, " + (source == PairGradientSource::Stored ? "stored" : "recomputed") +
                         (afterBreak == CorrectionAfterBreak::Reference ? ", cohesive" : ", recomputed rows"));
            auto make = [&](int width) { return breakingPlate(dim, source, afterBreak, 0.5, width, false); };
            auto fields = [](Solver<MemSpace> const& solver)
            {
                std::vector<double> out;
                auto x = host(solver.particles().x);
                auto v = host(solver.particles().v);
                auto sigma = host(solver.particles().sigma);
                auto damage = host(solver.particles().pairDamage);
                for (int i = 0; i < solver.particles().numOwned; ++i)
                {
                    for (int c = 0; c < 3; ++c)
                        out.insert(out.end(), {x(i, c), v(i, c), sigma(i, c, 0), sigma(i, c, 1), sigma(i, c, 2)});
                    out.push_back(damage(i));
                }
                out.push_back(solver.energy().fracture); // the cohesive pairs' dissipated energy
                return out;
            };
            int const steps = 120;
            auto reference = make(1);
            ASSERT_TRUE(reference.run(1.0, steps / 2).ok());
            auto const half = reference.state();
            auto const halfCounters = reference.counters();
            auto halfParticles = reference.particles().withGhostRoom(0);
            ASSERT_TRUE(reference.run(1.0, steps - steps / 2).ok());
            long const broken = reference.brokenPairs();
            EXPECT_GT(broken, 20);
            auto const expected = fields(reference);
            if (afterBreak == CorrectionAfterBreak::Reference)
            {
                EXPECT_GT(expected.back(), 0.0) << "the cohesive pairs dissipate";
            }
            for (int width : {5, 32})
            {
                auto sliced = make(width);
                ASSERT_EQ(sliced.referenceList().width, width);
                ASSERT_TRUE(sliced.run(1.0, steps).ok());
                EXPECT_EQ(sliced.brokenPairs(), broken) << "width " << width;
                EXPECT_EQ(fields(sliced), expected) << "width " << width;
            }
            auto restarted = make(32);
            Solver<MemSpace>::Particles::forEachField(
                [](char const*, auto& to, auto const& from)
                {
                    auto const owned = std::make_pair(std::size_t(0), from.extent(0));
                    using View = std::remove_reference_t<decltype(to)>;
                    if constexpr (int(View::rank) == 1)
                        Kokkos::deep_copy(Kokkos::subview(to, owned), from);
                    else if constexpr (int(View::rank) == 2)
                        Kokkos::deep_copy(Kokkos::subview(to, owned, Kokkos::ALL), from);
                    else
                        Kokkos::deep_copy(Kokkos::subview(to, owned, Kokkos::ALL, Kokkos::ALL), from);
                },
                restarted.particles(), halfParticles);
            restarted.restoreCounters(halfCounters);
            restarted.restoreState(half);
            ASSERT_TRUE(restarted.run(1.0, steps - steps / 2).ok());
            EXPECT_EQ(restarted.brokenPairs(), broken);
            EXPECT_EQ(fields(restarted), expected) << "restarted on width 32";
        }
}

TEST(TLSPH_SUITE(SolverPatch), SavedBrokenPairsRestoreOnAnotherParticleOrder)
{
    // A state saved with pairs broken (the 3D slab above: critical stretch, a mirror plane, so
    // pairs to mirror ghosts break too) restored into the same case stored in the reverse order:
    // the broken pairs, named by the row's global id, the neighbour's and its reflection and read
    // from each solver's list directly, must be the same set. The saved mask holds each row's
    // pairs in list order, which is storage-free because the reference rows are sorted by
    // neighbour id and reflection (mirrorRowKeys); a list left in search order (by cell, then
    // local index) would break other pairs here.
    auto brokenPairs = [](Solver<MemSpace> const& solver)
    {
        auto const list = hostCopy(solver.referenceList());
        auto const rows = list.rows();
        auto const gid = host(solver.particles().gid);
        auto const& ghosts = solver.ghosts();
        auto const reflection = host(ghosts.reflection);
        std::set<std::tuple<long, long, int>> out;
        for (LocalIndex k = 0; k < solver.particles().numOwned; ++k)
            for (PairIndex p = rows.begin(k); p < rows.end(k); p += rows.stride())
                if (list.indices(p) < 0)
                {
                    LocalIndex const j = Impl::pairNeighbour(list.indices(p));
                    int const image = !ghosts.empty() && j >= ghosts.numSources ? reflection(j - ghosts.numSources) : 0;
                    out.insert({long(gid(k)), long(gid(j)), image});
                }
        return out;
    };
    auto saved = breakingPlate(3, PairGradientSource::Stored, CorrectionAfterBreak::Recomputed, 0.5, 1);
    ASSERT_TRUE(saved.run(1.0, 80).ok());
    auto const broken = brokenPairs(saved);
    EXPECT_GT(broken.size(), 20u);
    int mirrored = 0;
    for (auto const& b : broken)
        mirrored += std::get<2>(b) != 0;
    EXPECT_GT(mirrored, 0) << "pairs to mirror ghosts break too";
    auto reversed = breakingPlate(3, PairGradientSource::Stored, CorrectionAfterBreak::Recomputed, 0.5, 1, true, true);
    ASSERT_NE(host(reversed.particles().gid)(0), host(saved.particles().gid)(0)) << "another storage order";
    reversed.restoreState(saved.state());
    EXPECT_EQ(reversed.brokenPairs(), saved.brokenPairs());
    EXPECT_EQ(brokenPairs(reversed), broken);
    EXPECT_EQ(reversed.state().pairMask, saved.state().pairMask);
}

TEST(TLSPH_SUITE(SolverPatch), KinematicsBlocksLieInTheirOwnChunksForceBlocks)
{
    // The packed loops' storage (tlsph/step/PackedPairSums.hpp) holds a force block of 24 values
    // per particle; the kinematics blocks of 9 values share it. Each particle's kinematics block
    // must lie inside the force blocks of its own chunk of 2^shift particles (the chunk a thread
    // packs in the force also gets its kinematics blocks from that thread), the blocks must not
    // overlap, and the 4-wide load at v (one value past it) must stay inside the storage, the
    // padding included. Counted by hand for each particle of a few sizes and chunks.
    constexpr int F = NeighbourBlock::size, K = KinematicsBlock::size;
    for (int shift : {0, 1, 7, 9, 12})
    {
        int const C = 1 << shift;
        for (int n : {1, C - 1, C, C + 1, 5 * C + 17, 64000})
        {
            if (n < 1)
                continue;
            std::vector<char> used(std::size_t(F) * n + NeighbourBlock::padding, 0);
            for (int j = 0; j < n; ++j)
            {
                long const chunkBegin = long(F) * C * (j / C);
                long const chunkEnd = long(F) * std::min(long(C) * (j / C + 1), long(n));
                long const at = long(KinematicsBlock::offset(j, shift));
                ASSERT_GE(at, chunkBegin) << "particle " << j << " of " << n << ", chunks of " << C;
                ASSERT_LE(at + K, chunkEnd) << "particle " << j << " of " << n << ", chunks of " << C;
                ASSERT_LE(at + KinematicsBlock::v + 4, long(used.size())) << "particle " << j << " of " << n;
                for (int k = 0; k < K; ++k)
                    ASSERT_EQ(used[std::size_t(at + k)]++, 0) << "particle " << j << " of " << n << " overlaps";
            }
        }
    }
    // The chunks follow the range policies' chunk size: the largest power of two not above it.
    EXPECT_EQ(KinematicsBlock::chunkShift(1), 0);
    EXPECT_EQ(KinematicsBlock::chunkShift(3), 1);
    EXPECT_EQ(KinematicsBlock::chunkShift(512), 9);
    EXPECT_EQ(KinematicsBlock::chunkShift(4096), 12);
    EXPECT_EQ(KinematicsBlock::chunkShift(5000), 12);
}

TEST(TLSPH_SUITE(SolverPatch), PackedPairLoopsAgreeWithTheScalarLoops)
{
    // The host's packed pair loops (tlsph/step/PackedPairSums.hpp: the kinematics' and the
    // variational force's sums on 4-wide vectors over a per-particle block) against the scalar
    // loops, on the 3D slab of the test above: hourglass control, a mirror plane, pairs breaking
    // during the run and their rows recomputed (the refactored Q_J reach the blocks). The same
    // pairs in the same order, contracted into multiply-adds where the compiler chooses: the runs
    // agree to round-off (measured with GCC 12: 1.3e-13 of the scale in v, 3e-13 in sigma after
    // 120 steps), and the same pairs break.
    auto packed = breakingPlate(3, PairGradientSource::Stored, CorrectionAfterBreak::Recomputed, 0.5, 1, true);
    if (!packed.packedPairLoops())
        GTEST_SKIP() << "no packed pair loops in this build (a GPU memory space, or no vector extensions)";
    auto scalar = breakingPlate(3, PairGradientSource::Stored, CorrectionAfterBreak::Recomputed, 0.5, 1, false);
    ASSERT_FALSE(scalar.packedPairLoops());
    int const steps = 120;
    ASSERT_TRUE(packed.run(1.0, steps).ok());
    ASSERT_TRUE(scalar.run(1.0, steps).ok());
    EXPECT_GT(scalar.brokenPairs(), 20);
    EXPECT_EQ(packed.brokenPairs(), scalar.brokenPairs());
    std::vector<double> v[2], sig[2];
    for (int k = 0; k < 2; ++k)
    {
        auto const& solver = k == 0 ? packed : scalar;
        auto vh = host(solver.particles().v);
        auto sh = host(solver.particles().sigma);
        for (int i = 0; i < solver.particles().numOwned; ++i)
            for (int a = 0; a < 3; ++a)
            {
                v[k].push_back(vh(i, a));
                for (int b = 0; b < 3; ++b)
                    sig[k].push_back(sh(i, a, b));
            }
    }
    auto const [dv, vScale] = largestDifference(v[0], v[1]);
    auto const [ds, sScale] = largestDifference(sig[0], sig[1]);
    ASSERT_GT(vScale, 0.1) << "the slab moves";
    // Round-off over 120 steps of a breaking slab: the tolerance of the stored / recomputed test.
    EXPECT_LE(dv, 1e-10 * vScale);
    EXPECT_LE(ds, 1e-10 * sScale);
    std::printf("[packed pair loops] 3D slab, %ld broken pairs: packed vs scalar |dv| %.1e of %.2f m/s, |dsigma| "
                "%.1e of %.2e Pa\n",
                packed.brokenPairs(), dv, vScale, ds, sScale);
}
} // namespace

TEST(TLSPH_SUITE(SolverPatch), PlainStepLaunchesFourKernelsAndWaitsForTheHostOnce)
{
    // A plain total Lagrangian step (tlsph/Solver.hpp) is the kick-drift, the kinematics and
    // stress, the force and kick (parallel_for) and the reduction of the next step's limit with
    // the step's problems: its one wait for the host. The host's packed pair loops add the
    // force's packing loop. No deep copy, no fence. Counted through Kokkos Tools over 10 steps
    // after a first step (which measures its limit with stableTimeStep()), for both gradient
    // sources, packed and portable loops, and both slice widths.
    int const steps = 10;
    for (auto source : sources)
        for (bool packed : {true, false})
            for (int sliceWidth : {1, 32})
            {
                SCOPED_TRACE(std::string(sourceName(source)) + (packed ? ", packed" : ", portable") +
                             ", slice width " + std::to_string(sliceWidth));
                double const dx = 0.1;
                ParticleBuilder pb(3);
                pb.addBody(latticeBox(3, {0, 0, 0}, {0.6, 0.6, 0.6}, dx, 0.2, 3), 0, dx, 1000.0, 1.3, {1.0, 0, 0});
                SolverSettings s;
                s.dim = 3;
                s.pairGradient = source;
                s.packedPairSums = packed;
                s.pairSliceWidth = sliceWidth;
                Solver<MemSpace> solver(pb.build<MemSpace>(), {tlsph::test::elasticBody(1000.0, 1e9, 0.3, dx)}, s);
                ASSERT_TRUE(solver.step().ok());
                tlsph::test::KokkosEventCounts counted;
                {
                    tlsph::test::CountKokkosEvents counting;
                    for (int n = 0; n < steps; ++n)
                        ASSERT_TRUE(solver.step().ok());
                    counted = counting.result();
                }
                int const packing = solver.packedPairLoops() ? 1 : 0;
                EXPECT_EQ(counted.forLaunches, (3 + packing) * steps);
                EXPECT_EQ(counted.reduceLaunches, steps);
                EXPECT_EQ(counted.scanLaunches, 0);
                EXPECT_EQ(counted.deepCopies, 0);
                EXPECT_EQ(counted.fences, 0);
                EXPECT_EQ(counted.hostWaits(), steps);
            }
    // The counter sees a fence of tlsph's and a deep copy (so the zeros above are not blind).
    Kokkos::View<double*, MemSpace> a("a", 4), b("b", 4);
    tlsph::test::CountKokkosEvents counting;
    tlsph::fence(ExecSpace(), "tlsph::test");
    Kokkos::deep_copy(a, b);
    EXPECT_EQ(counting.result().fences, 1);
    EXPECT_EQ(counting.result().deepCopies, 1);
    EXPECT_EQ(counting.result().hostWaits(), 2);
}
