#include "RunRanks.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <type_traits>

namespace tlsph
{
bool startedByMpiLauncher()
{
    for (char const* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "MPI_LOCALNRANKS"})
        if (std::getenv(v) != nullptr)
            return true;
    return false;
}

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

double RunRanks::max(double v) const
{
#ifdef TLSPH_HAVE_MPI
    if (many())
        MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MAX, comm_);
#endif
    return v;
}

void RunRanks::max(std::vector<double>& v) const
{
#ifdef TLSPH_HAVE_MPI
    if (many())
        MPI_Allreduce(MPI_IN_PLACE, v.data(), int(v.size()), MPI_DOUBLE, MPI_MAX, comm_);
#endif
    (void)v;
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
    return firstError(mine, rank_); // the lowest rank with an error
}

std::string RunRanks::firstError(std::string const& mine, long order) const
{
#ifdef TLSPH_HAVE_MPI
    if (!many())
        return mine;
    struct
    {
        long order;
        int rank;
    } first{mine.empty() ? std::numeric_limits<long>::max() : order, mine.empty() ? size_ : rank_};
    MPI_Allreduce(MPI_IN_PLACE, &first, 1, MPI_LONG_INT, MPI_MINLOC, comm_);
    if (first.rank >= size_)
        return "";
    long length = long(mine.size());
    MPI_Bcast(&length, 1, MPI_LONG, first.rank, comm_);
    std::string out = rank_ == first.rank ? mine : std::string(std::size_t(length), ' ');
    MPI_Bcast(out.data(), int(length), MPI_CHAR, first.rank, comm_);
    return out;
#else
    (void)order;
    return mine;
#endif
}

FileComm RunRanks::fileComm() const
{
#ifdef TLSPH_HAVE_MPI
    return many() ? comm_ : MPI_COMM_NULL;
#else
    return oneProcess;
#endif
}

std::string RunRanks::fromRoot(std::string const& v) const
{
#ifdef TLSPH_HAVE_MPI
    if (!many())
        return v;
    long const length = fromRoot(long(v.size()));
    std::string out = root() ? v : std::string(std::size_t(length), ' ');
    MPI_Bcast(out.data(), int(length), MPI_CHAR, 0, comm_);
    return out;
#else
    return v;
#endif
}

long RunRanks::sumBefore(long v) const
{
    long out = 0;
#ifdef TLSPH_HAVE_MPI
    if (many())
        MPI_Exscan(&v, &out, 1, MPI_LONG, MPI_SUM, comm_);
#endif
    (void)v;
    return rank_ == 0 ? 0 : out; // MPI_Exscan leaves rank 0's undefined
}

Rows RunRanks::block(std::size_t total) const
{
    std::size_t const units = (total + fileUnitRows - 1) / fileUnitRows;
    std::size_t const p = std::size_t(size_), r = std::size_t(rank_);
    std::size_t const first = std::min(total, units * r / p * fileUnitRows);
    std::size_t const last = std::min(total, units * (r + 1) / p * fileUnitRows);
    return {first, last - first, total};
}

