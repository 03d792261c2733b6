// Brittle fracture by pair breaking (tlsph/PairFailure.hpp): a bar pulled slowly breaks when its
// strain reaches the critical stretch, broken pairs are broken in both directions, and a
// pre-cracked plate pulled apart (mode I) cracks along the line of its pre-crack.
#include "SolverSetup.hpp"
#include "TestHelpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

namespace
{
using ExecSpace = TEST_EXECSPACE;
using MemSpace = TEST_MEMSPACE;
using namespace tlsph;
using tlsph::test::host;

// Pairs between owned particles whose reverse pair (J, I) has another mask value (pairs to mirror
// particles are left out: the bar has no symmetry plane).
long asymmetricPairs(Solver<MemSpace> const& solver)
{
    auto const hostList = hostCopy(solver.referenceList());
    auto const rows = hostList.rows();
    auto indices = host(solver.referenceList().indices);
    auto mask = host(solver.pairMask());
    int const n = solver.particles().numOwned;
    long bad = 0;
    for (int i = 0; i < n; ++i)
        for (PairIndex p = rows.begin(i); p < rows.end(i); p += rows.stride())
        {
            int const j = indices(p) >= 0 ? indices(p) : -1 - indices(p); // broken: -1 - J
            if (j >= n)
                continue; // checked by the mirror test through the ghosts' sources
            int r = -1;
            for (PairIndex q = rows.begin(j); q < rows.end(j); q += rows.stride())
                if (indices(q) == i || indices(q) == -1 - i)
                    r = q;
            bad += r < 0 || mask(r) != mask(p);
        }
    return bad;
}

// Cohesive pairs: pairs between owned particles whose reverse pair holds another integrity phi
// (bitwise), and the number of pairs that are softened but not broken (0 < phi < 1).
struct IntegrityCheck
{
    long asymmetric = 0, softened = 0;
};
IntegrityCheck checkIntegrity(Solver<MemSpace> const& solver)
{
    auto const hostList = hostCopy(solver.referenceList());
    auto const rows = hostList.rows();
    auto indices = host(solver.referenceList().indices);
    auto phi = host(solver.pairIntegrity());
    int const n = solver.particles().numOwned;
    IntegrityCheck r;
    for (int i = 0; i < n; ++i)
        for (PairIndex p = rows.begin(i); p < rows.end(i); p += rows.stride())
        {
            int const j = indices(p) >= 0 ? indices(p) : -1 - indices(p);
            r.softened += phi(p) > 0.0 && phi(p) < 1.0;
            if (j >= n || j == i)
                continue;
            for (PairIndex q = rows.begin(j); q < rows.end(j); q += rows.stride())
                if (indices(q) == i || indices(q) == -1 - i)
                    r.asymmetric += std::memcmp(&phi(p), &phi(q), sizeof(double)) != 0;
        }
    return r;
}

// The bilinear bond law (tlsph/PairFailure.hpp): phi s rises to s_0, then falls linearly to 0
// at s_c; the onset 1 is the brittle bond; the critical stretch from G0 keeps the bond work.
TEST(TLSPH_SUITE(PairFailure), CohesiveLawIsTheBilinearBond)
{
    PairFailure f;
    f.criterion = PairFailureCriterion::CriticalStretch;
    f.criticalStretch = 2e-3;
    f.softeningOnset = 0.5;
    EXPECT_EQ(f.integrity(0.5e-3, 0.0), 1.0);
    EXPECT_EQ(f.integrity(1e-3, 0.0), 1.0);
    for (double s : {1.2e-3, 1.5e-3, 1.9e-3})
        EXPECT_NEAR(f.integrity(s, 0.0) * s, 1e-3 * (2e-3 - s) / 1e-3, 1e-15) << s;
    EXPECT_EQ(f.integrity(2e-3, 0.0), 0.0);
    EXPECT_EQ(f.integrity(2.1e-3, 0.0), 0.0);
    f.softeningOnset = 1.0;
    EXPECT_EQ(f.integrity(2e-3, 0.0), 1.0);
    EXPECT_EQ(f.integrity(2.0000001e-3, 0.0), 0.0);
    // Bond work c s_0 s_c / 2 = c s_b^2 / 2.
    double const sb = 1.5e-3, onset = 0.25, sc = softenedCriticalStretch(sb, onset);
    EXPECT_NEAR(onset * sc * sc, sb * sb, 1e-18);
    EXPECT_THROW(softenedCriticalStretch(sb, 0.0), std::invalid_argument);
    EXPECT_THROW(softenedCriticalStretch(sb, 1.5), std::invalid_argument);
}

TEST(TLSPH_SUITE(PairFailure), CriticalStretchFromFractureEnergy)
{
    // Plane strain with nu = 1/4 (bond-based peridynamics' own Poisson ratio): the micromodulus
    // c = 48 E / (5 pi delta^3) and G0 = c s_c^2 delta^4 / 4 (Ha & Bobaru 2010, eq. 5-7 with the
    // plane-strain micromodulus) give s_c = sqrt(5 pi G0 / (12 E delta)).
    double const pi = 3.14159265358979323846;
    double const G0 = 42408.0, E = 191e9, delta = 2.4e-3;
    EXPECT_NEAR(criticalStretchFromFractureEnergy(2, G0, E, 0.25, delta),
                std::sqrt(5.0 * pi * G0 / (12.0 * E * delta)), 1e-15);
    // 3D, Silling & Askari 2005: s_c = sqrt(5 G0 / (9 K delta)), K = E / (3 (1 - 2 nu)) = E for
    // nu = 1/3.
    EXPECT_NEAR(criticalStretchFromFractureEnergy(3, G0, E, 1.0 / 3.0, delta),
                std::sqrt(5.0 * G0 / (9.0 * E * delta)), 1e-15);
    EXPECT_THROW(criticalStretchFromFractureEnergy(1, G0, E, 0.3, delta), std::invalid_argument);
    // The cut rule: a row on the cut's line stays with its left side.
    double const c[2] = {0.0, 0.0}, d[2] = {1.0, 0.0};
    double const on[2] = {0.5, 0.0}, above[2] = {0.5, 1.0}, below[2] = {0.5, -1.0}, past[2] = {2.0, 1.0},
                 pastBelow[2] = {2.0, -1.0};
    EXPECT_TRUE(segmentsCross(above, below, c, d));
    EXPECT_FALSE(segmentsCross(on, above, c, d));
    EXPECT_TRUE(segmentsCross(on, below, c, d));
    EXPECT_FALSE(segmentsCross(past, pastBelow, c, d));
}

// 1D bar, L = 0.1 m, dx = 1 mm, both ends (3 particles each) pulled apart, ramped linearly over
// tr = 0.2 ms (about 12 wave transits L / c: quasi-static) to the velocities of a uniform
// stretching, v0 (2 X / L - 1) with v0 = 0.05 m/s at the bar's ends X = 0, L (so the grips hold
// no kink: rigid grips make the first free pair 1.34 times the mean strain, measured). The strain
// is then uniform, eps = 2 d / L with d = v0 (t - tr / 2) after the ramp; every pair has stretch
// eps, so the first pair breaks at
//   t* = eps_c L / (2 v0) + tr / 2
// with eps_c the strain at which the criterion is met. Hourglass control (alpha = 1) damps the
// odd-even mode the ramp excites (without it the neighbour strains alternate by +-150 % around
// the mean before 0.5 ms, measured).
struct BarResult
{
    double tBefore = 0.0, tBreak = -1.0; // the first pair broke in (tBefore, tBreak]
    double worstBalance = 0.0, worstAfter = 0.0; // |energy balance| / (E eps_c^2 L / 2), before and after
    long broken = 0, asymmetric = 0;
    double maxDamage = 0.0;
};

constexpr double barLength = 0.1, barPull = 0.05, barRamp = 2e-4, barModulus = 200e9;

BarResult pullBarSlowly(PairFailure const& failure, double epsC)
{
    double const dx = 1e-3, L = barLength, v0 = barPull, tr = barRamp;
    auto pts = latticeBox(1, {0, 0, 0}, {L, 0, 0}, dx);
    ParticleBuilder pb(1);
    pb.addBody(pts, 0, dx, 7850.0, 1.2);
    for (std::size_t i = 0; i < pb.size(); ++i)
    {
        double const X = pb.X[i][0];
        if (X < 3 * dx || X > L - 3 * dx)
            pb.constrain(i, 0b001, {v0 * (2.0 * X / L - 1.0), 0, 0});
    }
    BodyModel body = test::elasticBody(7850.0, barModulus, 0.3, dx);
    body.hourglass = 1.0;
    body.pairFailure = failure;
    SolverSettings s;
    s.dim = 1;
    s.rampTime = tr;
    Solver<MemSpace> solver(pb.build<MemSpace>(), {body}, s);
    double const expected = epsC * L / (2.0 * v0) + 0.5 * tr;
    double const energyScale = 0.5 * barModulus * epsC * epsC * L; // elastic energy at eps_c per unit area
    BarResult r;
    while (solver.time() < 1.5 * expected)
    {
        double const t0 = solver.time();
        auto const st = solver.step();
        EXPECT_TRUE(st.ok()) << st.describe();
        if (!st.ok())
            break;
        double const balance = std::fabs(solver.energy().total()) / energyScale;
        double& worst = r.tBreak < 0.0 ? r.worstBalance : r.worstAfter;
        worst = std::max(worst, balance);
        if (r.tBreak < 0.0 && solver.brokenPairs() > 0)
        {
            r.tBefore = t0;
            r.tBreak = solver.time();
        }
    }
    r.broken = solver.brokenPairs();
    r.asymmetric = asymmetricPairs(solver);
    auto damage = host(solver.particles().pairDamage);
    for (int i = 0; i < solver.particles().numOwned; ++i)
        r.maxDamage = std::max(r.maxDamage, damage(i));
    return r;
}

void expectBarBreaksAt(char const* what, BarResult const& r, double epsC)
{
    double const expected = epsC * barLength / (2.0 * barPull) + 0.5 * barRamp;
    std::printf("[pair failure] bar, %s: first pair broken in (%.6g, %.6g] us, hand %.6g us (%+.3f %%); "
                "%ld pairs broken at the end; |energy balance| <= %.3g of the elastic energy at the "
                "criterion before the break, %.3g after\n",
                what, r.tBefore * 1e6, r.tBreak * 1e6, expected * 1e6, 100.0 * (r.tBreak - expected) / expected,
                r.broken, r.worstBalance, r.worstAfter);
    ASSERT_GT(r.tBreak, 0.0);
    // The ramp's waves add a strain of order eps_rate L / c = 2e-5 (2 % of eps_c) to the uniform one.
    EXPECT_NEAR(r.tBreak, expected, 0.02 * expected);
    EXPECT_EQ(r.asymmetric, 0);
    // The bar is cut through: some particle holds broken pairs, and its damage says which share.
    EXPECT_GT(r.maxDamage, 0.0);
    EXPECT_LE(r.maxDamage, 1.0);
    // Energy: the work of the ends goes into kinetic and internal energy, before the break and
    // after it (the rows keep their reference correction, so the broken pairs just drop out of
    // the sums, and the energy a break releases is counted as fracture energy; measured 8.1e-4
    // before, 4.2e-3 after with the critical stretch, 8.4e-4 / 1.7e-3 with the pair stress).
    EXPECT_LT(r.worstBalance, 0.01);
    EXPECT_LT(r.worstAfter, 0.02);
}

TEST(TLSPH_SUITE(PairFailure), SlowlyPulledBarBreaksAtTheCriticalStretch)
{
    double const sc = 1e-3;
    PairFailure f;
    f.criterion = PairFailureCriterion::CriticalStretch;
    f.criticalStretch = sc;
    expectBarBreaksAt("critical stretch", pullBarSlowly(f, sc), sc);
}

// The pair-stress criterion on the same bar: 1D is uniaxial strain, so the stress along the bar
// is sigma = M eps with the P-wave modulus M = E (1 - nu) / ((1 + nu)(1 - 2 nu)) (small strain);
// sigma_c = M 1e-3 breaks the first pair at the strain 1e-3, as the stretch criterion above.
TEST(TLSPH_SUITE(PairFailure), SlowlyPulledBarBreaksAtTheCriticalPairStress)
{
    double const nu = 0.3, M = barModulus * (1 - nu) / ((1 + nu) * (1 - 2 * nu)), epsC = 1e-3;
    PairFailure f;
    f.criterion = PairFailureCriterion::PairStress;
    f.criticalStress = M * epsC;
    expectBarBreaksAt("pair stress", pullBarSlowly(f, epsC), epsC);
}

struct PlateResult
{
    long preBroken = 0, broken = 0, offLine = 0, asymmetric = 0, atGrips = 0;
    double tipX = 0.0; // the largest x of a broken pair that crosses the line
    double meanOffset = 0.0, rmsOffset = 0.0,
           maxOffset = 0.0; // midpoints of the pairs the run broke, from the line
    double balance = 0.0;   // |total energy| / external work at the end
    double fracture = 0.0, external = 0.0; // dissipated and external work at the end [J/m]
    double kinetic = 0.0;
    IntegrityCheck integrity;
};

// 2D plane-strain plate 60 x 30 mm, dx = 1 mm, an edge pre-crack along the mid-line y = 15 mm
// (between two particle rows) from x = 0 to 20 mm; the top and bottom three rows pulled apart
// (mode I) at 0.5 m/s each, ramped over 5 us, to 30 us. Elastic steel, s_c = 2e-3: the mean
// strain 2 v t / H reaches only 1e-3 by the end, so pairs break only where the crack's tip
// concentrates the strain. (Later, from about 35 us, the freed halves bend about the grips and
// pairs break at the grips' edges too, 12.5 mm from the line: measured, and left out.) A broken
// pair counts as off the line when its midpoint lies more than 2h = 2.4 dx from it.
PlateResult pullPrecrackedPlate(CorrectionAfterBreak afterBreak, double onset = 1.0, double tEnd = 30e-6,
                                PairGradientSource source = PairGradientSource::Automatic)
{
    double const dx = 1e-3, W = 0.06, H = 0.03, a = 0.02, vPull = 0.5;
    auto pts = latticeBox(2, {0, 0, 0}, {W, H, 0}, dx);
    ParticleBuilder pb(2);
    pb.addBody(pts, 0, dx, 7850.0, 1.2);
    for (std::size_t i = 0; i < pb.size(); ++i)
    {
        if (pb.X[i][1] < 3 * dx)
            pb.constrain(i, 0b010, {0, -vPull, 0});
        if (pb.X[i][1] > H - 3 * dx)
            pb.constrain(i, 0b010, {0, vPull, 0});
    }
    BodyModel body = test::elasticBody(7850.0, 200e9, 0.3, dx);
    body.hourglass = 1.0;
    body.pairFailure.criterion = PairFailureCriterion::CriticalStretch;
    body.pairFailure.criticalStretch = softenedCriticalStretch(2e-3, onset); // the brittle bond's work
    body.pairFailure.afterBreak = afterBreak;
    body.pairFailure.softeningOnset = onset;
    SolverSettings s;
    s.dim = 2;
    s.rampTime = 5e-6;
    s.pairGradient = source;
    PreCrack crack;
    crack.from[0] = 0.0;
    crack.from[1] = 0.5 * H;
    crack.to[0] = a;
    crack.to[1] = 0.5 * H;
    s.preCracks.push_back(crack);
    Solver<MemSpace> solver(pb.build<MemSpace>(), {body}, s);
    PlateResult r;
    r.preBroken = solver.brokenPairs();
    while (solver.time() < tEnd)
    {
        auto const st = solver.step();
        EXPECT_TRUE(st.ok()) << st.describe();
        if (!st.ok())
            break;
    }
    auto const e = solver.energy();
    r.balance = std::fabs(e.total()) / e.external;
    r.fracture = e.fracture;
    r.external = e.external;
    r.kinetic = e.kinetic;
    if (body.pairFailure.cohesive())
        r.integrity = checkIntegrity(solver);
    r.broken = solver.brokenPairs();
    auto X = host(solver.particles().X);
    auto const hostList = hostCopy(solver.referenceList());
    auto const rows = hostList.rows();
    auto indices = host(solver.referenceList().indices);
    auto mask = host(solver.pairMask());
    int const n = solver.particles().numOwned;
    long newBroken = 0;
    for (int i = 0; i < n; ++i)
        for (PairIndex p = rows.begin(i); p < rows.end(i); p += rows.stride())
        {
            if (mask(p) != 0)
                continue;
            int const j = -1 - indices(p); // a broken pair holds -1 - J
            bool const across = (X(i, 1) - 0.5 * H) * (X(j, 1) - 0.5 * H) < 0.0;
            double const off = 0.5 * (X(i, 1) + X(j, 1)) - 0.5 * H;
            if (std::fabs(off) > 0.5 * H - 6 * dx)
            {
                ++r.atGrips; // within 3 rows of a grip's edge, not the crack
                continue;
            }
            r.offLine += std::fabs(off) > 2.4 * dx;
            if (0.5 * (X(i, 0) + X(j, 0)) > a + 2.4 * dx)
            {
                ++newBroken;
                r.meanOffset += off;
                r.rmsOffset += off * off;
                r.maxOffset = std::max(r.maxOffset, std::fabs(off));
            }
            if (across && X(i, 0) > r.tipX)
                r.tipX = X(i, 0);
        }
    r.meanOffset /= std::max(newBroken, 1L);
    r.rmsOffset = std::sqrt(r.rmsOffset / std::max(newBroken, 1L));
    r.asymmetric = asymmetricPairs(solver);
    return r;
}

// Mode I: by symmetry the crack runs along the pre-crack's line, so the pairs that break lie
// along it, as many on either side, and the energy balance holds while it runs. Measured at
// 30 us: tip at 34.5 mm, the broken pairs' midpoints -0.06 mm (mean) / 0.56 mm (rms) / 2.0 mm
// (max) from the line, none more than 2h away; |balance| 1.7e-3 with the fracture energy
// counted (13.4 J/m dissipated, external work 127.9 J/m). Before the breaks released the pairs'
// share of the stress (tlsph/PairFailure.hpp): tip 33.5 mm, 0.08 / 1.21 / 2.5 mm, 22 of 730
// pairs more than 2h away, |balance| 7.9e-3. With the rows'
// corrections recomputed after the breaks (CorrectionAfterBreak::Recomputed) the same plate
// breaks off the line and to one side: mean 1.01 mm, rms 1.81 mm, max 4.5 mm, 198 pairs more
// than 2h away; the reason tlsph keeps the reference correction by default
// (tlsph/PairFailure.hpp).
TEST(TLSPH_SUITE(PairFailure), PrecrackedPlateOpensAlongTheCrackLine)
{
    double const dx = 1e-3;
    auto const r = pullPrecrackedPlate(CorrectionAfterBreak::Reference);
    std::printf(
        "[pair failure] mode-I plate: %ld pairs pre-broken, %ld broken at the end, %ld of them "
        "more than 2h from the crack line; beyond the pre-crack the broken pairs' midpoints lie "
        "%.2f mm (mean) / %.2f mm (rms) / %.2f mm (max) from the line; crack tip at x = %.1f mm "
        "(pre-crack 20 mm); |energy balance| %.3g of the external work (fracture %.4g of %.4g J/m)\n",
        r.preBroken, r.broken, r.offLine, r.meanOffset * 1e3, r.rmsOffset * 1e3, r.maxOffset * 1e3,
        r.tipX * 1e3, r.balance, r.fracture, r.external);
    EXPECT_GT(r.preBroken, 0);
    EXPECT_EQ(r.asymmetric, 0);
    EXPECT_GT(r.tipX, 0.03);          // the crack ran at least 10 mm beyond the pre-crack
    EXPECT_LE(r.maxOffset, 3.0 * dx); // a crack one support wide, no side branch
    EXPECT_LT(std::fabs(r.meanOffset), 0.25 * dx); // on the line, not beside it
    EXPECT_LT(r.offLine, (r.broken - r.preBroken) / 10);
    EXPECT_EQ(r.atGrips, 0);
    EXPECT_LT(r.balance, 5e-3);
    EXPECT_GT(r.fracture, 0.0);
    EXPECT_EQ(r.integrity.asymmetric, 0);
}

// The same plate with cohesive softening (onset s_0 = s_c / 2, s_c = 2e-3 / sqrt(1/2): the
// brittle bond's work): the crack still runs along the line, phi is symmetric in every pair
// (softened ones included), and the balance with the dissipated energy closes. The softening
// starts at 0.71 of the brittle stretch, so the grips' edges (12 mm from the line), where the
// freed halves bend and the brittle plate breaks pairs from about 35 us, lose pairs before 25 us
// here: those (within 3 rows of a grip's edge) are counted apart and left out of the crack's
// measures.
TEST(TLSPH_SUITE(PairFailure), SofteningPrecrackedPlateOpensAlongTheCrackLine)
{
    double const dx = 1e-3;
    auto const r = pullPrecrackedPlate(CorrectionAfterBreak::Reference, 0.5);
    std::printf("[pair failure] mode-I plate, softening onset 0.5: %ld pairs broken (%ld at the grips' edges), "
                "%ld softened; crack pairs' midpoints %.2f / %.2f / %.2f mm (mean / rms / max) from the line, "
                "%ld more than 2h; tip at x = %.1f mm; |energy balance| %.3g of the external work (fracture "
                "%.4g of %.4g J/m); phi asymmetric in %ld pairs\n",
                r.broken, r.atGrips, r.integrity.softened, r.meanOffset * 1e3, r.rmsOffset * 1e3,
                r.maxOffset * 1e3, r.offLine, r.tipX * 1e3, r.balance, r.fracture, r.external,
                r.integrity.asymmetric);
    EXPECT_GT(r.tipX, 0.03);
    EXPECT_LT(r.offLine, (r.broken - r.preBroken - r.atGrips) / 10);
    EXPECT_LE(r.maxOffset, 3.0 * dx);
    EXPECT_LT(std::fabs(r.meanOffset), 0.25 * dx);
    EXPECT_GT(r.integrity.softened, 0);
    EXPECT_EQ(r.integrity.asymmetric, 0);
    EXPECT_GT(r.fracture, 0.0);
    EXPECT_LT(r.balance, 5e-3); // measured 1.0e-3
}

// The cohesive pair sums of the factored form (the recomputed gradients, the GPU's default:
// tlsph/PairGradient.hpp) against the stored ones, on the softening plate to 20 us: the same
// pairs soften and break, and the energies agree to round-off.
TEST(TLSPH_SUITE(PairFailure), SofteningPlateStoredAndRecomputedGradientsAgree)
{
    auto const a = pullPrecrackedPlate(CorrectionAfterBreak::Reference, 0.5, 20e-6, PairGradientSource::Stored);
    auto const b = pullPrecrackedPlate(CorrectionAfterBreak::Reference, 0.5, 20e-6, PairGradientSource::Recomputed);
    std::printf("[pair failure] softening plate, stored / recomputed gradients: %ld / %ld pairs broken, %ld / %ld "
                "softened; fracture %.10g / %.10g J/m, kinetic %.10g / %.10g J/m\n",
                a.broken, b.broken, a.integrity.softened, b.integrity.softened, a.fracture, b.fracture, a.kinetic,
                b.kinetic);
    EXPECT_GT(a.fracture, 0.0);
    EXPECT_EQ(a.broken, b.broken);
    EXPECT_EQ(a.integrity.softened, b.integrity.softened);
    EXPECT_EQ(b.integrity.asymmetric, 0);
    EXPECT_NEAR(a.fracture, b.fracture, 1e-9 * a.fracture);
    EXPECT_NEAR(a.kinetic, b.kinetic, 1e-9 * a.kinetic);
}

// The fracture energy: a 2D plane-strain strip L x W = 24 x 20 mm, dx = 0.5 mm, with an edge
// notch a = 4 mm deep from each long side at x = L / 2 (pre-cracks), so that the crack starts at
// the notch tips and crosses the ligament A = W - 2a = 12 mm; its ends (3 columns each) pulled
// apart along x with the uniform-stretching profile v0 (2 X / L - 1), v0 = 0.25 m/s, ramped over
// 10 us (several wave transits L / c). s_c from G0 = 1000 J/m^2 (Ha & Bobaru's relation with
// the plane-strain modulus, then the bilinear law's s_c for the onset). Run until no intact pair
// crosses the ligament, and 10 us beyond (the halves ring).
struct StripResult
{
    double dissipated = 0.0, dissipatedAtSeparation = 0.0, expected = 0.0; // [J/m]
    double tSeparated = -1.0;
    double worstBalance = 0.0; // max |total| / external work, after the ramp
    double external = 0.0;
    long broken = 0, softenedAtEnd = 0;
    IntegrityCheck integrity;
};

StripResult pullNotchedStrip(double onset, double dx = 5e-4)
{
    double const L = 0.024, W = 0.02, a = 0.004, v0 = 0.25, tr = 1e-5, G0 = 1000.0;
    double const E = 200e9, nu = 0.3, hFactor = 1.2;
    auto pts = latticeBox(2, {0, 0, 0}, {L, W, 0}, dx);
    ParticleBuilder pb(2);
    pb.addBody(pts, 0, dx, 7850.0, hFactor);
    for (std::size_t i = 0; i < pb.size(); ++i)
    {
        double const X = pb.X[i][0];
        if (X < 3 * dx || X > L - 3 * dx)
            pb.constrain(i, 0b001, {v0 * (2.0 * X / L - 1.0), 0, 0});
    }
    BodyModel body = test::elasticBody(7850.0, E, nu, dx);
    body.hourglass = 1.0;
    body.pairFailure.criterion = PairFailureCriterion::CriticalStretch;
    body.pairFailure.softeningOnset = onset;
    body.pairFailure.criticalStretch =
        softenedCriticalStretch(criticalStretchFromFractureEnergy(2, G0, E, nu, 2.0 * hFactor * dx), onset);
    SolverSettings s;
    s.dim = 2;
    s.rampTime = tr;
    for (double y0 : {0.0, W})
    {
        PreCrack c;
        c.from[0] = c.to[0] = 0.5 * L;
        c.from[1] = y0;
        c.to[1] = y0 == 0.0 ? a : W - a;
        s.preCracks.push_back(c);
    }
    Solver<MemSpace> solver(pb.build<MemSpace>(), {body}, s);
    auto X = host(solver.particles().X);
    auto const hostList = hostCopy(solver.referenceList());
    auto const rows = hostList.rows();
    int const n = solver.particles().numOwned;
    StripResult r;
    r.expected = G0 * (W - 2.0 * a);
    double tEnd = 4e-4;
    long step = 0;
    while (solver.time() < tEnd)
    {
        auto const st = solver.step();
        EXPECT_TRUE(st.ok()) << st.describe();
        if (!st.ok())
            break;
        auto const e = solver.energy();
        if (solver.time() > tr)
            r.worstBalance = std::max(r.worstBalance, std::fabs(e.total()) / e.external);
        if (r.tSeparated < 0.0 && ++step % 20 == 0)
        {
            auto indices = host(solver.referenceList().indices);
            long crossing = 0;
            for (int i = 0; i < n; ++i)
                for (PairIndex p = rows.begin(i); p < rows.end(i); p += rows.stride())
                    crossing += indices(p) >= 0 && X(i, 0) < 0.5 * L && X(indices(p), 0) > 0.5 * L;
            if (crossing == 0)
            {
                r.tSeparated = solver.time();
                r.dissipatedAtSeparation = e.fracture;
                tEnd = solver.time() + 1e-5;
            }
        }
    }
    auto const e = solver.energy();
    r.dissipated = e.fracture;
    r.external = e.external;
    r.broken = solver.brokenPairs();
    r.integrity = checkIntegrity(solver);
    r.softenedAtEnd = r.integrity.softened;
    return r;
}

// The dissipated energy against G0 A. The relation that gives s_c equates G0 to the work of the
// bonds of a continuum bond-based peridynamic body that cross a unit area of crack: c s_c^2 / 2
// per bond, summed over the bonds across (Ha & Bobaru 2010). Here a pair holds no energy of its
// own: what its loss releases is the particles' stress on its share of F, V_I P_I : (phi V_J du
// (x) g_IJ), i.e. about E' s^2 times the share of F_I that the pairs across carry, summed over a
// band one support wide on either side. That sum scales as E' s_c^2 delta like the peridynamic
// one, with another constant of the kernel and the correction: so D / (G0 A) is a property of the
// scheme, not 1, and a softened pair (onset < 1) releases less than a brittle one of the same bond
// work (the particles beside the crack unload while it softens). Measured at separation, h = 1.2
// dx, dx = 1 / 0.5 / 0.25 mm: brittle 0.544 / 0.631 / 0.734, onset 0.5 0.446 / 0.454 / 0.478
// (within 1 % at the end, 10 us later). The brittle value grows with the resolution: the pairs
// that break overstretched on compressed faces (tlsph/PairFailure.hpp) count what their loss
// costs, and more of them lie off the crack line at 0.25 mm (2808 broken against 2 x 1164).
// Asserted at dx = 0.5 mm: brittle within 15 % of 0.63 (the neighbouring spacings' spread),
// onset 0.5 within 10 % of 0.455. The balance including the fracture energy must close: |KE +
// internal + hourglass + fracture - external| / external below 1e-2 through the run (measured
// 6.7e-3 brittle, 1.1e-3 softening).
TEST(TLSPH_SUITE(PairFailure), NotchedStripDissipatesTheFractureEnergy)
{
    // (onset, measured D / (G0 A), tolerance)
    struct Expected
    {
        double onset, ratio, tolerance;
    };
    for (auto const& [onset, ratio, tolerance] : {Expected{1.0, 0.63, 0.15}, Expected{0.5, 0.455, 0.10}})
    {
        auto const r = pullNotchedStrip(onset);
        std::printf("[pair failure] notched strip, softening onset %.2f: separated at %.2f us; dissipated "
                    "%.4g J/m at separation, %.4g J/m at the end; G0 A = %.4g J/m (ratio %.3f at separation, "
                    "%.3f at the end); %ld pairs broken, %ld softened; |balance| <= %.3g of the external work "
                    "(%.4g J/m); phi asymmetric in %ld pairs\n",
                    onset, r.tSeparated * 1e6, r.dissipatedAtSeparation, r.dissipated, r.expected,
                    r.dissipatedAtSeparation / r.expected, r.dissipated / r.expected, r.broken, r.softenedAtEnd,
                    r.worstBalance, r.external, r.integrity.asymmetric);
        EXPECT_GT(r.tSeparated, 0.0);
        EXPECT_NEAR(r.dissipatedAtSeparation / r.expected, ratio, tolerance * ratio);
        EXPECT_NEAR(r.dissipated / r.expected, ratio, tolerance * ratio);
        EXPECT_LT(r.worstBalance, 1e-2);
        EXPECT_EQ(r.integrity.asymmetric, 0);
    }
}

// A 3D pre-crack is the plane through the cut's segment parallel to z: it breaks exactly the
// pairs whose x-y projection crosses the segment, in every layer, and nothing else. Reference: a
// brute-force count over all particle pairs within the kernel support, from the positions alone
// (the neighbour list and the reverse pairs play no part in it), with a mirror plane z = 0 whose
// mirror particles' pairs count for their sources (988 pairs: an exact-arithmetic count gives
// the same). The rows that lost pairs (and only they) show
// pair damage.
TEST(TLSPH_SUITE(PairFailure), PreCrackIn3dCutsThroughTheThickness)
{
    double const dx = 1e-3, hFactor = 1.2, support = 2.0 * hFactor * dx;
    auto pts = latticeBox(3, {0, 0, 0}, {0.012, 0.01, 0.004}, dx);
    ParticleBuilder pb(3);
    pb.addBody(pts, 0, dx, 7850.0, hFactor);
    BodyModel body = test::elasticBody(7850.0, 200e9, 0.3, dx);
    body.pairFailure.criterion = PairFailureCriterion::CriticalStretch;
    body.pairFailure.criticalStretch = 1.0; // nothing breaks by stretch here
    SolverSettings s;
    s.dim = 3;
    s.symmetryPlanes = {{2, 0.0}};
    PreCrack crack;
    crack.from[0] = 0.0;
    crack.from[1] = 0.005;
    crack.to[0] = 0.006;
    crack.to[1] = 0.005;
    s.preCracks.push_back(crack);
    Solver<MemSpace> solver(pb.build<MemSpace>(), {body}, s);
    auto X = host(solver.particles().X);
    int const n = solver.particles().numOwned;
    // A pair and its reverse (for a mirror particle: (I, J') and (J, I')) break together, even
    // where rounding puts a pair's segment on one side of the cut's end and its reverse on the
    // other: count each unordered pair twice when either direction crosses.
    long expected = 0;
    std::vector<int> cut(std::size_t(n), 0);
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j)
            for (double zSign : {1.0, -1.0}) // J itself, and its mirror image across z = 0
            {
                double const d[3] = {X(j, 0) - X(i, 0), X(j, 1) - X(i, 1), zSign * X(j, 2) - X(i, 2)};
                if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] >= support * support)
                    continue;
                double const a[2] = {X(i, 0), X(i, 1)}, b[2] = {X(j, 0), X(j, 1)};
                if (segmentsCross(a, b, crack.from, crack.to) || segmentsCross(b, a, crack.from, crack.to))
                {
                    expected += 2;
                    cut[std::size_t(i)] = cut[std::size_t(j)] = 1;
                }
            }
    auto damage = host(solver.particles().pairDamage);
    int damagedRight = 0, damagedWrong = 0;
    for (int i = 0; i < n; ++i)
        (cut[std::size_t(i)] == (damage(i) > 0.0) ? damagedRight : damagedWrong) += 1;
    std::printf("[pair failure] 3D pre-crack: %ld pairs broken, %ld by brute force; %d of %d rows with the "
                "right damage\n",
                solver.brokenPairs(), expected, damagedRight, n);
    EXPECT_GT(expected, 0);
    EXPECT_EQ(solver.brokenPairs(), expected);
    EXPECT_EQ(damagedWrong, 0);
    EXPECT_EQ(asymmetricPairs(solver), 0);
}

