// Partitions of the reference configuration and their halos (tlsph/Decomposition.hpp).
#include <tlsph/Decomposition.hpp>
#include <tlsph/SpaceFillingCurve.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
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
// The doubles' order as unsigned integers (for the bisection of a coordinate).
std::uint64_t orderedKey(double x)
{
    std::uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    return (u >> 63) ? ~u : (u | (std::uint64_t(1) << 63));
}
double fromOrderedKey(std::uint64_t k)
{
    std::uint64_t const u = (k >> 63) ? (k & ~(std::uint64_t(1) << 63)) : ~k;
    double x;
    std::memcpy(&x, &u, sizeof x);
    return x;
}
} // namespace

int BisectionTree::partOf(std::array<double, 3> const& X, GlobalId gid) const
{
    int n = 0;
    while (nodes[std::size_t(n)].axis >= 0)
    {
        auto const& node = nodes[std::size_t(n)];
        std::uint64_t const k = orderedKey(X[std::size_t(node.axis)]), cut = orderedKey(node.value);
        n = (k < cut || (k == cut && gid < node.gidBound)) ? node.left : node.right;
    }
    return nodes[std::size_t(n)].firstPart;
}

std::array<std::array<double, 3>, 2> BisectionTree::box(int part) const
{
    double const inf = std::numeric_limits<double>::infinity();
    std::array<std::array<double, 3>, 2> b{{{-inf, -inf, -inf}, {inf, inf, inf}}};
    int n = 0;
    while (nodes[std::size_t(n)].axis >= 0)
    {
        auto const& node = nodes[std::size_t(n)];
        auto const& left = nodes[std::size_t(node.left)];
        std::size_t const a = std::size_t(node.axis);
        if (part < left.firstPart + left.parts)
        {
            b[1][a] = std::min(b[1][a], node.value);
            n = node.left;
        }
        else
        {
            b[0][a] = std::max(b[0][a], node.value);
            n = node.right;
        }
    }
    return b;
}

double BisectionTree::distanceTo(int part, std::array<double, 3> const& X, int dim) const
{
    auto const b = box(part);
    double d2 = 0.0;
    for (std::size_t a = 0; a < std::size_t(dim); ++a)
    {
        double const out = X[a] < b[0][a] ? b[0][a] - X[a] : X[a] > b[1][a] ? X[a] - b[1][a] : 0.0;
        d2 += out * out;
    }
    return std::sqrt(d2);
}

