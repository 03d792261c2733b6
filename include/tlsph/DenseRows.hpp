#pragma once
// Read and write access to the rows of a contiguous View<T*[N]> or View<T*[3][3]> with the row
// length known at compile time, for the neighbour loops of the step.
//
// A LayoutRight View of rank 2 or more with a runtime first extent keeps its row stride as a
// runtime member (it may be padded), so every x(j, c) in a pair loop costs an integer multiply
// by a loaded stride, and a store anywhere in the loop makes the compiler reload the stride and
// the data pointer. The step's particle and pair arrays are never padded: this checks that once,
// on the host, and indexes data[N * i + c]. Measured in perf/LOG.md ("dense rows").
#include <tlsph/Types.hpp>

#include <Kokkos_Core.hpp>

#include <stdexcept>
#include <string>
#include <type_traits>

namespace tlsph
{
template <class T, int N>
struct DenseRows
{
    T* data = nullptr;

    DenseRows() = default;
    template <class View>
    DenseRows(View const& v) : data(v.data())
    {
        static_assert(int(View::rank) >= 1, "DenseRows: a View of rank 1 or more");
        // data[N * i + c] is row-major: a View of rank 2 or more must be LayoutRight, which a View
        // that names no layout is not on a GPU (Views<M>::Vector and Tensor name it).
        static_assert(int(View::rank) == 1 || std::is_same<typename View::array_layout, Kokkos::LayoutRight>::value,
                      "DenseRows: rows of a LayoutRight View");
        std::size_t row = 1;
        for (int r = 1; r < int(View::rank); ++r)
            row *= v.extent(r);
        if (v.extent(0) > 0 && (int(row) != N || !v.span_is_contiguous() || v.span() != v.extent(0) * row))
            throw std::logic_error("tlsph::DenseRows: '" + v.label() + "' is not a dense array of rows of " +
                                   std::to_string(N));
    }

    KOKKOS_FORCEINLINE_FUNCTION T& operator()(PairIndex i) const { return data[i]; }
    KOKKOS_FORCEINLINE_FUNCTION T& operator()(PairIndex i, int c) const { return data[N * i + c]; }
    KOKKOS_FORCEINLINE_FUNCTION T& operator()(PairIndex i, int a, int b) const { return data[N * i + 3 * a + b]; }
};

template <class T>
using DenseScalars = DenseRows<T, 1>;
template <class T>
using DenseVectors = DenseRows<T, 3>;
template <class T>
using DenseTensors = DenseRows<T, 9>;
} // namespace tlsph
