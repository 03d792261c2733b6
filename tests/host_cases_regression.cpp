// Reduced versions of the paper's example cases (cases/*/): each test loads the case file from
// the source tree, coarsens it (spacing, end time, output) so that it runs in seconds, runs it
// through tlsph::runDynamicsCase and asserts its key numbers against independent references
// (one-dimensional impact theory, conservation laws). The full cases and their measured
// numbers: cases/<name>/README.md and docs/validation.md.
#include "CaseModel.hpp"
#include "CaseSolverTypes.hpp"
#include "CaseReader.hpp"
#include "CaseRun.hpp"
#include "OutputHdf5.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace
{
namespace fs = std::filesystem;

struct Series
{
    std::vector<std::string> header;
    std::vector<std::vector<double>> rows;
    std::vector<double> column(std::string const& name) const
    {
        auto const it = std::find(header.begin(), header.end(), name);
        EXPECT_NE(it, header.end()) << "no column " << name;
        std::vector<double> out;
        if (it == header.end())
            return out;
        auto const k = std::size_t(it - header.begin());
        for (auto const& r : rows)
            out.push_back(r[k]);
        return out;
    }
};

Series readSeries(std::string const& path)
{
    Series s;
    std::ifstream in(path);
    std::string line;
    std::getline(in, line);
    std::stringstream hs(line);
    for (std::string c; std::getline(hs, c, ',');)
        s.header.push_back(c);
    while (std::getline(in, line))
    {
        std::vector<double> r;
        std::stringstream ss(line);
        for (std::string c; std::getline(ss, c, ',');)
            r.push_back(std::strtod(c.c_str(), nullptr)); // not stod: it throws on subnormal values (1e-310)
        s.rows.push_back(r);
    }
    return s;
}

// Loads cases/<file>, lets `edit` change it, writes it to the test folder, runs it there.
tlsph::RunSummary runReduced(std::string const& file, std::string const& name,
                             std::function<void(YAML::Node&)> const& edit, Series& series)
{
    YAML::Node root = YAML::LoadFile(std::string(TLSPH_SOURCE_DIR) + "/cases/" + file);
    edit(root);
    root["output"]["plot"] = false;
    auto const dir = fs::path(TLSPH_BINARY_DIR) / "test-output" / "host_cases_regression";
    fs::create_directories(dir);
    auto const caseFile = (dir / (name + ".yaml")).string();
    {
        YAML::Emitter e;
        e << root;
        std::ofstream(caseFile) << e.c_str() << "\n";
    }
    auto const out = (dir / name).string();
    fs::remove_all(out);
    std::ostringstream log;
    tlsph::RunOptions o;
    o.output = out;
    o.plot = false;
    o.progress = false;
    o.log = &log;
    auto const s = tlsph::runDynamicsCase(tlsph::CaseNode::load(caseFile), o);
    series = readSeries(out + "/timeseries.csv");
    return s;
}

double maxOf(std::vector<double> const& v)
{
    return *std::max_element(v.begin(), v.end());
}
double minOf(std::vector<double> const& v)
{
    return *std::min_element(v.begin(), v.end());
}

// The last particle frame (particles_<step>.h5) of a run's output folder; empty if none.
std::string lastParticleFrame(std::string const& dir)
{
    std::string last;
    for (auto const& e : fs::directory_iterator(dir))
        if (e.path().filename().string().rfind("particles_", 0) == 0 && e.path().extension() == ".h5" &&
            e.path().string() > last)
            last = e.path().string();
    return last;
}

// The radius of a bar's wall layer (the particles within dx / 2 of the lowest z, those `failed`
// marks left out when given) plus dx / 2: the foot's (mushroom's) radius.
double wallLayerRadius(std::vector<double> const& x, std::vector<int> const* failed, double dx)
{
    std::size_t const n = x.size() / 3;
    double zmin = 1e300, rmax = 0.0;
    for (std::size_t i = 0; i < n; ++i)
        zmin = std::min(zmin, x[3 * i + 2]);
    for (std::size_t i = 0; i < n; ++i)
        if (x[3 * i + 2] < zmin + 0.5 * dx && (failed == nullptr || (*failed)[i] == 0))
            rmax = std::max(rmax, std::hypot(x[3 * i], x[3 * i + 1]));
    return rmax + 0.5 * dx;
}

// First time the series y crosses level upwards (linear interpolation), -1 if never.
double firstCrossing(std::vector<double> const& t, std::vector<double> const& y, double level)
{
    for (std::size_t k = 1; k < y.size(); ++k)
        if (y[k - 1] < level && y[k] >= level)
            return t[k - 1] + (level - y[k - 1]) / (y[k] - y[k - 1]) * (t[k] - t[k - 1]);
    return -1.0;
}
} // namespace

// spall_copper reduced: the 1D runs of the resolution study (spall_copper_<v0>_fine.yaml) with
// dx = 10 um (300 particles instead of the fine runs' 1500) and the spall stress of the cases.
// References: symmetric impact, so the free surface reaches 2 up = v0; the elastic precursor
// reaches it at L / c_L, c_L = sqrt((rho0 C0^2 + 4G/3) / rho0) = 4757 m/s (K = rho0 C0^2 of the
// Mie-Grueneisen EOS), the shock (v = v0 / 2) at L / U_s, U_s = C0 + S1 up; the tension where the
// releases cross is about the Hugoniot pressure p_H = rho0 (C0 + S1 up) up (acoustic estimate;
// reverse yielding lowers it); contact forces are internal, so the momentum stays rho0 h_flyer v0
// per unit area. The paper's outcome: at 305 m/s the target spalls (the scab keeps the free
// surface moving: its velocity turns back up far above 0), at 290 m/s it does not (the free
// surface comes almost to rest, nothing fails).
// Smallest value after the series' maximum (the free-surface velocity's pull-back minimum).
double minAfterPeak(std::vector<double> const& v)
{
    auto const peak = std::max_element(v.begin(), v.end());
    return *std::min_element(peak, v.end());
}

