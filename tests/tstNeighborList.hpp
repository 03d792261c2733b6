#include "TestHelpers.hpp"

#include <tlsph/NeighborList.hpp>
#include <tlsph/SpaceFillingCurve.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>
#include <set>
#include <vector>

namespace
{
using ExecSpace = TEST_EXECSPACE;
using MemSpace = TEST_MEMSPACE;
using HostVec = Kokkos::View<double* [3], Kokkos::HostSpace>;

struct Cloud
{
    HostVec x;
    Kokkos::View<double*, Kokkos::HostSpace> radius;
    Kokkos::View<int*, Kokkos::HostSpace> body;
};

// Random cloud with very different extents per axis; some points snapped exactly onto cell faces.
Cloud makeCloud(int n, int dim, double r, unsigned seed, bool varyRadius)
{
    std::mt19937 gen(seed);
    double const extent[3] = {1.0, 0.05, 3.0};
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Cloud c{HostVec("x", n), Kokkos::View<double*, Kokkos::HostSpace>("r", n),
            Kokkos::View<int*, Kokkos::HostSpace>("b", n)};
    for (int i = 0; i < n; ++i)
    {
        for (int d = 0; d < dim; ++d)
        {
            double v = extent[d] * u(gen);
            if (i % 7 == 0) // exactly on a multiple of the cell size (cell faces)
                v = r * std::floor(v / r);
            c.x(i, d) = v;
        }
        c.radius(i) = varyRadius ? r * (0.5 + 0.5 * u(gen)) : r;
        c.body(i) = i % 3;
    }
    return c;
}

std::vector<std::set<int>> bruteForce(Cloud const& c, int numQuery, int dim, tlsph::SearchOptions opt)
{
    std::vector<std::set<int>> rows(numQuery);
    int const n = c.x.extent(0);
    for (int i = 0; i < numQuery; ++i)
        for (int j = 0; j < n; ++j)
        {
            if (i == j)
            {
                if (opt.includeSelf)
                    rows[i].insert(j);
                continue;
            }
            if (opt.filter == tlsph::BodyFilter::SameBody && c.body(i) != c.body(j))
                continue;
            if (opt.filter == tlsph::BodyFilter::OtherBody && c.body(i) == c.body(j))
                continue;
            double d2 = 0;
            for (int d = 0; d < dim; ++d)
                d2 += (c.x(j, d) - c.x(i, d)) * (c.x(j, d) - c.x(i, d));
            if (d2 < c.radius(i) * c.radius(i))
                rows[i].insert(j);
        }
    return rows;
}

void checkAgainstBruteForce(int dim, int n, int numQuery, double r, tlsph::SearchOptions opt,
                            bool varyRadius, unsigned seed)
{
    opt.dim = dim;
    auto c = makeCloud(n, dim, r, seed, varyRadius);
    auto x = Kokkos::create_mirror_view_and_copy(MemSpace(), c.x);
    auto rad = Kokkos::create_mirror_view_and_copy(MemSpace(), c.radius);
    auto body = Kokkos::create_mirror_view_and_copy(MemSpace(), c.body);
    auto list = tlsph::buildNeighborList(ExecSpace(), x, rad, body, numQuery, n, opt);
    auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.offsets);
    auto idx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.indices);
    auto expected = bruteForce(c, numQuery, dim, opt);
    ASSERT_EQ(list.numRows(), numQuery);
    std::size_t pairs = 0;
    for (int i = 0; i < numQuery; ++i)
    {
        std::set<int> got(&idx(off(i)), &idx(0) + off(i + 1));
        EXPECT_EQ(int(got.size()), off(i + 1) - off(i)) << "duplicate neighbour in row " << i;
        EXPECT_EQ(got, expected[i]) << "row " << i << " dim " << dim;
        pairs += expected[i].size();
    }
    EXPECT_EQ(std::size_t(list.numPairs()), pairs);
    EXPECT_GT(pairs, std::size_t(numQuery)); // the test is not vacuous
}

TEST(TLSPH_SUITE(NeighborList), MatchesBruteForce1D)
{
    checkAgainstBruteForce(1, 600, 600, 0.01, {}, false, 1);
}

TEST(TLSPH_SUITE(NeighborList), MatchesBruteForce2DAnisotropic)
{
    checkAgainstBruteForce(2, 1500, 1500, 0.02, {}, false, 2);
}

