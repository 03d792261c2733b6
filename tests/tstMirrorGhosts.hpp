// Symmetry planes by mirror ghosts: the ghost count of a box against two planes (hand count),
// a quarter model that reproduces the full symmetric body particle by particle (the full body
// is the reference), and a 3D column between four planes that stays in exact uniaxial strain.
#include "SolverSetup.hpp"
#include "TestHelpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>

namespace
{
using ExecSpace = TEST_EXECSPACE;
using MemSpace = TEST_MEMSPACE;
using namespace tlsph;
using tlsph::test::host;

// Box [0, 4dx]^3, h = 1.2 dx (radius 2.4 dx), planes x = 0 and y = 0: the layers at 0.5 and 1.5
// dx from a plane are within range, 2.5 dx is not. Ghosts: 2 x 4 x 4 across x, as many across
// y, and 2 x 2 x 4 corner images across both: 80, at the mirrored reference positions.
TEST(TLSPH_SUITE(MirrorGhosts), GhostCountAndPositionsOfABoxAgainstTwoPlanes)
{
    double const dx = 1e-3;
    ParticleBuilder pb(3);
    pb.addBody(latticeBox(3, {0, 0, 0}, {4 * dx, 4 * dx, 4 * dx}, dx), 0, dx, 7850.0, 1.2);
    SolverSettings s;
    s.dim = 3;
    s.symmetryPlanes = {{0, 0.0}, {1, 0.0}};
    Solver<MemSpace> solver(pb.build<MemSpace>(), {tlsph::test::elasticBody(7850, 200e9, 0.3, dx)},
                            s);
    auto const& p = solver.particles();
    EXPECT_EQ(p.numOwned, 64);
    EXPECT_EQ(p.numGhost, 80);
    auto X = host(p.X);
    auto source = host(solver.ghosts().source);
    auto refl = host(solver.ghosts().reflection);
    int corners = 0;
    for (int k = 0; k < p.numGhost; ++k)
    {
        int const g = p.numOwned + k, src = source(k);
        for (int a = 0; a < 3; ++a)
        {
            double const expect = (refl(k) >> a) & 1 ? -X(src, a) : X(src, a);
            EXPECT_NEAR(X(g, a), expect, 1e-15);
        }
        corners += refl(k) == 3;
    }
    EXPECT_EQ(corners, 16);
    // The row of the corner particle sees full support: as many neighbours as an interior one.
    auto const hostList = hostCopy(solver.referenceList());
    auto const rows = hostList.rows();
    int interiorMax = 0, cornerCount = 0;
    for (int i = 0; i < p.numOwned; ++i)
    {
        int const count = rows.count(i);
        interiorMax = std::max(interiorMax, count);
        if (X(i, 0) < dx && X(i, 1) < dx && std::fabs(X(i, 2) - 1.5 * dx) < 0.1 * dx)
            cornerCount = count;
    }
    // 4 x 4 lattice in z is cut at z = 0 and 4 dx, so compare with the same z layer: a particle
    // at (0.5, 0.5, 1.5) dx sees all lattice points within 2.4 dx in x, y on both sides.
    EXPECT_GT(cornerCount, 0);
    EXPECT_EQ(cornerCount, interiorMax);
}

struct Trajectory
{
    std::map<std::tuple<long, long, long>, std::array<double, 12>> state; // x, v, sigma diag+off
};

// Free elastic vibration of a body whose initial velocity is symmetric about x = 0 and y = 0.
Trajectory vibrate(bool quarter, int steps)
{
    double const dx = 1e-3, rho = 7850, E = 200e9, nu = 0.3, L = 4e-3, V = 5.0;
    ParticleBuilder pb(3);
    std::array<double, 3> const lo =
        quarter ? std::array<double, 3>{0, 0, 0} : std::array<double, 3>{-L, -L, 0};
    pb.addBody(latticeBox(3, lo, {L, L, 3 * dx}, dx), 0, dx, rho, 1.2);
    for (std::size_t i = 0; i < pb.size(); ++i)
    {
        auto const& X = pb.X[i];
        // v_x odd in x, even in y; v_y odd in y, even in x; v_z even in both.
        pb.v[i] = {V * X[0] / L * (1 + X[2] / L + X[1] * X[1] / (L * L)),
                   V * X[1] / L * (1 - X[2] / L), V * (X[0] * X[0] + X[1] * X[1]) / (L * L)};
    }
    SolverSettings s;
    s.dim = 3;
    s.fixedDt = 2e-8; // the same step in both models
    if (quarter)
        s.symmetryPlanes = {{0, 0.0}, {1, 0.0}};
    Solver<MemSpace> solver(pb.build<MemSpace>(), {tlsph::test::elasticBody(rho, E, nu, dx)}, s);
    for (int n = 0; n < steps; ++n)
        EXPECT_TRUE(solver.step().ok());
    auto const& p = solver.particles();
    auto X = host(p.X);
    auto x = host(p.x);
    auto v = host(p.v);
    auto sg = host(p.sigma);
    Trajectory t;
    for (int i = 0; i < p.numOwned; ++i)
    {
        if (X(i, 0) < 0 || X(i, 1) < 0)
            continue;
        auto key = std::make_tuple(std::lround(X(i, 0) / dx * 2), std::lround(X(i, 1) / dx * 2),
                                   std::lround(X(i, 2) / dx * 2));
        t.state[key] = {x(i, 0),     x(i, 1),     x(i, 2),     v(i, 0),
                        v(i, 1),     v(i, 2),     sg(i, 0, 0), sg(i, 1, 1),
                        sg(i, 2, 2), sg(i, 0, 1), sg(i, 0, 2), sg(i, 1, 2)};
    }
    return t;
}

// The quarter model with planes x = 0, y = 0 follows the full body (4x the particles, no
// ghosts) particle by particle: positions, velocities and stresses after 300 steps.
TEST(TLSPH_SUITE(MirrorGhosts), QuarterModelReproducesTheFullSymmetricBody)
{
    int const steps = 300;
    auto const q = vibrate(true, steps);
    auto const f = vibrate(false, steps);
    ASSERT_EQ(q.state.size(), 48u);
    ASSERT_EQ(f.state.size(), 48u);
    double dxMax = 0, dvMax = 0, dsMax = 0, vScale = 0, sScale = 0;
    for (auto const& [key, a] : q.state)
    {
        auto const& b = f.state.at(key);
        for (int c = 0; c < 3; ++c)
        {
            dxMax = std::max(dxMax, std::fabs(a[c] - b[c]));
            dvMax = std::max(dvMax, std::fabs(a[3 + c] - b[3 + c]));
            vScale = std::max(vScale, std::fabs(b[3 + c]));
        }
        for (int c = 6; c < 12; ++c)
        {
            dsMax = std::max(dsMax, std::fabs(a[c] - b[c]));
            sScale = std::max(sScale, std::fabs(b[c]));
        }
    }
    std::printf("[ghosts] quarter vs full after %d steps: |dx| %.2e m, |dv| %.2e of %.3g m/s, "
                "|dsigma| %.2e of %.3g Pa\n",
                steps, dxMax, dvMax, vScale, dsMax, sScale);
    EXPECT_GT(sScale, 1e6); // the body is really strained
    EXPECT_LT(dxMax, 1e-12);
    EXPECT_LT(dvMax, 1e-9 * vScale);
    EXPECT_LT(dsMax, 1e-9 * sScale);
}

// Two halves of a 3D column between four lateral planes meet at x = 0 at +-v0: every cross
// section stays uniform (1D strain exactly: the lateral neighbourhood of each particle is that
// of an infinite lattice), with sigma_xx = -rho c v0 behind the fronts (acoustic, c the P-wave
// speed) and the lateral velocity zero.
TEST(TLSPH_SUITE(MirrorGhosts), ColumnBetweenFourPlanesStaysInUniaxialStrain)
{
    double const dx = 1e-3, rho = 7850, E = 200e9, nu = 0.3, v0 = 2.0, L = 40 * dx, W = 4 * dx;
    ParticleBuilder pb(3);
    pb.addBody(latticeBox(3, {-L, 0, 0}, {L, W, W}, dx), 0, dx, rho, 1.2);
    for (std::size_t i = 0; i < pb.size(); ++i)
        pb.v[i] = {pb.X[i][0] < 0 ? v0 : -v0, 0.0, 0.0};
    auto body = tlsph::test::elasticBody(rho, E, nu, dx);
    double const c = std::sqrt(body.material.elastic.pWaveModulus() / rho);
    SolverSettings s;
    s.dim = 3;
    s.symmetryPlanes = {{1, 0.0}, {1, W}, {2, 0.0}, {2, W}};
    Solver<MemSpace> solver(pb.build<MemSpace>(), {body}, s);
    ASSERT_TRUE(solver.run(0.5 * L / c, 100000).ok());
    auto const& p = solver.particles();
    auto X = host(p.X);
    auto v = host(p.v);
    auto sg = host(p.sigma);
    // Per cross section (reference x): spread of sigma_xx and the largest lateral velocity.
    std::map<long, std::pair<double, double>> range;
    double vLat = 0, sum = 0;
    int count = 0;
    for (int i = 0; i < p.numOwned; ++i)
    {
        long const key = std::lround(X(i, 0) / dx * 2);
        auto it = range.find(key);
        if (it == range.end())
            range[key] = {sg(i, 0, 0), sg(i, 0, 0)};
        else
            it->second = {std::min(it->second.first, sg(i, 0, 0)),
                          std::max(it->second.second, sg(i, 0, 0))};
        vLat = std::max({vLat, std::fabs(v(i, 1)), std::fabs(v(i, 2))});
        if (std::fabs(X(i, 0)) < 0.3 * L) // behind the fronts (at 0.5 L), away from them
        {
            sum += sg(i, 0, 0);
            ++count;
        }
    }
    double spread = 0;
    for (auto const& [key, r] : range)
        spread = std::max(spread, r.second - r.first);
    double const expected = -rho * c * v0;
    std::printf("[ghosts] column: sigma_xx %.4g Pa vs -rho c v0 = %.4g Pa (%.2f%%), cross-section "
                "spread %.2e Pa, lateral |v| %.2e m/s\n",
                sum / count, expected, 100 * (sum / count / expected - 1), spread, vLat);
    EXPECT_NEAR(sum / count / expected, 1.0, 0.02);
    EXPECT_LT(spread, 1e-9 * std::fabs(expected));
    EXPECT_LT(vLat, 1e-9 * v0);
}
} // namespace
