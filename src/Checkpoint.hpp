#pragma once
// Checkpoints: the full state of a run in one HDF5 file - every ParticleSet field (rows in
// global-id order), the solver's counters and its own state (tlsph/SolverState.hpp: broken pairs,
// last hourglass force, contact state), the runner's scalars and the case's physics fingerprint
// (CasePhysics.hpp). Every dataset and the scalars carry a 64-bit FNV-1a checksum, verified on
// read: a dataset's is the FNV-1a of the FNV-1a of each unit of fileUnitRows rows (RunRanks.hpp),
// the same whichever ranks wrote the units. Written to "<file>.tmp", flushed to disk and renamed,
// so that a file with the final name is always complete; a failed write removes the temporary
// file.
//
// On many ranks every rank writes and reads its block of the rows (RunRanks::block), through
// parallel HDF5; the scalars are the same on every rank.
#include "OutputFields.hpp"
#include "RunRanks.hpp"

#include <tlsph/Solver.hpp>

#include <map>
#include <string>
#include <vector>

namespace tlsph
{
struct Checkpoint
{
    // The rows of the file that `particles` and `solver` hold: on one rank every row (a
    // default, total 0, means every row of `particles`); on many, the rank's block.
    Rows rows;
    HostParticles particles;
    SolverCounters counters;
    SolverState solver;
    std::map<std::string, double> extras; // the runner's own scalars (energy reference, ...)
    std::string caseFile;
    std::string physics; // the case's physics fingerprint (CasePhysics.hpp)
};

// Collective on many ranks: every rank passes its block.
void writeCheckpoint(std::string const& path, Checkpoint const& c, RunRanks const& ranks = RunRanks(true));
// Seals a checkpoint file again after a deliberate edit of its HDF5 content (tests of the checks
// behind the seal; a repair tool): its first 512 bytes get the checksum of the rest.
void sealCheckpoint(std::string const& path);
// Reads and checks a checkpoint: its seal first (the FNV-1a of its bytes in its first 512, checked
// before HDF5 parses the file), then format, completeness, checksums, finite and non-negative
// time, step and time step; throws std::runtime_error naming the file and what is wrong. On many
// ranks (collective): each rank its block (RunRanks::block), the same verdict on every rank.
Checkpoint readCheckpoint(std::string const& path, RunRanks const& ranks = RunRanks(true));
// The newest complete checkpoint_<step>.h5 in `dir` that reads back ("" if none), among the
// names only tlsph writes (OutputManifest.hpp: stepInName); tlsph's ".tmp" files (a write that
// was interrupted) and damaged files are skipped, and listed in `skipped`.
std::string latestCheckpoint(std::string const& dir, std::vector<std::string>* skipped = nullptr,
                             RunRanks const& ranks = RunRanks(true));
std::string checkpointName(long step);
} // namespace tlsph
