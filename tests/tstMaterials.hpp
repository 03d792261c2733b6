// Material point models on the device: radial return paths, Johnson-Cook flow stress and
// heating, plastic work, Johnson-Cook and maximum-strain failure, and the Jaumann objectivity
// check. Every expected value is an analytic or hand-derived reference.
#include "TestHelpers.hpp"

#include <tlsph/materials/MaterialParameters.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace tlsph_material_test
{
using namespace tlsph;
using ExecSpace = TEST_EXECSPACE;
using MemSpace = TEST_MEMSPACE;

// A strain path: per step rate of deformation d, spin w, end-of-step rho/rho0 and energy.
struct Path
{
    std::vector<Mat3> d, w;
    std::vector<double> rhoRatio, energy;
    double dt = 0.0;
    Mat3 sigma0;
    MaterialPointState state0;
    int steps() const { return static_cast<int>(d.size()); }
};

// Output per step n = 0..N (n = 0 the initial state); wpRate per step 1..N at index n - 1.
struct PathOutput
{
    std::vector<Mat3> sigma;
    std::vector<MaterialPointState> state;
    std::vector<double> wpRate;
};

// Runs every path on the device, one path per work item, all with the same number of steps.
inline std::vector<PathOutput> runPaths(Material const& mat, std::vector<Path> const& paths)
{
    int const np = static_cast<int>(paths.size());
    int const ns = paths[0].steps();
    Kokkos::View<double****, MemSpace> d("tlsph::test::d", np, ns, 3, 3);
    Kokkos::View<double****, MemSpace> w("tlsph::test::w", np, ns, 3, 3);
    Kokkos::View<double**, MemSpace> rr("tlsph::test::rhoRatio", np, ns);
    Kokkos::View<double**, MemSpace> en("tlsph::test::energy", np, ns);
    Kokkos::View<double*, MemSpace> dts("tlsph::test::dt", np);
    Kokkos::View<double****, MemSpace> sig("tlsph::test::sigma", np, ns + 1, 3, 3);
    Kokkos::View<double***, MemSpace> st("tlsph::test::state", np, ns + 1, 5);
    Kokkos::View<double**, MemSpace> wp("tlsph::test::wp", np, ns);
    auto dh = Kokkos::create_mirror_view(d);
    auto wh = Kokkos::create_mirror_view(w);
    auto rrh = Kokkos::create_mirror_view(rr);
    auto enh = Kokkos::create_mirror_view(en);
    auto dth = Kokkos::create_mirror_view(dts);
    auto sigh = Kokkos::create_mirror_view(sig);
    auto sth = Kokkos::create_mirror_view(st);
    for (int p = 0; p < np; ++p)
    {
        EXPECT_EQ(paths[p].steps(), ns);
        dth(p) = paths[p].dt;
        for (int n = 0; n < ns; ++n)
        {
            rrh(p, n) = paths[p].rhoRatio[n];
            enh(p, n) = paths[p].energy[n];
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j)
                {
                    dh(p, n, i, j) = paths[p].d[n](i, j);
                    wh(p, n, i, j) = paths[p].w[n](i, j);
                }
        }
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                sigh(p, 0, i, j) = paths[p].sigma0(i, j);
        auto const& s0 = paths[p].state0;
        sth(p, 0, 0) = s0.epsP;
        sth(p, 0, 1) = s0.epsPRate;
        sth(p, 0, 2) = s0.temperature;
        sth(p, 0, 3) = s0.damage;
        sth(p, 0, 4) = s0.failed;
    }
    Kokkos::deep_copy(d, dh);
    Kokkos::deep_copy(w, wh);
    Kokkos::deep_copy(rr, rrh);
    Kokkos::deep_copy(en, enh);
    Kokkos::deep_copy(dts, dth);
    Kokkos::deep_copy(sig, sigh);
    Kokkos::deep_copy(st, sth);

    Material const m = mat;
    Kokkos::parallel_for(
        "tlsph::test::Material::runPaths", Kokkos::RangePolicy<ExecSpace>(0, np),
        KOKKOS_LAMBDA(int p) {
            MaterialPointState s;
            s.epsP = st(p, 0, 0);
            s.epsPRate = st(p, 0, 1);
            s.temperature = st(p, 0, 2);
            s.damage = st(p, 0, 3);
            s.failed = static_cast<int>(st(p, 0, 4));
            Mat3 sigma;
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j)
                    sigma(i, j) = sig(p, 0, i, j);
            for (int n = 0; n < ns; ++n)
            {
                Mat3 dd, ww, sigmaNew;
                for (int i = 0; i < 3; ++i)
                    for (int j = 0; j < 3; ++j)
                    {
                        dd(i, j) = d(p, n, i, j);
                        ww(i, j) = w(p, n, i, j);
                    }
                double wpr = 0.0;
                m.updateStress(sigma, dd, ww, rr(p, n), en(p, n), dts(p), s, sigmaNew, wpr);
                sigma = sigmaNew;
                for (int i = 0; i < 3; ++i)
                    for (int j = 0; j < 3; ++j)
                        sig(p, n + 1, i, j) = sigma(i, j);
                st(p, n + 1, 0) = s.epsP;
                st(p, n + 1, 1) = s.epsPRate;
                st(p, n + 1, 2) = s.temperature;
                st(p, n + 1, 3) = s.damage;
                st(p, n + 1, 4) = s.failed;
                wp(p, n) = wpr;
            }
        });
    Kokkos::deep_copy(sigh, sig);
    Kokkos::deep_copy(sth, st);
    auto wph = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), wp);

    std::vector<PathOutput> out(np);
    for (int p = 0; p < np; ++p)
    {
        out[p].sigma.resize(ns + 1);
        out[p].state.resize(ns + 1);
        out[p].wpRate.resize(ns);
        for (int n = 0; n <= ns; ++n)
        {
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j)
                    out[p].sigma[n](i, j) = sigh(p, n, i, j);
            auto& s = out[p].state[n];
            s.epsP = sth(p, n, 0);
            s.epsPRate = sth(p, n, 1);
            s.temperature = sth(p, n, 2);
            s.damage = sth(p, n, 3);
            s.failed = static_cast<int>(sth(p, n, 4));
            if (n < ns)
                out[p].wpRate[n] = wph(p, n);
        }
    }
    return out;
}

inline double frobenius(Mat3 const& a)
{
    return std::sqrt(ddot(a, a));
}

inline double vonMisesHost(Mat3 const& sigma)
{
    Mat3 const s = deviator(sigma);
    return std::sqrt(1.5 * ddot(s, s));
}