struct SpallRun
{
    tlsph::RunSummary summary;
    Series ts;
};

SpallRun reducedSpall(int v0, double spacing, double spallStress = 0.0)
{
    SpallRun r;
    r.summary = runReduced(
        "spall_copper/spall_copper_" + std::to_string(v0) + "_fine.yaml",
        "spall_" + std::to_string(v0) + (spallStress > 0 ? "_strength" : ""),
        [&](YAML::Node& root)
        {
            for (auto b : root["bodies"])
            {
                b["spacing"] = spacing;
                if (spallStress > 0)
                    b["material"]["spall_stress"] = spallStress;
            }
            root["output"]["interval"] = 1.6e-6;
        },
        r.ts);
    return r;
}

void checkSpallImpact(int v0i, SpallRun const& r)
{
    ASSERT_EQ(r.summary.status, "finished");
    double const rho0 = 8960, C0 = 3940, S1 = 1.489, G = 47.7e9, v0 = v0i, up = v0 / 2;
    double const cL = std::sqrt((rho0 * C0 * C0 + 4.0 * G / 3.0) / rho0);
    double const pH = rho0 * (C0 + S1 * up) * up;
    auto const t = r.ts.column("time");
    auto const vfs = r.ts.column("v_free_surface");
    auto const sxx = r.ts.column("sxx_mid");
    auto const px = r.ts.column("momentum_x");
    double const arrival = firstCrossing(t, vfs, 5.0);
    double const shock = firstCrossing(t, vfs, 0.5 * v0);
    double const Us = C0 + S1 * up;
    double const vMinAfter = minAfterPeak(vfs);
    std::printf("[spall %d] shock arrival %.4g us (L/U_s %.4g us), precursor %.4g us (L/c_L %.4g us), "
                "peak v_fs %.2f m/s, min after the peak %.1f m/s, max tension mid %.4g GPa (p_H %.4g GPa), "
                "momentum %.6g (rho0 h v0 %.6g), energy error %.2e, %.3g particle-steps/s\n",
                v0i, shock * 1e6, 0.002 / Us * 1e6, arrival * 1e6, 0.002 / cL * 1e6, maxOf(vfs),
                vMinAfter, maxOf(sxx) / 1e9, pH / 1e9, px.back(), rho0 * 0.001 * v0,
                r.summary.maxEnergyError, r.summary.particleStepsPerSecond);
    EXPECT_NEAR(arrival / (0.002 / cL), 1.0, 0.06);
    EXPECT_NEAR(shock / (0.002 / Us), 1.0, 0.03);
    EXPECT_NEAR(maxOf(vfs) / v0, 1.0, 0.03);
    double const ratio = maxOf(sxx) / pH;
    EXPECT_GT(ratio, 0.8);
    EXPECT_LT(ratio, 1.05);
    EXPECT_NEAR(px.back() / (rho0 * 0.001 * v0), 1.0, 1e-6);
    // Measured 2.0e-4 at both speeds. Failed particles take their elastic energy with them:
    // the fine 1D 305 m/s run ends at 5e-3, the reduced one at 2e-4.
    EXPECT_LT(r.summary.maxEnergyError, 1e-3);
}

TEST(CasesRegression, SpallCopper305SpallsNearTheMiddle)
{
    auto const r = reducedSpall(305, 1.0e-5);
    checkSpallImpact(305, r);
    auto const vfs = r.ts.column("v_free_surface");
    auto const dmg = r.ts.column("damage_mid");
    double const vMinAfter = minAfterPeak(vfs);
    // Spalled: the scab keeps moving (full runs: minimum 142-146 m/s, then a ring-up), and
    // particles of the target's middle (0.475-0.525 of the thickness) failed: the probe is the
    // region's mean damage, which JC damage alone keeps at 0.07 (290 m/s), failure lifts above.
    EXPECT_GT(vMinAfter, 0.3 * 305.0);
    EXPECT_GT(maxOf(dmg), 0.2);
}

TEST(CasesRegression, SpallCopper290DoesNotSpall)
{
    auto const r = reducedSpall(290, 1.0e-5);
    checkSpallImpact(290, r);
    auto const vfs = r.ts.column("v_free_surface");
    auto const dmg = r.ts.column("damage_mid");
    double const vMinAfter = minAfterPeak(vfs);
    // Intact: the whole pulse is released, the free surface almost stops (full runs: 7.5-7.7
    // m/s); JC damage alone stays small (full runs 0.066).
    EXPECT_LT(vMinAfter, 0.05 * 290.0);
    EXPECT_LT(maxOf(dmg), 0.2);
}

// spall_copper_305_measured_strength reduced (dx 20 um): a failed particle carries no tension,
// so no cross-section of the target middle exceeds the spall stress of 1.3 GPa (region mean);
// the spall plane forms before the release from the flyer's rear reaches the free surface, so
// the free surface pulls back by much less than the acoustic 2 sigma_sp / (rho0 C0) = 73.6 m/s
// (full run 33 m/s: README) and then rings up again.
TEST(CasesRegression, SpallCopperMeasuredStrengthCapsTheTension)
{
    double const sigmaSp = 1.3e9;
    auto const r = reducedSpall(305, 2.0e-5, sigmaSp);
    ASSERT_EQ(r.summary.status, "finished");
    auto const vfs = r.ts.column("v_free_surface");
    auto const sxx = r.ts.column("sxx_mid");
    auto const dmg = r.ts.column("damage_mid");
    std::size_t const peak = std::max_element(vfs.begin(), vfs.end()) - vfs.begin();
    std::size_t const low = std::min_element(vfs.begin() + peak, vfs.end()) - vfs.begin();
    double const du = vfs[peak] - vfs[low];
    double const ringUp = *std::max_element(vfs.begin() + low, vfs.end()) - vfs[low];
    std::printf("[spall 1.3 GPa] max tension mid %.4g GPa, pull-back %.1f m/s (acoustic %.1f), ring-up "
                "%.1f m/s\n",
                maxOf(sxx) / 1e9, du, 2 * sigmaSp / (8960 * 3940.0), ringUp);
    EXPECT_LT(maxOf(sxx), sigmaSp * (1 + 1e-9));
    EXPECT_GT(maxOf(dmg), 0.2); // region mean: failed particles in the middle (see above)
    EXPECT_GT(du, 10.0);
    EXPECT_LT(du, 2 * sigmaSp / (8960 * 3940.0));
    EXPECT_GT(ringUp, 10.0);
}