BisectionTree bisectionTree(std::vector<std::array<double, 3>> const& X, std::vector<GlobalId> const& gid,
                            std::vector<double> const& weight, int parts, int dim, PointReductions const& reduce)
{
    std::size_t const n = X.size();
    if (parts < 1)
        throw std::invalid_argument("tlsph::bisectionTree: " + std::to_string(parts) + " parts; at least 1 is needed");
    if (gid.size() != n || weight.size() != n)
        throw std::invalid_argument("tlsph::bisectionTree: " + std::to_string(n) + " points, " +
                                    std::to_string(gid.size()) + " ids and " + std::to_string(weight.size()) +
                                    " weights");
    auto sum = [&](std::vector<double>& v) { if (reduce.sum) reduce.sum(v); };
    auto max = [&](std::vector<double>& v) { if (reduce.max) reduce.max(v); };
    BisectionTree tree;
    tree.nodes.push_back({0, parts});
    std::vector<int> node(n, 0); // every point's node
    std::vector<int> active;     // the nodes to cut at this level
    if (parts > 1)
        active.push_back(0);
    while (!active.empty())
    {
        std::size_t const G = active.size();
        std::vector<int> group(tree.nodes.size(), -1);
        for (std::size_t g = 0; g < G; ++g)
            group[std::size_t(active[g])] = int(g);
        auto groupOf = [&](std::size_t i) { return group[std::size_t(node[i])]; };
        // Each group's bounding box (the maxima of x and -x), largest id, weight and count.
        double const inf = std::numeric_limits<double>::infinity();
        std::vector<double> box(G * 7, -inf), totals(G * 2, 0.0);
        for (std::size_t i = 0; i < n; ++i)
        {
            int const g = groupOf(i);
            if (g < 0)
                continue;
            for (std::size_t a = 0; a < 3; ++a)
            {
                box[std::size_t(g) * 7 + a] = std::max(box[std::size_t(g) * 7 + a], X[i][a]);
                box[std::size_t(g) * 7 + 3 + a] = std::max(box[std::size_t(g) * 7 + 3 + a], -X[i][a]);
            }
            box[std::size_t(g) * 7 + 6] = std::max(box[std::size_t(g) * 7 + 6], double(gid[i]));
            totals[std::size_t(g) * 2] += weight[i];
            totals[std::size_t(g) * 2 + 1] += 1.0;
        }
        max(box);
        sum(totals);
        std::vector<int> axis(G, 0);
        std::vector<double> target(G);
        std::vector<std::uint64_t> lo(G), hi(G);
        for (std::size_t g = 0; g < G; ++g)
        {
            auto const& nd = tree.nodes[std::size_t(active[g])];
            if (totals[g * 2 + 1] < double(nd.parts))
                throw std::invalid_argument("tlsph::bisectionTree: " + std::to_string(long(totals[g * 2 + 1])) +
                                            " particles for " + std::to_string(nd.parts) + " parts; each part needs one");
            double longest = -1.0;
            for (int a = 0; a < dim; ++a)
            {
                double const extent = box[g * 7 + std::size_t(a)] + box[g * 7 + 3 + std::size_t(a)];
                if (extent > longest)
                {
                    longest = extent;
                    axis[g] = a;
                }
            }
            target[g] = totals[g * 2] * double(nd.parts / 2) / double(nd.parts);
            lo[g] = orderedKey(-box[g * 7 + 3 + std::size_t(axis[g])]);
            hi[g] = orderedKey(box[g * 7 + std::size_t(axis[g])]);
        }
        auto key = [&](std::size_t i, std::size_t g) { return orderedKey(X[i][std::size_t(axis[g])]); };
        // Every group's smallest bound in [lo, hi] at which the weight of the points `atOrBelow`
        // it reaches the target: a bisection of the bound, all groups in one sum per halving.
        std::vector<double> below(G);
        auto search = [&](auto& lo, auto& hi, auto const& atOrBelow)
        {
            auto open = [&]
            {
                for (std::size_t g = 0; g < G; ++g)
                    if (lo[g] < hi[g])
                        return true;
                return false;
            };
            auto mid = lo;
            while (open())
            {
                for (std::size_t g = 0; g < G; ++g)
                    mid[g] = lo[g] + (hi[g] - lo[g]) / 2;
                std::fill(below.begin(), below.end(), 0.0);
                for (std::size_t i = 0; i < n; ++i)
                {
                    int const g = groupOf(i);
                    if (g >= 0 && atOrBelow(i, std::size_t(g), mid[std::size_t(g)]))
                        below[std::size_t(g)] += weight[i];
                }
                sum(below);
                for (std::size_t g = 0; g < G; ++g)
                    if (lo[g] < hi[g])
                    {
                        if (below[g] >= target[g])
                            hi[g] = mid[g];
                        else
                            lo[g] = mid[g] + 1;
                    }
            }
        };
        // The plane: the smallest coordinate c with the weight at or below c reaching the target.
        search(lo, hi, [&](std::size_t i, std::size_t g, std::uint64_t c) { return key(i, g) <= c; });
        std::vector<std::uint64_t> const plane = lo;
        // In the plane: the smallest id with the weight at or below (plane, id) reaching the target.
        std::vector<GlobalId> glo(G, 0), ghi(G);
        for (std::size_t g = 0; g < G; ++g)
            ghi[g] = GlobalId(box[g * 7 + 6]);
        search(glo, ghi, [&](std::size_t i, std::size_t g, GlobalId id) {
            std::uint64_t const k = key(i, g);
            return k < plane[g] || (k == plane[g] && gid[i] <= id);
        });
        // The cut before or after that particle, whichever is nearer the target (before on a tie).
        std::vector<double> sides(G * 4, 0.0); // weight before, weight up to it, count before, count up to it
        for (std::size_t i = 0; i < n; ++i)
        {
            int const g = groupOf(i);
            if (g < 0)
                continue;
            std::uint64_t const k = key(i, std::size_t(g));
            bool const less = k < plane[std::size_t(g)] || (k == plane[std::size_t(g)] && gid[i] < glo[std::size_t(g)]);
            bool const upTo = less || (k == plane[std::size_t(g)] && gid[i] == glo[std::size_t(g)]);
            sides[std::size_t(g) * 4] += less ? weight[i] : 0.0;
            sides[std::size_t(g) * 4 + 1] += upTo ? weight[i] : 0.0;
            sides[std::size_t(g) * 4 + 2] += less ? 1.0 : 0.0;
            sides[std::size_t(g) * 4 + 3] += upTo ? 1.0 : 0.0;
        }
        sum(sides);
        std::vector<int> next;
        for (std::size_t g = 0; g < G; ++g)
        {
            int const id = active[g];
            int const first = tree.nodes[std::size_t(id)].firstPart, all = tree.nodes[std::size_t(id)].parts;
            int const leftParts = all / 2;
            bool before = std::fabs(sides[g * 4] - target[g]) <= std::fabs(sides[g * 4 + 1] - target[g]);
            // Each side keeps a particle per part.
            double const count = totals[g * 2 + 1];
            auto fits = [&](double left) { return left >= leftParts && count - left >= all - leftParts; };
            if (before && !fits(sides[g * 4 + 2]))
                before = false;
            else if (!before && !fits(sides[g * 4 + 3]))
                before = true;
            if (!fits(sides[g * 4 + (before ? 2 : 3)]))
                throw std::invalid_argument("tlsph::bisectionTree: a cut leaves a part without particles (" +
                                            std::to_string(long(count)) + " particles for " + std::to_string(all) +
                                            " parts)");
            auto& nd = tree.nodes[std::size_t(id)];
            nd.axis = axis[g];
            nd.value = fromOrderedKey(plane[g]);
            nd.gidBound = before ? glo[g] : glo[g] + 1;
            nd.left = int(tree.nodes.size());
            nd.right = nd.left + 1;
            int const left = nd.left; // nd does not survive the push_back
            tree.nodes.push_back({first, leftParts});
            tree.nodes.push_back({first + leftParts, all - leftParts});
            if (leftParts > 1)
                next.push_back(left);
            if (all - leftParts > 1)
                next.push_back(left + 1);
        }
        for (std::size_t i = 0; i < n; ++i)
        {
            int const g = groupOf(i);
            if (g < 0)
                continue;
            auto const& nd = tree.nodes[std::size_t(node[i])];
            std::uint64_t const k = key(i, std::size_t(g)), cut = orderedKey(nd.value);
            node[i] = (k < cut || (k == cut && gid[i] < nd.gidBound)) ? nd.left : nd.right;
        }
        active = next;
    }
    return tree;
}

