#pragma once
// A case's particles on one rank of a many-rank run, built without any rank holding them all
// (the runner: CaseRun.cpp; the solver's part of it: tlsph/RankParticles.hpp).
//
// Every rank makes the case's particles three times, in the same order (lattice bodies stream; a
// particle file is read through), and keeps:
// 1. every size-th particle by global id: together the ranks hold each particle once, and cut
//    them by recursive coordinate bisection with sums over the ranks (tlsph::bisectionTree),
//    weighing each by its body's pairs per particle, so that every rank knows every part's box;
// 2. the particles within the solver's two halo layers (4 h) of its first box: the reference
//    rows of the particles it owns there give their pairs, and the ranks cut again by those (the
//    work of each row, surfaces and mirror planes included: the cut `tlsph check --ranks` prints);
// 3. the particles of its part and every one within 4 h of its box: what it needs for its rows,
//    its halo and the checks that look at neighbours (overlapping bodies, a particle file's
//    repeated or stray rows), which each rank makes for its own particles and agrees on with the
//    others.
// A rank holds about 1/size of the particles in the first pass and a part with a 4 h layer in
// the others.
#include "CaseModel.hpp"
#include "CaseBuild.hpp"
#include "RunRanks.hpp"

#include <tlsph/Decomposition.hpp>
#include <tlsph/ParticleSet.hpp>

#include <Kokkos_Core.hpp>

#include <vector>

namespace tlsph
{
// The first cut's weight of a particle: the reference pairs of an inner particle of its body
// (the lattice count at its body's h / dx, a whole number, so that the sums are the same in any
// order). Bodies of other spacings or h balance by their pairs, not by their particle count.
double partitionWeight(DynamicsCase const& c, int body);

// The first cut of the case's particles over `parts` ranks (partitionWeight), from every particle
// or from each rank's share (`reduce` over the ranks): the same cuts.
BisectionTree caseBisection(DynamicsCase const& c, ParticleBuilder const& pb, int parts,
                            PointReductions const& reduce = {});

struct RankCaseParticles
{
    ParticleSet<Kokkos::HostSpace> particles; // this rank's and those near its box, owned, in the
                                              // problem's order (its OrderingGrid)
    std::vector<int> part;                    // the rank of each
    BisectionTree cuts;                       // every rank's part
    std::vector<ProbeSelection> probes;       // of the whole case
    GlobalId total = 0;                       // particles of the whole case
    long mostHeld = 0;                        // the most particles this rank held at once
};

// Collective over the ranks; a case error is thrown on every rank (the same message).
RankCaseParticles rankCaseParticles(DynamicsCase const& c, MemoryLimit const& limit,
                                    RunRanks const& ranks);
} // namespace tlsph