// The reduced wave bar of both wave-bar tests: dx 0.2 mm (1002 particles), frames at the end only.
static void reduceWaveBar(YAML::Node& r)
{
    r["bodies"][0]["spacing"] = 2.0e-4;
    r["bodies"][0]["min"][0] = -4.0e-4; // two piston layers at the new spacing
    r["boundary_conditions"][0]["region"]["min"][0] = -4.0e-4;
    r["output"]["interval"] = 4.5e-5;
    r.remove("checkpoint");
}

// wave_bar and wave_bar_difference at dx = 0.2 mm (1002 particles instead of 4002), 45 us: the
// two momentum forms (docs/validation.md). References: the analytic front velocity v0 = 10 m/s
// and the doubled 2 v0 after the free end's release reaches x = 0.15 m (42.7 us), energy
// conservation. The variational form gets both; the difference form gets the front but no
// release (10 m/s where 20 is due) and loses energy conservation at the ends (0.37 in the full run).
TEST(CasesRegression, WaveBarVariationalReleasesAtTheFreeEndAndTheDifferenceFormDoesNot)
{
    double vAfter[2], vFront[2], energyError[2];
    char const* files[2] = {"wave_bar/wave_bar.yaml", "wave_bar/wave_bar_difference.yaml"};
    for (int k = 0; k < 2; ++k)
    {
        Series ts;
        auto const s = runReduced(
            files[k], k == 0 ? "wave_bar_variational" : "wave_bar_difference",
            reduceWaveBar, ts);
        ASSERT_EQ(s.status, "finished");
        auto const t = ts.column("time");
        auto const v = ts.column("vx_three_quarters");
        auto const vm = ts.column("vx_middle");
        vAfter[k] = v.back();
        // behind the front at x = 0.1 m, before the release returns there (0.1 m + 0.2 m ... 51 us)
        vFront[k] = 0.0;
        for (std::size_t i = 0; i < t.size(); ++i)
            if (t[i] > 30e-6 && t[i] < 31e-6)
                vFront[k] = vm[i];
        energyError[k] = s.energyError;
    }
    std::printf("[wave bar] v(0.1 m, 30 us) %.4f / %.4f m/s; v(0.15 m, 45 us) %.3f / %.3f m/s (analytic 10, 20); "
                "energy error %.2e / %.2e (variational / difference)\n",
                vFront[0], vFront[1], vAfter[0], vAfter[1], energyError[0], energyError[1]);
    EXPECT_NEAR(vFront[0], 10.0, 0.02);
    EXPECT_NEAR(vFront[1], 10.0, 0.02);
    EXPECT_NEAR(vAfter[0], 20.0, 0.5); // 19.70 at this spacing: the release front is smeared over 2h
    EXPECT_LT(energyError[0], 1e-3);
    EXPECT_NEAR(vAfter[1], 10.0, 0.5); // the release does not form
    EXPECT_GT(energyError[1], 0.1);
}

// plate_impact_2d with dx = 0.2 mm (1255 particles instead of 5020).
// References: 1D impedance match, u = Z_Ti v0 / (Z_Ti + Z_Al) = 338.05 m/s at the interface,
// stress Z_Al u = 6.05 GPa (Z = rho c_P, plane-strain P-wave modulus); momentum conservation.
TEST(CasesRegression, PlateImpact2dInterfaceVelocityStressAndMomentum)
{
    Series ts;
    auto const s = runReduced(
        "plate_impact_2d/plate_impact_2d.yaml", "plate_impact_2d",
        [](YAML::Node& r)
        {
            for (auto b : r["bodies"])
                b["spacing"] = 2.0e-4;
            r["time"]["end_time"] = 2.0e-6;
            r["output"]["interval"] = 2.0e-6;
        },
        ts);
    ASSERT_EQ(s.status, "finished");
    ASSERT_EQ(s.particles, 49 * 5 + 101 * 10);
    auto pModulus = [](double E, double nu) { return E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)); };
    double const zTi = std::sqrt(4530.0 * pModulus(116e9, 0.342));
    double const zAl = std::sqrt(2780.0 * pModulus(74.3e9, 0.342));
    double const v0 = 550.0, u = zTi * v0 / (zTi + zAl), sigma = zAl * u;
    auto const vf = ts.column("vy_flyer_centre");
    auto const sy = ts.column("sy_target");
    auto const py = ts.column("momentum_y");
    // plateau of the flyer centre's velocity: median of the values between -450 and -250 m/s
    std::vector<double> plateau;
    for (double v : vf)
        if (v > -450.0 && v < -250.0)
            plateau.push_back(v);
    ASSERT_GT(plateau.size(), 10u);
    std::nth_element(plateau.begin(), plateau.begin() + plateau.size() / 2, plateau.end());
    double const vPlateau = plateau[plateau.size() / 2];
    double const p0 = -4530.0 * 0.0098 * 0.001 * v0;
    std::printf("[plate] flyer plateau %.1f m/s (-u = %.1f), min target sigma_yy %.4g GPa "
                "(-Z_Al u = %.4g), momentum %.6g (%.6g), max energy error %.3g, %.3g "
                "particle-steps/s\n",
                vPlateau, -u, minOf(sy) / 1e9, -sigma / 1e9, py.back(), p0, s.maxEnergyError,
                s.particleStepsPerSecond);
    EXPECT_NEAR(vPlateau / -u, 1.0, 0.05);
    EXPECT_NEAR(minOf(sy) / -sigma, 1.0, 0.2);
    EXPECT_NEAR(py.back() / p0, 1.0, 1e-6);
    EXPECT_LT(s.maxEnergyError, 1e-2);
}

