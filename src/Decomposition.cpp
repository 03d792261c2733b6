// Partitions of the reference configuration and their halos (tlsph/Decomposition.hpp).
#include <tlsph/Decomposition.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace tlsph
{
char const* partitionMethodName(PartitionMethod m)
{
    return m == PartitionMethod::MortonRanges ? "Morton ranges" : "coordinate bisection";
}

namespace
{
// Recursive coordinate bisection of `ids` into parts first .. first + parts - 1.
void bisect(std::vector<std::array<double, 3>> const& X, std::vector<double> const& weight, int dim,
            std::vector<int>& ids, std::size_t begin, std::size_t end, int first, int parts, std::vector<int>& out)
{
    if (parts == 1)
    {
        for (std::size_t k = begin; k < end; ++k)
            out[std::size_t(ids[k])] = first;
        return;
    }
    // The longest extent of the part's bounding box (the lowest axis on a tie).
    int axis = 0;
    double longest = -1.0;
    for (int a = 0; a < dim; ++a)
    {
        double lo = X[std::size_t(ids[begin])][a], hi = lo;
        for (std::size_t k = begin; k < end; ++k)
        {
            lo = std::min(lo, X[std::size_t(ids[k])][a]);
            hi = std::max(hi, X[std::size_t(ids[k])][a]);
        }
        if (hi - lo > longest)
        {
            longest = hi - lo;
            axis = a;
        }
    }
    // Sorted along it (the index breaks ties: lattice planes hold many equal coordinates).
    std::sort(ids.begin() + long(begin), ids.begin() + long(end), [&](int a, int b) {
        double const xa = X[std::size_t(a)][axis], xb = X[std::size_t(b)][axis];
        return xa < xb || (xa == xb && a < b);
    });
    int const leftParts = parts / 2;
    double total = 0.0;
    for (std::size_t k = begin; k < end; ++k)
        total += weight[std::size_t(ids[k])];
    double const target = total * double(leftParts) / double(parts);
    // The cut nearest the target weight that leaves each side at least one particle per part.
    std::size_t const lowest = begin + std::size_t(leftParts), highest = end - std::size_t(parts - leftParts);
    std::size_t cut = lowest;
    double sum = 0.0, best = -1.0;
    for (std::size_t k = begin; k <= highest; ++k)
    {
        if (k >= lowest && (best < 0.0 || std::fabs(sum - target) < best))
        {
            best = std::fabs(sum - target);
            cut = k;
        }
        if (k < end)
            sum += weight[std::size_t(ids[k])];
    }
    bisect(X, weight, dim, ids, begin, cut, first, leftParts, out);
    bisect(X, weight, dim, ids, cut, end, first + leftParts, parts - leftParts, out);
}
} // namespace

std::vector<int> partitionParticles(std::vector<std::array<double, 3>> const& X, std::vector<double> const& weight,
                                    int parts, int dim, PartitionMethod method)
{
    std::size_t const n = X.size();
    if (parts < 1)
        throw std::invalid_argument("tlsph::partitionParticles: " + std::to_string(parts) +
                                    " parts; at least 1 is needed");
    if (std::size_t(parts) > n)
        throw std::invalid_argument("tlsph::partitionParticles: " + std::to_string(parts) + " parts for " +
                                    std::to_string(n) + " particles; each part needs one");
    if (weight.size() != n)
        throw std::invalid_argument("tlsph::partitionParticles: " + std::to_string(weight.size()) +
                                    " weights for " + std::to_string(n) + " particles");
    if (dim < 1 || dim > 3)
        throw std::invalid_argument("tlsph::partitionParticles: dimension " + std::to_string(dim));
    std::vector<int> out(n, 0);
    if (method == PartitionMethod::MortonRanges)
    {
        // Particle i goes to the part its weight's midpoint falls in: contiguous, balanced ranges.
        double const total = std::accumulate(weight.begin(), weight.end(), 0.0);
        double before = 0.0;
        for (std::size_t i = 0; i < n; ++i)
        {
            double const mid = total > 0.0 ? (before + 0.5 * weight[i]) / total : double(i) / double(n);
            out[i] = std::min(parts - 1, int(mid * parts));
            before += weight[i];
        }
        return out;
    }
    std::vector<int> ids(n);
    std::iota(ids.begin(), ids.end(), 0);
    bisect(X, weight, dim, ids, 0, n, 0, parts, out);
    return out;
}

std::vector<PartHalo> partHalos(std::vector<int> const& part, int parts, NeighborList<Kokkos::HostSpace> const& list,
                                std::vector<int> const& ghostSource)
{
    LocalIndex const n = list.numRows();
    if (part.size() != std::size_t(n))
        throw std::invalid_argument("tlsph::partHalos: " + std::to_string(part.size()) + " parts for " +
                                    std::to_string(n) + " rows");
    std::vector<PartHalo> out(static_cast<std::size_t>(parts));
    std::vector<std::pair<int, int>> reached; // (part, particle of another part), repeats included
    auto const rows = list.rows();
    for (LocalIndex i = 0; i < n; ++i)
    {
        int const r = part[std::size_t(i)];
        auto& h = out[std::size_t(r)];
        ++h.owned;
        h.weight += rows.count(i);
        for (PairIndex p = rows.begin(i); p < rows.end(i); p += rows.stride())
        {
            int const j = Impl::pairNeighbour(list.indices(p));
            int const source = j < n ? j : ghostSource.at(std::size_t(j - n));
            ++h.pairs;
            if (part[std::size_t(source)] != r)
            {
                ++h.remotePairs;
                reached.emplace_back(r, source);
            }
        }
    }
    std::sort(reached.begin(), reached.end());
    reached.erase(std::unique(reached.begin(), reached.end()), reached.end());
    for (auto const& [r, j] : reached)
        ++out[std::size_t(r)].halo;
    return out;
}

RankLayout rankLayout(std::vector<int> const& part, int rank, NeighborList<Kokkos::HostSpace> const& list,
                      std::vector<int> const& ghostSource, int layers)
{
    LocalIndex const n = list.numRows();
    if (part.size() != std::size_t(n))
        throw std::invalid_argument("tlsph::rankLayout: " + std::to_string(part.size()) + " parts for " +
                                    std::to_string(n) + " rows");
    if (layers < 1 || layers > 2)
        throw std::invalid_argument("tlsph::rankLayout: 1 or 2 halo layers, not " + std::to_string(layers));
    auto const rows = list.rows();
    int const parts = std::max(rank + 1, part.empty() ? 0 : *std::max_element(part.begin(), part.end()) + 1);
    auto sourceOf = [&](int j) { return j < n ? j : ghostSource.at(std::size_t(j - n)); };
    // Every part's halo, layer by layer: (part, particle) pairs, sorted and unique.
    std::vector<std::vector<int>> layer(std::size_t(layers) * std::size_t(parts));
    auto const L = [&](int l, int q) -> std::vector<int>& { return layer[std::size_t(l * parts + q)]; };
    auto neighbours = [&](int i, auto&& f)
    {
        for (PairIndex p = rows.begin(i); p < rows.end(i); p += rows.stride())
            f(sourceOf(Impl::pairNeighbour(list.indices(p))));
    };
    for (LocalIndex i = 0; i < n; ++i)
    {
        int const q = part[std::size_t(i)];
        neighbours(i, [&](int s) { if (part[std::size_t(s)] != q) L(0, q).push_back(s); });
    }
    for (int q = 0; q < parts; ++q)
    {
        auto& first = L(0, q);
        std::sort(first.begin(), first.end());
        first.erase(std::unique(first.begin(), first.end()), first.end());
        if (layers < 2)
            continue;
        auto& second = L(1, q);
        for (int s : first)
            neighbours(s, [&](int t) {
                if (part[std::size_t(t)] != q && !std::binary_search(first.begin(), first.end(), t))
                    second.push_back(t);
            });
        std::sort(second.begin(), second.end());
        second.erase(std::unique(second.begin(), second.end()), second.end());
    }
    RankLayout out;
    for (LocalIndex g = 0; g < n; ++g)
        if (part[std::size_t(g)] == rank)
            out.gid.push_back(g);
    out.numOwned = LocalIndex(out.gid.size());
    std::vector<LocalIndex> local(std::size_t(n), -1);
    for (LocalIndex k = 0; k < out.numOwned; ++k)
        local[std::size_t(out.gid[std::size_t(k)])] = k;
    // The halo, layer by layer, each by owner, then global id.
    for (int l = 0; l < layers; ++l)
    {
        std::vector<std::pair<int, int>> byOwner;
        for (int s : L(l, rank))
            byOwner.emplace_back(part[std::size_t(s)], s);
        std::sort(byOwner.begin(), byOwner.end());
        for (auto const& [owner, s] : byOwner)
        {
            local[std::size_t(s)] = LocalIndex(out.gid.size());
            out.gid.push_back(s);
        }
        if (l == 0)
            out.numRows = LocalIndex(out.gid.size());
    }
    // Sent to q: the owned particles in q's halo; received from q: q's particles in this halo;
    // both in global-id order (the order both sides agree on).
    for (int q = 0; q < parts; ++q)
    {
        if (q == rank)
            continue;
        std::vector<LocalIndex> send, receive;
        std::vector<int> theirs, mine;
        for (int l = 0; l < layers; ++l)
        {
            for (int s : L(l, q))
                if (part[std::size_t(s)] == rank)
                    theirs.push_back(s);
            for (int s : L(l, rank))
                if (part[std::size_t(s)] == q)
                    mine.push_back(s);
        }
        std::sort(theirs.begin(), theirs.end());
        std::sort(mine.begin(), mine.end());
        for (int s : theirs)
            send.push_back(local[std::size_t(s)]);
        for (int s : mine)
            receive.push_back(local[std::size_t(s)]);
        if (send.empty() && receive.empty())
            continue;
        out.neighbourRanks.push_back(q);
        out.send.push_back(std::move(send));
        out.receive.push_back(std::move(receive));
    }
    return out;
}

std::string describePartition(std::vector<PartHalo> const& parts, PartitionMethod method, std::size_t maxLines)
{
    long owned = 0, halo = 0, maxHalo = 0;
    double weight = 0.0, maxWeight = 0.0;
    for (auto const& p : parts)
    {
        owned += p.owned;
        halo += p.halo;
        maxHalo = std::max(maxHalo, p.halo);
        weight += p.weight;
        maxWeight = std::max(maxWeight, p.weight);
    }
    std::string out = fmt::format("  partition over {} ranks by {}:\n", parts.size(), partitionMethodName(method));
    auto line = [&](std::size_t r)
    {
        auto const& p = parts[r];
        out += fmt::format("    rank {:>4}: {:>10} particles, {:>9} halo ({:5.1f} %), {:>12} pairs ({:5.2f} % to the "
                           "halo)",
                           r, p.owned, p.halo, p.owned > 0 ? 100.0 * double(p.halo) / double(p.owned) : 0.0, p.pairs,
                           p.pairs > 0 ? 100.0 * double(p.remotePairs) / double(p.pairs) : 0.0);
        if (p.solverHalo > 0)
            out += fmt::format(", {} in the solver's two layers", p.solverHalo);
        out += "\n";
    };
    if (parts.size() <= maxLines)
        for (std::size_t r = 0; r < parts.size(); ++r)
            line(r);
    else
    {
        auto const [lo, hi] = std::minmax_element(parts.begin(), parts.end(),
                                                  [](PartHalo const& a, PartHalo const& b) { return a.halo < b.halo; });
        out += "    smallest halo:\n";
        line(std::size_t(lo - parts.begin()));
        out += "    largest halo:\n";
        line(std::size_t(hi - parts.begin()));
    }
    double const mean = parts.empty() ? 0.0 : weight / double(parts.size());
    out += fmt::format("    halo / owned {:.2f} % in all, largest halo {} particles; load imbalance (largest / mean "
                       "pairs) {:.3f}\n",
                       owned > 0 ? 100.0 * double(halo) / double(owned) : 0.0, maxHalo,
                       mean > 0.0 ? maxWeight / mean : 0.0);
    return out;
}
} // namespace tlsph