// Kalthoff-Winkler's set-up: a pre-crack that starts on a symmetry plane cuts the pairs to the
// mirror particles too, where they cross the crack's image (PairBreaking::applyPreCracks reads each
// ghost's plane from MirrorGhosts::centre). Reference, by this test's own geometry: a reference
// pair is broken exactly when its segment crosses the line y = y0 within |x| <= a, the crack
// [0, a] and its image [-a, 0]; a ghost's position is its source's mirrored across x = 0. The ends
// of the crack and the lattice are placed so that no pair meets the line at x = +-a or lies on it.
TEST(TLSPH_SUITE(PairFailure), PreCrackOnASymmetryPlaneCutsThePairsAcrossItsImage)
{
    double const L = 0.01, H = 0.01, dx = 5e-4, y0 = 0.5 * H, a = 6.3 * dx;
    auto pts = latticeBox(2, {0, 0, 0}, {L, H, 0}, dx);
    ParticleBuilder pb(2);
    pb.addBody(pts, 0, dx, 7850.0, 1.2);
    SolverSettings s;
    s.dim = 2;
    s.symmetryPlanes.push_back(SymmetryPlane{0, 0.0});
    PreCrack crack;
    crack.from[1] = crack.to[1] = y0;
    crack.to[0] = a;
    s.preCracks.push_back(crack);
    Solver<MemSpace> solver(pb.build<MemSpace>(), {test::elasticBody(7850.0, 200e9, 0.3, dx)}, s);
    auto const& ghosts = solver.ghosts();
    ASSERT_GT(ghosts.numGhost, 0);
    auto X = host(solver.particles().X);
    auto source = host(ghosts.source);
    auto const hostList = hostCopy(solver.referenceList());
    auto const rows = hostList.rows();
    auto indices = host(solver.referenceList().indices);
    int const n = solver.particles().numOwned;
    long wrong = 0, broken = 0, brokenToGhosts = 0;
    for (int i = 0; i < n; ++i)
        for (PairIndex p = rows.begin(i); p < rows.end(i); p += rows.stride())
        {
            bool const isBroken = indices(p) < 0;
            int const j = isBroken ? -1 - indices(p) : indices(p);
            if (j == i)
                continue;
            bool const ghost = j >= ghosts.numSources;
            int const sj = ghost ? source(j - ghosts.numSources) : j;
            double const xi = X(i, 0), yi = X(i, 1), xj = ghost ? -X(sj, 0) : X(sj, 0), yj = X(sj, 1);
            bool expected = false;
            if ((yi - y0) * (yj - y0) < 0.0)
                expected = std::fabs(xi + (y0 - yi) / (yj - yi) * (xj - xi)) <= a;
            wrong += expected != isBroken;
            broken += isBroken;
            brokenToGhosts += isBroken && ghost;
        }
    EXPECT_EQ(wrong, 0);
    EXPECT_GT(brokenToGhosts, 0) << "no pair to a mirror particle crosses the crack's image";
    EXPECT_EQ(solver.brokenPairs(), broken);
}
} // namespace