// taylor_bar with dx = 1.27 mm (6 across, 20 along: 640 particles instead of 8,850), 80 us.
// References: the bar comes to rest (kinetic energy -> 0; the wall is a mirror plane, so no
// rebound); the full run's documented length and foot (17.33 mm, 13.40 mm; README), which the
// coarse model is within 3 % and 5 % of; and the test shot (16.21 mm, 13.56 mm: JC 1983).
TEST(CasesRegression, TaylorBarStopsWithTheMeasuredLengthAndFoot)
{
    double const dx = 1.27e-3;
    Series ts;
    auto const s = runReduced(
        "taylor_bar/taylor_bar.yaml", "taylor_bar",
        [dx](YAML::Node& r)
        {
            r["bodies"][0]["spacing"] = dx;
            r["output"]["interval"] = 8.0e-5;
        },
        ts);
    ASSERT_EQ(s.status, "finished");
    auto const ke = ts.column("kinetic");
    auto const ztop = ts.column("z_top");
    double const length = ztop.back() + 0.5 * dx;
    // foot: the largest radius of the intact particles (failed ones fly freely) in the wall layer
    // of the last particle frame, plus dx / 2
    auto const last = lastParticleFrame(s.outputDirectory);
    ASSERT_FALSE(last.empty());
    auto f = tlsph::Hdf5File::openReadOnly(last);
    std::vector<double> x(3 * std::size_t(s.particles));
    f.read("x", x.data(), x.size());
    std::vector<int> failed(std::size_t(s.particles));
    f.read("failed", failed.data(), failed.size());
    double const foot = 2.0 * wallLayerRadius(x, &failed, dx);
    std::printf("[taylor] length %.3f mm (full run 17.33, test 16.21), foot diameter %.3f mm (full run "
                "13.40, test 13.56), kinetic energy "
                "%.3g of %.4g J, %.3g particle-steps/s\n",
                length * 1e3, foot * 1e3, ke.back(), ke.front(), s.particleStepsPerSecond);
    EXPECT_LT(ke.back(), 0.01 * ke.front());
    EXPECT_NEAR(length / 17.33e-3, 1.0, 0.05);
    EXPECT_NEAR(foot / 13.40e-3, 1.0, 0.07);
    EXPECT_NEAR(length / 16.21e-3, 1.0, 0.08);
    EXPECT_NEAR(foot / 13.56e-3, 1.0, 0.08);
    // docs/validation.md's resolution row prints this run's numbers, 16.80 / 12.79 mm, and 16.796 /
    // 12.786 mm to three decimals: asserted to 0.005 mm around the latter (the printed 16.80 would
    // leave the run 1e-3 mm inside its interval, which another CPU's vector rounding could cross).
    EXPECT_NEAR(length * 1e3, 16.796, 5e-3);
    EXPECT_NEAR(foot * 1e3, 12.786, 5e-3);
}

// taylor_fe_benchmark (Kamoulakos 1990; Ansys Technology Showcase ch. 17) with dx = 0.9 mm (36
// layers, 7 across: 1404 particles instead of 11,520), 80 us, a few seconds. References: the
// coarse run's own numbers, which cases/taylor_fe_benchmark/README.md prints (length 21.04 mm,
// mushroom radius 6.09 mm, max effective plastic strain 1.31), to 1 % (length, radius) and 3 %
// (strain); DYNA3D's 21.66 mm and 7.02 mm (Hallquist & Benson 1987, the showcase's reference), to
// 5 % and 15 % (the coarse model's radius is 13 % small: README); and the bar at rest (kinetic
// energy below 1 % of its start).
TEST(CasesRegression, TaylorFeBenchmarkLengthAndMushroomRadius)
{
    double const dx = 9.0e-4;
    Series ts;
    auto const s = runReduced(
        "taylor_fe_benchmark/taylor_fe_benchmark.yaml", "taylor_fe_benchmark",
        [dx](YAML::Node& r)
        {
            r["bodies"][0]["spacing"] = dx;
            r["output"]["interval"] = 8.0e-5;
        },
        ts);
    ASSERT_EQ(s.status, "finished");
    ASSERT_EQ(s.particles, 1404);
    auto const ke = ts.column("kinetic");
    double const length = ts.column("z_top").back() + 0.5 * dx;
    auto const last = lastParticleFrame(s.outputDirectory);
    ASSERT_FALSE(last.empty());
    auto f = tlsph::Hdf5File::openReadOnly(last);
    std::vector<double> x(3 * std::size_t(s.particles)), ep(std::size_t(s.particles));
    f.read("x", x.data(), x.size());
    f.read("plastic_strain", ep.data(), ep.size());
    double const radius = wallLayerRadius(x, nullptr, dx);
    double const epMax = maxOf(ep);
    std::printf("[taylor fe] length %.3f mm (README 21.04, DYNA3D 21.66), mushroom radius %.3f mm "
                "(README 6.09, DYNA3D 7.02), max eps_p %.3f (README 1.31, DYNA3D 3.24), kinetic "
                "energy %.3g of %.4g J, %.3g particle-steps/s\n",
                length * 1e3, radius * 1e3, epMax, ke.back(), ke.front(), s.particleStepsPerSecond);
    EXPECT_LT(ke.back(), 0.01 * ke.front());
    EXPECT_NEAR(length / 21.04e-3, 1.0, 0.01);
    EXPECT_NEAR(radius / 6.09e-3, 1.0, 0.01);
    EXPECT_NEAR(epMax / 1.31, 1.0, 0.03);
    EXPECT_NEAR(length / 21.66e-3, 1.0, 0.05);
    EXPECT_NEAR(radius / 7.02e-3, 1.0, 0.15);
}