// Eigenvalues of a symmetric 3x3 matrix, ascending (trigonometric closed form).
inline std::vector<double> eigenvaluesSym(Mat3 const& a)
{
    double const p1 = a(0, 1) * a(0, 1) + a(0, 2) * a(0, 2) + a(1, 2) * a(1, 2);
    double const q = trace(a) / 3.0;
    double const p2 = (a(0, 0) - q) * (a(0, 0) - q) + (a(1, 1) - q) * (a(1, 1) - q) +
                      (a(2, 2) - q) * (a(2, 2) - q) + 2.0 * p1;
    double const p = std::sqrt(p2 / 6.0);
    if (p == 0.0)
        return {q, q, q};
    Mat3 b = (1.0 / p) * (a - q * Mat3::identity());
    double r = det(b) / 2.0;
    r = std::max(-1.0, std::min(1.0, r));
    double const phi = std::acos(r) / 3.0;
    double const pi = 3.14159265358979323846;
    double const e1 = q + 2.0 * p * std::cos(phi);
    double const e3 = q + 2.0 * p * std::cos(phi + 2.0 * pi / 3.0);
    double const e2 = 3.0 * q - e1 - e3;
    std::vector<double> e{e1, e2, e3};
    std::sort(e.begin(), e.end());
    return e;
}

inline Mat3 diag(double a, double b, double c)
{
    Mat3 m;
    m(0, 0) = a;
    m(1, 1) = b;
    m(2, 2) = c;
    return m;
}

// Elastic-perfectly plastic test material: E 70 GPa, nu 0.3, sigma_y 300 MPa, linear EOS.
inline Material eppMaterial(std::string const& damage = "none",
                            std::map<std::string, double> extra = {})
{
    MaterialParameters p;
    p.name = "test_epp";
    p.strength = "elastic_perfectly_plastic";
    p.eos = "linear";
    p.damage = damage;
    p.values = {{"density", 2700.0},
                {"youngs_modulus", 70.0e9},
                {"poisson_ratio", 0.3},
                {"yield_stress", 300.0e6}};
    for (auto const& kv : extra)
        p.values[kv.first] = kv.second;
    return makeMaterial(p);
}
} // namespace tlsph_material_test

