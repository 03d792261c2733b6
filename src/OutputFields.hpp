#pragma once
// Every ParticleSet field by name, and host copies of a particle set with rows in global-id
// order (row g = the particle with global id g): the layout of every tlsph HDF5 file, in which
// each rank of a many-rank run writes its block of rows (RunRanks.hpp).
#include <tlsph/ParticleSet.hpp>

#include <Kokkos_Core.hpp>

#include <stdexcept>
#include <string>
#include <vector>

namespace tlsph
{
using HostParticles = ParticleSet<Kokkos::HostSpace>;

// f(name, viewOfA, viewOfB) for every field of two particle sets (ParticleSet's field list).
template <class A, class B, class F>
void forEachParticleFieldPair(A& a, B& b, F&& f)
{
    HostParticles::forEachField(f, a, b);
}

template <class A, class F>
void forEachParticleField(A& a, F&& f)
{
    HostParticles::forEachField(f, a);
}

namespace Impl
{
// Values per row of a host view of a particle field (rows of 1, 3 or 9: LayoutRight, contiguous).
template <class View>
std::size_t rowWidth(View const& v)
{
    std::size_t w = 1;
    for (unsigned r = 1; r < unsigned(View::rank); ++r)
        w *= v.extent(r);
    return w;
}

// Row copy dst(to, ...) = src(from, ...) for views of rank 1, 2 or 3.
template <class D, class S>
void copyRow(D const& dst, std::size_t to, S const& src, std::size_t from)
{
    if constexpr (D::rank == 1)
        dst(to) = src(from);
    else if constexpr (D::rank == 2)
        for (std::size_t c = 0; c < dst.extent(1); ++c)
            dst(to, c) = src(from, c);
    else
        for (std::size_t c = 0; c < dst.extent(1); ++c)
            for (std::size_t e = 0; e < dst.extent(2); ++e)
                dst(to, c, e) = src(from, c, e);
}

template <class GidView>
void checkGids(GidView const& g, std::size_t n)
{
    std::vector<char> seen(n, 0);
    for (std::size_t k = 0; k < n; ++k)
    {
        auto const id = g(k);
        if (id < 0 || std::size_t(id) >= n || seen[id])
            throw std::runtime_error("particle global ids are not a permutation of 0..n-1 (id " +
                                     std::to_string(id) + " at row " + std::to_string(k) + ")");
        seen[id] = 1;
    }
}
} // namespace Impl

// Host copy of the owned particles, rows in global-id order.
template <class MemorySpace>
HostParticles hostCopyInGidOrder(ParticleSet<MemorySpace> const& p)
{
    std::size_t const n = std::size_t(p.numOwned);
    HostParticles h(p.dim, p.numOwned);
    auto gid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.gid);
    Impl::checkGids(gid, n);
    auto src = p; // shallow: views only
    forEachParticleFieldPair(h, src,
                             [&](char const*, auto& dst, auto& view)
                             {
                                 auto m =
                                     Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), view);
                                 for (std::size_t k = 0; k < n; ++k)
                                     Impl::copyRow(dst, std::size_t(gid(k)), m, k);
                             });
    return h;
}

// Writes the rows of `h` back into the first rows of a particle set, row k to row k (a restart:
// the rows a rank holds, fetched from a checkpoint; tlsph::RunRanks::fetch). Rows past them (the
// mirror particles of symmetry planes) keep their contents.
template <class MemorySpace>
void restoreRows(HostParticles const& h, ParticleSet<MemorySpace>& p)
{
    std::size_t const n = std::size_t(h.numOwned);
    auto gid = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.gid);
    if (h.dim != p.dim || n > std::size_t(p.numTotal()))
        throw std::runtime_error("the saved state holds " + std::to_string(n) + " particles in " +
                                 std::to_string(h.dim) + "D, the case " + std::to_string(p.numTotal()) + " in " +
                                 std::to_string(p.dim) + "D");
    for (std::size_t k = 0; k < n; ++k)
        if (gid(k) != h.gid(k))
            throw std::runtime_error("the saved row " + std::to_string(k) + " is particle " + std::to_string(h.gid(k)) +
                                     ", not " + std::to_string(gid(k)));
    auto src = h;
    forEachParticleFieldPair(p, src,
                             [&](char const*, auto& view, auto& saved)
                             {
                                 auto m = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), view);
                                 for (std::size_t k = 0; k < n; ++k)
                                     Impl::copyRow(m, k, saved, k);
                                 Kokkos::deep_copy(view, m);
                             });
}
} // namespace tlsph
