#pragma once
// Sums over particles whose result does not depend on the thread count or the backend's
// reduction tree: the range is cut into fixed blocks of `blockSize` consecutive indices, each
// block is summed in index order by one thread, and the block sums are added in block order.
// Kokkos' parallel_reduce combines per-thread partial sums in an order set by the thread count,
// so the same state gave energies that differed at 1e-14 between 1 and 2 threads; these do not.
//
// One kernel for the blocks, one for the block sums (a single work item), one copy of N doubles
// to the host. The scratch views are kept between calls, so a sum allocates nothing once sized.
#include <tlsph/Types.hpp>

#include <Kokkos_Core.hpp>

#include <array>
#include <string>
#include <utility>

namespace tlsph
{
template <int N, class MemorySpace>
class DeterministicSum
{
  public:
    using execution_space = typename MemorySpace::execution_space;
    static constexpr long blockSize = 256;

    // Returns sum_i f(i, s) for i in [0, n), where f adds particle i's N contributions to s[0..N).
    // f is called exactly once per i, so it may also update particle i's own state.
    template <class Contribution>
    std::array<double, N> operator()(std::string const& label, long n, Contribution const& f) const
    {
        long const blocks = (n + blockSize - 1) / blockSize;
        if (long(partial_.extent(0)) < blocks)
            partial_ = NativeView<double* [N], MemorySpace>(
                Kokkos::ViewAllocateWithoutInitializing("tlsph::DeterministicSum::partial"), blocks);
        if (total_.data() == nullptr)
        {
            total_ = Kokkos::View<double[N], MemorySpace>("tlsph::DeterministicSum::total");
            totalHost_ = Kokkos::create_mirror_view(total_);
        }
        auto partial = partial_;
        auto total = total_;
        Kokkos::parallel_for(
            label + "::blocks", Kokkos::RangePolicy<execution_space>(execution_space(), 0, blocks),
            KOKKOS_LAMBDA(long b) {
                double s[N] = {};
                long const end = (b + 1) * blockSize < n ? (b + 1) * blockSize : n;
                for (long i = b * blockSize; i < end; ++i)
                    f(i, s);
                for (int k = 0; k < N; ++k)
                    partial(b, k) = s[k];
            });
        Kokkos::parallel_for(
            label + "::total", Kokkos::RangePolicy<execution_space>(execution_space(), 0, 1),
            KOKKOS_LAMBDA(int) {
                for (int k = 0; k < N; ++k)
                {
                    double s = 0.0;
                    for (long b = 0; b < blocks; ++b)
                        s += partial(b, k);
                    total(k) = s;
                }
            });
        Kokkos::deep_copy(totalHost_, total);
        std::array<double, N> out;
        for (int k = 0; k < N; ++k)
            out[k] = totalHost_(k);
        return out;
    }

  private:
    mutable NativeView<double* [N], MemorySpace> partial_;
    mutable Kokkos::View<double[N], MemorySpace> total_;
    // The host mirror's type, spelled the same in every Kokkos version (5.x has no HostMirror).
    using TotalView = Kokkos::View<double[N], MemorySpace>;
    mutable decltype(Kokkos::create_mirror_view(std::declval<TotalView>())) totalHost_;
};
} // namespace tlsph