namespace
{
using namespace tlsph_material_test;

// Uniaxial strain in compression, L = diag(-rate, 0, 0): the deviator grows as
// s_xx = -(4/3) G eps until sigma_eq = 2 G eps reaches sigma_y at eps_y = sigma_y / (2G),
// then stays at s_xx = -(2/3) sigma_y with eps_p = (2/3)(eps - eps_y); p = K (rho/rho0 - 1)
// with rho/rho0 = exp(eps).
TEST(TLSPH_SUITE(Materials), EppUniaxialStrainFollowsAnalyticPath)
{
    Material const mat = eppMaterial();
    double const G = mat.shearModulus(), K = mat.bulkModulus(), sy = 300.0e6;
    EXPECT_NEAR(G, 70.0e9 / 2.6, 1.0e-6 * G);
    EXPECT_NEAR(K, 70.0e9 / 1.2, 1.0e-6 * K);
    double const rate = 1.0e3, dt = 1.0e-8; // strain 1e-5 per step
    int const N = 1500;
    Path path;
    path.dt = dt;
    for (int n = 1; n <= N; ++n)
    {
        path.d.push_back(diag(-rate, 0.0, 0.0));
        path.w.push_back(Mat3());
        path.rhoRatio.push_back(std::exp(rate * n * dt));
        path.energy.push_back(0.0);
    }
    path.state0 = mat.initialState();
    auto const out = runPaths(mat, {path})[0];

    double const epsY = sy / (2.0 * G); // 5.57e-3: yield between steps 557 and 558
    int firstPlastic = -1;
    for (int n = 1; n <= N; ++n)
    {
        double const eps = rate * n * dt;
        bool const plastic = eps > epsY;
        if (plastic && firstPlastic < 0)
            firstPlastic = n;
        double const sxx = plastic ? -2.0 / 3.0 * sy : -4.0 / 3.0 * G * eps;
        double const p = K * (std::exp(eps) - 1.0);
        Mat3 const ref = diag(sxx - p, -0.5 * sxx - p, -0.5 * sxx - p);
        Mat3 const& s = out.sigma[n];
        ASSERT_LT(frobenius(s - ref), 1.0e-10 * frobenius(ref)) << "step " << n;
        double const epsP = plastic ? 2.0 / 3.0 * (eps - epsY) : 0.0;
        ASSERT_NEAR(out.state[n].epsP, epsP, 1.0e-10 * std::max(epsP, 1.0e-3)) << "step " << n;
        if (plastic)
        {
            ASSERT_NEAR(vonMisesHost(s), sy, 1.0e-10 * sy) << "step " << n;
        }
        else
        {
            ASSERT_LT(vonMisesHost(s), sy);
        }
    }
    EXPECT_EQ(firstPlastic, 558);
    EXPECT_GT(out.state[firstPlastic].epsP, 0.0);
    EXPECT_EQ(out.state[firstPlastic - 1].epsP, 0.0);
}

// Pure shear, d_12 = d_21 = gammaDot/2, w = 0, J = 1: s_12 = G gamma until sqrt(3) G gamma
// = sigma_y, then s_12 = sigma_y / sqrt(3), eps_p = (gamma - gamma_y) / sqrt(3).
TEST(TLSPH_SUITE(Materials), EppPureShearFollowsAnalyticPath)
{
    Material const mat = eppMaterial();
    double const G = mat.shearModulus(), sy = 300.0e6;
    double const gdot = 2.0e3, dt = 1.0e-8;
    int const N = 1500;
    Path path;
    path.dt = dt;
    Mat3 d;
    d(0, 1) = d(1, 0) = 0.5 * gdot;
    for (int n = 1; n <= N; ++n)
    {
        path.d.push_back(d);
        path.w.push_back(Mat3());
        path.rhoRatio.push_back(1.0);
        path.energy.push_back(0.0);
    }
    path.state0 = mat.initialState();
    auto const out = runPaths(mat, {path})[0];
    double const gammaY = sy / (std::sqrt(3.0) * G); // 6.434e-3: between steps 321 and 322
    int firstPlastic = -1;
    for (int n = 1; n <= N; ++n)
    {
        double const gamma = gdot * n * dt;
        bool const plastic = gamma > gammaY;
        if (plastic && firstPlastic < 0)
            firstPlastic = n;
        double const s12 = plastic ? sy / std::sqrt(3.0) : G * gamma;
        Mat3 ref;
        ref(0, 1) = ref(1, 0) = s12;
        ASSERT_LT(frobenius(out.sigma[n] - ref), 1.0e-10 * frobenius(ref)) << "step " << n;
        double const epsP = plastic ? (gamma - gammaY) / std::sqrt(3.0) : 0.0;
        ASSERT_NEAR(out.state[n].epsP, epsP, 1.0e-10 * std::max(epsP, 1.0e-3)) << "step " << n;
        if (plastic)
        {
            ASSERT_NEAR(vonMisesHost(out.sigma[n]), sy, 1.0e-10 * sy);
        }
    }
    EXPECT_EQ(firstPlastic, 322);
}

// Linear isotropic hardening (strength 'elastic_plastic'), the Taylor benchmark's copper: E 117
// GPa, nu 0.35, sigma_y0 400 MPa, Et 100 MPa (Kamoulakos 1990), linear EOS.
inline Material linearHardeningMaterial(double tangentModulus)
{
    MaterialParameters p;
    p.name = "test_linear_hardening";
    p.strength = "elastic_plastic";
    p.eos = "linear";
    p.values = {{"density", 8930.0},
                {"youngs_modulus", 117.0e9},
                {"poisson_ratio", 0.35},
                {"yield_stress", 400.0e6},
                {"tangent_modulus", tangentModulus}};
    return makeMaterial(p);
}

inline Path constantRatePath(Mat3 const& d, Mat3 const& w, int steps, double dt,
                             double volumetricRate)
{
    Path path;
    path.dt = dt;
    for (int n = 1; n <= steps; ++n)
    {
        path.d.push_back(d);
        path.w.push_back(w);
        path.rhoRatio.push_back(std::exp(volumetricRate * n * dt));
        path.energy.push_back(0.0);
    }
    return path;
}

// Uniaxial strain in compression, L = diag(-rate, 0, 0), with linear hardening: the radial return
// is exact for this proportional path at any step size. By hand: elastic, s_xx = -(4/3) G eps and
// q = 2 G eps, up to eps_y = sigma_y0 / (2G); in the first plastic step the trial q = 2 G eps gives
// d eps_p = (2 G eps - sigma_y0) / (3G + H), in every later one the trial q = q_n + 2 G d eps on a
// surface q_n = sigma_y0 + H eps_p,n gives d eps_p = 2 G d eps / (3G + H); so
//   eps_p = 2 G (eps - eps_y) / (3G + H),  q = sigma_y0 + H eps_p,  s_xx = -(2/3) q,
// and p = K (rho/rho0 - 1). With G = 43.333 GPa, K = 130 GPa, H = E Et / (E - Et) = 100.0855 MPa:
// eps_y = 4.6154e-3 and at eps = 0.02 eps_p = 0.0102485200357, q = 401.025728695 MPa.
// 100 steps of d eps = 2e-4 (yield between steps 23 and 24); the deviator and eps_p must equal the
// closed form to 1e-12 (relative).
TEST(TLSPH_SUITE(Materials), LinearHardeningUniaxialStrainFollowsTheRadialReturn)
{
    Material const mat = linearHardeningMaterial(100.0e6);
    double const E = 117.0e9, Et = 100.0e6, sy0 = 400.0e6;
    double const G = mat.shearModulus(), K = mat.bulkModulus(), H = E * Et / (E - Et);
    EXPECT_NEAR(G, 117.0e9 / 2.7, 1.0e-12 * G);
    EXPECT_NEAR(K, 130.0e9, 1.0e-12 * K);
    EXPECT_EQ(mat.linearHardening.plasticModulus, H);
    double const rate = 2.0e4, dt = 1.0e-8; // d eps = 2e-4 per step
    int const N = 100;
    Mat3 const d = diag(-rate, 0.0, 0.0);
    Path path = constantRatePath(d, Mat3(), N, dt, rate);
    path.state0 = mat.initialState();
    auto const out = runPaths(mat, {path})[0];

    double const epsY = sy0 / (2.0 * G);
    int firstPlastic = -1;
    for (int n = 1; n <= N; ++n)
    {
        double const eps = rate * n * dt;
        bool const plastic = eps > epsY;
        if (plastic && firstPlastic < 0)
            firstPlastic = n;
        double const epsP = plastic ? 2.0 * G * (eps - epsY) / (3.0 * G + H) : 0.0;
        double const q = plastic ? sy0 + H * epsP : 2.0 * G * eps;
        double const sxx = -2.0 / 3.0 * q;
        Mat3 const sRef = diag(sxx, -0.5 * sxx, -0.5 * sxx);
        Mat3 const s = deviator(out.sigma[n]);
        ASSERT_LT(frobenius(s - sRef), 1.0e-12 * frobenius(sRef)) << "step " << n;
        ASSERT_NEAR(out.state[n].epsP, epsP, 1.0e-12 * epsP) << "step " << n;
        double const p = K * (std::exp(eps) - 1.0);
        ASSERT_NEAR(pressureOf(out.sigma[n]), p, 1.0e-12 * p) << "step " << n;
    }
    EXPECT_EQ(firstPlastic, 24);
    // The hand-computed end point (eps = 0.02), to the 12 digits written above.
    EXPECT_NEAR(out.state[N].epsP, 0.0102485200357, 1.0e-12);
    EXPECT_NEAR(vonMisesHost(out.sigma[N]), 401.025728695e6, 1.0e-3);
    // The flow stress the material reports is the radius the deviator was returned to.
    EXPECT_NEAR(mat.yieldStress(out.state[N]), vonMisesHost(out.sigma[N]), 1.0e-12 * sy0);
}

// Pure shear with linear hardening, d_12 = d_21 = gammaDot / 2, J = 1: q = sqrt(3) G gamma up to
// gamma_y = sigma_y0 / (sqrt(3) G), then (as above, the trial q growing by sqrt(3) G d gamma)
// eps_p = sqrt(3) G (gamma - gamma_y) / (3G + H), s_12 = (sigma_y0 + H eps_p) / sqrt(3);
// at gamma = 0.04: eps_p = 0.0200016886147, s_12 = 232.095893558 MPa.
TEST(TLSPH_SUITE(Materials), LinearHardeningPureShearFollowsTheRadialReturn)
{
    Material const mat = linearHardeningMaterial(100.0e6);
    double const E = 117.0e9, Et = 100.0e6, sy0 = 400.0e6;
    double const G = mat.shearModulus(), H = E * Et / (E - Et);
    double const gdot = 4.0e4, dt = 1.0e-8; // d gamma = 4e-4 per step
    int const N = 100;
    Mat3 d;
    d(0, 1) = d(1, 0) = 0.5 * gdot;
    Path path = constantRatePath(d, Mat3(), N, dt, 0.0);
    path.state0 = mat.initialState();
    auto const out = runPaths(mat, {path})[0];
    double const gammaY = sy0 / (std::sqrt(3.0) * G);
    for (int n = 1; n <= N; ++n)
    {
        double const gamma = gdot * n * dt;
        bool const plastic = gamma > gammaY;
        double const epsP = plastic ? std::sqrt(3.0) * G * (gamma - gammaY) / (3.0 * G + H) : 0.0;
        double const s12 = plastic ? (sy0 + H * epsP) / std::sqrt(3.0) : G * gamma;
        Mat3 ref;
        ref(0, 1) = ref(1, 0) = s12;
        ASSERT_LT(frobenius(out.sigma[n] - ref), 1.0e-12 * frobenius(ref)) << "step " << n;
        ASSERT_NEAR(out.state[n].epsP, epsP, 1.0e-12 * epsP) << "step " << n;
    }
    EXPECT_NEAR(out.state[N].epsP, 0.0200016886147, 1.0e-12);
    EXPECT_NEAR(out.sigma[N](0, 1), 232.095893558e6, 1.0e-3);
}

// Et = 0 gives H = 0, and the linear hardening return reduces operation by operation to the
// perfectly plastic one: on a non-proportional path (compression, lateral flow, shear and spin,
// loading and unloading) the two materials give bitwise the same stress, plastic strain and plastic
// work rate at every step.
TEST(TLSPH_SUITE(Materials), LinearHardeningWithZeroTangentIsPerfectlyPlastic)
{
    Material const hardening = linearHardeningMaterial(0.0);
    EXPECT_EQ(hardening.linearHardening.plasticModulus, 0.0);
    MaterialParameters p;
    p.name = "test_epp_copper";
    p.strength = "elastic_perfectly_plastic";
    p.eos = "linear";
    p.values = {{"density", 8930.0},
                {"youngs_modulus", 117.0e9},
                {"poisson_ratio", 0.35},
                {"yield_stress", 400.0e6}};
    Material const epp = makeMaterial(p);
    Path path;
    path.dt = 1.0e-8;
    int const N = 400;
    for (int n = 1; n <= N; ++n)
    {
        double const a = 0.01 * n, sign = n < 300 ? 1.0 : -1.0; // unloads after step 300
        Mat3 d = diag(-2.0e4 * sign, 0.6e4 * std::cos(a), 0.4e4 * std::sin(a));
        d(0, 1) = d(1, 0) = 0.8e4 * std::sin(2.0 * a);
        d(1, 2) = d(2, 1) = 0.3e4;
        Mat3 w;
        w(0, 2) = 0.5e4;
        w(2, 0) = -0.5e4;
        path.d.push_back(d);
        path.w.push_back(w);
        path.rhoRatio.push_back(1.0 + 1.0e-4 * n);
        path.energy.push_back(0.0);
    }
    path.state0 = epp.initialState();
    auto const a = runPaths(hardening, {path})[0];
    auto const b = runPaths(epp, {path})[0];
    ASSERT_GT(b.state[N].epsP, 0.01); // the path is plastic
    for (int n = 1; n <= N; ++n)
    {
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                ASSERT_EQ(a.sigma[n](i, j), b.sigma[n](i, j)) << "step " << n;
        ASSERT_EQ(a.state[n].epsP, b.state[n].epsP) << "step " << n;
        ASSERT_EQ(a.wpRate[n - 1], b.wpRate[n - 1]) << "step " << n;
    }
}

struct FlowStressFunctor
{
    Material mat;
    Kokkos::View<double* [3], MemSpace> in;
    Kokkos::View<double*, MemSpace> out;
    KOKKOS_INLINE_FUNCTION void operator()(int i) const
    {
        out(i) = mat.johnsonCook.flowStress(in(i, 0), in(i, 1), in(i, 2));
    }
};

// sigma_y = (A + B eps^n)(1 + C ln max(epsdot/epsdot0, 1))(1 - T*^m), T* clamped to [0, 1].
TEST(TLSPH_SUITE(Materials), JohnsonCookFlowStressEqualsFormula)
{
    Material const mat = namedMaterial("ofhc_copper");
    double const A = 90e6, B = 292e6, n = 0.31, C = 0.025, m = 1.09, Tr = 300, Tm = 1356;
    // (eps_p, rate, T, expected)
    std::vector<std::array<double, 3>> cases = {
        {0.0, 0.0, 300.0},   {0.1, 1.0e3, 300.0},  {0.5, 0.5, 300.0},
        {0.2, 1.0e4, 600.0}, {1.0, 1.0e5, 1000.0}, {0.3, 10.0, 250.0},
        {0.3, 10.0, 1356.0}, {0.3, 10.0, 1500.0},  {2.0, 1.0, 700.0}};
    int const nc = static_cast<int>(cases.size());
    FlowStressFunctor f{mat, Kokkos::View<double* [3], MemSpace>("tlsph::test::in", nc),
                        Kokkos::View<double*, MemSpace>("tlsph::test::out", nc)};
    auto inh = Kokkos::create_mirror_view(f.in);
    for (int i = 0; i < nc; ++i)
        for (int k = 0; k < 3; ++k)
            inh(i, k) = cases[i][k];
    Kokkos::deep_copy(f.in, inh);
    Kokkos::parallel_for("tlsph::test::JohnsonCook::flowStress",
                         Kokkos::RangePolicy<ExecSpace>(0, nc), f);
    auto outh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), f.out);
    for (int i = 0; i < nc; ++i)
    {
        double const eps = cases[i][0], rate = cases[i][1], T = cases[i][2];
        double const rateTerm = rate > 1.0 ? 1.0 + C * std::log(rate) : 1.0;
        double const Ts = std::min(1.0, std::max(0.0, (T - Tr) / (Tm - Tr)));
        double const ref = (A + B * std::pow(eps, n)) * rateTerm * (1.0 - std::pow(Ts, m));
        EXPECT_NEAR(outh(i), ref, 1.0e-13 * (A + B)) << "case " << i;
    }
    // Hand values: eps 0.1, rate 1e3, 300 K: (90 + 292 * 0.1^0.31) * (1 + 0.025 ln 1000) MPa.
    EXPECT_NEAR(outh(1), 273.26e6, 0.01e6);
    EXPECT_EQ(outh(6), 0.0); // at the melt temperature
    EXPECT_EQ(outh(7), 0.0); // above it
    EXPECT_NEAR(outh(5), (A + B * std::pow(0.3, n)) * (1.0 + C * std::log(10.0)),
                1.0e-13 * (A + B)); // below room temperature: no strengthening
}