namespace
{
// Rows of `width` values: row at[k] of `to` = row k of `from`.
template <class T>
void placeRows(T* to, std::vector<T> const& from, std::vector<std::size_t> const& at, std::size_t width)
{
    for (std::size_t k = 0; k < at.size(); ++k)
        std::memcpy(to + at[k] * width, from.data() + k * width, width * sizeof(T));
}

// Rows of `width` values picked from `from`: row k = from's row rows[k].
template <class T>
std::vector<T> pickRows(T const* from, std::vector<std::size_t> const& rows, std::size_t width)
{
    std::vector<T> out(rows.size() * width);
    for (std::size_t k = 0; k < rows.size(); ++k)
        std::memcpy(out.data() + k * width, from + rows[k] * width, width * sizeof(T));
    return out;
}

#ifdef TLSPH_HAVE_MPI
// The first row of every rank's block (and the total after the last).
std::vector<std::size_t> blockFirsts(std::size_t total, int size)
{
    std::size_t const units = (total + fileUnitRows - 1) / fileUnitRows;
    std::vector<std::size_t> f(std::size_t(size) + 1);
    for (std::size_t r = 0; r <= std::size_t(size); ++r)
        f[r] = std::min(total, units * r / std::size_t(size) * fileUnitRows);
    return f;
}

int blockOwner(std::vector<std::size_t> const& firsts, std::size_t g)
{
    return int(std::upper_bound(firsts.begin(), firsts.end(), g) - firsts.begin()) - 1;
}

// Sends `values`, grouped by destination (count[r] of them to rank r), and returns what every
// rank sent here, source by source (their counts in `received`). Counts are in elements of one
// contiguous MPI type per T; more than 2^31 - 1 of them at once is refused on every rank.
template <class T>
std::vector<T> exchangeAll(std::vector<T> const& values, std::vector<long> const& count, MPI_Comm comm,
                           std::vector<long>* received = nullptr)
{
    int const size = int(count.size());
    std::vector<long> from(count.size());
    MPI_Alltoall(count.data(), 1, MPI_LONG, from.data(), 1, MPI_LONG, comm);
    std::vector<int> sc(count.size()), so(count.size()), rc(count.size()), ro(count.size());
    long const limit = long(std::numeric_limits<int>::max());
    long s = 0, r = 0;
    int tooMany = 0;
    for (int k = 0; k < size; ++k)
    {
        sc[k] = int(std::min(count[k], limit));
        so[k] = int(std::min(s, limit));
        rc[k] = int(std::min(from[k], limit));
        ro[k] = int(std::min(r, limit));
        s += count[k];
        r += from[k];
        tooMany = tooMany || s > limit || r > limit;
    }
    MPI_Allreduce(MPI_IN_PLACE, &tooMany, 1, MPI_INT, MPI_MAX, comm); // every rank throws, or none
    if (tooMany)
        throw std::runtime_error("tlsph: more than 2^31 values of one field moved between ranks at once (use more "
                                 "ranks)");
    MPI_Datatype type;
    MPI_Type_contiguous(int(sizeof(T)), MPI_BYTE, &type);
    MPI_Type_commit(&type);
    std::vector<T> out(std::size_t(r) + 1); // + 1: a valid buffer when nothing comes
    MPI_Alltoallv(values.empty() ? out.data() : values.data(), sc.data(), so.data(), type, out.data(), rc.data(),
                  ro.data(), type, comm);
    MPI_Type_free(&type);
    out.pop_back();
    if (received)
        *received = from;
    return out;
}

template <class T>
std::vector<long> times(std::vector<long> c, T w)
{
    for (auto& x : c)
        x *= long(w);
    return c;
}

// Every rank's values on rank 0, rank after rank.
template <class T>
std::vector<T> gatherOnRoot(std::vector<T> const& mine, MPI_Comm comm, int size, int rank)
{
    long const n = long(mine.size());
    std::vector<long> all(std::size_t(size), 0);
    MPI_Gather(&n, 1, MPI_LONG, all.data(), 1, MPI_LONG, 0, comm);
    std::vector<int> counts(all.size(), 0), offsets(all.size(), 0);
    long total = 0;
    for (int r = 0; r < size; ++r)
    {
        counts[std::size_t(r)] = int(all[std::size_t(r)] * long(sizeof(T)));
        offsets[std::size_t(r)] = int(total * long(sizeof(T)));
        total += all[std::size_t(r)];
    }
    std::vector<T> out(rank == 0 ? std::size_t(total) + 1 : 1);
    MPI_Gatherv(mine.empty() ? out.data() : mine.data(), int(n * long(sizeof(T))), MPI_BYTE, out.data(),
                counts.data(), offsets.data(), MPI_BYTE, 0, comm);
    out.pop_back();
    return out;
}
#endif
} // namespace

std::vector<std::uint64_t> RunRanks::onRoot(std::vector<std::uint64_t> const& mine) const
{
#ifdef TLSPH_HAVE_MPI
    if (many())
        return gatherOnRoot(mine, comm_, size_, rank_);
#endif
    return mine;
}

