#pragma once
// The rows of a solver module's part of the checkpoint (tlsph/SolverState.hpp): fields gathered
// from the owned particles into global-id order on the host, and scattered back on a restart.
#include <tlsph/SolverState.hpp>
#include <tlsph/Types.hpp>

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace tlsph
{
namespace Impl
{
template <class View>
constexpr int componentsOf(View const& v)
{
    if constexpr (int(View::rank) == 1)
        return 1;
    else
        return int(v.extent(1));
}

// The rows `order` of a rank-1 or rank-2 view, on the host, in that order.
template <class View>
SolverState::Field gatherInGidOrder(std::string const& name, View const& v, std::vector<LocalIndex> const& order)
{
    auto m = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    SolverState::Field f;
    f.name = name;
    f.components = componentsOf(v);
    f.values.resize(order.size() * std::size_t(f.components));
    for (std::size_t r = 0; r < order.size(); ++r)
    {
        std::size_t const row = r * std::size_t(f.components);
        if constexpr (int(View::rank) == 1)
            f.values[row] = m(order[r]);
        else
            for (int c = 0; c < f.components; ++c)
                f.values[row + std::size_t(c)] = m(order[r], c);
    }
    return f;
}

// The rows of a saved state: row r holds the particle with global id gid[r] (ascending).
struct SavedRows
{
    std::vector<long> const& gid;
    std::size_t size() const { return gid.size(); }
    std::size_t operator()(long g) const
    {
        auto const it = std::lower_bound(gid.begin(), gid.end(), g);
        if (it == gid.end() || *it != g)
            throw std::runtime_error("the saved state has no row for particle " + std::to_string(g));
        return std::size_t(it - gid.begin());
    }
};

// The inverse: fills the first `rows` rows of v from f, which holds the rows `saved` (rows past
// `rows` keep their contents).
template <class View, class GidHost>
void scatterFromGidOrder(SolverState::Field const& f, View const& v, GidHost const& gid, SavedRows const& saved,
                         std::size_t rows)
{
    std::size_t const n = saved.size();
    int const comps = componentsOf(v);
    if (f.components != comps || f.values.size() != n * std::size_t(comps))
        throw std::runtime_error("solver field '" + f.name + "' holds " +
                                 std::to_string(f.values.size()) + " values in rows of " +
                                 std::to_string(f.components) + ", this case needs " +
                                 std::to_string(n) + " rows of " + std::to_string(comps));
    auto m = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    for (std::size_t k = 0; k < rows; ++k)
    {
        std::size_t const row = saved(long(gid(k))) * std::size_t(comps);
        if constexpr (int(View::rank) == 1)
            m(k) = f.values[row];
        else
            for (int c = 0; c < comps; ++c)
                m(k, c) = f.values[row + std::size_t(c)];
    }
    Kokkos::deep_copy(v, m);
}
} // namespace Impl
} // namespace tlsph