// The Johnson-Cook return map against a plain bisection of its consistency condition
//   q_trial - 3G x - sigma_y(eps_p + x, x / dt, T) = 0
// (300 halvings: to the last bit), from each kind of start the solver gives it: the last
// step's increment as a guess close to the root, a guess far off, no guess; and a trial stress
// between A theta and the flow stress at zero increment, with a guess > 0 (a particle that
// unloads after plastic flow), which must stay elastic and leave the deviator alone.
TEST(TLSPH_SUITE(Materials), JohnsonCookReturnMapSolvesTheConsistencyCondition)
{
    Material const mat = namedMaterial("ofhc_copper");
    auto const& jc = mat.johnsonCook;
    double const G = mat.shearModulus(), dt = 2.0e-8;
    auto bisect = [&](double q, double epsP, double T)
    {
        double lo = 0.0, hi = (q - jc.A * jc.thermalFactor(T)) / (3.0 * G);
        for (int k = 0; k < 300; ++k)
        {
            double const x = 0.5 * (lo + hi);
            (q - 3.0 * G * x - jc.flowStress(epsP + x, x / dt, T) > 0.0 ? lo : hi) = x;
        }
        return 0.5 * (lo + hi);
    };
    // (q_trial [Pa], eps_p, T [K]): yielding states, fresh and hardened, cold and hot.
    std::vector<std::array<double, 3>> states = {
        {300e6, 0.0, 300.0}, {420e6, 0.2, 350.0}, {650e6, 1.0, 600.0}, {200e6, 0.05, 900.0}};
    for (auto const& st : states)
    {
        double const q = st[0], epsP = st[1], T = st[2];
        double const xRef = bisect(q, epsP, T);
        ASSERT_GT(xRef, 0.0);
        for (double guess : {0.0, 0.97 * xRef, 1.0001 * xRef, 40.0 * xRef})
        {
            Mat3 s = deviator(diag(-q * 2.0 / 3.0, q / 3.0, q / 3.0)); // von Mises q
            double sigmaY = 0.0;
            double const x = jc.returnMap(s, G, epsP, T, dt, guess, sigmaY);
            EXPECT_NEAR(x, xRef, 1.0e-12 * xRef) << "q " << q << " guess " << guess;
            double const sy = jc.flowStress(epsP + x, x / dt, T);
            EXPECT_NEAR(sigmaY, sy, 1.0e-12 * sy) << "q " << q << " guess " << guess;
            EXPECT_NEAR(vonMisesHost(s), sigmaY, 1.0e-12 * sy);
        }
    }
    // Elastic although a guess > 0 is given: A theta < q_trial < sigma_y(eps_p, 0, T).
    double const epsP = 0.3, T = 300.0;
    double const sy0 = jc.flowStress(epsP, 0.0, T);
    double const q = 0.5 * (jc.A + sy0);
    ASSERT_GT(q, jc.A);
    Mat3 s = deviator(diag(-q * 2.0 / 3.0, q / 3.0, q / 3.0));
    Mat3 const sIn = s;
    double sigmaY = -1.0;
    EXPECT_EQ(jc.returnMap(s, G, epsP, T, dt, 1.0e-4, sigmaY), 0.0);
    EXPECT_EQ(sigmaY, 0.0);
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            EXPECT_EQ(s(a, b), sIn(a, b));
}

