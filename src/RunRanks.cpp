#include "RunRanks.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <type_traits>

namespace tlsph
{
RunRanks::RunRanks(bool alone)
{
#ifdef TLSPH_HAVE_MPI
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (initialised && !alone)
    {
        comm_ = MPI_COMM_WORLD;
        MPI_Comm_rank(comm_, &rank_);
        MPI_Comm_size(comm_, &size_);
    }
#else
    (void)alone;
#endif
}

long RunRanks::sum(long v) const
{
#ifdef TLSPH_HAVE_MPI
    if (many())
        MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_LONG, MPI_SUM, comm_);
#endif
    return v;
}

void RunRanks::sum(std::vector<double>& v) const
{
#ifdef TLSPH_HAVE_MPI
    if (many() && !v.empty())
        MPI_Allreduce(MPI_IN_PLACE, v.data(), int(v.size()), MPI_DOUBLE, MPI_SUM, comm_);
#else
    (void)v;
#endif
}

int RunRanks::max(int v) const
{
#ifdef TLSPH_HAVE_MPI
    if (many())
        MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_MAX, comm_);
#endif
    return v;
}

long RunRanks::fromRoot(long v) const
{
#ifdef TLSPH_HAVE_MPI
    if (many())
        MPI_Bcast(&v, 1, MPI_LONG, 0, comm_);
#endif
    return v;
}

std::string RunRanks::firstError(std::string const& mine) const
{
#ifdef TLSPH_HAVE_MPI
    if (!many())
        return mine;
    int first = mine.empty() ? size_ : rank_;
    MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_INT, MPI_MIN, comm_);
    if (first == size_)
        return "";
    long length = long(mine.size());
    MPI_Bcast(&length, 1, MPI_LONG, first, comm_);
    std::string out = rank_ == first ? mine : std::string(std::size_t(length), ' ');
    MPI_Bcast(out.data(), int(length), MPI_CHAR, first, comm_);
    return out;
#else
    return mine;
#endif
}

#ifdef TLSPH_HAVE_MPI
namespace
{
// Every rank's values on rank 0, rank by rank (counts: how many each rank sent).
template <class T>
std::vector<T> gatherOnRoot(std::vector<T> const& mine, MPI_Comm comm, int size, int rank, std::vector<long>* counts = nullptr)
{
    long const bytes = long(mine.size() * sizeof(T));
    std::vector<long> all(std::size_t(size), 0);
    MPI_Gather(&bytes, 1, MPI_LONG, all.data(), 1, MPI_LONG, 0, comm);
    std::vector<int> sizes(static_cast<std::size_t>(size)), offsets(static_cast<std::size_t>(size), 0);
    long total = 0;
    for (int r = 0; r < size; ++r)
    {
        if (all[std::size_t(r)] > long(std::numeric_limits<int>::max()) || total > long(std::numeric_limits<int>::max()))
            throw std::runtime_error("tlsph: more than 2 GiB of one field gathered on rank 0 (use fewer particles per "
                                     "file or the parallel HDF5 writer)");
        sizes[std::size_t(r)] = int(all[std::size_t(r)]);
        offsets[std::size_t(r)] = int(total);
        total += all[std::size_t(r)];
    }
    std::vector<T> out(rank == 0 ? std::size_t(total) / sizeof(T) : 0);
    MPI_Gatherv(mine.data(), int(bytes), MPI_BYTE, out.data(), sizes.data(), offsets.data(), MPI_BYTE, 0, comm);
    if (counts)
    {
        counts->resize(std::size_t(size));
        for (int r = 0; r < size; ++r)
            (*counts)[std::size_t(r)] = all[std::size_t(r)] / long(sizeof(T));
    }
    return out;
}
} // namespace
#endif

