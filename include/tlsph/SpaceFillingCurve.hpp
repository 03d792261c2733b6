#pragma once
// Orders of particles in memory that keep particles close in space close in memory, so that
// neighbour gathers hit cache lines already loaded:
// - mortonOrder: along a Morton (Z-order) curve (the partition's ranges: tlsph/Decomposition.hpp);
// - cellLineOrder: by body, then by cells of about the body's spacing, x fastest, then y, then z
//   (the order particles are stored in: tlsph/ParticleBuilder.hpp). On a lattice it is the
//   lattice's own order: a row's neighbours lie on a few x-lines, each of which the pair loop
//   reads as one forward stream that the hardware prefetcher follows; the Morton curve breaks
//   those streams every few particles (perf/LOG.md: the step 10 % faster than in Morton order
//   at 64,000 particles, 12 % at 512,000, 2 threads).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace tlsph
{
namespace Impl
{
inline std::uint64_t spreadBits3(std::uint64_t v) // 21 bits -> every third bit
{
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
}
} // namespace Impl

// Morton code of a point quantised on 2^21 levels per axis inside [lo, hi].
inline std::uint64_t mortonCode(std::array<double, 3> const& p, std::array<double, 3> const& lo,
                                std::array<double, 3> const& hi)
{
    std::uint64_t code = 0;
    for (int d = 0; d < 3; ++d)
    {
        double const ext = hi[d] - lo[d];
        double const t = ext > 0.0 ? (p[d] - lo[d]) / ext : 0.0;
        auto q = std::uint64_t(std::clamp(t, 0.0, 1.0) * double((1u << 21) - 1));
        code |= Impl::spreadBits3(q) << d;
    }
    return code;
}

// Permutation that orders the points along the Morton curve of the box [lo, hi]: new position k
// holds old perm[k]. Ties keep their original order, so the result is deterministic.
inline std::vector<int> mortonOrder(std::vector<std::array<double, 3>> const& points, std::array<double, 3> const& lo,
                                    std::array<double, 3> const& hi)
{
    std::vector<std::uint64_t> codes(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
        codes[i] = mortonCode(points[i], lo, hi);
    std::vector<int> perm(points.size());
    std::iota(perm.begin(), perm.end(), 0);
    std::stable_sort(perm.begin(), perm.end(), [&](int a, int b) { return codes[a] < codes[b]; });
    return perm;
}

// The bounding box of the points.
inline std::array<std::array<double, 3>, 2> boundingBox(std::vector<std::array<double, 3>> const& points)
{
    std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
    if (!points.empty())
        lo = hi = points[0];
    for (auto const& p : points)
        for (int d = 0; d < 3; ++d)
        {
            lo[d] = std::min(lo[d], p[d]);
            hi[d] = std::max(hi[d], p[d]);
        }
    return {lo, hi};
}

// The order along the Morton curve of the points' bounding box.
inline std::vector<int> mortonOrder(std::vector<std::array<double, 3>> const& points)
{
    auto const box = boundingBox(points);
    return mortonOrder(points, box[0], box[1]);
}

// The grid cellLineOrder sorts by: a box and a cell side per body. Every rank of a run orders
// its particles on the problem's grid, so that any subset of the particles is in the order the
// whole problem has (the same sums in the same order on any number of ranks).
struct OrderingGrid
{
    std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
    std::vector<double> cell; // of body b: cell[b]
};

namespace Impl
{
// One body index (>= 0) per point, and one h per point where given.
inline void checkOrderingInput(char const* what, std::size_t points, std::vector<int> const& body,
                               std::vector<double> const* h)
{
    if (body.size() != points || (h && h->size() != points))
        throw std::invalid_argument(std::string("tlsph::") + what + ": " + std::to_string(points) + " points, " +
                                    std::to_string(body.size()) + " body indices" +
                                    (h ? ", " + std::to_string(h->size()) + " smoothing lengths" : std::string()));
    for (std::size_t i = 0; i < points; ++i)
        if (body[i] < 0)
            throw std::invalid_argument(std::string("tlsph::") + what + ": point " + std::to_string(i) +
                                        " has body " + std::to_string(body[i]));
}
} // namespace Impl

// The grid of the points' bounding box with the cells of each body half its smallest smoothing
// length: at h <= 2 dx a cell is at most one spacing, so every lattice line has its own cells.
inline OrderingGrid orderingGrid(std::vector<std::array<double, 3>> const& points, std::vector<double> const& h,
                                 std::vector<int> const& body)
{
    Impl::checkOrderingInput("orderingGrid", points.size(), body, &h);
    auto const box = boundingBox(points);
    OrderingGrid grid{box[0], box[1], {}};
    for (std::size_t i = 0; i < points.size(); ++i)
    {
        auto const b = std::size_t(body[i]);
        if (b >= grid.cell.size())
            grid.cell.resize(b + 1, std::numeric_limits<double>::infinity());
        grid.cell[b] = std::min(grid.cell[b], 0.5 * h[i]);
    }
    return grid;
}

// Permutation that orders the points by body, then by the cells of their body on `grid` (cell
// centres on lo + k cell), z slowest, x fastest; points that share a cell along the Morton curve
// of the box, then in their original order. Each body is one contiguous range (its pairs stay
// inside it). A body without a positive, finite cell has one cell: its Morton order.
inline std::vector<int> cellLineOrder(std::vector<std::array<double, 3>> const& points, std::vector<int> const& body,
                                      OrderingGrid const& grid)
{
    Impl::checkOrderingInput("cellLineOrder", points.size(), body, nullptr);
    using Key = std::tuple<int, std::int64_t, std::int64_t, std::int64_t, std::uint64_t>;
    double const cellsMax = 0x1p52; // exact in a double and an int64
    auto cellOf = [&](std::array<double, 3> const& p, int b, int d) -> std::int64_t
    {
        double const cell = std::size_t(b) < grid.cell.size() ? grid.cell[std::size_t(b)] : 0.0;
        if (!(cell > 0.0) || !(cell < std::numeric_limits<double>::infinity()))
            return 0;
        return std::int64_t(std::clamp(std::round((p[std::size_t(d)] - grid.lo[std::size_t(d)]) / cell), 0.0, cellsMax));
    };
    std::vector<Key> keys(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
    {
        int const b = body[i];
        keys[i] = Key{b, cellOf(points[i], b, 2), cellOf(points[i], b, 1), cellOf(points[i], b, 0),
                      mortonCode(points[i], grid.lo, grid.hi)};
    }
    std::vector<int> perm(points.size());
    std::iota(perm.begin(), perm.end(), 0);
    std::stable_sort(perm.begin(), perm.end(), [&](int a, int b) { return keys[std::size_t(a)] < keys[std::size_t(b)]; });
    return perm;
}
} // namespace tlsph
