#pragma once
// A static partition of the reference configuration over ranks, and the halo each part needs
// (the many-rank solver: tlsph/RankParticles.hpp). The total Lagrangian pairs never change, so a
// particle never migrates for the internal forces: the partition and its halo are made once.
//
// Two partitions, both balanced by a weight per particle (its reference pairs: the work of its
// row, so that bodies of different spacing balance too):
// - MortonRanges: contiguous ranges of the particle order, which is a Morton (Z-order) curve over
//   all bodies (tlsph/ParticleBuilder.hpp); a range is a union of octree cells;
// - CoordinateBisection: recursive coordinate bisection (Berger & Bokhari, IEEE Trans. Comput.
//   C-36 (1987) 570): cut the longest extent of the part's bounding box at the weighted median,
//   give each side its share of the ranks, repeat. Every part is a box.
// The halo of a part: every particle its rows reach that another part owns; a mirror particle
// counts as its source (the rank makes the mirror from the source it receives). It is what a
// rank receives each step (positions and velocities, then F, P), so its size against the owned
// particles is the communication per step. `tlsph check --ranks N` prints both partitions of a
// case; docs/validation.md has them for the paper's examples.
#include <tlsph/NeighborList.hpp>

#include <array>
#include <string>
#include <vector>

namespace tlsph
{
enum class PartitionMethod
{
    MortonRanges,
    CoordinateBisection
};

char const* partitionMethodName(PartitionMethod m);

// The part (0 .. parts - 1) of every particle: weight-balanced, deterministic. The first `dim`
// coordinates of X are cut. Throws std::invalid_argument for parts < 1 or more parts than
// particles.
std::vector<int> partitionParticles(std::vector<std::array<double, 3>> const& X, std::vector<double> const& weight,
                                    int parts, int dim, PartitionMethod method);

struct PartHalo
{
    long owned = 0;       // particles
    long halo = 0;        // distinct particles of other parts that the owned rows reach
    long solverHalo = 0;  // the solver's two-layer halo (rankLayout with 2 layers), when counted
    long pairs = 0;       // reference pairs of the owned rows (the self pairs included)
    long remotePairs = 0; // of which reach a halo particle
    double weight = 0.0;  // sum of the owned particles' weights
};

// Each part's halo from a reference list (rows = the owned particles 0 .. n-1, in the order of
// `part`) whose indices >= n are mirror particles of the sources `ghostSource[j - n]`.
// Broken pairs (index -1 - J) still count: a pair that breaks during a run was exchanged before.
std::vector<PartHalo> partHalos(std::vector<int> const& part, int parts, NeighborList<Kokkos::HostSpace> const& list,
                                std::vector<int> const& ghostSource);

// One rank's rows in a many-rank run: the particles it owns (ascending global id), then its halo
// layer by layer, each by owner rank, then global id, and what it exchanges with each neighbour
// rank (local rows, in global-id order on both sides). Made from the partition and the reference
// list of all particles. The first layer is every particle an owned row reaches; with 2 layers,
// also every particle a first-layer row reaches (then the rank can keep the first layer's rows:
// tlsph/SolverRanks.hpp). A rank sends particle j to rank q when j is in q's halo.
struct RankLayout
{
    std::vector<long> gid; // local row -> global id
    LocalIndex numOwned = 0;
    LocalIndex numRows = 0; // owned + the first halo layer
    std::vector<int> neighbourRanks;
    std::vector<std::vector<LocalIndex>> send, receive; // per neighbour rank
};
RankLayout rankLayout(std::vector<int> const& part, int rank, NeighborList<Kokkos::HostSpace> const& list,
                      std::vector<int> const& ghostSource, int layers = 1);

// A table of the parts (one line each up to `maxLines` parts, then the largest and smallest) and
// a summary line: halo particles over owned ones, the largest halo, the imbalance of the weights.
std::string describePartition(std::vector<PartHalo> const& parts, PartitionMethod method, std::size_t maxLines = 16);
} // namespace tlsph
