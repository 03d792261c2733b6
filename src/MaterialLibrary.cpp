// Named materials with cited constants. Values the sources do not give are marked "chosen".
#include <tlsph/materials/MaterialParameters.hpp>

namespace tlsph
{
namespace
{
MaterialParameters ofhcCopper()
{
    MaterialParameters p;
    p.name = "ofhc_copper";
    p.strength = "johnson_cook";
    p.eos = "mie_gruneisen";
    p.damage = "johnson_cook";
    p.values = {
        {"density", 8960.0},
        {"shear_modulus", 47.7e9}, // paper section 5.4
        // Johnson & Cook, Proc. 7th Int. Symp. Ballistics, The Hague (1983) 541-547, OFHC copper:
        {"A", 90.0e6},
        {"B", 292.0e6},
        {"n", 0.31},
        {"C", 0.025},
        {"m", 1.09},
        {"epsdot0", 1.0},
        {"T_melt", 1356.0}, // JC 1983 / Steinberg
        {"T_room", 300.0},  // chosen (not stated in the paper)
        {"c_v", 383.0},     // JC 1983, paper section 5.4
        {"beta", 0.9},      // Taylor-Quinney, chosen
        // Johnson & Cook, Eng. Fract. Mech. 21 (1985) 31-48, OFHC copper; D5 = 0 as in the
        // paper, JC 1985 lists D5 = 1.12.
        {"D1", 0.54},
        {"D2", 4.89},
        {"D3", -3.03},
        {"D4", 0.014},
        {"D5", 0.0},
        // Mie-Grueneisen as in the paper (section 5.4; Steinberg 1996 copper).
        {"sound_speed", 3940.0},
        {"S1", 1.489},
        {"S2", 0.0},
        {"S3", 0.0},
        {"gamma0", 2.02},
        {"a", 0.47},
    };
    return p;
}

MaterialParameters ti6al4v()
{
    MaterialParameters p;
    p.name = "ti6al4v";
    p.strength = "elastic_perfectly_plastic";
    p.eos = "linear";
    p.values = {
        {"density", 4530.0}, // paper section 5.2
        {"youngs_modulus", 116.0e9},
        {"poisson_ratio", 0.342},
        // Not stated in the paper; chosen: the Johnson-Cook A of Ti-6Al-4V, Lesuer,
        // DOT/FAA/AR-00/25 (2000).
        {"yield_stress", 1098.0e6},
    };
    return p;
}

MaterialParameters al2024()
{
    MaterialParameters p;
    p.name = "al2024";
    p.strength = "elastic_perfectly_plastic";
    p.eos = "linear";
    p.values = {
        {"density", 2780.0}, // paper section 5.2
        {"youngs_modulus", 74.3e9},
        {"poisson_ratio", 0.342},
        // Not stated in the paper; chosen: the Johnson-Cook A of 2024-T3, Lesuer,
        // DOT/FAA/AR-00/25 (2000).
        {"yield_stress", 369.0e6},
    };
    return p;
}

MaterialParameters al7075t651()
{
    // Stand-in for the paper's Al7010-T7651 plate (section 5.3, constants not stated).
    double const E = 71.7e9, nu = 0.33; // ASM handbook, 7075-T651
    double const K = E / (3.0 * (1.0 - 2.0 * nu));
    // Linear polynomial coefficients from expanding a linear us-up Hugoniot p = rho0 C^2 eta /
    // (1 - s eta)^2 in mu: C1 = K, C2 = (2s - 1) K, C3 = (3s^2 - 4s + 1) K, with s = 1.338 and
    // gamma0 = 2.0 of Al 2024 (Steinberg, UCRL-MA-106439, 1996; the closest tabulated alloy);
    // C4 = C5 = gamma0 (rho gamma = const).
    double const s = 1.338, gamma0 = 2.0;
    MaterialParameters p;
    p.name = "al7075_t651";
    p.strength = "johnson_cook";
    p.eos = "linear_polynomial";
    p.damage = "johnson_cook";
    p.values = {
        {"density", 2810.0}, // ASM handbook
        {"youngs_modulus", E},
        {"poisson_ratio", nu},
        // Brar, Joshi, Harris, "Constitutive model constants for Al7075-T651 and Al7075-T6",
        // AIP Conf. Proc. 1195 (2009) 945, doi:10.1063/1.3295300, Al7075-T651:
        {"A", 527.0e6},
        {"B", 676.0e6},
        {"n", 0.71},
        {"C", 0.017},
        {"m", 1.61},
        {"D1", 0.110},
        {"D2", 0.573},
        {"D3", -3.4446},
        {"D4", 0.016},
        {"D5", 1.099},
        {"epsdot0", 1.0},
        {"T_room", 293.0}, // chosen
        {"T_melt", 908.0}, // chosen: liquidus of 7075 (635 C), ASM handbook
        {"c_v", 960.0},    // ASM handbook
        {"beta", 0.9},     // chosen
        {"C0", 0.0},
        {"C1", K},
        {"C2", (2.0 * s - 1.0) * K},
        {"C3", (3.0 * s * s - 4.0 * s + 1.0) * K},
        {"C4", gamma0},
        {"C5", gamma0},
        {"C6", 0.0},
    };
    return p;
}

MaterialParameters steelElastic()
{
    // Generic structural steel, handbook values; for the paper's projectile of section 5.3,
    // whose material is not stated.
    MaterialParameters p;
    p.name = "steel_elastic";
    p.strength = "elastic";
    p.eos = "linear";
    p.values = {{"density", 7850.0}, {"youngs_modulus", 200.0e9}, {"poisson_ratio", 0.3}};
    return p;
}
} // namespace

std::vector<std::string> namedMaterialNames()
{
    return {"ofhc_copper", "ti6al4v", "al2024", "al7075_t651", "steel_elastic"};
}

MaterialParameters namedMaterialParameters(std::string const& name)
{
    if (name == "ofhc_copper")
        return ofhcCopper();
    if (name == "ti6al4v")
        return ti6al4v();
    if (name == "al2024")
        return al2024();
    if (name == "al7075_t651")
        return al7075t651();
    if (name == "steel_elastic")
        return steelElastic();
    std::string list;
    for (auto const& n : namedMaterialNames())
        list += (list.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown named material '" + name + "' (known: " + list + ")");
}

Material namedMaterial(std::string const& name)
{
    return makeMaterial(namedMaterialParameters(name));
}
} // namespace tlsph
