#pragma once
// The `problem: dynamics` case file as a validated description (see docs/case-format.md); its
// size before anything is built is in CaseSize.hpp, its particles in CaseBuild.hpp, the solver's
// types made from it in CaseSolverTypes.hpp. Every error is a CaseError naming file:line:col, the key, what was
// found and what was expected.
#include "CaseReader.hpp"
#include "TriangleMesh.hpp"

#include <tlsph/BodyModel.hpp>
#include <tlsph/materials/MaterialParameters.hpp>

#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace tlsph
{
using Point3 = std::array<double, 3>;

// A box of reference positions (inclusive), optionally restricted to one body.
struct CaseRegion
{
    bool hasBox = false;
    Point3 lo{-1e308, -1e308, -1e308}, hi{1e308, 1e308, 1e308};
    int body = -1; // -1: any body
    bool contains(Point3 const& X, int b, int dim) const;
};

struct CaseBody
{
    std::string name, where, path;       // path: "bodies[i]"
    std::string spacingWhere, fileWhere; // file:line:col of the `spacing` and `file` keys
    std::string shape;               // box, cylinder, sphere, file, mesh
    Point3 lo{0, 0, 0}, hi{0, 0, 0}; // box
    Point3 center{0, 0, 0};          // cylinder (centre of its base), sphere (centre)
    double radius = 0.0, length = 0.0;
    int axis = 2;     // cylinder axis in 3D
    std::string file; // particle CSV or mesh file (resolved against the case folder)
    // shape: mesh: the surface, read, transformed into the case's frame and checked at parse time
    std::shared_ptr<TriangleMesh const> mesh;
    double spacing = 0.0, hFactor = 1.2, jitter = 0.0;
    Point3 velocity{0, 0, 0};
    MaterialParameters materialParameters;
    BodyModel model;
    int dim = 3;                      // the case's dimension (pair failure relations depend on it)
    std::vector<PreCrack> preCracks; // cuts broken before the first step (body set by solverSettings)
    std::vector<std::string> preCrackWheres; // file:line:col of each cut
};

struct CaseBoundary
{
    std::string name, type, where; // type: fixed, velocity, symmetry, symmetry_plane
    CaseRegion region;
    int axis = -1;         // symmetry_plane: the normal axis
    double position = 0.0; // symmetry_plane: X_axis of the plane [m]
    int mask = 0; // velocity components it prescribes (bit d = component d)
    Point3 velocity{0, 0, 0};
};

struct CaseProbe
{
    std::string name, quantity, where;
    std::string path, keyWhere; // "probes[k]"; file:line:col of its `at` or `region`
    bool atPoint = true;
    Point3 point{0, 0, 0};
    CaseRegion region;
    std::optional<Point3> arrivalFrom; // plot marker: P-wave arrival time from this point
    std::optional<double> expected;    // plot marker: a reference value
};

// Contact between bodies: parsed and validated here, passed on by solverSettings().
struct CaseContact
{
    bool present = false;
    bool enabled = false;
    std::string type = "particle_to_particle";
    double distanceFactor = 1.0; // contact distance as a multiple of the mean particle spacing
    double penaltyFactor = 1.0;  // dimensionless penalty stiffness scale
    double friction = 0.0;       // Coulomb coefficient
    std::vector<std::pair<int, int>> pairs; // body index pairs (empty: every pair)
};

struct CaseOutput
{
    double interval = 0.0;           // particle fields every this much time [s]
    double timeseriesInterval = 0.0; // energies, momentum, probes (0: every step) [s]
    std::vector<std::string> fields;
    bool plot = true;
};

struct CaseCheckpoint
{
    long interval = 0; // steps between checkpoints (0: only at the end)
    int keep = 2;      // how many periodic checkpoints to keep
};

struct DynamicsCase
{
    std::string file, directory, description;
    int dim = 3;
    bool axisymmetric = false; // 2D: (x, y) = (r, z), bodies of revolution, masses per radian
    std::vector<CaseBody> bodies;
    std::vector<CaseBoundary> boundaries;
    std::vector<CaseProbe> probes;
    double endTime = 0.0, cfl = 0.3, dtFloor = 0.0, rampTime = 0.0;
    long maxSteps = 1000000000L;
    Point3 gravity{0, 0, 0};
    std::string gravityWhere; // file:line:col of the `gravity` key
    CaseOutput output;
    CaseCheckpoint checkpoint;
    CaseContact contact;
};

// Parses and validates a `problem: dynamics` case (materials included).
DynamicsCase parseDynamicsCase(CaseNode const& root);

// Output field names (the `output.fields` choices) and probe quantities.
std::vector<std::string> outputFieldNames();
std::vector<std::string> probeQuantityNames();

} // namespace tlsph
