#pragma once
// What a case will cost before anything is allocated, and the refusal of one that does not fit.
#include "CaseModel.hpp"
#include "MemoryLimit.hpp"

#include <tlsph/solver/SolverBytes.hpp>

#include <string>

namespace tlsph
{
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
BodySize estimateBodySize(DynamicsCase const& c, std::size_t body);
// The memory model behind BodySize: what a run of this case allocates per particle and per
// reference pair, the solver's arrays (tlsph/solver/SolverBytes.hpp, for the run's memory space)
// and the runner's host copies.
SolverBytes runBytes(DynamicsCase const& c);
// Of which the runner's host copies per particle: the particle fields' gid-ordered copy of an
// output frame or checkpoint, and the ParticleBuilder.
double hostCopyBytesPerParticle(int dim);

// Refuses a case whose bodies need more particles or particle pairs than the 32-bit indices
// address, or more memory than `limit`; the error names the largest body's `spacing` line (a
// particle file: its `file` line).
// `ranks`: the number of processes that share the particles (the limit is each one's).
void checkCaseSize(DynamicsCase const& c, MemoryLimit const& limit, int ranks = 1);
} // namespace tlsph
