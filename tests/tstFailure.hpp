// Failure in the Total Lagrangian form: failed particles break their reference pairs, so a body
// can separate; without failure it cannot.
#include "SolverSetup.hpp"
#include "TestHelpers.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace
{
using ExecSpace = TEST_EXECSPACE;
using MemSpace = TEST_MEMSPACE;
using namespace tlsph;
using tlsph::test::host;

// Closest distance (current positions) between a particle left of the mid-plane X = xMid and
// one right of it, and the number of intact reference pairs that cross the plane.
std::pair<double, long> separation(Solver<MemSpace> const& solver, double xMid)
{
    auto X = host(solver.particles().X);
    auto x = host(solver.particles().x);
    auto const hostList = hostCopy(solver.referenceList());
    auto const rows = hostList.rows();
    auto indices = host(solver.referenceList().indices);
    auto mask = host(solver.pairMask());
    int const n = solver.particles().numOwned;
    double closest = 1e9;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            if (X(i, 0) < xMid && X(j, 0) > xMid)
                closest = std::min(closest, std::hypot(x(i, 0) - x(j, 0), x(i, 1) - x(j, 1)));
    long crossing = 0;
    for (int i = 0; i < n; ++i)
        for (PairIndex p = rows.begin(i); p < rows.end(i); p += rows.stride())
            crossing += mask(p) && X(i, 0) < xMid && X(indices(p), 0) > xMid; // intact: index >= 0
    return {closest, crossing};
}

struct NotchedBar
{
    double gapEarly, gapLate, brokenFraction;
    long crossingLate;
    long failed;
};

NotchedBar pullNotchedBar(bool withFailure)
{
    // 2D plane strain bar 60 x 10 particles (dx = 1 mm), a notch 3 particles deep and 2 wide at
    // mid-length on the lower edge; elastic-perfectly plastic, failing at 8% plastic strain.
    // Both ends pulled apart at 25 m/s each.
    double const dx = 1e-3, L = 60 * dx, H = 10 * dx, vPull = 25.0;
    auto pts = latticeBox(2, {0, 0, 0}, {L, H, 0}, dx);
    std::vector<std::array<double, 3>> kept;
    for (auto const& p : pts)
        if (!(std::fabs(p[0] - 0.5 * L) < 1.01 * dx && p[1] < 3 * dx))
            kept.push_back(p);
    ParticleBuilder pb(2);
    pb.addBody(kept, 0, dx, 7850.0, 1.2);
    for (std::size_t i = 0; i < pb.size(); ++i)
    {
        double const xr = pb.X[i][0];
        double const v = vPull * (2 * xr / L - 1); // start from the homogeneous stretching field
        pb.v[i][0] = v;
        if (xr < 3 * dx)
            pb.constrain(i, 0b001, {-vPull, 0, 0});
        if (xr > L - 3 * dx)
            pb.constrain(i, 0b001, {vPull, 0, 0});
    }
    MaterialParameters mp;
    mp.name = "notched_steel";
    mp.strength = "elastic_perfectly_plastic";
    mp.eos = "linear";
    mp.values = {{"density", 7850.0}, {"youngs_modulus", 200e9}, {"poisson_ratio", 0.3}, {"yield_stress", 400e6}};
    if (withFailure)
        mp.values["max_plastic_strain"] = 0.08;
    BodyModel body;
    body.material = makeMaterial(mp);
    body.spacing = dx;
    SolverSettings s;
    s.dim = 2;
    Solver<MemSpace> solver(pb.build<MemSpace>(), {body}, s);
    NotchedBar r{};
    double const tEnd = 200e-6; // ends 10 mm further apart: 17% nominal strain
    auto st = solver.run(0.5 * tEnd, 1000000);
    EXPECT_TRUE(st.ok()) << st.describe();
    r.gapEarly = separation(solver, 0.5 * L).first;
    st = solver.run(tEnd, 1000000);
    EXPECT_TRUE(st.ok()) << st.describe();
    auto const late = separation(solver, 0.5 * L);
    r.gapLate = late.first;
    r.crossingLate = late.second;
    auto failed = host(solver.particles().failed);
    for (int i = 0; i < solver.particles().numOwned; ++i)
        r.failed += failed(i);
    r.brokenFraction = double(solver.brokenPairs()) / solver.referenceList().numPairsInRows();
    return r;
}

TEST(TLSPH_SUITE(Failure), NotchedBarSeparatesOnlyWithFailure)
{
    auto const broken = pullNotchedBar(true);
    auto const intact = pullNotchedBar(false);
    std::printf("[failure] with failure: %ld failed particles, %.3f of pairs broken, %ld intact pairs across "
                "the notch plane, gap between the halves %.2f -> %.2f mm; without failure: %ld pairs across, "
                "gap %.2f -> %.2f mm\n",
                broken.failed, broken.brokenFraction, broken.crossingLate, broken.gapEarly * 1e3,
                broken.gapLate * 1e3, intact.crossingLate, intact.gapEarly * 1e3, intact.gapLate * 1e3);
    double const dx = 1e-3;
    EXPECT_GT(broken.failed, 0);
    // Separated: no intact pair joins the halves, and the gap between them grows.
    EXPECT_EQ(broken.crossingLate, 0);
    EXPECT_GT(broken.gapLate, 2 * dx);
    EXPECT_GT(broken.gapLate, broken.gapEarly + dx);
    // Without failure the bar necks but stays connected: pairs across, particles within a spacing.
    EXPECT_EQ(intact.failed, 0);
    EXPECT_GT(intact.crossingLate, 10);
    EXPECT_LT(intact.gapLate, 1.5 * dx);
}
} // namespace