// A hot point yields where q_trial crosses A theta(T), whatever the thermal exponent: the return
// map's shortcut for m >= 1 (elastic below A (1 - T*) without the thermal pow) must not take a
// point with m < 1, whose A theta = A (1 - T*^m) lies below A (1 - T*).
TEST(TLSPH_SUITE(Materials), JohnsonCookHotPointYieldsAtATheta)
{
    Material const mat = namedMaterial("ofhc_copper");
    double const G = mat.shearModulus(), dt = 2.0e-8;
    for (double m : {mat.johnsonCook.m, 1.0, 0.5})
    {
        JohnsonCookStrength jc = mat.johnsonCook;
        jc.m = m;
        for (double T : {400.0, 800.0, 1200.0})
        {
            double const t = jc.homologousTemperature(T);
            ASSERT_GT(t, 0.0);
            ASSERT_LT(t, 1.0);
            double const yieldAt = jc.A * jc.thermalFactor(T); // sigma_y at eps_p = 0, no rate
            // Just below: elastic, nothing changed.
            for (double q : {0.5 * yieldAt, (1.0 - 1e-9) * yieldAt})
            {
                Mat3 s = deviator(diag(-q * 2.0 / 3.0, q / 3.0, q / 3.0));
                double sigmaY = -1.0;
                EXPECT_EQ(jc.returnMap(s, G, 0.0, T, dt, 0.0, sigmaY), 0.0) << "m " << m << " T " << T;
                EXPECT_EQ(sigmaY, 0.0);
                EXPECT_NEAR(vonMisesHost(s), q, 1e-12 * q);
            }
            // Just above, and (m < 1) between A theta and A (1 - T*): plastic, on the yield surface.
            std::vector<double> above = {(1.0 + 1e-6) * yieldAt};
            if (m < 1.0)
            {
                ASSERT_LT(yieldAt, jc.A * (1.0 - t));
                above.push_back(0.5 * (yieldAt + jc.A * (1.0 - t)));
            }
            for (double q : above)
            {
                Mat3 s = deviator(diag(-q * 2.0 / 3.0, q / 3.0, q / 3.0));
                double sigmaY = 0.0;
                double const x = jc.returnMap(s, G, 0.0, T, dt, 0.0, sigmaY);
                EXPECT_GT(x, 0.0) << "m " << m << " T " << T << " q / (A theta) " << q / yieldAt;
                double const sy = jc.flowStress(x, x / dt, T);
                EXPECT_NEAR(q - 3.0 * G * x, sy, 1e-10 * q) << "m " << m << " T " << T;
                EXPECT_NEAR(vonMisesHost(s), sigmaY, 1e-10 * q);
            }
        }
    }
}

