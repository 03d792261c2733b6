#pragma once
// Filling a closed triangle mesh with particles: the points of the cubic lattice over the mesh's
// bounding box (tlsph::latticeBox: cell centres lo + (k + 1/2) dx, the lattice `shape: box` uses)
// that lie inside the surface.
//
// Inside or outside is decided line by line: one ray along +x per lattice line (y_j, z_k) is
// intersected with every triangle whose projection onto the y-z plane can contain the line, and a
// point is inside when an odd number of crossings lies before it (even-odd rule). A ray through
// an edge or a vertex shared by several triangles is the delicate case (a cube's faces split along
// their diagonals put whole lattice lines on edges): each triangle's edge functions are evaluated
// on its edges in one canonical direction (lower vertex index first), so that two triangles
// sharing an edge compute exactly opposite values, and a point on an edge is given to one side by
// a fixed tie rule (the rasterisation "top-left" rule; Woop, Benthin & Wald 2013, "Watertight
// ray/triangle intersection", JCGT 2(1)). So every crossing of the surface is counted once, and a
// ray that grazes a silhouette edge counts zero or two crossings. One ray per lattice line instead
// of one per point makes the fill cost O(lines x triangles per line + points).
#include "TriangleMesh.hpp"

#include <array>
#include <functional>
#include <vector>

namespace tlsph
{
struct MeshFillStatistics
{
    long latticePoints = 0, inside = 0, lines = 0;
    double seconds = 0.0;
};

// The lattice points (spacing dx, jittered by up to jitter * dx as latticeBox does, classified by
// their unjittered cell centres) inside the closed mesh, in lattice order: visit(point) for each,
// none stored (a body of any size streams through; the memory is the rays' crossings).
void forEachMeshPoint(TriangleMesh const& mesh, double dx, double jitter, unsigned seed,
                      std::function<void(std::array<double, 3> const&)> const& visit,
                      MeshFillStatistics* stats = nullptr);
// The same points in a vector.
std::vector<std::array<double, 3>> fillMesh(TriangleMesh const& mesh, double dx, double jitter,
                                            unsigned seed, MeshFillStatistics* stats = nullptr);
} // namespace tlsph