HostParticles RunRanks::toBlock(HostParticles const& owned, std::size_t total) const
{
#ifdef TLSPH_HAVE_MPI
    if (!many())
#endif
    {
        if (std::size_t(owned.numOwned) != total)
            throw std::runtime_error("tlsph: " + std::to_string(owned.numOwned) + " particles, expected " +
                                     std::to_string(total));
        return hostCopyInGidOrder(owned); // one rank: its rows in global-id order
    }
#ifdef TLSPH_HAVE_MPI
    Rows const mine = block(total);
    auto const firsts = blockFirsts(total, size_);
    std::size_t const n = std::size_t(owned.numOwned);
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return owned.gid(a) < owned.gid(b); });
    std::vector<GlobalId> gid(n);
    std::vector<long> count(std::size_t(size_), 0);
    std::string bad;
    for (std::size_t k = 0; k < n; ++k)
    {
        gid[k] = owned.gid(order[k]);
        if (gid[k] < 0 || std::size_t(gid[k]) >= total)
            bad = "particle global id " + std::to_string(gid[k]) + " is not in 0 .. " + std::to_string(total - 1);
        else
            ++count[std::size_t(blockOwner(firsts, std::size_t(gid[k])))];
    }
    bad = firstError(bad);
    if (!bad.empty())
        throw std::runtime_error("tlsph: " + bad);
    auto const got = exchangeAll(gid, count, comm_);
    std::vector<std::size_t> at(got.size());
    std::vector<char> seen(mine.count, 0);
    for (std::size_t k = 0; k < got.size() && bad.empty(); ++k)
    {
        std::size_t const g = std::size_t(got[k]);
        if (g < mine.first || g >= mine.first + mine.count || seen[g - mine.first])
            bad = "particle global id " + std::to_string(g) + " is on two ranks";
        else
            seen[g - mine.first] = 1;
        at[k] = g - mine.first;
    }
    if (bad.empty() && got.size() != mine.count)
        bad = "rank " + std::to_string(rank_) + " received " + std::to_string(got.size()) + " of the " +
              std::to_string(mine.count) + " particles of its block";
    bad = firstError(bad);
    if (!bad.empty())
        throw std::runtime_error("tlsph: the ranks' particles are not 0 .. n - 1 once each: " + bad);
    HostParticles out(owned.dim, LocalIndex(mine.count));
    auto src = owned;
    forEachParticleFieldPair(out, src,
                             [&](char const*, auto& to, auto& from)
                             {
                                 std::size_t const w = Impl::rowWidth(from);
                                 auto const recv = exchangeAll(pickRows(from.data(), order, w), times(count, w), comm_);
                                 placeRows(to.data(), recv, at, w);
                             });
    return out;
#endif
}

SolverState RunRanks::toBlock(SolverState const& mine, std::size_t total) const
{
    (void)total; // one rank: every row
#ifdef TLSPH_HAVE_MPI
    if (!many())
#endif
        return mine; // tlsph::Solver::state: every row, in global-id order
#ifdef TLSPH_HAVE_MPI
    Rows const rows = block(total);
    auto const firsts = blockFirsts(total, size_);
    std::size_t const n = mine.gid.size();
    std::vector<long> count(std::size_t(size_), 0), pairs(std::size_t(size_), 0);
    bool const hasPairs = max(int(!mine.rowLength.empty())) != 0; // a rank may own no rows
    bool const hasIntegrity = max(int(!mine.pairIntegrity.empty())) != 0;
    for (std::size_t k = 0; k < n; ++k) // ascending: grouped by owner
    {
        int const r = blockOwner(firsts, std::size_t(mine.gid[k]));
        ++count[std::size_t(r)];
        if (hasPairs)
            pairs[std::size_t(r)] += mine.rowLength[k];
    }
    SolverState out;
    out.brokenPairs = mine.brokenPairs; // global already (tlsph::Solver::brokenPairs)
    out.frictionWork = mine.frictionWork;
    out.contactSearched = mine.contactSearched;
    auto const got = exchangeAll(mine.gid, count, comm_);
    std::vector<std::size_t> at(got.size());
    for (std::size_t k = 0; k < got.size(); ++k)
        at[k] = std::size_t(got[k]) - rows.first;
    for (std::size_t k = 0; k < rows.count; ++k)
        out.gid.push_back(long(rows.first + k));
    for (auto const& f : mine.fields)
    {
        SolverState::Field g;
        g.name = f.name;
        g.components = f.components;
        g.values.resize(rows.count * std::size_t(f.components));
        placeRows(g.values.data(), exchangeAll(f.values, times(count, f.components), comm_), at,
                  std::size_t(f.components));
        out.fields.push_back(std::move(g));
    }
    if (!hasPairs)
        return out;
    // The rows' pairs, received row after row, moved to their rows' places in the block.
    auto const length = exchangeAll(mine.rowLength, count, comm_);
    out.rowLength.assign(rows.count, 0);
    for (std::size_t k = 0; k < got.size(); ++k)
        out.rowLength[at[k]] = length[k];
    std::vector<long> start(rows.count + 1, 0);
    for (std::size_t r = 0; r < rows.count; ++r)
        start[r + 1] = start[r] + out.rowLength[r];
    auto placePairs = [&](auto const& received, auto& to)
    {
        to.resize(std::size_t(start[rows.count]));
        long from = 0;
        for (std::size_t k = 0; k < got.size(); ++k)
        {
            std::copy_n(received.begin() + from, length[k], to.begin() + start[at[k]]);
            from += length[k];
        }
    };
    placePairs(exchangeAll(mine.pairMask, pairs, comm_), out.pairMask);
    if (hasIntegrity)
        placePairs(exchangeAll(mine.pairIntegrity, pairs, comm_), out.pairIntegrity);
    return out;
#endif
}

