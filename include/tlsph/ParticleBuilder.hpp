#pragma once
// Host-side assembly of particles (bodies from lattices or files), then one copy to the device.
#include <tlsph/ParticleSet.hpp>
#include <tlsph/SpaceFillingCurve.hpp>

#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <optional>
#include <vector>

namespace tlsph
{
struct ParticleBuilder
{
    int dim = 3;
    std::vector<std::array<double, 3>> X, v, prescribedV;
    std::vector<double> mass, rho0, h;
    std::vector<int> body, constraint;
    std::vector<GlobalId> gid; // global id: the particle's place among all of the problem's particles
    std::vector<int> line;     // its row in a particle file (1: the header), 0 for lattice points

    explicit ParticleBuilder(int dimension) : dim(dimension) {}

    std::size_t size() const { return X.size(); }

    // Adds the points of one body on a lattice of spacing dx: mass rho0 dx^dim (per unit
    // thickness in 2D, per unit area in 1D), smoothing length hFactor dx. Returns the first index.
    std::size_t addBody(std::vector<std::array<double, 3>> const& points, int bodyIndex, double dx,
                        double density, double hFactor, std::array<double, 3> velocity = {0, 0, 0})
    {
        std::size_t const first = X.size();
        double const m = density * std::pow(dx, dim);
        for (auto const& p : points)
            add(p, bodyIndex, m, density, hFactor * dx, velocity, GlobalId(X.size()));
        return first;
    }

    // Adds one particle (a builder that holds only some of the problem's particles gives each its
    // global id).
    void add(std::array<double, 3> const& point, int bodyIndex, double particleMass, double density,
             double smoothingLength, std::array<double, 3> const& velocity, GlobalId globalId, int fileLine = 0)
    {
        X.push_back(point);
        v.push_back(velocity);
        prescribedV.push_back({0.0, 0.0, 0.0});
        mass.push_back(particleMass);
        rho0.push_back(density);
        h.push_back(smoothingLength);
        body.push_back(bodyIndex);
        constraint.push_back(0);
        gid.push_back(globalId);
        line.push_back(fileLine);
    }

    // Axisymmetric bodies (2D, x = r): the masses of particles [first, size()) become masses per
    // radian, m = rho0 R A (A the cross-section each carried, R = X_r its reference radius).
    void toMassPerRadian(std::size_t first)
    {
        for (std::size_t i = first; i < X.size(); ++i)
            mass[i] *= X[i][0];
    }

    // Prescribes velocity component(s) `mask` (bit d = component d) of particle i.
    void constrain(std::size_t i, int mask, std::array<double, 3> velocity = {0, 0, 0})
    {
        constraint[i] |= mask;
        for (int d = 0; d < 3; ++d)
            if (mask & (1 << d))
                prescribedV[i][d] = velocity[d];
    }

    // Builds the device particle set. With `sort`, particles are reordered by cells, x fastest
    // (cellLineOrder, tlsph/SpaceFillingCurve.hpp) on `grid` (default: orderingGrid of these
    // particles; a builder of some of the problem's particles passes the problem's, so that every
    // rank orders its particles as one rank would). Global ids keep the insertion order, so
    // output can be mapped back.
    template <class MemorySpace>
    ParticleSet<MemorySpace> build(bool sort = true, std::optional<OrderingGrid> grid = {}) const
    {
        std::vector<int> order(X.size());
        std::iota(order.begin(), order.end(), 0);
        if (sort)
            order = cellLineOrder(X, body, grid ? *grid : orderingGrid(X, h, body));
        return buildInOrder<MemorySpace>(order);
    }

    // The same with particle k of the set the builder's order[k] (a permutation).
    template <class MemorySpace>
    ParticleSet<MemorySpace> buildInOrder(std::vector<int> const& order) const
    {
        int const n = int(X.size());
        if (order.size() != X.size())
            throw std::invalid_argument("tlsph::ParticleBuilder::buildInOrder: " + std::to_string(order.size()) +
                                        " places for " + std::to_string(n) + " particles");
        ParticleSet<MemorySpace> p(dim, n);
        auto Xh = Kokkos::create_mirror_view(p.X);
        auto vh = Kokkos::create_mirror_view(p.v);
        auto pvh = Kokkos::create_mirror_view(p.prescribedV);
        auto mh = Kokkos::create_mirror_view(p.mass);
        auto rh = Kokkos::create_mirror_view(p.rho0);
        auto hh = Kokkos::create_mirror_view(p.h);
        auto bh = Kokkos::create_mirror_view(p.body);
        auto ch = Kokkos::create_mirror_view(p.constraint);
        auto gh = Kokkos::create_mirror_view(p.gid);
        for (int k = 0; k < n; ++k)
        {
            int const i = order[k];
            for (int d = 0; d < 3; ++d)
            {
                Xh(k, d) = X[i][d];
                vh(k, d) = v[i][d];
                pvh(k, d) = prescribedV[i][d];
            }
            mh(k) = mass[i];
            rh(k) = rho0[i];
            hh(k) = h[i];
            bh(k) = body[i];
            ch(k) = constraint[i];
            gh(k) = gid[std::size_t(i)];
        }
        Kokkos::deep_copy(p.X, Xh);
        Kokkos::deep_copy(p.x, Xh);
        Kokkos::deep_copy(p.v, vh);
        Kokkos::deep_copy(p.prescribedV, pvh);
        Kokkos::deep_copy(p.mass, mh);
        Kokkos::deep_copy(p.rho0, rh);
        Kokkos::deep_copy(p.rho, rh);
        Kokkos::deep_copy(p.h, hh);
        Kokkos::deep_copy(p.body, bh);
        Kokkos::deep_copy(p.constraint, ch);
        Kokkos::deep_copy(p.gid, gh);
        return p;
    }
};
} // namespace tlsph
