#pragma once
// The fixed Total Lagrangian gradient written as sparse matrices (Kokkos Kernels CrsMatrix):
// component a of <grad f>_I = - sum_J V_J (f_J - f_I) g_IJ,a  =  sum_J G^a_IJ f_J, with
//   G^a_IJ = - V_J g_IJ,a  (J != I),   G^a_II = sum_{J != I} V_J g_IJ,a.
// An independent implementation of the hand-written CSR gather (tlsph/FieldGradient.hpp), and a
// way to hand the operator to sparse linear algebra (implicit solvers, spectral analysis). Needs
// Kokkos Kernels (link Kokkos::kokkoskernels); the tlsph library itself does not.
#include <tlsph/CorrectedGradient.hpp>

#include <KokkosSparse_CrsMatrix.hpp>
#include <KokkosSparse_spmv.hpp>

namespace tlsph
{
template <class Device>
using GradientMatrix = KokkosSparse::CrsMatrix<double, LocalIndex, Device, void, PairIndex>;

// The matrix of gradient component `a` (0, 1, 2); its sparsity is the CSR list's (self pair
// included, which carries the diagonal).
template <class ExecutionSpace, class Device, class VolumeView>
GradientMatrix<Device> gradientMatrix(ExecutionSpace const& space, NeighborList<Device> const& list,
                                      CorrectedGradient<Device> const& cg, VolumeView const& volume,
                                      int a)
{
    static_assert(accessible<ExecutionSpace, Device>(), "data not accessible from the space");
    int const n = list.numRows();
    PairIndex const nnz = list.numPairs();
    Kokkos::View<double*, Device> values(Kokkos::ViewAllocateWithoutInitializing("tlsph::GradientMatrix::values"), nnz);
    auto offsets = list.offsets;
    auto indices = list.indices;
    auto g = cg.g;
    Kokkos::parallel_for(
        "tlsph::GradientMatrix::fill", Kokkos::RangePolicy<ExecutionSpace>(space, 0, n), KOKKOS_LAMBDA(int i) {
            double diagonal = 0.0;
            PairIndex self = -1;
            for (PairIndex p = offsets(i); p < offsets(i + 1); ++p)
            {
                int const j = indices(p);
                if (j == i)
                {
                    self = p;
                    values(p) = 0.0;
                    continue;
                }
                double const c = volume(j) * g(p, a);
                values(p) = -c;
                diagonal += c;
            }
            if (self >= 0)
                values(self) = diagonal;
        });
    typename GradientMatrix<Device>::staticcrsgraph_type graph(indices, offsets);
    return GradientMatrix<Device>("tlsph::GradientMatrix", list.numRows(), values, graph);
}

// y = G^a f for each component: the gradient of a scalar field through KokkosSparse::spmv.
template <class ExecutionSpace, class Device, class VolumeView, class FieldView>
typename Views<Device>::Vector sparseScalarGradient(ExecutionSpace const& space, NeighborList<Device> const& list,
                                                       CorrectedGradient<Device> const& cg,
                                                       VolumeView const& volume, FieldView const& f, int dim)
{
    typename Views<Device>::Vector grad("tlsph::sparseScalarGradient::grad", list.numRows());
    Kokkos::View<double*, Device> y("tlsph::sparseScalarGradient::y", list.numRows());
    for (int a = 0; a < dim; ++a)
    {
        auto const G = gradientMatrix(space, list, cg, volume, a);
        KokkosSparse::spmv("N", 1.0, G, f, 0.0, y); // contiguous vectors (spmv's fast path)
        Kokkos::parallel_for(
            "tlsph::sparseScalarGradient::scatter", Kokkos::RangePolicy<ExecutionSpace>(space, 0, list.numRows()),
            KOKKOS_LAMBDA(int i) { grad(i, a) = y(i); });
    }
    return grad;
}
} // namespace tlsph
