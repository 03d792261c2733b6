#pragma once
// What a user sets for a run: the solver's settings and the plain types they hold (contact pairs,
// symmetry planes, pre-cracks, the pair-gradient source). No Kokkos: the case layer builds these
// without the solver's headers.
#include <utility>
#include <vector>

namespace tlsph
{
// A symmetry plane, X_axis = position, by mirror ghosts (tlsph/MirrorGhosts.hpp).
struct SymmetryPlane
{
    int axis = 0;          // 0, 1, 2: the plane's normal is x, y or z
    double position = 0.0; // [m] the plane is X_axis = position
};

// A pre-crack: the straight cut from `from` to `to` (reference x, y) in one body; in 3D the cut
// is the plane through that segment parallel to z (a notch through the thickness). Every
// reference pair of that body whose segment X_I X_J crosses the cut (in 3D: whose projection on
// the x-y plane crosses the segment) is broken before the first step (a notch of zero width:
// both faces keep their material).
struct PreCrack
{
    int body = 0;
    double from[2] = {0.0, 0.0};
    double to[2] = {0.0, 0.0};
};

// Contact between bodies (tlsph/Contact.hpp): which pairs, friction, penalty stiffness, search skin.
struct ContactSettings
{
    std::vector<std::pair<int, int>> pairs; // body pairs in contact (order does not matter)
    bool all = false;                       // every pair of distinct bodies
    double friction = 0.0;                  // Coulomb coefficient mu
    double stiffnessScale = 1.0;            // s in k = s M d_c^(dim-2)
    double skin = -1.0; // [m] Verlet skin; 0: search every step; < 0: d_c,min / 4
    bool enabled() const { return all || !pairs.empty(); }
};

// Where the total Lagrangian loops get the kernel slope of each pair (tlsph/PairGradient.hpp).
enum class PairGradientSource
{
    Automatic, // stored where the step runs on the host, recomputed on a GPU (perf/LOG.md)
    Recomputed,
    Stored
};

struct SolverSettings
{
    int dim = 3;
    double cfl = 0.3;
    double dtFloor = 0.0;      // stop when the step falls below this [s] (0: 1e-6 of the first)
    double rampTime = 0.0;     // prescribed velocities ramp linearly over this time [s]
    double bodyForce[3] = {0.0, 0.0, 0.0}; // acceleration [m/s^2], e.g. gravity
    double fixedDt = 0.0;      // > 0: use this step instead of the CFL step (tests)
    ContactSettings contact;   // contact between bodies (tlsph/Contact.hpp); off by default
    // Symmetry planes by mirror ghosts (tlsph/MirrorGhosts.hpp); total Lagrangian bodies only.
    std::vector<SymmetryPlane> symmetryPlanes;
    // 2D only: the bodies are solids of revolution about the axis x = 0, (x, y) = (r, z), with
    // masses per radian (tlsph/step/Axisymmetric.hpp); the axis becomes a mirror plane (added by
    // the solver: no plane normal to x may be given), every particle must lie at x > 0.
    bool axisymmetric = false;
    // Cuts whose crossing reference pairs are broken before the first step (2D; total Lagrangian).
    std::vector<PreCrack> preCracks;
    // How the total Lagrangian loops get the kernel of g_IJ (tlsph/PairGradient.hpp). Automatic:
    // its slope stored per pair on the host (8 bytes a pair; measured 2.3-2.9x faster per step than
    // recomputing it on a CPU), recomputed on a GPU (the index alone per pair: compute is cheaper
    // than bandwidth there).
    PairGradientSource pairGradient = PairGradientSource::Automatic;
    // The reference list's layout (tlsph/NeighborList.hpp, PairRows): rows in slices of this
    // many (1: compressed rows). 0: automatic, 1 on the host (a thread walks a row; the CSR
    // layout streams it), 32 on a GPU (a warp reads its rows' k-th pairs in one transaction).
    int pairSliceWidth = 0;
    // The kinematics' and the variational force's pair sums on 4-wide vectors over the components
    // on the host (3D, stored kernel, compressed rows: tlsph/step/PackedPairSums.hpp). The same
    // sums to round-off; false gives the portable scalar loops, whose runs match the sliced
    // layout's bit for bit.
    bool packedPairSums = true;
    // Fenced timings of each phase in timers() (off: the step never waits for a phase).
    bool timePhases = false;
};

// The mirror planes of a problem: its symmetry planes, and the axis x = 0 of an axisymmetric one.
inline std::vector<SymmetryPlane> mirrorPlanes(SolverSettings const& s)
{
    std::vector<SymmetryPlane> planes = s.symmetryPlanes;
    if (s.axisymmetric)
        planes.push_back({0, 0.0});
    return planes;
}
} // namespace tlsph
