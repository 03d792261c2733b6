#include "TriangleMesh.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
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

namespace
{
[[noreturn]] void badHeader(std::string const& what)
{
    throw std::runtime_error(what);
}

// The least number of bytes of the PLY body the header announces: every element's count times
// the least bytes of one (a scalar's size, or a list's count; "0 " per value in ASCII).
void checkPlyHeader(std::string const& head, double fileBytes)
{
    std::istringstream in(head);
    std::string line;
    bool ascii = true, ended = false;
    double least = 0.0, count = 0.0, each = 0.0, headerBytes = 0.0;
    auto const sizeOf = [](std::string const& t) -> double
    {
        for (auto const& [name, bytes] : std::vector<std::pair<std::string, double>>{
                 {"char", 1}, {"uchar", 1}, {"int8", 1}, {"uint8", 1}, {"short", 2}, {"ushort", 2}, {"int16", 2},
                 {"uint16", 2}, {"int", 4}, {"uint", 4}, {"int32", 4}, {"uint32", 4}, {"float", 4}, {"float32", 4},
                 {"double", 8}, {"float64", 8}})
            if (t == name)
                return bytes;
        return 1.0;
    };
    while (!ended && std::getline(in, line))
    {
        headerBytes += double(line.size()) + 1.0;
        std::istringstream words(line);
        std::string key;
        words >> key;
        if (key == "format")
        {
            std::string f;
            words >> f;
            ascii = f == "ascii";
        }
        else if (key == "element" || key == "end_header")
        {
            least += count * std::max(each, 1.0);
            count = 0.0;
            each = 0.0;
            if (key == "end_header")
                ended = true;
            else
            {
                std::string name, n;
                words >> name >> n;
                char* end = nullptr;
                count = std::strtod(n.c_str(), &end);
                if (n.empty() || *end != '\0' || !(count >= 0.0))
                    badHeader(fmt::format("has a PLY element '{}' with the count '{}'", name, n));
            }
        }
        else if (key == "property")
        {
            std::string type;
            words >> type;
            if (type == "list")
            {
                std::string countType;
                words >> countType;
                each += ascii ? 2.0 : sizeOf(countType);
            }
            else
                each += ascii ? 2.0 : sizeOf(type);
        }
    }
    if (!ended)
        return; // no header Assimp could take either: it refuses the file
    if (headerBytes + least > fileBytes)
        badHeader(fmt::format("has a PLY header that announces at least {:.4g} bytes of data, in a file of {:.0f} bytes",
                              least, fileBytes));
}

// OFF: "OFF", then "vertices faces edges"; each vertex at least "0 0 0\n", each face "3 0 1 2\n".
void checkOffHeader(std::string const& head, double fileBytes)
{
    std::istringstream in(head);
    std::string line;
    while (std::getline(in, line))
    {
        auto const first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#')
            continue;
        std::string const body = line.substr(first);
        if (body.rfind("OFF", 0) == 0 && body.find_first_of("0123456789") == std::string::npos)
            continue; // the keyword alone on its line
        std::istringstream words(body.rfind("OFF", 0) == 0 ? body.substr(3) : body);
        double vertices = 0.0, faces = 0.0;
        if (!(words >> vertices >> faces) || !(vertices >= 0.0 && faces >= 0.0))
            return; // Assimp refuses it
        if (6.0 * vertices + 8.0 * faces > fileBytes)
            badHeader(fmt::format("has an OFF header that announces {:.4g} vertices and {:.4g} faces, at least "
                                  "{:.4g} bytes, in a file of {:.0f} bytes",
                                  vertices, faces, 6.0 * vertices + 8.0 * faces, fileBytes));
        return;
    }
}

void checkMeshFile(std::string const& file)
{
    std::string ext = std::filesystem::path(file).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (ext != ".stl" && ext != ".obj" && ext != ".ply" && ext != ".off")
        badHeader("is not named .stl, .obj, .ply or .off (the formats tlsph reads)");
    std::error_code ec;
    double const bytes = double(std::filesystem::file_size(file, ec));
    if (ec)
        badHeader("cannot be read: " + ec.message());
    if (bytes > maxMeshFileBytes)
        badHeader(fmt::format("has {:.0f} bytes, more than the {:.0f} a mesh file may have", bytes, maxMeshFileBytes));
    std::ifstream in(file, std::ios::binary);
    std::string head(std::size_t(std::min(bytes, 65536.0)), '\0');
    in.read(head.data(), std::streamsize(head.size()));
    head.resize(std::size_t(in.gcount()));
    if (ext == ".ply")
        checkPlyHeader(head, bytes);
    else if (ext == ".off")
        checkOffHeader(head, bytes);
}
} // namespace

TriangleMesh readTriangleMesh(std::string const& file)
{
    checkMeshFile(file);
    Assimp::Importer importer;
    // Triangulate polygons, bake the scene's node transforms into the vertices; no other
    // processing (Assimp's own vertex joining also compares normals, which STL gives per face).
    aiScene const* scene =
        importer.ReadFile(file, aiProcess_Triangulate | aiProcess_PreTransformVertices);
    if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
        throw std::runtime_error(std::string("could not read it as a mesh: ") +
                                 importer.GetErrorString());
    TriangleMesh mesh;
    std::unordered_map<std::array<double, 3>, std::size_t, PositionHash> index;
    long skipped = 0;
    for (unsigned m = 0; m < scene->mNumMeshes; ++m)
    {
        aiMesh const* am = scene->mMeshes[m];
        std::vector<std::size_t> local(am->mNumVertices);
        for (unsigned v = 0; v < am->mNumVertices; ++v)
        {
            std::array<double, 3> const p{double(am->mVertices[v].x), double(am->mVertices[v].y),
                                          double(am->mVertices[v].z)};
            auto const [it, added] = index.emplace(p, mesh.vertices.size());
            if (added)
                mesh.vertices.push_back(p);
            local[v] = it->second;
        }
        for (unsigned f = 0; f < am->mNumFaces; ++f)
        {
            aiFace const& face = am->mFaces[f];
            if (face.mNumIndices != 3)
            {
                ++skipped; // points and lines bound no volume
                continue;
            }
            mesh.triangles.push_back(
                {local[face.mIndices[0]], local[face.mIndices[1]], local[face.mIndices[2]]});
        }
    }
    if (mesh.triangles.empty())
        throw std::runtime_error(fmt::format("the file holds no triangles ({} points or lines)", skipped));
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