HostParticles RunRanks::fetch(HostParticles const& block, Rows rows, std::vector<GlobalId> const& wanted) const
{
    HostParticles out(block.dim, LocalIndex(wanted.size()));
    auto src = block;
#ifdef TLSPH_HAVE_MPI
    if (!many())
#endif
    {
        std::vector<std::size_t> at(wanted.size());
        for (std::size_t k = 0; k < wanted.size(); ++k)
        {
            if (wanted[k] < 0 || std::size_t(wanted[k]) >= rows.count)
                throw std::runtime_error("tlsph: no particle " + std::to_string(wanted[k]) + " in the saved rows");
            at[k] = std::size_t(wanted[k]);
        }
        forEachParticleFieldPair(out, src,
                                 [&](char const*, auto& to, auto& from)
                                 {
                                     std::size_t const w = Impl::rowWidth(from);
                                     auto const picked = pickRows(from.data(), at, w);
                                     std::copy(picked.begin(), picked.end(), to.data());
                                 });
        return out;
    }
#ifdef TLSPH_HAVE_MPI
    auto const firsts = blockFirsts(rows.total, size_);
    std::vector<std::size_t> order(wanted.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::string bad;
    for (auto g : wanted)
        if (g < 0 || std::size_t(g) >= rows.total)
            bad = "no particle " + std::to_string(g) + " in the saved rows";
    bad = firstError(bad);
    if (!bad.empty())
        throw std::runtime_error("tlsph: " + bad);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return wanted[a] < wanted[b]; });
    std::vector<GlobalId> ask(wanted.size());
    std::vector<long> count(std::size_t(size_), 0);
    for (std::size_t k = 0; k < order.size(); ++k)
    {
        ask[k] = wanted[order[k]];
        ++count[std::size_t(blockOwner(firsts, std::size_t(ask[k])))];
    }
    std::vector<long> asked;
    auto const requests = exchangeAll(ask, count, comm_, &asked);
    std::vector<std::size_t> rowsAsked(requests.size());
    for (std::size_t k = 0; k < requests.size(); ++k)
        rowsAsked[k] = std::size_t(requests[k]) - rows.first;
    forEachParticleFieldPair(out, src,
                             [&](char const*, auto& to, auto& from)
                             {
                                 std::size_t const w = Impl::rowWidth(from);
                                 auto const answer =
                                     exchangeAll(pickRows(from.data(), rowsAsked, w), times(asked, w), comm_);
                                 placeRows(to.data(), answer, order, w);
                             });
    return out;
#endif
}