HostParticles RunRanks::gather(HostParticles const& owned) const
{
#ifdef TLSPH_HAVE_MPI
    if (!many())
#endif
        return hostCopyInGidOrder(owned); // one rank: its rows in global-id order
#ifdef TLSPH_HAVE_MPI
    std::vector<GlobalId> gid(owned.gid.data(), owned.gid.data() + owned.numOwned);
    auto const allGid = gatherOnRoot(gid, comm_, size_, rank_);
    HostParticles out(owned.dim, root() ? LocalIndex(allGid.size()) : 0);
    if (root())
        Impl::checkGids(Kokkos::View<GlobalId const*, Kokkos::HostSpace, Kokkos::MemoryUnmanaged>(allGid.data(), allGid.size()),
                        allGid.size());
    auto src = owned;
    forEachParticleFieldPair(out, src,
                             [&](char const*, auto& to, auto& from)
                             {
                                 using T = typename std::decay_t<decltype(from)>::non_const_value_type;
                                 using View = std::decay_t<decltype(from)>;
                                 std::size_t row = 1; // values per particle (static extents)
                                 for (int r = 1; r < int(View::rank); ++r)
                                     row *= from.extent(r);
                                 std::vector<T> mine(from.data(), from.data() + from.span());
                                 auto const all = gatherOnRoot(mine, comm_, size_, rank_);
                                 if (!root())
                                     return;
                                 for (std::size_t k = 0; k < allGid.size(); ++k)
                                     std::memcpy(to.data() + std::size_t(allGid[k]) * row, all.data() + k * row,
                                                 row * sizeof(T));
                             });
    return out;
#endif
}

SolverState RunRanks::gather(SolverState const& mine) const
{
#ifdef TLSPH_HAVE_MPI
    if (!many())
#endif
        return mine;
#ifdef TLSPH_HAVE_MPI
    SolverState out;
    out.brokenPairs = mine.brokenPairs; // global already (tlsph::Solver::brokenPairs)
    out.frictionWork = mine.frictionWork;
    out.contactSearched = mine.contactSearched;
    std::vector<long> rowsPerRank;
    auto const gid = gatherOnRoot(mine.gid, comm_, size_, rank_, &rowsPerRank);
    std::size_t const n = gid.size();
    // Position of each gathered row in global-id order.
    std::vector<std::size_t> rowOfGid(n);
    for (std::size_t k = 0; k < n; ++k)
        rowOfGid[std::size_t(gid[k])] = k;
    for (auto const& f : mine.fields)
    {
        auto const all = gatherOnRoot(f.values, comm_, size_, rank_);
        SolverState::Field g;
        g.name = f.name;
        g.components = f.components;
        if (root())
        {
            std::size_t const c = std::size_t(f.components);
            g.values.resize(n * c);
            for (std::size_t k = 0; k < n; ++k)
                std::copy_n(all.begin() + long(k * c), c, g.values.begin() + long(std::size_t(gid[k]) * c));
        }
        out.fields.push_back(std::move(g));
    }
    auto const length = gatherOnRoot(mine.rowLength, comm_, size_, rank_);
    auto const mask = gatherOnRoot(mine.pairMask, comm_, size_, rank_);
    auto const phi = gatherOnRoot(mine.pairIntegrity, comm_, size_, rank_);
    if (!root() || length.empty())
        return out;
    // The rows' pairs, gathered rank by rank, moved into global-id order.
    std::vector<long> gatheredStart(n + 1, 0);
    for (std::size_t k = 0; k < n; ++k)
        gatheredStart[k + 1] = gatheredStart[k] + length[k];
    out.rowLength.resize(n);
    for (std::size_t g = 0; g < n; ++g)
        out.rowLength[g] = length[rowOfGid[g]];
    out.pairMask.reserve(mask.size());
    out.pairIntegrity.reserve(phi.size());
    for (std::size_t g = 0; g < n; ++g)
    {
        std::size_t const k = rowOfGid[g];
        out.pairMask.insert(out.pairMask.end(), mask.begin() + gatheredStart[k], mask.begin() + gatheredStart[k + 1]);
        if (!phi.empty())
            out.pairIntegrity.insert(out.pairIntegrity.end(), phi.begin() + gatheredStart[k],
                                     phi.begin() + gatheredStart[k + 1]);
    }
    for (std::size_t g = 0; g < n; ++g)
        out.gid.push_back(long(g));
    return out;
#endif
}
} // namespace tlsph