std::vector<int> partitionParticles(std::vector<std::array<double, 3>> const& X, std::vector<double> const& weight,
                                    int parts, int dim, PartitionMethod method, std::vector<GlobalId> const& gid)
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
        // Along the Morton curve of the particles' box, particle i goes to the part its weight's
        // midpoint falls in: contiguous, balanced ranges of the curve.
        double const total = std::accumulate(weight.begin(), weight.end(), 0.0);
        double before = 0.0;
        auto const curve = mortonOrder(X);
        for (std::size_t k = 0; k < n; ++k)
        {
            std::size_t const i = std::size_t(curve[k]);
            double const mid = total > 0.0 ? (before + 0.5 * weight[i]) / total : double(k) / double(n);
            out[i] = std::min(parts - 1, int(mid * parts));
            before += weight[i];
        }
        return out;
    }
    std::vector<GlobalId> id = gid;
    if (id.empty())
    {
        id.resize(n);
        std::iota(id.begin(), id.end(), GlobalId(0));
    }
    if (id.size() != n)
        throw std::invalid_argument("tlsph::partitionParticles: " + std::to_string(id.size()) + " global ids for " +
                                    std::to_string(n) + " particles");
    auto const tree = bisectionTree(X, id, weight, parts, dim);
    for (std::size_t i = 0; i < n; ++i)
        out[i] = tree.partOf(X[i], id[i]);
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
