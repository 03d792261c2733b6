#include "MeshSelfIntersection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace tlsph
{
namespace
{
using P3 = std::array<double, 3>;

// Six times the signed volume of the tetrahedron abcd.
double orient(P3 const& a, P3 const& b, P3 const& c, P3 const& d)
{
    double const u0 = b[0] - a[0], u1 = b[1] - a[1], u2 = b[2] - a[2];
    double const v0 = c[0] - a[0], v1 = c[1] - a[1], v2 = c[2] - a[2];
    double const w0 = d[0] - a[0], w1 = d[1] - a[1], w2 = d[2] - a[2];
    return u0 * (v1 * w2 - v2 * w1) - u1 * (v0 * w2 - v2 * w0) + u2 * (v0 * w1 - v1 * w0);
}

// Whether the segment pq passes through the inside of the triangle abc, each sign beyond tol;
// where it does, the point.
bool pierces(P3 const& p, P3 const& q, P3 const& a, P3 const& b, P3 const& c, double tol, P3& at)
{
    double const dp = orient(a, b, c, p), dq = orient(a, b, c, q);
    if (!((dp > tol && dq < -tol) || (dp < -tol && dq > tol)))
        return false;
    double const s1 = orient(p, q, a, b), s2 = orient(p, q, b, c), s3 = orient(p, q, c, a);
    if (!((s1 > tol && s2 > tol && s3 > tol) || (s1 < -tol && s2 < -tol && s3 < -tol)))
        return false;
    double const t = dp / (dp - dq);
    for (int d = 0; d < 3; ++d)
        at[d] = p[d] + t * (q[d] - p[d]);
    return true;
}

struct Box
{
    P3 lo, hi;
};

// A uniform grid over the mesh's bounds, cells of side `side`.
struct Grid
{
    P3 origin;
    double side;
    std::array<long, 3> cells;
    long cell(double x, int d) const
    {
        return std::clamp(long((x - origin[d]) / side), 0L, cells[d] - 1);
    }
    std::size_t size() const { return std::size_t(cells[0] * cells[1] * cells[2]); }
    std::size_t index(long i, long j, long k) const
    {
        return std::size_t(i + cells[0] * (j + cells[1] * k));
    }
};

// Registrations of the triangles in the grid's cells (each in every cell its box touches).
double registrations(Grid const& g, std::vector<Box> const& boxes, std::vector<char> const& used)
{
    double r = 0.0;
    for (std::size_t t = 0; t < boxes.size(); ++t)
        if (used[t])
        {
            double cells = 1.0;
            for (int d = 0; d < 3; ++d)
                cells *= double(g.cell(boxes[t].hi[d], d) - g.cell(boxes[t].lo[d], d) + 1);
            r += cells;
        }
    return r;
}

template <class Visit>
void forEachCell(Grid const& g, Box const& b, Visit&& visit)
{
    long const i0 = g.cell(b.lo[0], 0), i1 = g.cell(b.hi[0], 0);
    long const j0 = g.cell(b.lo[1], 1), j1 = g.cell(b.hi[1], 1);
    long const k0 = g.cell(b.lo[2], 2), k1 = g.cell(b.hi[2], 2);
    for (long k = k0; k <= k1; ++k)
        for (long j = j0; j <= j1; ++j)
            for (long i = i0; i <= i1; ++i)
                visit(g.index(i, j, k));
}
} // namespace

MeshSelfIntersection meshSelfIntersection(TriangleMesh const& mesh, double maxWork)
{
    MeshSelfIntersection result;
    auto const& V = mesh.vertices;
    auto const& T = mesh.triangles;
    std::size_t const n = T.size();
    std::vector<Box> boxes(n);
    std::vector<char> used(n, 0);
    std::size_t usedCount = 0;
    for (std::size_t t = 0; t < n; ++t)
    {
        auto const& tri = T[t];
        used[t] = tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2];
        usedCount += std::size_t(used[t]);
        for (int d = 0; d < 3; ++d)
        {
            boxes[t].lo[d] = std::min({V[tri[0]][d], V[tri[1]][d], V[tri[2]][d]});
            boxes[t].hi[d] = std::max({V[tri[0]][d], V[tri[1]][d], V[tri[2]][d]});
        }
    }
    if (usedCount < 2)
        return result;
    P3 lo, hi;
    meshBounds(mesh, lo, hi);
    double largest = 0.0;
    for (int d = 0; d < 3; ++d)
        largest = std::max(largest, hi[d] - lo[d]);
    if (!(largest > 0.0) || !std::isfinite(largest))
        return result;

    // Cells about one per triangle, then coarser by halves down to one cell: the grid that needs
    // the least work (registrations plus pairs sharing a cell) is used, among those whose
    // registrations (4 bytes each) stay within 32 per triangle and 10^6 more (one cell: one each).
    double volume = 1.0;
    for (int d = 0; d < 3; ++d)
        volume *= std::max(hi[d] - lo[d], 1e-6 * largest);
    Grid best{lo, 0.0, {1, 1, 1}};
    double bestWork = 1e308;
    double const maxRegistrations = 32.0 * double(usedCount) + 1e6;
    for (double side = std::max(std::cbrt(volume / double(usedCount)), largest / 4096.0);;
         side *= 2.0)
    {
        Grid g{lo, side, {1, 1, 1}};
        for (int d = 0; d < 3; ++d)
            g.cells[d] = std::max(1L, long(std::ceil((hi[d] - lo[d]) / side)));
        if (g.size() <= 2 * usedCount + 8)
        {
            double work = registrations(g, boxes, used);
            if (work <= maxRegistrations && work < bestWork)
            {
                std::vector<std::uint32_t> count(g.size(), 0);
                for (std::size_t t = 0; t < n; ++t)
                    if (used[t])
                        forEachCell(g, boxes[t], [&](std::size_t c) { ++count[c]; });
                for (auto k : count)
                    work += 0.5 * double(k) * double(k - 1.0);
                if (work < bestWork)
                {
                    bestWork = work;
                    best = g;
                }
            }
        }
        if (g.size() == 1)
            break;
    }
    result.work = bestWork;
    if (bestWork > maxWork)
    {
        result.tooCostly = true;
        return result;
    }

    // The cells' triangles, in compressed rows.
    Grid const& g = best;
    std::vector<std::size_t> start(g.size() + 1, 0);
    for (std::size_t t = 0; t < n; ++t)
        if (used[t])
            forEachCell(g, boxes[t], [&](std::size_t c) { ++start[c + 1]; });
    for (std::size_t c = 0; c < g.size(); ++c)
        start[c + 1] += start[c];
    std::vector<std::uint32_t> members(start.back());
    {
        std::vector<std::size_t> next(start.begin(), start.end() - 1);
        for (std::size_t t = 0; t < n; ++t)
            if (used[t])
                forEachCell(g, boxes[t], [&](std::size_t c) { members[next[c]++] = std::uint32_t(t); });
    }

    auto crossing = [&](std::size_t a, std::size_t b, P3& at)
    {
        auto const& A = T[a];
        auto const& B = T[b];
        int shared = 0, ia = 0, ib = 0;
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                if (A[i] == B[j])
                {
                    ++shared;
                    ia = i;
                    ib = j;
                }
        if (shared >= 2)
            return false; // neighbours across an edge
        double size = 0.0;
        for (int d = 0; d < 3; ++d)
            size = std::max(size, std::max(boxes[a].hi[d], boxes[b].hi[d]) -
                                      std::min(boxes[a].lo[d], boxes[b].lo[d]));
        double const tol = 1e-12 * size * size * size;
        auto edgeThrough = [&](std::array<std::size_t, 3> const& E, int i,
                               std::array<std::size_t, 3> const& F)
        {
            return pierces(V[E[i]], V[E[(i + 1) % 3]], V[F[0]], V[F[1]], V[F[2]], tol, at);
        };
        if (shared == 1) // only the edges away from the common corner can pierce
            return edgeThrough(A, (ia + 1) % 3, B) || edgeThrough(B, (ib + 1) % 3, A);
        for (int i = 0; i < 3; ++i)
            if (edgeThrough(A, i, B) || edgeThrough(B, i, A))
                return true;
        return false;
    };

    for (long k = 0; k < g.cells[2]; ++k)
        for (long j = 0; j < g.cells[1]; ++j)
            for (long i = 0; i < g.cells[0]; ++i)
            {
                std::size_t const c = g.index(i, j, k);
                for (std::size_t m = start[c]; m < start[c + 1]; ++m)
                    for (std::size_t o = m + 1; o < start[c + 1]; ++o)
                    {
                        std::size_t const a = members[m], b = members[o];
                        Box const &ba = boxes[a], &bb = boxes[b];
                        bool apart = false;
                        P3 overlapLo;
                        for (int d = 0; d < 3; ++d)
                        {
                            apart = apart || ba.hi[d] < bb.lo[d] || bb.hi[d] < ba.lo[d];
                            overlapLo[d] = std::max(ba.lo[d], bb.lo[d]);
                        }
                        // Each pair once: in the cell of its boxes' overlap's lower corner.
                        if (apart || g.cell(overlapLo[0], 0) != i || g.cell(overlapLo[1], 1) != j ||
                            g.cell(overlapLo[2], 2) != k)
                            continue;
                        P3 at;
                        if (crossing(a, b, at) && result.crossingPairs++ == 0)
                            result.first = at;
                    }
            }
    return result;
}
} // namespace tlsph
