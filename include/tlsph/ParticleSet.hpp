#pragma once
// Particle state as a structure of arrays: one labelled Kokkos View per field.
//
// Local indices [0, numOwned) are the particles this process owns; ghosts are appended after
// them in [numOwned, numTotal): on many ranks first the halo (copies of other ranks' particles,
// tlsph/RankParticles.hpp), then the mirror particles of symmetry planes (tlsph/MirrorGhosts.hpp).
// Every particle carries a globally unique id beside its local index.
#include <tlsph/Types.hpp>

#include <string>
#include <type_traits>
#include <utility>

namespace tlsph
{
template <class MemorySpace>
class ParticleSet
{
  public:
    using memory_space = MemorySpace;
    using execution_space = typename MemorySpace::execution_space;
    using V = Views<MemorySpace>;

    ParticleSet() = default;
    explicit ParticleSet(int dimension, LocalIndex owned, LocalIndex ghosts = 0)
    {
        resize(dimension, owned, ghosts);
    }

    void resize(int dimension, LocalIndex owned, LocalIndex ghosts = 0)
    {
        dim = dimension;
        numOwned = owned;
        numGhost = ghosts;
        LocalIndex const n = owned + ghosts;
        forEachField(
            [n](char const* field, auto& view)
            {
                using View = std::remove_reference_t<decltype(view)>;
                view = View(std::string("tlsph::ParticleSet::") + field, n); // zero-initialised
            },
            *this);
    }

    // A new set holding the owned particles of this one, with room for `ghosts` ghosts after
    // them (zero-initialised). This set is not changed.
    ParticleSet withGhostRoom(LocalIndex ghosts) const { return copyRows(numOwned, ghosts); }
    // A new set holding every particle of this one (its ghosts stay ghosts), with room for
    // `more` ghosts after them (zero-initialised). This set is not changed.
    ParticleSet withMoreGhosts(LocalIndex more) const { return copyRows(numTotal(), numGhost + more); }

    // Calls f(name, sets.field...) for every per-particle field of the given sets.
    template <class Function, class... Sets>
    static void forEachField(Function&& f, Sets&... sets)
    {
        f("gid", sets.gid...);
        f("body", sets.body...);
        f("X", sets.X...);
        f("x", sets.x...);
        f("u", sets.u...);
        f("v", sets.v...);
        f("a", sets.a...);
        f("mass", sets.mass...);
        f("volume0", sets.volume0...);
        f("rho0", sets.rho0...);
        f("rho", sets.rho...);
        f("h", sets.h...);
        f("F", sets.F...);
        f("sigma", sets.sigma...);
        f("P", sets.P...);
        f("energy", sets.energy...);
        f("epsP", sets.epsP...);
        f("epsPRate", sets.epsPRate...);
        f("temperature", sets.temperature...);
        f("damage", sets.damage...);
        f("failed", sets.failed...);
        f("pairDamage", sets.pairDamage...);
        f("viscousWork", sets.viscousWork...);
        f("constraint", sets.constraint...);
        f("prescribedV", sets.prescribedV...);
    }

    LocalIndex numTotal() const { return numOwned + numGhost; }

    int dim = 3;
    LocalIndex numOwned = 0;
    LocalIndex numGhost = 0;

    typename V::Gid gid;        // global id
    typename V::Int body;       // body index
    typename V::Vector X;       // reference position [m]
    typename V::Vector x;       // current position [m]
    typename V::Vector u;       // displacement x - X [m]
    typename V::Vector v;       // velocity [m/s]
    typename V::Vector a;       // acceleration [m/s^2]
    typename V::Scalar mass;    // [kg] (per unit thickness in 2D, per unit area in 1D)
    typename V::Scalar volume0; // reference volume V0 = m / rho0 (axisymmetric: the area m / (rho0 R))
    typename V::Scalar rho0;    // reference density [kg/m^3]
    typename V::Scalar rho;     // current density rho0 / det F
    typename V::Scalar h;       // smoothing length [m]
    typename V::Tensor F;       // deformation gradient
    typename V::Tensor sigma;   // Cauchy stress [Pa]
    typename V::Tensor P;       // first Piola-Kirchhoff stress J sigma F^-T [Pa]
    typename V::Scalar energy;  // specific internal energy [J/kg] (viscous heating included)

    // Material history (see tlsph/materials/Material.hpp).
    typename V::Scalar epsP;        // equivalent plastic strain
    typename V::Scalar epsPRate;    // its rate [1/s]
    typename V::Scalar temperature; // [K]
    typename V::Scalar damage;      // Johnson-Cook damage D in [0, 1]
    typename V::Int failed;         // 1 once failed
    // Broken fraction of the particle's reference pairs (itself excluded): 0 intact, 1 detached.
    typename V::Scalar pairDamage;
    typename V::Scalar viscousWork; // artificial-viscosity work done on the particle [J]

    // Velocity constraints: bit d set = component d prescribed to prescribedV(i, d) * ramp(t).
    typename V::Int constraint;
    typename V::Vector prescribedV;

  private:
    // The first `rows` particles of this set, in a new set of numOwned owned ones and `ghosts`.
    ParticleSet copyRows(LocalIndex rows, LocalIndex ghosts) const
    {
        ParticleSet out(dim, numOwned, ghosts);
        std::pair<std::size_t, std::size_t> const kept(0, std::size_t(rows));
        forEachField(
            [&kept](char const*, auto& to, auto const& from)
            {
                using View = std::remove_reference_t<decltype(to)>;
                if constexpr (int(View::rank) == 1)
                    Kokkos::deep_copy(Kokkos::subview(to, kept), Kokkos::subview(from, kept));
                else if constexpr (int(View::rank) == 2)
                    Kokkos::deep_copy(Kokkos::subview(to, kept, Kokkos::ALL), Kokkos::subview(from, kept, Kokkos::ALL));
                else
                    Kokkos::deep_copy(Kokkos::subview(to, kept, Kokkos::ALL, Kokkos::ALL),
                                      Kokkos::subview(from, kept, Kokkos::ALL, Kokkos::ALL));
            },
            out, *this);
        return out;
    }
};
} // namespace tlsph