// normal_impact_3d with dx = 5.5 mm (2 particles through the thickness, 1712 particles instead
// of 13,252), 40 us. References: the quarter projectile is 0.74 / 4 kg (the case's density is
// chosen for it), so the z-momentum starts at -0.185 x 137 N s; until the stress waves reach the
// clamped edges (0.148 m / c_P = 24 us) no external force acts in z (the mirror planes act in x
// and y only) and the momentum must stay at that value through the contact; after it the
// clamps take momentum out and the plate centre moves down.
TEST(CasesRegression, NormalImpact3dMomentumThroughTheContactAndDeflection)
{
    Series ts;
    auto const s = runReduced(
        "normal_impact_3d/normal_impact_3d.yaml", "normal_impact_3d",
        [](YAML::Node& r)
        {
            for (auto b : r["bodies"])
                b["spacing"] = 5.5e-3;
            r["time"]["end_time"] = 4.0e-5;
            r["output"]["interval"] = 4.0e-5;
        },
        ts);
    ASSERT_EQ(s.status, "finished");
    auto const t = ts.column("time");
    auto const pz = ts.column("momentum_z");
    auto const w = ts.column("w_centre");
    double const p0 = -0.74 / 4.0 * 137.0;
    double pzEarly = 0.0, worst = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k)
        if (t[k] <= 1.5e-5)
        {
            pzEarly = pz[k];
            worst = std::max(worst, std::fabs(pz[k] / p0 - 1.0));
        }
    std::printf("[normal] momentum_z %.5g at t = 0, %.5g at 15 us (-m v0 / 4 = %.5g), worst "
                "%.2e; centre deflection %.3g mm at 40 us; max energy error %.3g, %.3g "
                "particle-steps/s\n",
                pz.front(), pzEarly, p0, worst, -w.back() * 1e3, s.maxEnergyError,
                s.particleStepsPerSecond);
    EXPECT_NEAR(pz.front() / p0, 1.0, 1e-4); // the case's density 7722 is 7721.85 rounded
    EXPECT_LT(worst, 1e-3);
    EXPECT_LT(w.back(), -1.0e-3); // the centre has moved down by more than 1 mm
    EXPECT_LT(s.maxEnergyError, 0.05);
}

// normal_impact_3d reduced as above (dx = 5.5 mm, 2 particles through the thickness, 1712
// particles) but run to 500 us, past the maximum deflection (~5 s). The README prints this reduced
// run's maximum centre deflection, 17.67 mm at 352 us, next to the full 4-layer run's 23.22 mm at
// 440 us: two particles through the thickness make the plate much stiffer in bending (-24 %), so
// this guards the reduced model's own numbers (1 % and 5 %), not the full run's (3.5 min, README).
TEST(CasesRegression, NormalImpact3dReducedMaximumDeflection)
{
    Series ts;
    auto const s = runReduced(
        "normal_impact_3d/normal_impact_3d.yaml", "normal_impact_3d_500us",
        [](YAML::Node& r)
        {
            for (auto b : r["bodies"])
                b["spacing"] = 5.5e-3;
            r["time"]["end_time"] = 5.0e-4;
            r["output"]["interval"] = 5.0e-4;
        },
        ts);
    ASSERT_EQ(s.status, "finished");
    auto const t = ts.column("time");
    auto const w = ts.column("w_centre");
    std::size_t const k = std::min_element(w.begin(), w.end()) - w.begin();
    std::printf("[normal 500 us] maximum centre deflection %.3f mm at %.0f us (full 4-layer run: "
                "23.22 mm at 440 us); max energy error %.3g, %.3g particle-steps/s\n",
                -w[k] * 1e3, t[k] * 1e6, s.maxEnergyError, s.particleStepsPerSecond);
    EXPECT_NEAR(-w[k] / 17.67e-3, 1.0, 0.01);
    EXPECT_NEAR(t[k] / 352e-6, 1.0, 0.05);
    EXPECT_LT(s.maxEnergyError, 0.05);
}

// The 8-layer variant's contact between bodies of different spacings (plate dx half the
// projectile's; contact distance (dx_plate + dx_projectile) / 2, the initial gap), reduced to the
// same 1 : 2 ratio at dx 2.75 / 5.5 mm (12,244 particles, 20 us, a few seconds): the z-momentum
// stays at -m v0 / 4 until the waves reach the clamps (0.15 m / 6.2 km/s = 24 us).
TEST(CasesRegression, NormalImpact3d8LayersMixedSpacingContactConservesMomentum)
{
    Series ts;
    auto const s = runReduced(
        "normal_impact_3d/normal_impact_3d_8layers.yaml", "normal_impact_3d_8layers",
        [](YAML::Node& r)
        {
            r["bodies"][0]["spacing"] = 2.75e-3; // plate
            r["bodies"][1]["spacing"] = 5.5e-3;  // projectile
            r["time"]["end_time"] = 2.0e-5;
            r["output"]["interval"] = 2.0e-5;
        },
        ts);
    ASSERT_EQ(s.status, "finished");
    auto const t = ts.column("time");
    auto const pz = ts.column("momentum_z");
    auto const w = ts.column("w_centre");
    auto const vp = ts.column("vz_projectile");
    double const p0 = -0.74 / 4.0 * 137.0;
    double worst = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k)
        worst = std::max(worst, std::fabs(pz[k] / p0 - 1.0));
    std::printf("[normal 8 layers, reduced] momentum_z %.5g at t = 0, %.5g at %.3g us (-m v0 / 4 = "
                "%.5g), worst %.2e; centre deflection %.3g mm, projectile rear v_z %.4g m/s; max "
                "energy error %.3g, %d particles, %.3g particle-steps/s\n",
                pz.front(), pz.back(), t.back() * 1e6, p0, worst, -w.back() * 1e3, vp.back(),
                s.maxEnergyError, int(s.particles), s.particleStepsPerSecond);
    EXPECT_NEAR(pz.front() / p0, 1.0, 1e-4); // the case's density 7722 is 7721.85 rounded
    EXPECT_LT(worst, 1e-3);
    EXPECT_LT(w.back(), -1.0e-3); // the contact pushed the plate centre down by more than 1 mm
    EXPECT_GT(vp.back(), -137.0 * 0.95); // and slowed the projectile's rear (wave back by 17 us)
    EXPECT_LT(s.maxEnergyError, 0.05);
}

