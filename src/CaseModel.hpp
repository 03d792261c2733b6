#pragma once
// The `problem: dynamics` case file as a validated description (see docs/case-format.md), and
// the particles it builds. Every error is a CaseError naming file:line:col, the key, what was
// found and what was expected.
#include "CaseReader.hpp"
#include "MemoryLimit.hpp"
#include "RunRanks.hpp"
#include "TriangleMesh.hpp"

#include <tlsph/BodyModel.hpp>
#include <tlsph/ParticleBuilder.hpp>
#include <tlsph/SolverSettings.hpp>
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

// What a body will cost, estimated from its shape and spacing (a CSV: its rows) before anything
// is allocated. Computed in double: no count can overflow.
struct BodySize
{
    double latticePoints = 0.0;    // points built: the lattice (the bounding box of a cylinder or
                                   // sphere, cut afterwards), or the rows of a particle file
    double particles = 0.0;        // particles the body keeps
    double pairsPerParticle = 0.0; // reference neighbours of an inner lattice particle, self too
    double bytesPerParticle = 0.0;
    double fillBytes = 0.0; // a mesh body's fill, before any particle exists (MeshFill.hpp)
    std::string shape; // for messages: "a box of 1 x 0.5 m at spacing 0.001 m"
};
BodySize estimateBodySize(CaseBody const& b, int dim);
// The memory model behind BodySize for a built case: particles (mirror particles included) and
// reference pairs [bytes].
double estimatedSolverBytes(double particles, double pairs);

// Refuses a case whose bodies need more particles or particle pairs than the 32-bit indices
// address, or more memory than `limit`; the error names the largest body's `spacing` line (a
// particle file: its `file` line).
// `ranks`: the number of processes that share the particles (the limit is each one's).
void checkCaseSize(DynamicsCase const& c, MemoryLimit const& limit, int ranks = 1);

// Which of a case's particles this process holds, by reference position and global id (empty:
// every one). The others are made in the same order, counted and checked, and dropped.
using ParticleKeep = std::function<bool(Point3 const&, GlobalId)>;

// The particles a probe reads, found while the case's particles are made (on every rank, whatever
// it keeps).
struct ProbeSelection
{
    GlobalId nearest = -1;     // a probe `at` a point: its nearest particle
    double distance2 = 1e308;  // its squared distance
    Point3 nearestX{0, 0, 0};  // and its reference position
    double nearestH = 0.0;     // and smoothing length
    long count = 0;            // a probe over a region: its particles
    int firstBody = -1;        // the body of the nearest particle, or of the region's first one
    // Whether the probe reads the particle at X of body b with id gid.
    bool holds(CaseProbe const& p, Point3 const& X, int b, GlobalId gid, int dim) const;
};

struct CaseParticles
{
    ParticleBuilder particles;          // the ones this process keeps, in global-id order
    GlobalId total = 0;                 // all of the case's particles
    std::vector<ProbeSelection> probes; // one per probe of the case
};

// Checks the size (checkCaseSize, the memory shared by `ranks`), fills the bodies with particles
// (insertion order = global id), applies the boundary conditions to the kept ones, and checks for
// empty bodies, empty boundary regions, particles on the wrong side of a symmetry plane and
// probes without particles. Every rank makes every particle (a lattice body streams: nothing
// but the kept particles is stored), so every rank finds the same error without a message.
CaseParticles buildCaseParticles(DynamicsCase const& c, MemoryLimit const& limit = memoryLimit(),
                                 ParticleKeep const& keep = {}, int ranks = 1);

// The checks that need a particle's neighbours: overlapping bodies, particle files with
// duplicated or isolated points; made for the particles `owned` marks (pb: those and every
// particle within neighbourCheckReach of them, and within half a spacing of another body's
// particles). On many ranks every rank throws the same error (the first by global id or line).
void checkParticleNeighbours(DynamicsCase const& c, ParticleBuilder const& pb, std::vector<char> const& owned,
                             RunRanks const& ranks);
// How far around its own particles a rank needs the others for checkParticleNeighbours [m].
double neighbourCheckReach(DynamicsCase const& c);

// Every particle of the case, checked (buildCaseParticles and checkParticleNeighbours on one
// process), with the probes' particles; buildParticles: its particles.
CaseParticles buildWholeCase(DynamicsCase const& c, MemoryLimit const& limit = memoryLimit());
ParticleBuilder buildParticles(DynamicsCase const& c, MemoryLimit const& limit = memoryLimit());

SolverSettings solverSettings(DynamicsCase const& c);
std::vector<BodyModel> bodyModels(DynamicsCase const& c);

// Output field names (the `output.fields` choices) and probe quantities.
std::vector<std::string> outputFieldNames();
std::vector<std::string> probeQuantityNames();

} // namespace tlsph
