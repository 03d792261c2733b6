#pragma once
// Brittle fracture by breaking reference pairs: a body's pair failure criterion, the stretch and
// the normal stress of a pair, the critical stretch from a fracture energy, and pre-cracks (pairs
// broken at the start). The measurements behind each rule below: docs/pair-failure.md.
//
// A crack is a set of broken pairs of the Total Lagrangian reference list, as in peridynamics a
// set of broken bonds. A pair (I, J) breaks for good
// - CriticalStretch: when its stretch s = |x_J - x_I| / |X_J - X_I| - 1 exceeds the body's s_c;
// - PairStress: when the normal stress along it, n . sigma . n with n = (x_J - x_I) / |x_J - x_I|,
//   exceeds the body's critical stress at both of its particles (the smaller of the two, of the
//   last stress update): the maximum principal stress criterion projected on the pair.
// (I, J) and (J, I) break in the same step: both rows form their quantities from exactly negated
// differences (reflected stresses for mirror particles), so they see the same bits.
//
// What a row that lost pairs keeps (`afterBreak`):
// - Reference (the default): its corrected gradient of the reference configuration, summed over
//   the pairs it keeps, as a broken bond drops out of a peridynamic sum (Silling & Askari 2005)
//   and as the pseudo-spring SPH's interaction factor (1 intact, 0 broken) multiplies a pair's
//   kernel terms (Chakraborty & Shaw, Int. J. Impact Eng. 58 (2013); in total Lagrangian SPH:
//   Islam & Peng, arXiv:1901.08342, 2019);
// - Recomputed: C_I, B_I and g from the pairs it keeps (what a failed particle's neighbours get in
//   bodies without a pair criterion): first-order consistent, but ill-conditioned for a row left
//   with a wedge of neighbours.
//
// s_c is given, or derived from the fracture energy G0 and the support delta = 2h with the
// bond-based peridynamic relations (G0 = the energy of the bonds that cross a unit crack area):
//   3D:                s_c = sqrt(5 G0 / (9 K delta))          Silling & Askari, Comput. Struct.
//                                                              83 (2005) 1526, eq. (31)
//   2D plane stress:   s_c = sqrt(4 pi G0 / (9 E delta))       Ha & Bobaru, Int. J. Fract. 162
//                                                              (2010) 229, eq. (7)
//   2D plane strain:   s_c = sqrt(4 pi G0 / (9 E' delta)),  E' = E / (1 - nu^2)
// tlsph's 2D is plane strain: its in-plane response is plane stress with E' (and nu / (1 - nu)),
// and G = K_I^2 / E' in linear fracture mechanics, so the plane-stress relation takes E'. In SPH
// these give the scale of s_c, not an energy release rate the scheme reproduces exactly.
//
// Cohesive pairs (bodies that keep their reference correction, `cohesive()`): each pair carries
// an integrity phi_IJ in [0, 1] (phi_IJ = phi_JI, never increasing) that weights it in every pair
// sum, F_I = I - sum_J phi_IJ V_J (u_J - u_I) (x) g_IJ, and in the force's pair terms (the force
// stays the derivative of the stored energy); phi = 0 is the broken pair. The law is the bilinear
// bond law (linear-softening cohesive law: Hillerborg, Modeer & Petersson, Cem. Concr. Res. 6
// (1976) 773; as a bond law: Gerstle, Sau & Silling, Nucl. Eng. Des. 237 (2007) 1250):
//   phi(s) = 1                                   s <= s_0
//          = s_0 (s_c - s) / (s (s_c - s_0))     s_0 < s < s_c
//          = 0                                   s >= s_c
// softeningOnset = s_0 / s_c (1: brittle). A bond's work to break is c s_0 s_c / 2 against
// c s_c^2 / 2 brittle, so from G0: s_c = s_b / sqrt(onset), s_0 = s_b sqrt(onset), s_b the brittle
// relation above (`softenedCriticalStretch`).
// The rate of F has a part from phi, Fdot_phi = - sum_J phidot V_J (u_J - u_I) (x) g_IJ; its work
// D = - int V_I P_I : Fdot_phi dt leaves the stored energy as the dissipated fracture energy
// (EnergyBalance::fracture). For a pair stretched along n, -P_I : Fdot_phi ~ -phidot V_J |du| |g|
// n . sigma_I . n, positive when the particles pull along the pair: so phi falls only while
// n . sigma . n > 0 at both particles, except past 2 s_c (`overstretched`: a crack has opened the
// pair), where it breaks anyway and what its loss costs is counted in D as it is. Breaks by
// detachment and by failed particles are not gated (their phi falls at once).
#include <tlsph/KokkosCompat.hpp>
#include <tlsph/SolverSettings.hpp>
#include <tlsph/Types.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace tlsph
{
enum class PairFailureCriterion
{
    None,           // pairs never break by themselves (particle failure may still break them)
    CriticalStretch, // a pair breaks when its stretch exceeds criticalStretch
    PairStress       // when its normal stress at both particles exceeds criticalStress
};

// The corrected gradient of a row that lost pairs to this body's criterion (see above).
enum class CorrectionAfterBreak
{
    Reference, // the reference configuration's C_I, B_I, g_IJ over the intact pairs
    Recomputed // C_I, B_I, g_IJ recomputed from the intact pairs
};

struct PairFailure
{
    PairFailureCriterion criterion = PairFailureCriterion::None;
    double criticalStretch = 0.0; // s_c
    double criticalStress = 0.0;  // sigma_c [Pa]
    CorrectionAfterBreak afterBreak = CorrectionAfterBreak::Reference;
    // A particle that has lost this share of its reference pairs loses the rest (becomes debris):
    // a corrected gradient from a few remaining pairs on one side is ill-conditioned, and its
    // stress then drives the last pairs unstably. 1: off.
    double detachDamage = 1.0;
    // s_0 / s_c of the cohesive softening (see above): 1 brittle.
    double softeningOnset = 1.0;

    KOKKOS_INLINE_FUNCTION bool active() const { return criterion != PairFailureCriterion::None; }
    // Whether a row of this body keeps its reference correction when it loses pairs (to this
    // criterion, or to a failed neighbour). Bodies without a pair criterion recompute theirs.
    KOKKOS_INLINE_FUNCTION bool keepsReferenceCorrection() const
    {
        return active() && afterBreak == CorrectionAfterBreak::Reference;
    }
    // Whether this body's pairs carry an integrity phi whose fall dissipates (see above): rows
    // that keep their reference correction, so that phi is the only thing that changes F.
    KOKKOS_INLINE_FUNCTION bool cohesive() const { return keepsReferenceCorrection(); }
    // The integrity the criterion allows at this stretch (and normal stress, PairStress): the
    // bilinear law above for CriticalStretch, 1 or 0 for PairStress. 0 exactly when breaks().
    KOKKOS_INLINE_FUNCTION double integrity(double stretch, double normalStress) const
    {
        if (breaks(stretch, normalStress))
            return 0.0;
        if (criterion != PairFailureCriterion::CriticalStretch)
            return 1.0;
        double const onset = softeningOnset * criticalStretch;
        if (stretch <= onset)
            return 1.0;
        return onset * (criticalStretch - stretch) / (stretch * (criticalStretch - onset));
    }
    // A cohesive pair stretched this far has been opened by the crack whatever the stress of its
    // particles (see above): it breaks even where they are compressed along it.
    KOKKOS_INLINE_FUNCTION bool overstretched(double stretch) const
    {
        return criterion == PairFailureCriterion::CriticalStretch && stretch > 2.0 * criticalStretch;
    }
    KOKKOS_INLINE_FUNCTION bool usesStress() const { return criterion == PairFailureCriterion::PairStress; }
    // `normalStress`: the smaller of the pair's normal stresses at its two particles (read only
    // by PairStress).
    KOKKOS_INLINE_FUNCTION bool breaks(double stretch, double normalStress) const
    {
        return criterion == PairFailureCriterion::CriticalStretch ? stretch > criticalStretch
               : criterion == PairFailureCriterion::PairStress    ? normalStress > criticalStress
                                                                  : false;
    }
};

// Stretch |dx| / |dX| - 1 of a pair from its current and reference differences (x_J - x_I,
// X_J - X_I). The squares do not see the sign, so (J, I) with the negated differences gets the
// same bits.
KOKKOS_INLINE_FUNCTION double pairStretch(double const dx[3], double const dX[3])
{
    double const current = dx[0] * dx[0] + dx[1] * dx[1] + dx[2] * dx[2];
    double const reference = dX[0] * dX[0] + dX[1] * dX[1] + dX[2] * dX[2];
    return math::sqrt(current / reference) - 1.0;
}

// Normal stress n . sigma . n along the pair direction d (not normalised: divided by |d|^2 here).
// sigma is the row's stress, with each component (a, b) multiplied by sign(a) sign(b): the
// reflection of a mirror particle's source stress (all signs +1 for an owned particle).
template <class TensorView>
KOKKOS_INLINE_FUNCTION double pairNormalStress(TensorView const& sigma, int row, double const sign[3],
                                               double const d[3])
{
    double s = 0.0;
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
            s += (sign[a] * d[a]) * (sign[b] * d[b]) * sigma(row, a, b);
    return s / (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
}

// Critical stretch from the fracture energy G0 [J/m^2] (see above): dim 2 (plane strain) or 3,
// Young's modulus E, Poisson's ratio nu, kernel support delta = 2h [m].
inline double criticalStretchFromFractureEnergy(int dim, double G0, double E, double nu, double delta)
{
    constexpr double pi = 3.14159265358979323846;
    if (dim == 3)
    {
        double const K = E / (3.0 * (1.0 - 2.0 * nu));
        return std::sqrt(5.0 * G0 / (9.0 * K * delta));
    }
    if (dim == 2)
    {
        double const planeStrainModulus = E / (1.0 - nu * nu);
        return std::sqrt(4.0 * pi * G0 / (9.0 * planeStrainModulus * delta));
    }
    throw std::invalid_argument("tlsph: a critical stretch from a fracture energy needs 2D or 3D (got " +
                                std::to_string(dim) + "D)");
}

// The final stretch s_c of the bilinear law whose bond work equals that of the brittle bond with
// the critical stretch `brittle` (s_0 s_c = s_b^2, see above), for s_0 / s_c = onset in (0, 1].
inline double softenedCriticalStretch(double brittle, double onset)
{
    if (!(onset > 0.0 && onset <= 1.0))
        throw std::invalid_argument("tlsph: the softening onset s_0 / s_c must lie in (0, 1], not " +
                                    std::to_string(onset));
    return brittle / std::sqrt(onset);
}


// Whether the pair segment a-b crosses the cut c-d (2D, x and y): a and b lie on opposite sides
// of the cut's line and a-b passes within the cut's extent (its ends included). A point exactly on
// the cut's line counts as lying on its left (seen from c to d), so a row of particles on the
// line stays joined to the particles on its left and is cut from those on its right, as a
// zero-width notch between two rows would be.
inline bool segmentsCross(double const a[2], double const b[2], double const c[2], double const d[2])
{
    auto side = [](double const p[2], double const q[2], double const r[2])
    { return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]); };
    if ((side(c, d, a) >= 0.0) == (side(c, d, b) >= 0.0))
        return false;
    return side(a, b, c) * side(a, b, d) <= 0.0;
}
} // namespace tlsph