// Uniaxial strain compression of OFHC copper at 1e4/s to eps 0.5: every step satisfies the
// JC consistency condition q_trial - 3G d eps_p = sigma_y(eps_p, d eps_p/dt, T_start) and the
// temperature rise equals beta * sum sigma_eq d eps_p / (rho c_v), both evaluated from the
// returned stresses and strains.
TEST(TLSPH_SUITE(Materials), JohnsonCookReturnMapAndAdiabaticHeating)
{
    Material const mat = namedMaterial("ofhc_copper");
    double const G = mat.shearModulus();
    double const rate = 1.0e4, dt = 1.0e-8;
    int const N = 5000;
    Path path;
    path.dt = dt;
    for (int n = 1; n <= N; ++n)
    {
        path.d.push_back(diag(-rate, 0.0, 0.0));
        path.w.push_back(Mat3());
        path.rhoRatio.push_back(std::exp(rate * n * dt));
        path.energy.push_back(0.0);
    }
    path.state0 = mat.initialState();
    EXPECT_EQ(path.state0.temperature, 300.0);
    auto const out = runPaths(mat, {path})[0];

    double heating = 0.0;
    double maxConsistency = 0.0;
    auto const& jc = mat.johnsonCook;
    for (int n = 1; n <= N; ++n)
    {
        auto const& s0 = out.state[n - 1];
        auto const& s1 = out.state[n];
        double const dEps = s1.epsP - s0.epsP;
        Mat3 const sTrial = deviator(out.sigma[n - 1]) + dt * 2.0 * G * deviator(path.d[n - 1]);
        double const qTrial = std::sqrt(1.5 * ddot(sTrial, sTrial));
        double const q = vonMisesHost(out.sigma[n]);
        if (dEps > 0.0)
        {
            double const sy = jc.flowStress(s1.epsP, dEps / dt, s0.temperature);
            maxConsistency = std::max(maxConsistency, std::fabs(qTrial - 3.0 * G * dEps - sy) / sy);
            ASSERT_NEAR(q, sy, 1.0e-10 * sy) << "step " << n;
            ASSERT_NEAR(out.wpRate[n - 1] * dt, q * dEps, 1.0e-12 * q * dEps);
        }
        double const rho = mat.rho0 * path.rhoRatio[n - 1];
        heating += 0.9 * q * dEps / (rho * 383.0);
    }
    EXPECT_LT(maxConsistency, 1.0e-10);
    double const dT = out.state[N].temperature - 300.0;
    EXPECT_NEAR(dT, heating, 1.0e-8 * heating);
    std::printf("JC copper, uniaxial strain 0.5 at 1e4/s: dT = %.6f K, beta sum q deps/(rho c_v) = "
                "%.6f K (rel. diff %.2e), max consistency residual %.2e, eps_p %.5f\n",
                dT, heating, (dT - heating) / heating, maxConsistency, out.state[N].epsP);
    // Plausibility of the magnitudes: eps_p ~ (2/3) 0.5 at sigma_y ~ 0.1-0.35 GPa, rho up to
    // 1.65 rho0: ~20 K (measured 20.07 K).
    EXPECT_NEAR(out.state[N].epsP, 2.0 / 3.0 * 0.5, 0.01);
    EXPECT_GT(dT, 10.0);
    EXPECT_LT(dT, 40.0);
    // The stored rate is the last increment over dt, a little below the (2/3) * 1e4 /s of a
    // non-hardening material because hardening keeps part of the deviatoric rate elastic.
    EXPECT_NEAR(out.state[N].epsPRate, (out.state[N].epsP - out.state[N - 1].epsP) / dt,
                1.0e-6 * rate);
    EXPECT_NEAR(out.state[N].epsPRate, 2.0 / 3.0 * rate, 0.01 * rate);
}

// Plastic compression (EPP): the plastic work rate integrated over the path equals
// sigma_y * eps_p, and it closes the energy balance  sum 1/2 (s_n + s_n+1) : dev(d) dt =
// elastic deviatoric energy s:s/(4G) + plastic work  (1% tolerance; the only discretisation
// error is the trapezoidal rule in the step that crosses the yield surface).
TEST(TLSPH_SUITE(Materials), PlasticWorkMatchesYieldStressTimesPlasticStrain)
{
    Material const mat = eppMaterial();
    double const G = mat.shearModulus(), sy = 300.0e6;
    double const rate = 1.0e3, dt = 1.0e-7;
    int const N = 500; // eps 0.05, ~9 x eps_y
    Path path;
    path.dt = dt;
    for (int n = 1; n <= N; ++n)
    {
        path.d.push_back(diag(-rate, 0.5 * rate * 0.2, 0.0)); // non-symmetric lateral flow
        path.w.push_back(Mat3());
        path.rhoRatio.push_back(std::exp(0.9 * rate * n * dt));
        path.energy.push_back(0.0);
    }
    path.state0 = mat.initialState();
    auto const out = runPaths(mat, {path})[0];
    double wp = 0.0, wdev = 0.0;
    for (int n = 1; n <= N; ++n)
    {
        wp += out.wpRate[n - 1] * dt;
        Mat3 const sm = 0.5 * (deviator(out.sigma[n - 1]) + deviator(out.sigma[n]));
        wdev += ddot(sm, deviator(path.d[n - 1])) * dt;
    }
    Mat3 const sEnd = deviator(out.sigma[N]);
    double const wel = ddot(sEnd, sEnd) / (4.0 * G);
    double const epsP = out.state[N].epsP;
    EXPECT_GT(epsP, 0.02);
    EXPECT_NEAR(wp, sy * epsP, 1.0e-10 * sy * epsP);
    EXPECT_NEAR(wdev - wel, wp, 0.01 * wp); // measured 2.2e-6

    std::printf("plastic work: sum wpRate dt = %.6e J/m^3, sigma_y eps_p = %.6e, deviatoric work - "
                "elastic energy = %.6e (rel. diff %.2e)\n",
                wp, sy * epsP, wdev - wel, (wdev - wel - wp) / wp);
}

