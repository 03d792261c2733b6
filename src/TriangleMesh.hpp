#pragma once
// Closed triangle surfaces from CAD files, for bodies of `shape: mesh`: read by tlsph's own
// readers (MeshFormats.hpp: STL, OBJ, PLY, OFF), welded into one indexed mesh (corners at the
// same position become one vertex, whatever normals or texture coordinates the file gives them),
// transformed into the case's frame, and checked: a body needs a closed, consistently oriented,
// two-manifold surface with a volume.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace tlsph
{
struct TriangleMesh
{
    std::vector<std::array<double, 3>> vertices;
    std::vector<std::array<std::size_t, 3>> triangles;
};

// Reads the file's triangles into one welded mesh; throws std::runtime_error with the reader's
// reason when the file cannot be read or holds no triangles.
TriangleMesh readTriangleMesh(std::string const& file);

// x' = R (scale x) + translate, R = Rz Ry Rx: rotations by rotateDegrees about x, then y, then z.
struct MeshTransform
{
    double scale = 1.0;
    std::array<double, 3> rotateDegrees{0.0, 0.0, 0.0};
    std::array<double, 3> translate{0.0, 0.0, 0.0};
};
void transformMesh(TriangleMesh& mesh, MeshTransform const& t);

// What makes a mesh unusable as a body's surface, with the first place of each defect.
struct MeshDefects
{
    long openEdges = 0;         // edges of one triangle only (a hole)
    long misorientedEdges = 0;  // edges two triangles traverse in the same direction
    long nonManifoldEdges = 0;  // edges of more than two triangles
    long degenerateTriangles = 0;
    std::array<double, 3> firstOpen{}, firstMisoriented{}, firstNonManifold{};
    bool ok() const
    {
        return openEdges == 0 && misorientedEdges == 0 && nonManifoldEdges == 0;
    }
    std::string describe() const; // one line: counts and the first place of each defect
};
MeshDefects meshDefects(TriangleMesh const& mesh);

// Enclosed volume by the divergence theorem (positive for outward normals) [unit^3].
double meshVolume(TriangleMesh const& mesh);
void meshBounds(TriangleMesh const& mesh, std::array<double, 3>& lo, std::array<double, 3>& hi);
} // namespace tlsph