SolverState RunRanks::fetch(SolverState const& block, Rows rows, std::vector<long> const& wanted) const
{
    SolverState out;
    out.brokenPairs = block.brokenPairs;
    out.frictionWork = block.frictionWork;
    out.contactSearched = block.contactSearched;
    out.gid = wanted;
    for (auto const& f : block.fields)
        out.fields.push_back({f.name, f.components, {}});
    std::vector<long> start(block.rowLength.size() + 1, 0);
    for (std::size_t r = 0; r < block.rowLength.size(); ++r)
        start[r + 1] = start[r] + block.rowLength[r];
    // The answer to requests for the block's rows `at` (perRank[r] of them from rank r, in rank
    // order): send(values, values per row, values per rank or null) for the fields, then the row
    // lengths and the pairs.
    auto answer = [&](std::vector<std::size_t> const& at, std::vector<long> const& perRank, bool pairs,
                      bool integrity, auto&& send)
    {
        for (auto const& f : block.fields)
            send(pickRows(f.values.data(), at, std::size_t(f.components)), f.components, nullptr);
        if (!pairs)
            return;
        std::vector<long> length(at.size()), pairsPerRank(perRank.size(), 0);
        std::vector<std::uint8_t> mask;
        std::vector<double> phi;
        std::size_t k = 0;
        for (std::size_t r = 0; r < perRank.size(); ++r)
            for (long m = 0; m < perRank[r]; ++m, ++k)
            {
                auto const b = start[at[k]], e = start[at[k] + 1];
                length[k] = e - b;
                pairsPerRank[r] += e - b;
                mask.insert(mask.end(), block.pairMask.begin() + b, block.pairMask.begin() + e);
                if (integrity)
                    phi.insert(phi.end(), block.pairIntegrity.begin() + b, block.pairIntegrity.begin() + e);
            }
        send(std::move(length), 1, nullptr);
        send(std::move(mask), 0, &pairsPerRank);
        if (integrity)
            send(std::move(phi), 0, &pairsPerRank);
    };
    std::size_t field = 0;
    auto store = [&](auto&& got)
    {
        using T = typename std::decay_t<decltype(got)>::value_type;
        if constexpr (std::is_same_v<T, double>)
        {
            if (field < out.fields.size())
                out.fields[field++].values = std::move(got);
            else
                out.pairIntegrity = std::move(got);
        }
        else if constexpr (std::is_same_v<T, long>)
            out.rowLength = std::move(got);
        else
            out.pairMask = std::move(got);
    };
#ifdef TLSPH_HAVE_MPI
    if (!many())
#endif
    {
        std::vector<std::size_t> at(wanted.size());
        for (std::size_t k = 0; k < wanted.size(); ++k)
        {
            if (wanted[k] < long(rows.first) || std::size_t(wanted[k]) >= rows.first + rows.count)
                throw std::runtime_error("tlsph: no particle " + std::to_string(wanted[k]) + " in the saved rows");
            at[k] = std::size_t(wanted[k]) - rows.first;
        }
        answer(at, {long(at.size())}, !block.rowLength.empty(), !block.pairIntegrity.empty(),
               [&](auto&& values, int, std::vector<long> const*) { store(std::move(values)); });
        return out;
    }
#ifdef TLSPH_HAVE_MPI
    std::string bad;
    for (long g : wanted)
        if (g < 0 || std::size_t(g) >= rows.total)
            bad = "no particle " + std::to_string(g) + " in the saved rows";
    bad = firstError(bad);
    if (!bad.empty())
        throw std::runtime_error("tlsph: " + bad);
    auto const firsts = blockFirsts(rows.total, size_);
    std::vector<long> count(std::size_t(size_), 0);
    for (long g : wanted) // ascending: grouped by owner
        ++count[std::size_t(blockOwner(firsts, std::size_t(g)))];
    std::vector<long> asked;
    auto const requests = exchangeAll(wanted, count, comm_, &asked);
    std::vector<std::size_t> at(requests.size());
    for (std::size_t k = 0; k < requests.size(); ++k)
        at[k] = std::size_t(requests[k]) - rows.first;
    // A rank's block may hold no rows: the pair list is there if any rank has one.
    bool const pairs = max(int(!block.rowLength.empty())) != 0;
    bool const integrity = max(int(!block.pairIntegrity.empty())) != 0;
    answer(at, asked, pairs, integrity,
           [&](auto&& values, int width, std::vector<long> const* perRank)
           { store(exchangeAll(values, perRank ? *perRank : times(asked, width), comm_)); });
    return out;
#endif
}
} // namespace tlsph