// Objectivity of the Jaumann update: a pre-stressed point in rigid rotation (d = 0,
// w = skew, constant spin omega about n) must carry sigma(t) = R sigma0 R^T, R = exp(W t).
// Forward Euler on s_dot = W s - s W grows the modes rotating at k omega (k = 1, 2) by
// (1 + k^2 omega^2 dt^2)^(N/2) ~ 1 + k^2 theta^2 / (2N): the error is first order in dt and
// bounded by 2 theta^2 / N * |dev sigma0|. Checked for N = 1000, 2000, 4000 at theta = pi/2.
TEST(TLSPH_SUITE(Materials), JaumannRateIsObjectiveUnderRigidRotation)
{
    MaterialParameters prm;
    prm.name = "test_elastic";
    prm.values = {{"density", 7850.0}, {"youngs_modulus", 200.0e9}, {"poisson_ratio", 0.3}};
    Material const mat = makeMaterial(prm);
    Mat3 sigma0;
    double const v[3][3] = {{200.0, 50.0, -30.0}, {50.0, -100.0, 80.0}, {-30.0, 80.0, 50.0}};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            sigma0(i, j) = 1.0e6 * v[i][j];
    double const p0 = -trace(sigma0) / 3.0; // -50 MPa: hydrostatic tension
    double const rhoRatio = 1.0 + p0 / mat.bulkModulus();
    double const pi = 3.14159265358979323846;
    double const theta = 0.5 * pi, omega = 1.0e4;
    double const nx = 1.0 / std::sqrt(14.0), ny = 2.0 / std::sqrt(14.0), nz = 3.0 / std::sqrt(14.0);
    Mat3 Kn; // [n]x
    Kn(0, 1) = -nz;
    Kn(0, 2) = ny;
    Kn(1, 0) = nz;
    Kn(1, 2) = -nx;
    Kn(2, 0) = -ny;
    Kn(2, 1) = nx;
    Mat3 const W = omega * Kn;
    Mat3 const R = Mat3::identity() + std::sin(theta) * Kn + (1.0 - std::cos(theta)) * (Kn * Kn);
    Mat3 const exact = R * sigma0 * transpose(R);
    Mat3 const wrongSign = transpose(R) * sigma0 * R;

    std::vector<int> const steps = {1000, 2000, 4000};
    std::vector<double> errors;
    for (int N : steps)
    {
        Path path;
        path.dt = theta / (omega * N);
        path.sigma0 = sigma0;
        path.state0 = mat.initialState();
        for (int n = 0; n < N; ++n)
        {
            path.d.push_back(Mat3());
            path.w.push_back(W);
            path.rhoRatio.push_back(rhoRatio);
            path.energy.push_back(0.0);
        }
        auto const out = runPaths(mat, {path})[0];
        Mat3 const& s = out.sigma[N];
        double const scale = frobenius(deviator(sigma0));
        double const bound = 2.0 * theta * theta / N * scale;
        double const err = frobenius(s - exact);
        errors.push_back(err);
        EXPECT_LT(err, bound) << "N = " << N;
        EXPECT_GT(frobenius(s - wrongSign), 0.25 * scale); // the opposite sense is far off
        std::printf("Jaumann rigid rotation, N = %d: |sigma - R sigma0 R^T| / |dev sigma0| = "
                    "%.3e (bound 2 theta^2/N = %.3e), opposite sense %.3f\n",
                    N, err / scale, bound / scale, frobenius(s - wrongSign) / scale);
        auto const e0 = eigenvaluesSym(sigma0);
        auto const e1 = eigenvaluesSym(s);
        for (int k = 0; k < 3; ++k)
            EXPECT_NEAR(e1[k], e0[k], bound) << "eigenvalue " << k << ", N = " << N;
        EXPECT_NEAR(trace(s), trace(sigma0), 1.0e-12 * scale); // pressure is the EOS's
        EXPECT_EQ(out.state[N].epsP, 0.0);
    }
    // First order: halving dt halves the error.
    EXPECT_NEAR(errors[0] / errors[1], 2.0, 0.05);
    EXPECT_NEAR(errors[1] / errors[2], 2.0, 0.05);
}

// Johnson-Cook damage on constant-triaxiality paths: an EPP point starts on the yield surface
// in shear (s_12 = sigma_y/sqrt(3)) at a fixed density, so p = K mu and sigma* = -p/sigma_y are
// constant, and is sheared at gammaDot: every step adds d eps_p = gammaDot dt / sqrt(3) at the
// plastic rate gammaDot / sqrt(3). With the copper D1..D5 the point must fail at the first step
// with eps_p >= eps_f = (D1 + D2 exp(D3 sigma*)) (1 + D4 ln(epsdot_p)), D = eps_p / eps_f before.
TEST(TLSPH_SUITE(Materials), JohnsonCookDamageFailsAtFormulaStrain)
{
    double const D1 = 0.54, D2 = 4.89, D3 = -3.03, D4 = 0.014;
    Material const mat =
        eppMaterial("johnson_cook", {{"D1", D1}, {"D2", D2}, {"D3", D3}, {"D4", D4}, {"D5", 0.0}});
    double const sy = 300.0e6, K = mat.bulkModulus();
    std::vector<double> const triax = {-0.3, 0.0, 1.0 / 3.0, 0.8};
    double const epsRate = 1.0e3;
    double const gdot = std::sqrt(3.0) * epsRate, dt = 2.0e-6; // d eps_p = 2e-3 per step
    double const dEps = epsRate * dt;
    int const N = 7500; // eps_p up to 15 > eps_f(-0.3) = 13.9
    std::vector<Path> paths;
    for (double t : triax)
    {
        Path path;
        path.dt = dt;
        double const p = -t * sy;
        path.sigma0(0, 1) = path.sigma0(1, 0) = sy / std::sqrt(3.0);
        for (int i = 0; i < 3; ++i)
            path.sigma0(i, i) = -p;
        path.state0 = mat.initialState();
        Mat3 d;
        d(0, 1) = d(1, 0) = 0.5 * gdot;
        for (int n = 0; n < N; ++n)
        {
            path.d.push_back(d);
            path.w.push_back(Mat3());
            path.rhoRatio.push_back(1.0 + p / K);
            path.energy.push_back(0.0);
        }
        paths.push_back(path);
    }
    auto const out = runPaths(mat, paths);
    std::vector<double> epsF;
    for (std::size_t k = 0; k < triax.size(); ++k)
    {
        double const ef = (D1 + D2 * std::exp(D3 * triax[k])) * (1.0 + D4 * std::log(epsRate));
        epsF.push_back(ef);
        int failStep = -1;
        for (int n = 1; n <= N; ++n)
        {
            auto const& s = out[k].state[n];
            if (s.failed)
            {
                failStep = n;
                break;
            }
            ASSERT_NEAR(s.epsP, n * dEps, 1.0e-9 * n * dEps);
            ASSERT_NEAR(s.damage, s.epsP / ef, 1.0e-9) << "triaxiality " << triax[k];
        }
        ASSERT_GT(failStep, 0) << "triaxiality " << triax[k] << " never failed";
        double const epsAtFail = out[k].state[failStep].epsP;
        EXPECT_GE(epsAtFail, ef * (1.0 - 1.0e-9)) << "triaxiality " << triax[k];
        EXPECT_LT(out[k].state[failStep - 1].epsP, ef * (1.0 + 1.0e-9));
        EXPECT_EQ(out[k].state[failStep].damage, 1.0);
        // Failed: no deviator, no tension; stays failed.
        double const p = -triax[k] * sy;
        Mat3 const ref = diag(-std::max(p, 0.0), -std::max(p, 0.0), -std::max(p, 0.0));
        for (int n = failStep; n <= N; n += 97)
        {
            EXPECT_LT(frobenius(out[k].sigma[n] - ref), 1.0e-6 * sy);
            EXPECT_EQ(out[k].state[n].failed, 1);
        }
    }
    // The sign convention sigma* = -p / sigma_eq: tension fails first.
    EXPECT_LT(epsF[3], epsF[2]);
    EXPECT_LT(epsF[2], epsF[1]);
    EXPECT_LT(epsF[1], epsF[0]);
    // Hand value at zero triaxiality: (0.54 + 4.89) (1 + 0.014 ln 1000) = 5.955.
    EXPECT_NEAR(epsF[1], 5.9550, 1.0e-3);
}