// The case file's contact section reaches the solver (tlsph::ContactSettings).
TEST(CasesRegression, ContactSectionMapsOntoTheSolverSettings)
{
    auto const dir = fs::path(TLSPH_BINARY_DIR) / "test-output" / "host_cases_regression";
    fs::create_directories(dir);
    auto parse = [&](std::string const& contact)
    {
        auto const file = (dir / "contact_keys.yaml").string();
        std::ofstream(file) << "problem: dynamics\n"
                               "dimension: 1\n"
                               "bodies:\n"
                               "  - {name: a, shape: box, min: [0.0], max: [0.01], spacing: 0.001,"
                               " material: steel_elastic}\n"
                               "  - {name: b, shape: box, min: [0.02], max: [0.03], spacing: 0.001,"
                               " material: steel_elastic}\n"
                               "  - {name: c, shape: box, min: [0.04], max: [0.05], spacing: 0.001,"
                               " material: steel_elastic}\n"
                               "time: {end_time: 1.0e-6}\n"
                            << contact;
        return tlsph::solverSettings(tlsph::parseDynamicsCase(tlsph::CaseNode::load(file)));
    };
    auto const none = parse("");
    EXPECT_FALSE(none.contact.enabled());
    auto const all = parse("contact: {}\n");
    EXPECT_TRUE(all.contact.all);
    EXPECT_TRUE(all.contact.enabled());
    EXPECT_DOUBLE_EQ(all.contact.stiffnessScale, 1.0);
    EXPECT_DOUBLE_EQ(all.contact.friction, 0.0);
    auto const off = parse("contact: {enabled: false}\n");
    EXPECT_FALSE(off.contact.enabled());
    auto const some =
        parse("contact: {penalty_factor: 2.5, friction: 0.3, pairs: [[c, a], [a, b]]}\n");
    EXPECT_FALSE(some.contact.all);
    ASSERT_EQ(some.contact.pairs.size(), 2u);
    EXPECT_EQ(some.contact.pairs[0], (std::pair<int, int>{2, 0}));
    EXPECT_EQ(some.contact.pairs[1], (std::pair<int, int>{0, 1}));
    EXPECT_DOUBLE_EQ(some.contact.stiffnessScale, 2.5);
    EXPECT_DOUBLE_EQ(some.contact.friction, 0.3);
    EXPECT_NO_THROW(parse("contact: {distance_factor: 1.0}\n"));
    try
    {
        parse("contact:\n  distance_factor: 1.5\n");
        ADD_FAILURE() << "distance_factor 1.5 accepted";
    }
    catch (tlsph::CaseError const& e)
    {
        std::string const m = e.what();
        EXPECT_NE(m.find("contact_keys.yaml:9"), std::string::npos) << m;
        EXPECT_NE(m.find("distance_factor"), std::string::npos) << m;
    }
}

// kalthoff_winkler (dx 1 mm, the case file as it is) to 50 us instead of 90 us. References: the
// experiment's crack angle, about 70 degrees from the notch (Kalthoff 2000), which this spacing
// gives 66.1 degrees of (README); the energy balance with the fracture energy the breaking pairs
// dissipate counted (tlsph/PairFailure.hpp; measured 2.9e-3 at 50 us); and the region between the
// notches, which the impact compresses and which stays whole. The angle is the plot script's:
// the principal axis, about the notch tip, of the particles whose pair damage grew by >= 0.2,
// between 2h = 2.4 dx and 20 mm from the tip.
TEST(CasesRegression, KalthoffWinklerCrackRunsAtTheMeasuredAngle)
{
    Series ts;
    auto const s = runReduced(
        "kalthoff_winkler/kalthoff_winkler.yaml", "kalthoff_winkler",
        [](YAML::Node& r)
        {
            r["time"]["end_time"] = 5.0e-5;
            r["output"]["interval"] = 5.0e-5;
        },
        ts);
    ASSERT_EQ(s.status, "finished");
    ASSERT_EQ(s.particles, 100 * 100);
    auto const dir = fs::path(TLSPH_BINARY_DIR) / "test-output" / "host_cases_regression" / "kalthoff_winkler";
    std::vector<fs::path> frames;
    for (auto const& e : fs::directory_iterator(dir))
        if (e.path().filename().string().rfind("particles_", 0) == 0 && e.path().extension() == ".h5")
            frames.push_back(e.path());
    std::sort(frames.begin(), frames.end());
    ASSERT_GE(frames.size(), 2u);
    auto const n = std::size_t(s.particles);
    auto readFrame = [n](fs::path const& p, std::vector<double>& X, std::vector<double>& damage)
    {
        auto f = tlsph::Hdf5File::openReadOnly(p.string());
        std::vector<double> x(3 * n), u(3 * n);
        f.read("x", x.data(), x.size());
        f.read("displacement", u.data(), u.size());
        X.resize(3 * n);
        for (std::size_t k = 0; k < 3 * n; ++k)
            X[k] = x[k] - u[k];
        damage.resize(n);
        f.read("pair_damage", damage.data(), n);
    };
    std::vector<double> X, D0, D;
    readFrame(frames.front(), X, D0);
    readFrame(frames.back(), X, D);
    double const dx = 1e-3, tipX = 0.05, tipY = 0.025, radius = 0.02;
    double M[2][2] = {{0, 0}, {0, 0}}, sum[2] = {0, 0}, length = 0.0;
    int used = 0, centreDamaged = 0;
    for (std::size_t i = 0; i < n; ++i)
    {
        if (D[i] - D0[i] < 0.2)
            continue;
        double const r[2] = {X[3 * i] - tipX, X[3 * i + 1] - tipY};
        double const d = std::hypot(r[0], r[1]);
        length = std::max(length, d);
        centreDamaged += X[3 * i] < 0.048 && X[3 * i + 1] < 0.022;
        if (d <= 2.4 * dx || d > radius)
            continue;
        ++used;
        for (int a = 0; a < 2; ++a)
        {
            sum[a] += r[a];
            for (int b = 0; b < 2; ++b)
                M[a][b] += r[a] * r[b];
        }
    }
    ASSERT_GE(used, 3);
    // The principal axis of the symmetric 2x2 moment: angle 0.5 atan2(2 Mxy, Mxx - Myy).
    double theta = 0.5 * std::atan2(2.0 * M[0][1], M[0][0] - M[1][1]);
    if (std::cos(theta) * sum[0] + std::sin(theta) * sum[1] < 0.0)
        theta += 3.14159265358979323846;
    double const angle = theta * 180.0 / 3.14159265358979323846;
    auto const e = ts.column("energy_error");
    std::printf("[kalthoff-winkler] dx 1 mm, 50 us: crack angle %.1f deg from %d particles (experiment about "
                "70), crack %.1f mm long, %d damaged particles between the notches, final energy error "
                "%.3g, %.3g particle-steps/s\n",
                angle, used, length * 1e3, centreDamaged, e.back(), s.particleStepsPerSecond);
    EXPECT_NEAR(angle, 70.0, 12.0); // the experiment; this spacing's own 66.1 degrees (README)
    EXPECT_NEAR(angle, 66.1, 2.0);  // the README's number for this run
    EXPECT_GT(length, 0.025);       // 33.4 mm at 50 us (README)
    EXPECT_EQ(centreDamaged, 0);
    EXPECT_LT(std::fabs(e.back()), 0.01);
}

