#pragma once
// Gradients of particle fields from a corrected gradient:
//   difference form  <grad f>_I = - sum_J V_J (f_J - f_I) g_IJ
//   plain form       <grad f>_I = - sum_J V_J f_J g_IJ
#include <tlsph/CorrectedGradient.hpp>

namespace tlsph
{
enum class GradientForm
{
    Difference,
    Plain
};

// Gradient of a scalar field f (one value per particle) for every row of the list.
template <class ExecutionSpace, class MemorySpace, class VolumeView, class FieldView>
typename Views<MemorySpace>::Vector
scalarGradient(ExecutionSpace const& space, NeighborList<MemorySpace> const& list,
               CorrectedGradient<MemorySpace> const& cg, VolumeView const& volume, FieldView const& f,
               GradientForm form)
{
    static_assert(accessible<ExecutionSpace, MemorySpace>(), "data not accessible from the space");
    typename Views<MemorySpace>::Vector grad("tlsph::scalarGradient::grad", list.numRows());
    auto offsets = list.offsets;
    auto indices = list.indices;
    auto g = cg.g;
    bool const difference = form == GradientForm::Difference;
    Kokkos::parallel_for(
        "tlsph::scalarGradient", Kokkos::RangePolicy<ExecutionSpace>(space, 0, list.numRows()),
        KOKKOS_LAMBDA(int i) {
            double s[3] = {0.0, 0.0, 0.0};
            double const fi = difference ? f(i) : 0.0;
            for (PairIndex p = offsets(i); p < offsets(i + 1); ++p)
            {
                int const j = indices(p);
                double const c = volume(j) * (f(j) - fi);
                for (int a = 0; a < 3; ++a)
                    s[a] -= c * g(p, a);
            }
            for (int a = 0; a < 3; ++a)
                grad(i, a) = s[a];
        });
    return grad;
}
} // namespace tlsph
