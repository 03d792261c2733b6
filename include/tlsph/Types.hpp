#pragma once
// Index types and View aliases shared by every part of tlsph.
#include <tlsph/MemorySpaces.hpp>

#include <Kokkos_Core.hpp>

#include <cstdint>
#include <type_traits>

namespace tlsph
{
// Local particle index: owned particles first [0, n_owned), ghosts appended after them.
using LocalIndex = int;
// Position in a CSR list (offsets / pair arrays).
using PairIndex = std::int64_t; // 64-bit: more than 2^31 pairs (3.8e7 particles at 56 neighbours) fit
// Globally unique particle id, stable across reordering and (later) MPI ranks.
using GlobalId = std::int64_t;

// Every vector and tensor is stored with three components; 1D and 2D problems leave the
// unused components at zero (vectors) or identity (tensors). `dim` says which are active.
// Vectors and tensors are rows, LayoutRight in every memory space (a GPU's default is LayoutLeft):
// the pair loops read them as rows of 3 and 9 (DenseRows.hpp), a 3-vector one 24 B gather.
template <class MemorySpace>
struct Views
{
    using Scalar = Kokkos::View<double*, MemorySpace>;
    using Vector = Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace>;
    using Tensor = Kokkos::View<double* [3][3], Kokkos::LayoutRight, MemorySpace>;
    using ConstVector = Kokkos::View<double const* [3], Kokkos::LayoutRight, MemorySpace>;
    using ConstTensor = Kokkos::View<double const* [3][3], Kokkos::LayoutRight, MemorySpace>;
    using Index = Kokkos::View<LocalIndex*, MemorySpace>;
    using Offset = Kokkos::View<PairIndex*, MemorySpace>;
    using Int = Kokkos::View<int*, MemorySpace>;
    using Gid = Kokkos::View<GlobalId*, MemorySpace>;
};

// Accessibility check used by every algorithm that takes an execution space and data: the space
// can access the memory, or is the memory's own execution space (the device-shaped host space's
// kernels run on the host, whose code outside kernels may not read it).
template <class ExecutionSpace, class MemorySpace>
constexpr bool accessible()
{
    // MemorySpace may be a memory space or a Kokkos::Device<ExecutionSpace, MemorySpace>.
    return Kokkos::SpaceAccessibility<ExecutionSpace, typename MemorySpace::memory_space>::accessible ||
           std::is_same<ExecutionSpace, typename MemorySpace::execution_space>::value;
}
} // namespace tlsph
