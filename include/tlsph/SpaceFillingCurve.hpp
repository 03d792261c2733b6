#pragma once
// Ordering particles along a Morton (Z-order) curve, so that particles close in space are close
// in memory: neighbour gathers then hit cache lines that are already loaded.
#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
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
} // namespace tlsph