// Maximum plastic strain failure, no JC damage: D = eps_p / eps_max, failure at D >= 1.
TEST(TLSPH_SUITE(Materials), MaxPlasticStrainFailure)
{
    double const epsMax = 0.0505;
    Material const mat = eppMaterial("none", {{"max_plastic_strain", epsMax}});
    double const sy = 300.0e6, dt = 1.0e-6, gdot = std::sqrt(3.0) * 1.0e3;
    Path path;
    path.dt = dt;
    path.sigma0(0, 1) = path.sigma0(1, 0) = sy / std::sqrt(3.0);
    path.state0 = mat.initialState();
    Mat3 d;
    d(0, 1) = d(1, 0) = 0.5 * gdot;
    for (int n = 0; n < 100; ++n)
    {
        path.d.push_back(d);
        path.w.push_back(Mat3());
        path.rhoRatio.push_back(1.0);
        path.energy.push_back(0.0);
    }
    auto const out = runPaths(mat, {path})[0];
    for (int n = 1; n <= 50; ++n)
    {
        EXPECT_EQ(out.state[n].failed, 0);
        EXPECT_NEAR(out.state[n].damage, n * 1.0e-3 / epsMax, 1.0e-9);
    }
    EXPECT_EQ(out.state[51].failed, 1); // eps_p = 0.051 >= 0.0505
    EXPECT_EQ(frobenius(out.sigma[51]), 0.0);
}
} // namespace

namespace
{
using namespace tlsph_material_test;

// The largest eigenvalue of R diag(l) R^T on the device equals max(l), for a rotation R about
// an oblique axis and for repeated eigenvalues (reference: the construction).
TEST(TLSPH_SUITE(Materials), MaxEigenvalueOfRotatedDiagonal)
{
    double const c = std::cos(0.7), s = std::sin(0.7);
    Mat3 rz, rx;
    rz(0, 0) = c, rz(0, 1) = -s, rz(1, 0) = s, rz(1, 1) = c, rz(2, 2) = 1.0;
    rx(0, 0) = 1.0, rx(1, 1) = c, rx(1, 2) = -s, rx(2, 1) = s, rx(2, 2) = c;
    Mat3 const r = rz * rx;
    std::vector<std::array<double, 3>> const cases = {{{-2.0e9, 3.5e8, 1.2e9}},
                                                      {{5.0, 5.0, -1.0}},
                                                      {{-7.0, -7.0, -7.0}},
                                                      {{1.0e9, -1.0e9, 0.0}},
                                                      {{-3.0, -1.0, -1.0}}};
    int const n = static_cast<int>(cases.size());
    Kokkos::View<double* [3][3], MemSpace> a("tlsph::test::a", n);
    Kokkos::View<double*, MemSpace> e("tlsph::test::e", n);
    auto ah = Kokkos::create_mirror_view(a);
    for (int k = 0; k < n; ++k)
    {
        Mat3 const m = r * diag(cases[k][0], cases[k][1], cases[k][2]) * transpose(r);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                ah(k, i, j) = m(i, j);
    }
    Kokkos::deep_copy(a, ah);
    Kokkos::parallel_for(
        "tlsph::test::maxEigenvalueSymmetric", Kokkos::RangePolicy<ExecSpace>(0, n),
        KOKKOS_LAMBDA(int k) { e(k) = maxEigenvalueSymmetric(loadTensor(a, k)); });
    auto eh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), e);
    for (int k = 0; k < n; ++k)
    {
        double const ref = std::max({cases[k][0], cases[k][1], cases[k][2]});
        double const scale = std::max({std::fabs(cases[k][0]), std::fabs(cases[k][1]),
                                       std::fabs(cases[k][2])});
        // Distinct eigenvalues: round-off. The two largest equal (cases 1, 4): r = det(B)/2 sits
        // at -1, where phi = acos(r)/3 has an infinite slope, so the error is ~sqrt(1e-16) p.
        double const tol = (k == 1 || k == 4) ? 2.0e-8 : 1.0e-12;
        EXPECT_NEAR(eh(k), ref, tol * scale) << "case " << k;
    }
}

// Spall failure under uniaxial tensile strain, L = diag(rate, 0, 0), elastic range: the
// deviator is s_xx = (4/3) G eps, the pressure p = K (rho/rho0 - 1) with rho/rho0 = exp(-eps),
// so sigma_1 = s_xx - p. Hand prediction of the first failing step for each criterion; the
// principal-stress criterion fails first (sigma_1 > -p), and a failed point carries no stress.
TEST(TLSPH_SUITE(Materials), SpallFailsAtTensileLimit)
{
    double const limit = 100.0e6, rate = 10.0, dt = 1.0e-6;
    int const N = 300;
    Path path;
    path.dt = dt;
    Mat3 d;
    d(0, 0) = rate;
    for (int n = 1; n <= N; ++n)
    {
        path.d.push_back(d);
        path.w.push_back(Mat3());
        path.rhoRatio.push_back(std::exp(-n * rate * dt));
        path.energy.push_back(0.0);
    }
    for (std::string const key : {"spall_pressure", "spall_stress"})
    {
        Material const mat = eppMaterial("none", {{key, limit}});
        path.state0 = mat.initialState();
        double const G = mat.elastic.G, K = mat.elastic.K;
        int predicted = -1;
        for (int n = 1; n <= N && predicted < 0; ++n)
        {
            double const eps = n * rate * dt;
            double const p = K * (std::exp(-eps) - 1.0);
            double const sigma1 = 4.0 / 3.0 * G * eps - p;
            if (key == std::string("spall_pressure") ? p <= -limit : sigma1 >= limit)
                predicted = n;
        }
        ASSERT_GT(predicted, 1) << key;
        auto const out = runPaths(mat, {path})[0];
        EXPECT_EQ(out.state[predicted - 1].failed, 0) << key;
        EXPECT_LT(out.state[predicted - 1].damage, 1.0e-12) << key;
        EXPECT_EQ(out.state[predicted].failed, 1) << key;
        EXPECT_EQ(out.state[predicted].damage, 1.0) << key;
        EXPECT_EQ(frobenius(out.sigma[predicted]), 0.0) << key; // no tension, no deviator
        EXPECT_NEAR(out.sigma[predicted - 1](0, 0),
                    4.0 / 3.0 * G * (predicted - 1) * rate * dt -
                        K * (std::exp(-(predicted - 1) * rate * dt) - 1.0),
                    1.0e-9 * limit)
            << key;
        std::printf("[spall] %s = %.0f MPa: fails at step %d (eps = %.4e)\n", key.c_str(), limit * 1e-6,
                    predicted, predicted * rate * dt);
        if (key == std::string("spall_pressure"))
            EXPECT_NEAR(predicted * rate * dt, -std::log(1.0 - limit / K), 1.01 * rate * dt);
        else
            EXPECT_LT(predicted * rate * dt, 1.01 * limit / (K + 4.0 * G / 3.0) + rate * dt);
    }
}
} // namespace
