#pragma once
// The state of cohesive reference pairs (tlsph/PairFailure.hpp: a pair's integrity phi falls
// from 1 to 0 with its stretch, so that the work of separation is the body's fracture energy):
//   phi           per reference pair, in the list's order: 1 intact, 0 broken (pre-cracks too);
//   dphi          per pair, its change in this step's break (the kinematics reads it);
//   rowChanged    per row, whether any of its phi changed in this step's break (else its dphi
//                 are all 0 and the next break need not clear them);
//   fractureWork  per owned particle, the energy dissipated by its pairs' softening [J].
// Empty, and active() false, when no body's pairs are cohesive. fractureWork is part of the
// checkpoint as a solver field; phi travels with the pair mask (tlsph/SolverState.hpp).
#include <tlsph/DeterministicSum.hpp>
#include <tlsph/SolverState.hpp>
#include <tlsph/Types.hpp>
#include <tlsph/solver/StateRows.hpp>

#include <Kokkos_Core.hpp>

#include <string>
#include <vector>

namespace tlsph
{
template <class MemorySpace>
class CohesivePairs
{
  public:
    using execution_space = typename MemorySpace::execution_space;
    using Scalar = Kokkos::View<double*, MemorySpace>;
    using Int = Kokkos::View<int*, MemorySpace>;

    bool active() const { return active_; }
    Scalar const& phi() const { return phi_; }
    Scalar const& dphi() const { return dphi_; }
    Int const& rowChanged() const { return rowChanged_; }
    Scalar const& fractureWork() const { return fractureWork_; }

    // Set-up: phi = 1 on the intact pairs of `indices` (a broken pair's index is -1 - J), 0 on
    // the broken ones; no change, no work.
    template <class Indices>
    void initialize(Indices const& indices, PairIndex numPairs, LocalIndex rows, LocalIndex owned)
    {
        active_ = true;
        phi_ = Scalar(Kokkos::ViewAllocateWithoutInitializing("tlsph::Solver::pairIntegrity"), numPairs);
        dphi_ = Scalar("tlsph::Solver::pairIntegrityChange", numPairs);
        rowChanged_ = Int("tlsph::Solver::rowIntegrityChanged", rows);
        fractureWork_ = Scalar("tlsph::Solver::fractureWork", owned);
        auto phi = phi_;
        Kokkos::parallel_for(
            "tlsph::Solver::pairIntegrity", Kokkos::RangePolicy<execution_space>(execution_space(), 0, numPairs),
            KOKKOS_LAMBDA(PairIndex p) { phi(p) = indices(p) >= 0 ? 1.0 : 0.0; });
    }

    // This rank's fracture work over its `owned` particles, in a fixed order.
    double fractureWorkSum(DeterministicSum<2, MemorySpace> const& sum, long owned) const
    {
        if (!active_)
            return 0.0;
        auto fw = fractureWork_;
        return sum("tlsph::Solver::fractureWork", owned, KOKKOS_LAMBDA(long i, double* s) { s[0] += fw(i); })[0];
    }

    double allocatedBytes() const
    {
        return double(phi_.span() + dphi_.span() + fractureWork_.span()) * sizeof(double) +
               double(rowChanged_.span()) * sizeof(int);
    }

    // The checkpoint's solver fields (none when inactive), and the owned rows `order` of them.
    std::vector<std::string> fieldNames() const { return active_ ? std::vector<std::string>{"fracture_work"} : std::vector<std::string>{}; }
    void save(SolverState& s, std::vector<LocalIndex> const& order) const
    {
        if (active_)
            s.fields.push_back(Impl::gatherInGidOrder("fracture_work", fractureWork_, order));
    }
    template <class FindField, class GidHost>
    void restore(FindField const& field, GidHost const& gid, Impl::SavedRows const& saved, std::size_t owned)
    {
        if (active_)
            Impl::scatterFromGidOrder(field("fracture_work"), fractureWork_, gid, saved, owned);
    }
    // Restart: the saved phi (in the list's order, on the host); the next step's break sets the
    // changes.
    template <class HostPhi>
    void restoreIntegrity(HostPhi const& phi)
    {
        Kokkos::deep_copy(phi_, phi);
        Kokkos::deep_copy(dphi_, 0.0);
        Kokkos::deep_copy(rowChanged_, 0);
    }

  private:
    bool active_ = false;
    Scalar phi_, dphi_, fractureWork_;
    Int rowChanged_;
};
} // namespace tlsph
