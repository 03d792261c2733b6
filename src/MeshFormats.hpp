#pragma once
// The triangles of a surface file, read by tlsph's own readers of the four formats CAD tools
// export for a closed body: STL (ASCII, or binary when the size is 84 + 50 n bytes), OBJ (`v`
// and `f` lines; polygons fanned, negative indices relative), OFF and PLY (ASCII and both binary
// byte orders; the `vertex` element's x, y, z and the `face` element's index list). The format
// is the file's extension. Every count is checked against the file's size before anything is
// allocated, and every error names the file's line (text) or byte (binary): a mesh from someone
// else is read in bounded time and memory, by code the sanitizers and the fuzzer see.
#include <array>
#include <string>
#include <vector>

namespace tlsph
{
using MeshTriangle = std::array<std::array<double, 3>, 3>;

// At most this many bytes are read (1 GiB).
constexpr double maxMeshFileBytes = 1024.0 * 1024.0 * 1024.0;

// Throws std::runtime_error with the reason ("line 12: a face with vertex 9 of 8", ...).
std::vector<MeshTriangle> readMeshTriangles(std::string const& file);
} // namespace tlsph
