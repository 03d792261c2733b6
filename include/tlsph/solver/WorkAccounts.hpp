#pragma once
// The works done on the particles that their energies do not hold, per owned particle:
//   hourglass work  W_hg += dt (f_hg^n + f_hg^n+1) / 2 . v^n+1/2, the work of the hourglass
//                   forces (energy taken out: positive), trapezoidal in the force, so the last
//                   force f_hg^n is kept (tlsph/step/ForceKick.hpp);
//   external work   the work of the constraints and the body forces on the particles, in each
//                   half kick (tlsph/step/KickDrift.hpp, tlsph/step/ForceKick.hpp).
// Accumulated on the device without reductions, summed in a fixed order only when asked for
// (the same bits at any thread count). All three fields are part of the checkpoint, and a
// restart checks the saved totals against the sums of the saved accumulators.
#include <tlsph/DeterministicSum.hpp>
#include <tlsph/SolverState.hpp>
#include <tlsph/Types.hpp>
#include <tlsph/solver/StateRows.hpp>

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace tlsph
{
template <class MemorySpace>
class WorkAccounts
{
  public:
    using Scalar = typename Views<MemorySpace>::Scalar;
    using Vector = typename Views<MemorySpace>::Vector;

    WorkAccounts() = default;
    explicit WorkAccounts(LocalIndex owned)
        : hourglassForce_("tlsph::Solver::hourglassForce", owned),
          hourglassWork_("tlsph::Solver::hourglassWork", owned),
          externalWork_("tlsph::Solver::externalWork", owned)
    {
    }

    Vector const& hourglassForce() const { return hourglassForce_; } // the last one [N]
    Scalar const& hourglassWork() const { return hourglassWork_; }   // accumulated [J]
    Scalar const& externalWork() const { return externalWork_; }     // accumulated [J]

    // This rank's totals {hourglass, external} over its `owned` particles, in a fixed order.
    std::array<double, 2> sums(DeterministicSum<2, MemorySpace> const& sum, long owned) const
    {
        auto hg = hourglassWork_;
        auto ext = externalWork_;
        return sum(
            "tlsph::Solver::works", owned, KOKKOS_LAMBDA(long i, double* s) {
                s[0] += hg(i);
                s[1] += ext(i);
            });
    }

    double allocatedBytes() const
    {
        return double(hourglassForce_.span() + hourglassWork_.span() + externalWork_.span()) * sizeof(double);
    }

    // The checkpoint's part: the names of the fields, and the fields of the owned rows `order`.
    static std::vector<std::string> fieldNames() { return {"hourglass_force", "hourglass_work", "external_work"}; }
    void save(SolverState& s, std::vector<LocalIndex> const& order) const
    {
        s.fields.push_back(Impl::gatherInGidOrder("hourglass_force", hourglassForce_, order));
        s.fields.push_back(Impl::gatherInGidOrder("hourglass_work", hourglassWork_, order));
        s.fields.push_back(Impl::gatherInGidOrder("external_work", externalWork_, order));
    }
    // Restart: the first `owned` rows from the saved fields (field(name) finds one; gid holds the
    // rows' global ids on the host).
    template <class FindField, class GidHost>
    void restore(FindField const& field, GidHost const& gid, Impl::SavedRows const& saved, std::size_t owned)
    {
        Impl::scatterFromGidOrder(field("hourglass_force"), hourglassForce_, gid, saved, owned);
        Impl::scatterFromGidOrder(field("hourglass_work"), hourglassWork_, gid, saved, owned);
        Impl::scatterFromGidOrder(field("external_work"), externalWork_, gid, saved, owned);
    }
    // After restore: the saved totals must be the sums of the saved accumulators (to rounding: a
    // run on another number of ranks summed them in another order). Throws std::runtime_error.
    static void checkTotals(std::array<double, 2> const& summed, double savedHourglass, double savedExternal)
    {
        auto differ = [](double a, double b)
        { return std::fabs(a - b) > 1e-12 * std::max({std::fabs(a), std::fabs(b), 1e-300}); };
        if (differ(summed[0], savedHourglass) || differ(summed[1], savedExternal))
            throw std::runtime_error("the saved works (hourglass " + std::to_string(savedHourglass) +
                                     " J, external " + std::to_string(savedExternal) +
                                     " J) are not the sums of the saved per-particle works (" +
                                     std::to_string(summed[0]) + " J, " + std::to_string(summed[1]) + " J)");
    }

  private:
    Vector hourglassForce_;
    Scalar hourglassWork_, externalWork_;
};
} // namespace tlsph