TEST(TLSPH_SUITE(NeighborList), MatchesBruteForce3DVaryingRadiusAndFilters)
{
    tlsph::SearchOptions same;
    same.filter = tlsph::BodyFilter::SameBody;
    checkAgainstBruteForce(3, 2500, 2500, 0.12, same, true, 3);
    tlsph::SearchOptions other;
    other.filter = tlsph::BodyFilter::OtherBody;
    other.includeSelf = false;
    checkAgainstBruteForce(3, 2500, 2000, 0.12, other, false, 4); // ghosts: rows < particles
}

TEST(TLSPH_SUITE(NeighborList), LatticeCountsAndDeterministicOrder)
{
    // Cubic lattice, spacing 1, radius 2.4 (h = 1.2 dx, support 2h): an interior particle has
    // exactly the lattice points within distance 2.4: count them by hand.
    int const m = 12, n = m * m * m;
    HostVec xh("x", n);
    for (int k = 0; k < m; ++k)
        for (int j = 0; j < m; ++j)
            for (int i = 0; i < m; ++i)
            {
                int const p = (k * m + j) * m + i;
                xh(p, 0) = i;
                xh(p, 1) = j;
                xh(p, 2) = k;
            }
    int expected = 0;
    for (int a = -3; a <= 3; ++a)
        for (int b = -3; b <= 3; ++b)
            for (int c = -3; c <= 3; ++c)
                expected += (a * a + b * b + c * c < 2.4 * 2.4);
    EXPECT_EQ(expected, 57); // |d|^2 = 0,1,2,3,4,5: 1 + 6 + 12 + 8 + 6 + 24
    auto x = Kokkos::create_mirror_view_and_copy(MemSpace(), xh);
    Kokkos::View<double*, MemSpace> rad("r", n);
    Kokkos::deep_copy(rad, 2.4);
    Kokkos::View<int*, MemSpace> body("b", 0);
    auto list = tlsph::buildNeighborList(ExecSpace(), x, rad, body, n, n, tlsph::SearchOptions{});
    auto off = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.offsets);
    int const centre = (6 * m + 6) * m + 6;
    EXPECT_EQ(off(centre + 1) - off(centre), 57);
    auto idx = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.indices);
    tlsph::test::recordDeterminism("NeighborList.lattice", tlsph::test::bitwiseHash(idx));
    // Same build twice gives the same order.
    auto again = tlsph::buildNeighborList(ExecSpace(), x, rad, body, n, n, tlsph::SearchOptions{});
    auto idx2 = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), again.indices);
    EXPECT_EQ(tlsph::test::bitwiseHash(idx), tlsph::test::bitwiseHash(idx2));
}

TEST(TLSPH_SUITE(NeighborList), MortonOrderIsAPermutationThatImprovesLocality)
{
    std::mt19937 gen(5);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<std::array<double, 3>> pts(4000);
    for (auto& p : pts)
        p = {u(gen), u(gen), u(gen)};
    auto perm = tlsph::mortonOrder(pts);
    auto sorted = perm;
    std::sort(sorted.begin(), sorted.end());
    for (int i = 0; i < int(sorted.size()); ++i)
        ASSERT_EQ(sorted[i], i);
    auto meanStep = [&](auto at) {
        double s = 0;
        for (std::size_t k = 1; k < pts.size(); ++k)
        {
            auto a = at(k - 1), b = at(k);
            s += std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                           (a[2] - b[2]) * (a[2] - b[2]));
        }
        return s / (pts.size() - 1);
    };
    double const before = meanStep([&](std::size_t k) { return pts[k]; });
    double const after = meanStep([&](std::size_t k) { return pts[perm[k]]; });
    // Random order: mean step ~0.66; along the curve it is a few times the mean spacing (~0.06).
    EXPECT_LT(after, 0.2 * before);
}

