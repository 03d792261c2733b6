#pragma once
// Particle fields per output step: one HDF5 file per step (attributes time and step; datasets
// named by field, rows in global-id order, `gid` written beside them) and an XDMF index,
// particles.xdmf, that ParaView opens directly (a temporal collection of polyvertex grids).
// On many ranks every rank writes its block of the rows (RunRanks::block) of each frame through
// parallel HDF5, and rank 0 the index. Each file is listed in the folder's manifest
// (OutputManifest.hpp) once complete; the index lists only frames the manifest lists.
#include "OutputFields.hpp"
#include "OutputManifest.hpp"
#include "RunRanks.hpp"

#include <string>
#include <vector>

namespace tlsph
{
struct ParticleFrame
{
    long step = 0;
    double time = 0.0;
    std::string file; // name inside the output folder
};

class ParticleOutput
{
  public:
    // The frames go into the manifest's folder (rank 0 lists them; the manifest outlives this).
    ParticleOutput(OutputManifest& manifest, std::vector<std::string> fields);

    // Writes particles_<step>.h5 and rewrites particles.xdmf: every row, from one process.
    void write(HostParticles const& p, long step, double time);
    // The same from every rank (collective), each with its block `rows` (`block`: those rows).
    void write(HostParticles const& block, Rows rows, long step, double time, RunRanks const& ranks);
    // Restart in the same folder: keeps the listed frames up to `step`, deletes the later ones
    // and tlsph's interrupted frame writes (rank 0's work on many ranks: the list of frames is
    // rank 0's).
    void adoptExisting(long step);
    std::vector<ParticleFrame> const& frames() const { return frames_; }

  private:
    void writeIndex() const;
    OutputManifest& manifest_;
    std::string dir_;
    std::vector<std::string> fields_;
    std::vector<ParticleFrame> frames_;
    long numParticles_ = 0;
};
} // namespace tlsph
