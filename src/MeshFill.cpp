#include "MeshFill.hpp"

#include <tlsph/Lattice.hpp>

#include <Kokkos_Core.hpp>
#include <Kokkos_Timer.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tlsph
{
namespace
{
// Edge function of the canonical edge a -> b (a < b by index) at the point (py, pz) of the y-z
// plane, with the tie rule for a point on the edge's line: +0 or -0 as a fixed function of the
// edge, never of the triangle.
struct EdgeValue
{
    double value;
    bool positive; // the sign, ties resolved
};

EdgeValue canonicalEdge(std::array<double, 3> const& a, std::array<double, 3> const& b, double py,
                        double pz)
{
    double const ey = b[1] - a[1], ez = b[2] - a[2];
    double const e = ey * (pz - a[2]) - ez * (py - a[1]);
    if (e != 0.0)
        return {e, e > 0.0};
    bool const topLeft = ez > 0.0 || (ez == 0.0 && ey < 0.0);
    return {0.0, topLeft};
}

// The x at which the ray (py, pz) along +x crosses the triangle, or NaN when it misses.
double crossing(TriangleMesh const& mesh, std::array<std::size_t, 3> const& t, double py, double pz)
{
    double w[3];
    bool sign[3];
    for (int k = 0; k < 3; ++k)
    {
        std::size_t a = t[(k + 1) % 3], b = t[(k + 2) % 3]; // the edge opposite vertex k
        bool const flip = a > b;
        if (flip)
            std::swap(a, b);
        EdgeValue const e = canonicalEdge(mesh.vertices[a], mesh.vertices[b], py, pz);
        w[k] = flip ? -e.value : e.value;
        sign[k] = flip ? !e.positive : e.positive;
    }
    if (!((sign[0] && sign[1] && sign[2]) || (!sign[0] && !sign[1] && !sign[2])))
        return std::nan("");
    double const sum = w[0] + w[1] + w[2];
    if (sum == 0.0)
        return std::nan(""); // a triangle seen edge-on covers no point
    double x = 0.0;
    for (int k = 0; k < 3; ++k)
        x += w[k] * mesh.vertices[t[k]][0];
    return x / sum;
}
} // namespace

void forEachMeshPoint(TriangleMesh const& mesh, double dx, double jitter, unsigned seed,
                      std::function<void(std::array<double, 3> const&)> const& visit, MeshFillStatistics* stats)
{
    Kokkos::Timer timer;
    std::array<double, 3> lo, hi;
    meshBounds(mesh, lo, hi);
    long n[3];
    for (int d = 0; d < 3; ++d)
        n[d] = std::max(1L, long(std::floor((hi[d] - lo[d]) / dx + 0.5)));
    long const lines = n[1] * n[2];

    // Triangles by the lattice lines their y-z bounding box covers (CSR).
    auto lineRange = [&](double a, double b, int d, long& first, long& last)
    {
        first = std::max(0L, long(std::ceil((a - lo[d]) / dx - 0.5)));
        last = std::min(n[d] - 1, long(std::floor((b - lo[d]) / dx - 0.5)));
    };
    std::vector<long> offsets(std::size_t(lines) + 1, 0);
    auto forLines = [&](std::array<std::size_t, 3> const& t, auto&& f)
    {
        double ymin = 1e308, ymax = -1e308, zmin = 1e308, zmax = -1e308;
        for (std::size_t v : t)
        {
            ymin = std::min(ymin, mesh.vertices[v][1]);
            ymax = std::max(ymax, mesh.vertices[v][1]);
            zmin = std::min(zmin, mesh.vertices[v][2]);
            zmax = std::max(zmax, mesh.vertices[v][2]);
        }
        long j0, j1, k0, k1;
        lineRange(ymin, ymax, 1, j0, j1);
        lineRange(zmin, zmax, 2, k0, k1);
        for (long k = k0; k <= k1; ++k)
            for (long j = j0; j <= j1; ++j)
                f(k * n[1] + j);
    };
    for (auto const& t : mesh.triangles)
        forLines(t, [&](long line) { ++offsets[std::size_t(line) + 1]; });
    for (long l = 0; l < lines; ++l)
        offsets[std::size_t(l) + 1] += offsets[std::size_t(l)];
    std::vector<std::size_t> bins(std::size_t(offsets.back()));
    {
        std::vector<long> fill(offsets.begin(), offsets.end() - 1);
        for (std::size_t tri = 0; tri < mesh.triangles.size(); ++tri)
            forLines(mesh.triangles[tri], [&](long line) { bins[std::size_t(fill[std::size_t(line)]++)] = tri; });
    }

    // One ray per line, lines in parallel: each line's sorted crossings (a surface's worth of
    // numbers, not a flag per lattice point).
    std::vector<std::vector<double>> crossings(static_cast<std::size_t>(lines));
    Kokkos::parallel_for(
        "tlsph::fillMesh::lines", Kokkos::RangePolicy<Kokkos::DefaultHostExecutionSpace>(0, lines),
        [&](long line)
        {
            long const j = line % n[1], k = line / n[1];
            double const py = lo[1] + (double(j) + 0.5) * dx, pz = lo[2] + (double(k) + 0.5) * dx;
            auto& xs = crossings[std::size_t(line)];
            for (long b = offsets[std::size_t(line)]; b < offsets[std::size_t(line) + 1]; ++b)
            {
                double const x = crossing(mesh, mesh.triangles[bins[std::size_t(b)]], py, pz);
                if (!std::isnan(x))
                    xs.push_back(x);
            }
            std::sort(xs.begin(), xs.end());
        });

    long latticePoints = 0, inside = 0;
    if (jitter == 0.0)
    {
        // Only the inside runs of each line: the work is the lines and the particles, not the
        // bounding box's lattice (two small parts far apart along x made 10^9 points to test).
        // The same points in the same order as the loop below, which jitter needs (its random
        // offsets are drawn point after point).
        if (!(double(n[0]) * double(n[1]) * double(n[2]) <= maxLatticePoints))
            throw std::length_error("tlsph::fillMesh: more lattice points than a particle index can address");
        latticePoints = n[0] * n[1] * n[2];
        for (long k = 0; k < n[2]; ++k)
            for (long j = 0; j < n[1]; ++j)
            {
                auto const& xs = crossings[std::size_t(k * n[1] + j)];
                std::array<double, 3> p{0.0, lo[1] + (double(j) + 0.5) * dx, lo[2] + (double(k) + 0.5) * dx};
                for (std::size_t m = 0; m < xs.size(); m += 2)
                {
                    // Inside: an odd number of crossings before the point, xs[m] < x <= xs[m + 1]
                    // (beyond the last crossing when their number is odd).
                    double const end = m + 1 < xs.size() ? xs[m + 1] : std::numeric_limits<double>::infinity();
                    long i = long(std::clamp(std::floor((xs[m] - lo[0]) / dx - 0.5), 0.0, double(n[0])));
                    while (i < n[0] && lo[0] + (double(i) + 0.5) * dx <= xs[m])
                        ++i;
                    for (; i < n[0] && lo[0] + (double(i) + 0.5) * dx <= end; ++i)
                    {
                        p[0] = lo[0] + (double(i) + 0.5) * dx;
                        ++inside;
                        visit(p);
                    }
                }
            }
    }
    else
    {
        forEachLatticePoint(3, lo, hi, dx, jitter, seed,
                            [&](std::array<double, 3> const& p, std::array<std::int64_t, 3> const& c)
                            {
                                ++latticePoints;
                                auto const& xs = crossings[std::size_t(c[2] * n[1] + c[1])];
                                double const px = lo[0] + (double(c[0]) + 0.5) * dx; // the unjittered centre
                                auto const before = std::lower_bound(xs.begin(), xs.end(), px) - xs.begin();
                                if (before % 2 == 1)
                                {
                                    ++inside;
                                    visit(p);
                                }
                            });
    }
    if (stats)
    {
        stats->latticePoints = latticePoints;
        stats->inside = inside;
        stats->lines = lines;
        stats->seconds = timer.seconds();
    }
}

std::vector<std::array<double, 3>> fillMesh(TriangleMesh const& mesh, double dx, double jitter,
                                            unsigned seed, MeshFillStatistics* stats)
{
    std::vector<std::array<double, 3>> out;
    forEachMeshPoint(mesh, dx, jitter, seed, [&](std::array<double, 3> const& p) { out.push_back(p); }, stats);
    return out;
}
} // namespace tlsph