TEST(TLSPH_SUITE(NeighborList), CellLineOrderIsTheLatticeOrderAndTheSameOnAnySubset)
{
    // Two bodies listed shuffled together: a 7 x 5 x 4 lattice of spacing dx = 1e-3 at h = 1.2 dx
    // (cells of 0.6 dx) and, overlapping it, a 3 x 3 x 2 lattice of spacing 3 dx at h = 2 (3 dx)
    // (cells of 3 dx, centred on its points), each point of it moved by up to 0.4 of its spacing:
    // its own cells keep each of its lines whole, the finer body's cells (0.6 dx) would scatter
    // them. The order must be body 0 in its lattice order, index x + 7 (y + 5 z), then body 1 in
    // its own, 140 + x + 3 (y + 3 z).
    double const dx = 1e-3;
    std::vector<std::array<double, 3>> lattice;
    std::vector<int> latticeBody;
    std::vector<double> latticeH;
    for (int z = 0; z < 4; ++z)
        for (int y = 0; y < 5; ++y)
            for (int x = 0; x < 7; ++x)
            {
                lattice.push_back({0.25 + x * dx, -0.5 + y * dx, 3.0 + z * dx});
                latticeBody.push_back(0);
                latticeH.push_back(1.2 * dx);
            }
    std::mt19937 gen(11);
    std::uniform_real_distribution<double> coarseJitter(-1.2 * dx, 1.2 * dx);
    for (int z = 0; z < 2; ++z)
        for (int y = 0; y < 3; ++y)
            for (int x = 0; x < 3; ++x)
            {
                // One spacing in from body 0's first point, the box's low corner (the cells' centres
                // lie on the box's corner + k cell), so no jitter moves that corner.
                lattice.push_back({0.25 + 3 * (x + 1) * dx + coarseJitter(gen), -0.5 + 3 * (y + 1) * dx + coarseJitter(gen),
                                   3.0 + 3 * (z + 1) * dx + coarseJitter(gen)});
                latticeBody.push_back(1);
                latticeH.push_back(6.0 * dx);
            }
    std::vector<int> shuffle(lattice.size());
    std::iota(shuffle.begin(), shuffle.end(), 0);
    std::shuffle(shuffle.begin(), shuffle.end(), gen);
    std::vector<std::array<double, 3>> pts;
    std::vector<int> body;
    std::vector<double> h;
    for (int i : shuffle)
    {
        pts.push_back(lattice[std::size_t(i)]);
        body.push_back(latticeBody[std::size_t(i)]);
        h.push_back(latticeH[std::size_t(i)]);
    }
    auto const grid = tlsph::orderingGrid(pts, h, body);
    ASSERT_EQ(grid.cell.size(), 2u);
    EXPECT_DOUBLE_EQ(grid.cell[0], 0.6 * dx);
    EXPECT_DOUBLE_EQ(grid.cell[1], 3.0 * dx);
    auto const perm = tlsph::cellLineOrder(pts, body, grid);
    ASSERT_EQ(perm.size(), pts.size());
    for (std::size_t k = 0; k < perm.size(); ++k)
        EXPECT_EQ(shuffle[std::size_t(perm[k])], int(k)) << "place " << k;
    // On the finer body's cells the jittered coarse lines do scatter (what the per-body cells avoid).
    auto fine = grid;
    fine.cell[1] = fine.cell[0];
    auto const scattered = tlsph::cellLineOrder(pts, body, fine);
    int misplaced = 0;
    for (std::size_t k = 0; k < scattered.size(); ++k)
        misplaced += shuffle[std::size_t(scattered[k])] != int(k);
    EXPECT_GT(misplaced, 0);
    // Jittered points (ties within cells): on the whole problem's grid, every subset is in the
    // order the whole set has (what lets every rank order its particles as one rank would).
    std::uniform_real_distribution<double> u(-0.45 * dx, 0.45 * dx);
    for (auto& p : pts)
        for (auto& c : p)
            c += u(gen);
    auto const whole = tlsph::cellLineOrder(pts, body, grid);
    std::vector<int> place(pts.size());
    for (std::size_t k = 0; k < whole.size(); ++k)
        place[std::size_t(whole[k])] = int(k);
    std::vector<std::array<double, 3>> subset;
    std::vector<int> subsetBody, from;
    for (std::size_t i = 0; i < pts.size(); ++i)
        if (i % 3 != 1)
        {
            subset.push_back(pts[i]);
            subsetBody.push_back(body[i]);
            from.push_back(int(i));
        }
    auto const part = tlsph::cellLineOrder(subset, subsetBody, grid);
    for (std::size_t k = 1; k < part.size(); ++k)
        EXPECT_LT(place[std::size_t(from[std::size_t(part[k - 1])])], place[std::size_t(from[std::size_t(part[k])])])
            << "subset place " << k;
}
} // namespace
