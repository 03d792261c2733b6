#pragma once
// A static partition of the reference configuration over ranks, and the halo each part needs
// (the many-rank solver: tlsph/RankParticles.hpp). The total Lagrangian pairs never change, so a
// particle never migrates for the internal forces: the partition and its halo are made once.
//
// Two partitions, both balanced by a weight per particle (the work of its row: its reference
// pairs, or before any list exists its body's pairs per particle, so that bodies of different
// spacing balance too):
// - MortonRanges: contiguous ranges of the Morton (Z-order) curve over the particles' bounding
//   box (tlsph/SpaceFillingCurve.hpp), all bodies on one curve; a range is a union of octree cells;
// - CoordinateBisection: recursive coordinate bisection (Berger & Bokhari, IEEE Trans. Comput.
//   C-36 (1987) 570): cut the longest extent of the part's bounding box at the weighted median,
//   give each side its share of the ranks, repeat. Every part is a box (BisectionTree).
// The halo of a part: every particle its rows reach that another part owns; a mirror particle
// counts as its source (the rank makes the mirror from the source it receives). It is what a
// rank receives each step (positions and velocities, then F, P), so its size against the owned
// particles is the communication per step. `tlsph check --ranks N` prints both partitions of a
// case; docs/validation.md has them for the paper's examples.
#include <tlsph/NeighborList.hpp>
#include <tlsph/Types.hpp>

#include <array>
#include <functional>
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
// coordinates of X are cut; the bisection splits a lattice plane by global id (`gid`; without
// it, the index in X), as a run does (bisectionTree). Throws std::invalid_argument for parts < 1
// or more parts than particles.
std::vector<int> partitionParticles(std::vector<std::array<double, 3>> const& X, std::vector<double> const& weight,
                                    int parts, int dim, PartitionMethod method,
                                    std::vector<GlobalId> const& gid = {});

// A recursive coordinate bisection as the cuts that make it. Every rank holds all the cuts (a few
// per rank), so the part of a point follows from its reference position and global id alone,
// and a part's box is known without its particles: a rank builds only its own particles and
// those near its box (tlsph/RankParticles.hpp, the runner's CaseParticles).
// A point is on the left of a cut when its coordinate along the cut's axis is below the cut's
// value, or equal to it with a global id below the cut's gidBound (lattice planes hold many equal
// coordinates: the id splits a plane, so that the parts balance to one particle).
class BisectionTree
{
  public:
    struct Node
    {
        int firstPart = 0, parts = 1;
        int axis = -1; // -1: a leaf (one part)
        double value = 0.0;
        GlobalId gidBound = 0;
        int left = -1, right = -1; // child nodes
    };
    std::vector<Node> nodes; // nodes[0]: the root

    int parts() const { return nodes.empty() ? 0 : nodes[0].parts; }
    int partOf(std::array<double, 3> const& X, GlobalId gid) const;
    // The part's box, closed (points on a cut's plane may be on either side); unbounded where no
    // cut bounds it.
    std::array<std::array<double, 3>, 2> box(int part) const;
    // The distance from X to the part's box in the first `dim` coordinates (0 inside).
    double distanceTo(int part, std::array<double, 3> const& X, int dim) const;
};

// Sums and maxima, element by element and in place, over every process that holds some of the
// points (empty: this process holds them all).
struct PointReductions
{
    std::function<void(std::vector<double>&)> sum, max;
};

// The bisection of the points (each with its global id and weight; the points of all processes
// together, each point on one process) into `parts` parts: at each level the longest extent of
// a part's bounding box (the lowest axis on a tie) is cut where the weight on the left comes
// nearest the left parts' share (the smaller side on a tie), found by bisecting the coordinate
// and then the global id over the processes' sums. The result is the same on any number of
// processes for weights that are whole numbers (their sums are exact). Throws
// std::invalid_argument when a part would be empty.
BisectionTree bisectionTree(std::vector<std::array<double, 3>> const& X, std::vector<GlobalId> const& gid,
                            std::vector<double> const& weight, int parts, int dim,
                            PointReductions const& reduce = {});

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