// wave_bar and wave_bar_difference reduced as above (dx 0.2 mm, 1002 particles, 45 us, under 1 s
// each on 1 thread): the numbers of the "Reduced run" table of cases/wave_bar/README.md (and the
// wave_bar section of docs/validation.md), each to half a unit of its last printed digit, and
// against 1D elastic wave theory with stated tolerances. The full runs (dx 0.05 mm, 4002
// particles, 11 s on 1 thread each) print their own numbers in the README; they are not run here.
// Theory (uniaxial strain, steel_elastic): c = sqrt((K + 4G/3) / rho) = 5856.4 m/s, behind the
// front v = v0 = 10 m/s and sigma_xx = -rho c v0 = -459.72 MPa, the free end's release doubles
// the velocity (20 m/s at x = 0.15 m from (0.2 + 0.05) / c = 42.69 us), and the piston's work,
// rho c v0^2 t, equals kinetic + internal energy.
TEST(CasesRegression, WaveBarReducedNumbersTheReadmePrints)
{
    double const rho = 7850, E = 200e9, nu = 0.3, v0 = 10.0;
    double const K = E / (3 * (1 - 2 * nu)), G = E / (2 * (1 + nu)), c = std::sqrt((K + 4 * G / 3) / rho);
    struct Measured
    {
        double arrival[3], frontSpeed, vBehind[2], sigma, vReflected, work12, kinternal12, energyError;
    } m[2];
    char const* files[2] = {"wave_bar/wave_bar.yaml", "wave_bar/wave_bar_difference.yaml"};
    for (int k = 0; k < 2; ++k)
    {
        Series ts;
        auto const s = runReduced(
            files[k], k == 0 ? "wave_bar_reduced_numbers" : "wave_bar_difference_reduced_numbers",
            reduceWaveBar, ts);
        ASSERT_EQ(s.status, "finished");
        ASSERT_EQ(s.particles, 1002);
        auto const t = ts.column("time");
        auto nearest = [&t](double time)
        {
            std::size_t best = 0;
            for (std::size_t i = 1; i < t.size(); ++i)
                if (std::fabs(t[i] - time) < std::fabs(t[best] - time))
                    best = i;
            return best;
        };
        char const* probes[3] = {"vx_quarter", "vx_middle", "vx_three_quarters"};
        for (int p = 0; p < 3; ++p)
            m[k].arrival[p] = firstCrossing(t, ts.column(probes[p]), 0.5 * v0); // the front's midpoint
        m[k].frontSpeed = 0.1 / (m[k].arrival[2] - m[k].arrival[0]);
        std::size_t const i30 = nearest(30e-6), i12 = nearest(12e-6);
        m[k].vBehind[0] = ts.column("vx_quarter")[i30];
        m[k].vBehind[1] = ts.column("vx_middle")[i30];
        m[k].sigma = ts.column("sxx_middle")[i30];
        m[k].vReflected = ts.column("vx_three_quarters")[nearest(44.9e-6)];
        m[k].work12 = ts.column("external")[i12];
        m[k].kinternal12 = ts.column("kinetic")[i12] + ts.column("internal")[i12];
        m[k].energyError = s.energyError;
        std::printf("[wave bar reduced, %s] arrival %.3f / %.3f / %.3f us (d / c %.3f / %.3f / %.3f), front "
                    "speed %.1f m/s (c %.1f), v(30 us) %.4f / %.4f m/s, sigma_xx %.2f MPa (-rho c v0 %.2f), "
                    "v(0.15 m, 44.9 us) %.3f m/s, piston work at 12 us %.2f kJ (kinetic + internal %.2f), "
                    "final energy error %.2e\n",
                    k == 0 ? "variational" : "difference", m[k].arrival[0] * 1e6, m[k].arrival[1] * 1e6,
                    m[k].arrival[2] * 1e6, 0.05 / c * 1e6, 0.1 / c * 1e6, 0.15 / c * 1e6, m[k].frontSpeed, c,
                    m[k].vBehind[0], m[k].vBehind[1], m[k].sigma / 1e6, -rho * c * v0 / 1e6, m[k].vReflected,
                    m[k].work12 / 1e3, m[k].kinternal12 / 1e3, m[k].energyError);
    }
    // The printed values (README "Reduced run" table), variational / difference.
    double const arrival[2][3] = {{8.604, 17.144, 25.682}, {8.607, 17.147, 25.685}}; // [us], +-0.0005
    double const front[2] = {5855.7, 5855.6};                                         // [m/s], +-0.05
    double const behind[2][2] = {{9.9999, 10.0006}, {10.0000, 10.0010}};              // [m/s], +-5e-5
    double const sigma[2] = {-460.02, -460.02};                                       // [MPa], +-0.005
    double const reflected[2] = {19.718, 10.002};                                     // [m/s], +-5e-4
    double const work[2] = {55.23, 67.05};                                            // [kJ], +-0.005
    double const energyError[2] = {4.9e-7, 0.372};                                    // +-5e-9 / +-5e-4
    for (int k = 0; k < 2; ++k)
    {
        SCOPED_TRACE(k == 0 ? "variational" : "difference");
        for (int p = 0; p < 3; ++p)
            EXPECT_NEAR(m[k].arrival[p] * 1e6, arrival[k][p], 5e-4);
        EXPECT_NEAR(m[k].frontSpeed, front[k], 0.05);
        EXPECT_NEAR(m[k].vBehind[0], behind[k][0], 5e-5);
        EXPECT_NEAR(m[k].vBehind[1], behind[k][1], 5e-5);
        EXPECT_NEAR(m[k].sigma / 1e6, sigma[k], 5e-3);
        EXPECT_NEAR(m[k].vReflected, reflected[k], 5e-4);
        EXPECT_NEAR(m[k].work12 / 1e3, work[k], 5e-3);
        EXPECT_NEAR(m[k].kinternal12 / 1e3, 55.23, 5e-3); // [kJ] kinetic + internal, both forms
        EXPECT_NEAR(m[k].energyError, energyError[k], k == 0 ? 5e-9 : 5e-4);
        // Theory, both forms (they agree inside the bar): the front speed to 0.1 %, the arrival
        // times to 1 % (the front is smeared over 2h: its midpoint arrives 0.07 us late), the state
        // behind the front to 1e-3 (velocity) and 0.2 % (stress), kinetic + internal energy to the
        // piston's work to 0.5 %.
        EXPECT_NEAR(m[k].frontSpeed / c, 1.0, 1e-3);
        for (int p = 0; p < 3; ++p)
            EXPECT_NEAR(m[k].arrival[p] / (0.05 * (p + 1) / c), 1.0, 0.01);
        EXPECT_NEAR(m[k].vBehind[0], v0, 1e-3);
        EXPECT_NEAR(m[k].vBehind[1], v0, 1e-3);
        EXPECT_NEAR(m[k].sigma / (-rho * c * v0), 1.0, 2e-3);
        EXPECT_NEAR(m[k].kinternal12 / (rho * c * v0 * v0 * 12e-6), 1.0, 5e-3);
    }
    // The release: the variational form doubles the velocity (to 2 %: 19.72 at this spacing,
    // 20.002 in the full run) and conserves energy, the piston's impulsive start included (the
    // balance closes to 1e-6: booked as m v0^2 for the 0.5 m v0^2 it gives, it was 3e-3 short);
    // the difference form does neither.
    EXPECT_NEAR(m[0].vReflected / (2 * v0), 1.0, 0.02);
    EXPECT_NEAR(m[0].work12 / m[0].kinternal12, 1.0, 1e-5);
    EXPECT_LT(m[0].energyError, 1e-5);
    EXPECT_NEAR(m[1].vReflected / v0, 1.0, 0.01);
    EXPECT_GT(m[1].work12 / m[1].kinternal12, 1.15); // 21 % more work than the bar receives
    EXPECT_GT(m[1].energyError, 0.1);
}

