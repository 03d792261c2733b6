#pragma once
// Whether a closed surface crosses itself. Two overlapping parts exported as one file without a
// Boolean union (a common CAD slip) pass every edge check, and an inside test by ray parity then
// fills their overlap as a hole. The triangles are binned in a uniform grid; each pair that shares
// a cell and no edge is tested for an edge of one piercing the other, with orientation signs
// (Moeller, "A fast triangle-triangle intersection test", J. Graphics Tools 2 (1997), in the
// signed-volume form of Guigue and Devillers, J. Graphics Tools 8 (2003)). Touching within 1e-12
// of the pair's size and coplanar overlaps are not counted.
#include "TriangleMesh.hpp"

#include <array>

namespace tlsph
{
struct MeshSelfIntersection
{
    long crossingPairs = 0;            // pairs of triangles that pierce each other
    std::array<double, 3> first{};     // where the first pair found crosses
    double work = 0.0;                 // the triangle registrations and pair tests it took
    bool tooCostly = false;            // no grid kept the work under the budget: not checked
};

// maxWork bounds registrations of triangles in grid cells plus pair tests (a surface of a few
// huge triangles among many small ones may need more than any grid allows); the registrations
// alone stay within 32 per triangle and 10^6 more, so the check's memory is of the mesh's order.
MeshSelfIntersection meshSelfIntersection(TriangleMesh const& mesh, double maxWork = 1e9);
} // namespace tlsph
