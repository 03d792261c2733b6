#pragma once
// Regular particle lattices (host side): the building block of bodies made from primitives.
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace tlsph
{
// The most points latticeBox builds: particle indices are 32-bit (LocalIndex).
constexpr double maxLatticePoints = 2147483647.0;

// Cells per direction of the lattice latticeBox builds on [lo, hi) with spacing dx:
// round((hi - lo) / dx), at least 1, unused dimensions 1. Computed in double, so a huge box or a
// tiny dx gives a huge (or infinite) count rather than an overflow; the product is the number of
// points.
inline std::array<double, 3> latticeCells(int dim, std::array<double, 3> const& lo,
                                          std::array<double, 3> const& hi, double dx)
{
    std::array<double, 3> n{1.0, 1.0, 1.0};
    for (int d = 0; d < dim; ++d)
    {
        double const cells = std::floor((hi[d] - lo[d]) / dx + 0.5);
        n[d] = cells < 1.0 ? 1.0 : cells; // NaN stays NaN
    }
    return n;
}

// Calls f(point, cell) for every point of a square / cubic lattice of spacing dx filling the box
// [lo, hi) in `dim` dimensions, at cell centres (lo + (k + 1/2) dx), x fastest, then y, then z;
// `cell` is the point's (i, j, k). Unused dimensions are 0. Optionally jittered by a uniform random
// offset of up to `jitter` * dx per component (seeded, so reproducible: the same points whatever
// f keeps). More than maxLatticePoints points (or a non-finite count) is a std::length_error,
// thrown before the first call. Nothing is stored: a body of any size streams through f.
template <class Visit>
void forEachLatticePoint(int dim, std::array<double, 3> const& lo, std::array<double, 3> const& hi, double dx,
                         double jitter, unsigned seed, Visit&& f)
{
    std::array<double, 3> const cells = latticeCells(dim, lo, hi, dx);
    double const total = cells[0] * cells[1] * cells[2];
    if (!(total <= maxLatticePoints))
        throw std::length_error("tlsph::latticeBox: " + std::to_string(total) +
                                " points, more than the " + std::to_string(maxLatticePoints) +
                                " a particle index can address");
    std::int64_t const n[3] = {std::int64_t(cells[0]), std::int64_t(cells[1]),
                               std::int64_t(cells[2])};
    std::mt19937 gen(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::int64_t k = 0; k < n[2]; ++k)
        for (std::int64_t j = 0; j < n[1]; ++j)
            for (std::int64_t i = 0; i < n[0]; ++i)
            {
                std::array<std::int64_t, 3> const c{i, j, k};
                std::array<double, 3> p{0.0, 0.0, 0.0};
                for (int d = 0; d < dim; ++d)
                    p[d] = lo[d] + (double(c[std::size_t(d)]) + 0.5) * dx +
                           (jitter > 0.0 ? jitter * dx * u(gen) : 0.0);
                f(p, c);
            }
}

// The points of forEachLatticePoint, in its order.
inline std::vector<std::array<double, 3>> latticeBox(int dim, std::array<double, 3> lo,
                                                     std::array<double, 3> hi, double dx,
                                                     double jitter = 0.0, unsigned seed = 1)
{
    std::array<double, 3> const cells = latticeCells(dim, lo, hi, dx);
    std::vector<std::array<double, 3>> pts;
    if (cells[0] * cells[1] * cells[2] <= maxLatticePoints)
        pts.reserve(std::size_t(cells[0] * cells[1] * cells[2]));
    forEachLatticePoint(dim, lo, hi, dx, jitter, seed,
                        [&](std::array<double, 3> const& p, std::array<std::int64_t, 3> const&) { pts.push_back(p); });
    return pts;
}
} // namespace tlsph
