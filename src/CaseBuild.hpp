#pragma once
// The particles of a case: every rank makes every particle in global-id order and keeps its own,
// with the checks that need the particles.
#include "CaseModel.hpp"
#include "MemoryLimit.hpp"
#include "RunRanks.hpp"

#include <tlsph/ParticleBuilder.hpp>

#include <functional>
#include <vector>

namespace tlsph
{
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
} // namespace tlsph