// taylor_bar_axisymmetric (dx 0.508 mm, the case file as it is: 400 particles in (r, z), about
// 1 s): the 2D axisymmetric model of the 3D bar. References: the 3D case at the same spacing,
// 17.33 mm (cases/taylor_bar/README.md), which the axisymmetric length meets to the resolution
// error (the rear-end probe + dx/2: 17.24 mm, -0.5 %; the README's 17.25 mm is the highest
// particle + dx/2); the test shot, 16.21 mm (Johnson & Cook 1983); the bar at
// rest at the end (kinetic energy below 1 % of its start); and the energy balance (the pairs
// with a mirror particle of the axis are not variational: measured 6.8e-3).
TEST(CasesRegression, TaylorBarAxisymmetricMeetsThe3dLength)
{
    double const dx = 5.08e-4;
    Series ts;
    auto const s = runReduced(
        "taylor_bar/taylor_bar_axisymmetric.yaml", "taylor_bar_axisymmetric",
        [](YAML::Node& r)
        {
            r["bodies"][0]["file"] =
                std::string(TLSPH_SOURCE_DIR) + "/cases/taylor_bar/taylor_bar_axisymmetric_particles.csv";
            r["output"]["interval"] = 8.0e-5;
        },
        ts);
    ASSERT_EQ(s.status, "finished") << s.message;
    ASSERT_EQ(s.particles, 400);
    auto const ke = ts.column("kinetic");
    double const length = ts.column("z_top").back() + 0.5 * dx;
    std::printf("[taylor axisymmetric] length %.3f mm (3D at this spacing 17.33, test 16.21), kinetic energy "
                "%.3g of %.4g J per radian, energy error %.3g, %.3g particle-steps/s\n",
                length * 1e3, ke.back(), ke.front(), s.energyError, s.particleStepsPerSecond);
    EXPECT_NEAR(length / 17.33e-3, 1.0, 0.01);
    EXPECT_NEAR(length / 16.21e-3, 1.0, 0.08);
    EXPECT_LT(ke.back(), 0.01 * ke.front());
    EXPECT_LT(std::fabs(s.energyError), 0.02);
}
