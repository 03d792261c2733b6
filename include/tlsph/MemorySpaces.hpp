#pragma once
// Where the step's data lives, and the layout a View gets there when it names none.
//
//  - DeviceMemorySpace: the memory space of the build's step (CudaSpace in a CUDA build, HostSpace
//    on the host), and DeviceShapedSpace, a host memory space with the device's rules, so that the
//    device's code path runs and is tested on the host (DeviceShapedHost.hpp):
//      * its own type (Kokkos::Experimental::LogicalMemorySpace over HostSpace, no shared access),
//        so host mirrors of its Views are real copies and a missing deep_copy shows;
//      * a View that names no layout is LayoutLeft there, as in CudaSpace (NativeView below);
//      * host code outside a kernel may not read it, and a deep_copy between Views of two layouts
//        across it and HostSpace stops the run: both fail on a GPU.
//  - NativeLayout / NativeView: the layout Kokkos gives a View in a memory space when it names
//    none (LayoutLeft on GPUs). Every View of rank 2 or more in tlsph names its layout: LayoutRight
//    for the particle and pair arrays the loops read as rows (Views<M> in Types.hpp), NativeView
//    for the rest (tests/CheckViewLayouts.cmake refuses a View that names neither).
#include <Kokkos_Core.hpp>

#include <type_traits>

#if defined(TLSPH_DEVICE_SHAPED_HOST) && KOKKOS_VERSION >= 40000
#error "TLSPH_DEVICE_SHAPED_HOST needs Kokkos 3.x (Kokkos_LogicalSpaces.hpp and Impl::verify_space)"
#endif

namespace tlsph
{
#ifdef TLSPH_DEVICE_SHAPED_HOST
struct DeviceShapedSpaceName
{
    static constexpr char const* get_name() { return "tlsph::DeviceShapedSpace"; }
};
using DeviceShapedSpace = Kokkos::Experimental::LogicalMemorySpace<
    Kokkos::HostSpace, Kokkos::DefaultHostExecutionSpace, DeviceShapedSpaceName,
    Kokkos::Experimental::LogicalSpaceSharesAccess::no_shared_access>;

namespace Impl
{
// Aborts unless a kernel is running (DeviceShapedHost.hpp installs the Kokkos Tools callbacks).
void checkDeviceShapedAccess();
} // namespace Impl
#endif

#ifdef TLSPH_DEVICE_SHAPED_HOST
using DeviceMemorySpace = DeviceShapedSpace;
#else
using DeviceMemorySpace = Kokkos::DefaultExecutionSpace::memory_space;
#endif

template <class M, class = void>
struct NativeLayout
{
    using type = typename M::execution_space::array_layout;
};
#ifdef TLSPH_DEVICE_SHAPED_HOST
template <class M>
struct NativeLayout<M, std::enable_if_t<std::is_same<typename M::memory_space, DeviceShapedSpace>::value>>
{
    using type = Kokkos::LayoutLeft; // as Kokkos::CudaSpace's
};
#endif

template <class DataType, class M>
using NativeView = Kokkos::View<DataType, typename NativeLayout<M>::type, M>;
} // namespace tlsph

#ifdef TLSPH_DEVICE_SHAPED_HOST
namespace Kokkos::Impl
{
// Every View access from host code checks that HostSpace may read the View's memory. For the
// device-shaped space the answer is "inside a kernel only", which Kokkos cannot tell: ask tlsph.
template <>
struct verify_space<Kokkos::HostSpace, tlsph::DeviceShapedSpace, false>
{
    static void check() { tlsph::Impl::checkDeviceShapedAccess(); }
};
} // namespace Kokkos::Impl
#endif
