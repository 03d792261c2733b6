#include "TriangleMesh.hpp"

#include "MeshFormats.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <stdexcept>
#include <unordered_map>

namespace tlsph
{
namespace
{
struct PositionHash
{
    std::size_t operator()(std::array<double, 3> const& p) const
    {
        std::uint64_t h = 1469598103934665603ull;
        for (double v : p)
        {
            std::uint64_t b;
            std::memcpy(&b, &v, 8);
            h = (h ^ b) * 1099511628211ull;
        }
        return std::size_t(h);
    }
};
} // namespace

TriangleMesh readTriangleMesh(std::string const& file)
{
    TriangleMesh mesh;
    std::unordered_map<std::array<double, 3>, std::size_t, PositionHash> index;
    for (auto const& t : readMeshTriangles(file))
    {
        std::array<std::size_t, 3> corners;
        for (int c = 0; c < 3; ++c)
        {
            auto const [it, added] = index.emplace(t[std::size_t(c)], mesh.vertices.size());
            if (added)
                mesh.vertices.push_back(t[std::size_t(c)]);
            corners[std::size_t(c)] = it->second;
        }
        mesh.triangles.push_back(corners);
    }
    if (mesh.triangles.empty())
        throw std::runtime_error("holds no triangles");
    return mesh;
}

void transformMesh(TriangleMesh& mesh, MeshTransform const& t)
{
    double const pi = 3.14159265358979323846;
    double R[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int axis = 0; axis < 3; ++axis)
    {
        double const a = t.rotateDegrees[axis] * pi / 180.0, c = std::cos(a), s = std::sin(a);
        double Q[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        int const u = (axis + 1) % 3, v = (axis + 2) % 3;
        Q[u][u] = c;
        Q[u][v] = -s;
        Q[v][u] = s;
        Q[v][v] = c;
        double next[3][3];
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
            {
                next[i][j] = 0.0;
                for (int k = 0; k < 3; ++k)
                    next[i][j] += Q[i][k] * R[k][j];
            }
        std::memcpy(R, next, sizeof R);
    }
    for (auto& p : mesh.vertices)
    {
        std::array<double, 3> q{};
        for (int i = 0; i < 3; ++i)
        {
            for (int j = 0; j < 3; ++j)
                q[i] += R[i][j] * t.scale * p[j];
            q[i] += t.translate[i];
        }
        p = q;
    }
}

MeshDefects meshDefects(TriangleMesh const& mesh)
{
    // Each undirected edge: how often it is traversed a -> b (a < b) and b -> a.
    std::map<std::pair<std::size_t, std::size_t>, std::array<int, 2>> uses;
    MeshDefects d;
    for (auto const& t : mesh.triangles)
    {
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
        {
            ++d.degenerateTriangles;
            continue;
        }
        for (int k = 0; k < 3; ++k)
        {
            std::size_t const a = t[k], b = t[(k + 1) % 3];
            auto& u = uses[{std::min(a, b), std::max(a, b)}];
            ++u[a < b ? 0 : 1];
        }
    }
    auto midpoint = [&](std::pair<std::size_t, std::size_t> const& e)
    {
        std::array<double, 3> m{};
        for (int i = 0; i < 3; ++i)
            m[i] = 0.5 * (mesh.vertices[e.first][i] + mesh.vertices[e.second][i]);
        return m;
    };
    for (auto const& [edge, u] : uses)
    {
        int const total = u[0] + u[1];
        if (total == 1)
        {
            if (d.openEdges++ == 0)
                d.firstOpen = midpoint(edge);
        }
        else if (total > 2)
        {
            if (d.nonManifoldEdges++ == 0)
                d.firstNonManifold = midpoint(edge);
        }
        else if (u[0] != 1) // two uses in the same direction
        {
            if (d.misorientedEdges++ == 0)
                d.firstMisoriented = midpoint(edge);
        }
    }
    return d;
}

std::string MeshDefects::describe() const
{
    auto at = [](std::array<double, 3> const& p)
    { return fmt::format("({:.6g}, {:.6g}, {:.6g})", p[0], p[1], p[2]); };
    std::string s;
    if (openEdges > 0)
        s += fmt::format("{} open edge(s), the first at {} (the surface has a hole)", openEdges,
                         at(firstOpen));
    if (misorientedEdges > 0)
        s += fmt::format("{}{} edge(s) where two triangles have opposite normals, the first at {}",
                         s.empty() ? "" : "; ", misorientedEdges, at(firstMisoriented));
    if (nonManifoldEdges > 0)
        s += fmt::format("{}{} edge(s) shared by more than two triangles, the first at {}",
                         s.empty() ? "" : "; ", nonManifoldEdges, at(firstNonManifold));
    return s;
}

double meshVolume(TriangleMesh const& mesh)
{
    double v = 0.0;
    for (auto const& t : mesh.triangles)
    {
        auto const& a = mesh.vertices[t[0]];
        auto const& b = mesh.vertices[t[1]];
        auto const& c = mesh.vertices[t[2]];
        v += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
             a[2] * (b[0] * c[1] - b[1] * c[0]);
    }
    return v / 6.0;
}

void meshBounds(TriangleMesh const& mesh, std::array<double, 3>& lo, std::array<double, 3>& hi)
{
    lo = {1e308, 1e308, 1e308};
    hi = {-1e308, -1e308, -1e308};
    for (auto const& p : mesh.vertices)
        for (int i = 0; i < 3; ++i)
        {
            lo[i] = std::min(lo[i], p[i]);
            hi[i] = std::max(hi[i], p[i]);
        }
}
} // namespace tlsph
