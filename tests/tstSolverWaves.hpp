// Total Lagrangian dynamics against analytic answers: wave speed, plate vibration, energy,
// objectivity, tensile instability.
#include "SolverSetup.hpp"
#include "TestHelpers.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

namespace
{
using ExecSpace = TEST_EXECSPACE;
using MemSpace = TEST_MEMSPACE;
using namespace tlsph;
using tlsph::test::host;

TEST(TLSPH_SUITE(SolverWaves), ElasticWaveInALaterallyConstrainedBar)
{
    // 2D plane strain column 200 x 4 particles, symmetry planes y = 0 and y = W (normal velocity
    // zero on the outer layers): a uniaxial-strain state. A piston (2 layers at x < 0) pushes at
    // v0 = 10 m/s. Wave speed c = sqrt((K + 4G/3)/rho), stress behind the front -rho c v0.
    double const dx = 1e-3, rho = 7850, E = 200e9, nu = 0.3, v0 = 10.0;
    int const nx = 200, ny = 4;
    ParticleBuilder pb(2);
    pb.addBody(latticeBox(2, {-2 * dx, 0, 0}, {nx * dx, ny * dx, 0}, dx), 0, dx, rho, 1.2);
    for (std::size_t i = 0; i < pb.size(); ++i)
    {
        if (pb.X[i][0] < 0.0)
            pb.constrain(i, 0b011, {v0, 0.0, 0.0}); // piston
        if (pb.X[i][1] < dx || pb.X[i][1] > (ny - 1) * dx)
            pb.constrain(i, 0b010); // symmetry planes: v_y = 0
    }
    auto body = tlsph::test::elasticBody(rho, E, nu, dx);
    double const c = std::sqrt(body.material.elastic.pWaveModulus() / rho);
    SolverSettings s;
    s.dim = 2;
    Solver<MemSpace> solver(pb.build<MemSpace>(), {body}, s);

    double const L = nx * dx;
    auto front = [&]() {
        // Position (reference x) where v_x crosses v0/2 along the bar, from the centre rows.
        auto X = host(solver.particles().X);
        auto v = host(solver.particles().v);
        std::vector<std::pair<double, double>> row;
        for (int i = 0; i < solver.particles().numOwned; ++i)
            if (std::fabs(X(i, 1) - 1.5 * dx) < 0.1 * dx && X(i, 0) > 0)
                row.push_back({X(i, 0), v(i, 0)});
        std::sort(row.begin(), row.end());
        for (std::size_t k = row.size() - 1; k > 0; --k)
            if (row[k - 1].second >= 0.5 * v0 && row[k].second < 0.5 * v0)
                return row[k - 1].first + (row[k - 1].second - 0.5 * v0) / (row[k - 1].second - row[k].second) * dx;
        return -1.0;
    };
    double const t1 = 0.3 * L / c, t2 = 0.7 * L / c;
    ASSERT_TRUE(solver.run(t1, 100000).ok());
    double const x1 = front(), time1 = solver.time();
    ASSERT_TRUE(solver.run(t2, 100000).ok());
    double const x2 = front(), time2 = solver.time();
    double const cMeasured = (x2 - x1) / (time2 - time1);
    std::printf("[wave] c analytic %.1f m/s, measured %.1f m/s (%.2f%%)\n", c, cMeasured,
                100 * (cMeasured / c - 1));
    EXPECT_NEAR(cMeasured / c, 1.0, 0.02);

    // Stress behind the front, away from the piston and the front.
    auto X = host(solver.particles().X);
    auto sigma = host(solver.particles().sigma);
    double sum = 0;
    int count = 0;
    for (int i = 0; i < solver.particles().numOwned; ++i)
        if (X(i, 0) > 20 * dx && X(i, 0) < x2 - 20 * dx)
        {
            sum += sigma(i, 0, 0);
            ++count;
        }
    ASSERT_GT(count, 100);
    double const expected = -rho * c * v0;
    std::printf("[wave] sigma_xx behind the front %.4g Pa, rho c v0 = %.4g Pa (%.2f%%)\n", sum / count,
                expected, 100 * (sum / count / expected - 1));
    EXPECT_NEAR(sum / count / expected, 1.0, 0.03);

    // Energy balance: the piston's work equals the kinetic plus internal energy put into the bar,
    // its impulsive start included (the jump to v0 does 0.5 m v0^2 on each piston particle, 0.7 %
    // of the total here: tlsph/step/ConstraintWork.hpp; booked as m v0^2 before, the balance was
    // short by exactly that). Analytic: rho c v0^2 t per unit area.
    auto const e = solver.energy();
    std::printf("[wave] energy: kinetic + internal %.4g J/m, piston work %.4g J/m, analytic %.4g J/m\n",
                e.kinetic + e.internal, e.external, rho * c * v0 * v0 * time2 * ny * dx);
    EXPECT_NEAR((e.kinetic + e.internal) / e.external, 1.0, 1e-3);
    EXPECT_NEAR(e.external / (rho * c * v0 * v0 * time2 * ny * dx), 1.0, 0.02);
}

TEST(TLSPH_SUITE(SolverWaves), EnergyOfAFreeVibrationIsConservedOverTenPeriods)
{
    // Free-free bar (2D plane strain, 40 x 4) in its first longitudinal mode, v = v0 cos(pi x/L).
    double const dx = 1e-3, rho = 7850, E = 200e9, nu = 0.3, v0 = 1.0;
    int const nx = 40, ny = 4;
    double const L = nx * dx;
    ParticleBuilder pb(2);
    pb.addBody(latticeBox(2, {0, 0, 0}, {L, ny * dx, 0}, dx), 0, dx, rho, 1.2);
    for (std::size_t i = 0; i < pb.size(); ++i)
        pb.v[i][0] = v0 * std::cos(M_PI * pb.X[i][0] / L);
    auto body = tlsph::test::elasticBody(rho, E, nu, dx);
    SolverSettings s;
    s.dim = 2;
    Solver<MemSpace> solver(pb.build<MemSpace>(), {body}, s);
    double const cBar = std::sqrt(E / (rho * (1 - nu * nu))); // plane-strain plate speed
    double const T = 2 * L / cBar;
    auto const e0 = solver.energy();
    double maxDrift = 0.0, minKinetic = e0.kinetic;
    for (int k = 1; k <= 40; ++k)
    {
        ASSERT_TRUE(solver.run(k * T / 4, 1000000).ok());
        auto const e = solver.energy();
        maxDrift = std::max(maxDrift, std::fabs(e.total() - e0.total()));
        minKinetic = std::min(minKinetic, e.kinetic);
    }
    std::printf("[energy] 10 periods, %ld steps: max |E - E0| / E0 = %.3e, viscous share %.3e\n",
                solver.stepCount(), maxDrift / e0.total(), solver.energy().viscous / e0.total());
    EXPECT_LT(maxDrift, 0.01 * e0.total());
    EXPECT_LT(minKinetic, 0.2 * e0.kinetic); // it really vibrated: energy went into strain and back
}

TEST(TLSPH_SUITE(SolverWaves), CantileverPlatePeriodMatchesThinPlateTheory)
{
    // Gray, Monaghan & Swift (2001): plate L = 0.2 m, H = 0.02 m, clamped at x = 0, E = 2 MPa,
    // nu = 0.3975, rho = 1000, plane strain; omega^2 = E H^2 k^4 / (12 rho (1 - nu^2)), kL = 1.875.
    // Measured period error against thin-plate theory: 13.1% with 6 particles through the
    // thickness, 8.2% with 8, 4.5% with 12 (converging; Timoshenko shear/rotary inertia adds
    // about 1-2% at L/H = 10). CI runs 12 (TLSPH_PLATE_LAYERS overrides).
    double const Lp = 0.2, H = 0.02, E = 2e6, nu = 0.3975, rho = 1000;
    int const layers = std::getenv("TLSPH_PLATE_LAYERS") ? std::atoi(std::getenv("TLSPH_PLATE_LAYERS")) : 12;
    double const dx = H / layers;
    ParticleBuilder pb(2);
    pb.addBody(latticeBox(2, {-3 * dx, 0, 0}, {Lp, H, 0}, dx), 0, dx, rho, 1.2);
    double const k = 1.875 / Lp;
    auto mode = [&](double x) {
        double const a = (std::cos(k * Lp) + std::cosh(k * Lp)) / (std::sin(k * Lp) + std::sinh(k * Lp));
        return (std::cos(k * x) - std::cosh(k * x)) - a * (std::sin(k * x) - std::sinh(k * x));
    };
    double const tipSpeed = 0.05;
    int tip = -1;
    for (std::size_t i = 0; i < pb.size(); ++i)
    {
        if (pb.X[i][0] < 0.0)
            pb.constrain(i, 0b011); // clamp
        else
            pb.v[i][1] = tipSpeed * mode(pb.X[i][0]) / mode(Lp);
    }
    auto body = tlsph::test::elasticBody(rho, E, nu, dx);
    body.hourglass = 0.0;
    SolverSettings s;
    s.dim = 2;
    Solver<MemSpace> solver(pb.build<MemSpace>(), {body}, s);
    {
        auto X = host(solver.particles().X);
        double best = 1e9;
        for (int i = 0; i < solver.particles().numOwned; ++i)
        {
            double const d = std::hypot(X(i, 0) - Lp, X(i, 1) - H / 2);
            if (d < best)
            {
                best = d;
                tip = i;
            }
        }
    }
    double const omega = std::sqrt(E * H * H * k * k * k * k / (12 * rho * (1 - nu * nu)));
    double const T = 2 * M_PI / omega;
    // Tip velocity starts at its maximum; its zero crossings come every half period.
    std::vector<double> crossings;
    double prevV = tipSpeed, prevT = 0.0;
    while (solver.time() < 0.9 * T && crossings.size() < 2)
    {
        auto st = solver.step();
        ASSERT_TRUE(st.ok()) << st.describe();
        double vy = 0;
        Kokkos::deep_copy(vy, Kokkos::subview(solver.particles().v, tip, 1));
        if ((prevV > 0) != (vy > 0))
            crossings.push_back(prevT + (solver.time() - prevT) * prevV / (prevV - vy));
        prevV = vy;
        prevT = solver.time();
    }
    ASSERT_EQ(crossings.size(), 2u);
    double const Tmeasured = 2 * (crossings[1] - crossings[0]);
    std::printf("[plate] %d layers, %ld steps: period %.4f s, thin-plate theory %.4f s (%.2f%%)\n", layers,
                solver.stepCount(), Tmeasured, T, 100 * (Tmeasured / T - 1));
    EXPECT_NEAR(Tmeasured / T, 1.0, 0.05);
}

TEST(TLSPH_SUITE(SolverWaves), PrestressedBlockInRigidRotationKeepsItsPrincipalStresses)
{
    // Drive a block through a rigid quarter turn about z (x = R(theta) F0 X), in 400 steps, and
    // compare the eigenvalues of sigma with those at the start.
    double const dx = 0.1;
    for (auto model : {StressModel::NeoHookean, StressModel::Hypoelastic})
    {
        ParticleBuilder pb(3);
        pb.addBody(latticeBox(3, {0, 0, 0}, {0.5, 0.5, 0.5}, dx), 0, dx, 1000.0, 1.3);
        SolverSettings s;
        s.dim = 3;
        Solver<MemSpace> solver(pb.build<MemSpace>(), {tlsph::test::elasticBody(1000, 1e9, 0.3, dx, model)}, s);
        Mat3 F0 = Mat3::identity();
        if (model == StressModel::NeoHookean)
        {
            F0(0, 0) = 1.01; // pre-stretch
            F0(1, 1) = 0.995;
            F0(0, 1) = 0.003;
            solver.imposeAffineDeformation(F0, Vec3{});
        }
        else
        {
            // Hypoelastic deviatoric pre-stress set directly (the EOS owns the pressure: J = 1).
            auto sig = host(solver.particles().sigma);
            for (int i = 0; i < solver.particles().numOwned; ++i)
            {
                sig(i, 0, 0) = 2e7;
                sig(i, 1, 1) = -1e7;
                sig(i, 2, 2) = -1e7;
                sig(i, 0, 1) = sig(i, 1, 0) = 5e6;
            }
            Kokkos::deep_copy(solver.particles().sigma, sig);
        }
        auto eig = [](Mat3 const& m) {
            // in-plane eigenvalues of the symmetric xy block, and zz
            double const a = m(0, 0), b = m(1, 1), c = m(0, 1);
            double const mean = 0.5 * (a + b), r = std::sqrt(0.25 * (a - b) * (a - b) + c * c);
            return std::array<double, 3>{mean + r, mean - r, m(2, 2)};
        };
        int const probe = 40;
        auto sig0 = host(solver.particles().sigma);
        auto const e0 = eig(loadTensor(sig0, probe));
        int const steps = 400;
        double const theta = 0.5 * M_PI, dt = 1e-5, w = theta / (steps * dt);
        auto X = host(solver.particles().X);
        auto x = host(solver.particles().x);
        auto u = host(solver.particles().u);
        auto v = host(solver.particles().v);
        StepStatus status;
        for (int k = 1; k <= steps; ++k)
        {
            double const t = k * theta / steps, tm = (k - 0.5) * theta / steps;
            for (int i = 0; i < solver.particles().numOwned; ++i)
            {
                double y[3] = {0, 0, 0};
                for (int a = 0; a < 3; ++a)
                    for (int b = 0; b < 3; ++b)
                        y[a] += F0(a, b) * X(i, b);
                x(i, 0) = std::cos(t) * y[0] - std::sin(t) * y[1];
                x(i, 1) = std::sin(t) * y[0] + std::cos(t) * y[1];
                x(i, 2) = y[2];
                // mid-step velocity of the rigid rotation
                double const xm = std::cos(tm) * y[0] - std::sin(tm) * y[1];
                double const ym = std::sin(tm) * y[0] + std::cos(tm) * y[1];
                v(i, 0) = -w * ym;
                v(i, 1) = w * xm;
                v(i, 2) = 0;
                for (int a = 0; a < 3; ++a)
                    u(i, a) = x(i, a) - X(i, a);
            }
            Kokkos::deep_copy(solver.particles().x, x);
            Kokkos::deep_copy(solver.particles().u, u);
            Kokkos::deep_copy(solver.particles().v, v);
            solver.computeKinematicsStress(dt, status);
        }
        ASSERT_TRUE(status.ok());
        auto sig1 = host(solver.particles().sigma);
        auto const e1 = eig(loadTensor(sig1, probe));
        double const scale = std::max(std::fabs(e0[0]), std::fabs(e0[1]));
        double worst = 0;
        for (int a = 0; a < 3; ++a)
            worst = std::max(worst, std::fabs(e1[a] - e0[a]) / scale);
        // The stress tensor itself must have rotated: sigma_xx and sigma_yy swap in a quarter turn.
        std::printf("[objectivity] %s: principal stresses change by %.2e (relative) over a quarter turn "
                    "in %d steps\n",
                    model == StressModel::NeoHookean ? "neo-Hookean" : "Jaumann", worst, steps);
        EXPECT_NEAR(sig1(probe, 0, 0), sig0(probe, 1, 1), (model == StressModel::NeoHookean ? 1e-6 : 1e-2) * scale);
        if (model == StressModel::NeoHookean)
            EXPECT_LT(worst, 1e-6);
        else
            EXPECT_LT(worst, 1e-2); // forward-Euler Jaumann: O(w dt) drift per unit angle
    }
}

double spacingSpread(Solver<MemSpace> const& solver, double dx, double& minRatio)
{
    // Nearest-neighbour distance of each particle, relative to dx: its spread and minimum.
    auto x = host(solver.particles().x);
    int const n = solver.particles().numOwned;
    std::vector<double> nn(n, 1e9);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            if (i != j)
                nn[i] = std::min(nn[i], std::hypot(x(i, 0) - x(j, 0), x(i, 1) - x(j, 1)) / dx);
    double mean = 0, var = 0;
    minRatio = 1e9;
    for (double d : nn)
    {
        mean += d / n;
        minRatio = std::min(minRatio, d);
    }
    for (double d : nn)
        var += (d - mean) * (d - mean) / n;
    return std::sqrt(var) / mean;
}

TEST(TLSPH_SUITE(SolverWaves), TensileInstabilityClumpsConventionalSphButNotTotalLagrangian)
{
    // A bar pulled at both ends to 8% strain (strain rate 2000/s), same cubic kernel, h = 1.2 dx.
    double const dx = 1e-3, rho = 7850, E = 200e9, nu = 0.3, rate = 2000.0;
    int const nx = 40, ny = 8;
    double const L = nx * dx;
    double spread[2], minRatio[2];
    for (int run = 0; run < 2; ++run)
    {
        bool const conventional = run == 1;
        ParticleBuilder pb(2);
        pb.addBody(latticeBox(2, {0, 0, 0}, {L, ny * dx, 0}, dx), 0, dx, rho, 1.2);
        std::mt19937 gen(9);
        std::uniform_real_distribution<double> noise(-1e-3, 1e-3);
        for (std::size_t i = 0; i < pb.size(); ++i)
        {
            double const vx = rate * (pb.X[i][0] - 0.5 * L);
            pb.v[i] = {vx + noise(gen), noise(gen), 0.0};
            if (pb.X[i][0] < 2 * dx || pb.X[i][0] > L - 2 * dx)
                pb.constrain(i, 0b001, {vx, 0, 0});
        }
        auto body = tlsph::test::elasticBody(rho, E, nu, dx);
        if (conventional)
        {
            body.formulation = Formulation::UpdatedLagrangian;
            body.correction = Correction::None;
        }
        SolverSettings s;
        s.dim = 2;
        Solver<MemSpace> solver(pb.build<MemSpace>(), {body}, s);
        auto st = solver.run(0.08 / rate, 100000);
        ASSERT_TRUE(st.ok()) << st.describe();
        spread[run] = spacingSpread(solver, dx, minRatio[run]);
    }
    std::printf("[tensile] nearest-neighbour spacing / dx at 8%% strain: TL spread %.3f min %.3f; "
                "conventional SPH spread %.3f min %.3f\n",
                spread[0], minRatio[0], spread[1], minRatio[1]);
    EXPECT_LT(spread[0], 0.05);
    EXPECT_GT(minRatio[0], 0.9);
    EXPECT_GT(spread[1], 2.0 * spread[0]);
    EXPECT_LT(minRatio[1], 0.8);
}
} // namespace
