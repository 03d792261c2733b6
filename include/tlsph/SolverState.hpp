#pragma once
// What the solver keeps beyond the particle fields (ParticleSet) and its scalar counters
// (SolverCounters), on the host, owned rows in global-id order: everything else a restart needs
// to continue a run bitwise.
//   pair mask        which reference pairs are broken (failure); each row's pairs in the order
//                    of the reference neighbour list, which the same case builds identically
//   pair integrity   the cohesive pairs' phi in the same order, and the fracture work per
//                    particle (a solver field)
//   hourglass force  the last hourglass force per particle: the hourglass work is integrated
//                    trapezoidally, (f^n + f^n+1) / 2 . v^n+1/2
//   contact          the last contact force, penalty potential and spring stiffness sum per
//                    particle (the contact time-step limit of the next step), the positions at the
//                    last candidate search (the Verlet skin test, and the list rebuilt from them),
//                    and the friction work
#include <cstdint>
#include <string>
#include <vector>

namespace tlsph
{
struct SolverState
{
    struct Field
    {
        std::string name;
        int components = 1;
        std::vector<double> values; // numOwned x components, rows in global-id order
    };
    // The global ids of the rows, ascending: on one rank 0 .. n - 1; from state() on many ranks,
    // the rank's own (the runner merges them into one state in global-id order).
    std::vector<long> gid;
    std::vector<Field> fields;
    std::vector<long> rowLength;        // reference pairs of each particle (global-id order)
    std::vector<std::uint8_t> pairMask; // 1 intact, 0 broken: the rows' masks in global-id order
    // The pairs' integrity phi in the pair mask's order (cohesive bodies; empty without).
    std::vector<double> pairIntegrity;
    long brokenPairs = 0;
    double frictionWork = 0.0;
    bool contactSearched = false; // a contact candidate list exists (built at the saved positions)
};
} // namespace tlsph
