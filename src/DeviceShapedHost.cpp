#include <tlsph/DeviceShapedHost.hpp>
#include <tlsph/MemorySpaces.hpp>

#ifdef TLSPH_DEVICE_SHAPED_HOST
#include <atomic>
#include <cstring>
#include <string>

namespace tlsph
{
namespace
{
namespace Tools = Kokkos::Tools::Experimental;
using SpaceHandle = Kokkos_Profiling_SpaceHandle;

std::atomic<int> kernelsRunning{0};
Tools::EventSet previous;
// The deep_copy in progress crosses between the device-shaped space and another space.
bool crossSpaceCopy = false;
std::string copyWhat;

template <Kokkos::Tools::beginFunction Tools::EventSet::*Previous>
void beginKernel(char const* name, uint32_t device, uint64_t* id)
{
    if (crossSpaceCopy && std::strncmp(name, "Kokkos::ViewCopy", 16) == 0)
        Kokkos::abort(("tlsph device-shaped host: deep_copy " + copyWhat +
                       " between Views of two layouts across memory spaces (a GPU build throws "
                       "'no available copy mechanism' here): copy into a mirror of the source "
                       "(Kokkos::create_mirror_view_and_copy)\n")
                          .c_str());
    kernelsRunning.fetch_add(1);
    if (auto f = previous.*Previous)
        f(name, device, id);
}

template <Kokkos::Tools::endFunction Tools::EventSet::*Previous>
void endKernel(uint64_t id)
{
    kernelsRunning.fetch_sub(1);
    if (auto f = previous.*Previous)
        f(id);
}

void beginDeepCopy(SpaceHandle dst, char const* dstName, void const* dstPtr, SpaceHandle src, char const* srcName,
                   void const* srcPtr, uint64_t bytes)
{
    std::string const shaped = DeviceShapedSpaceName::get_name();
    crossSpaceCopy = std::strcmp(dst.name, src.name) != 0 && (shaped == dst.name || shaped == src.name);
    copyWhat = std::string("'") + srcName + "' (" + src.name + ") -> '" + dstName + "' (" + dst.name + ")";
    if (previous.begin_deep_copy)
        previous.begin_deep_copy(dst, dstName, dstPtr, src, srcName, srcPtr, bytes);
}

void endDeepCopy()
{
    crossSpaceCopy = false;
    if (previous.end_deep_copy)
        previous.end_deep_copy();
}
} // namespace

void enableDeviceShapedChecks()
{
    static bool done = false;
    if (done)
        return;
    done = true;
    previous = Tools::get_callbacks();
    Tools::set_begin_parallel_for_callback(beginKernel<&Tools::EventSet::begin_parallel_for>);
    Tools::set_begin_parallel_reduce_callback(beginKernel<&Tools::EventSet::begin_parallel_reduce>);
    Tools::set_begin_parallel_scan_callback(beginKernel<&Tools::EventSet::begin_parallel_scan>);
    Tools::set_end_parallel_for_callback(endKernel<&Tools::EventSet::end_parallel_for>);
    Tools::set_end_parallel_reduce_callback(endKernel<&Tools::EventSet::end_parallel_reduce>);
    Tools::set_end_parallel_scan_callback(endKernel<&Tools::EventSet::end_parallel_scan>);
    Tools::set_begin_deep_copy_callback(beginDeepCopy);
    Tools::set_end_deep_copy_callback(endDeepCopy);
}

namespace Impl
{
void checkDeviceShapedAccess()
{
    if (kernelsRunning.load(std::memory_order_relaxed) == 0)
        Kokkos::abort("tlsph device-shaped host: host code read a View of the device's memory space outside a "
                      "kernel (on a GPU this reads device memory from the host): read a host mirror "
                      "(Kokkos::create_mirror_view_and_copy), or call tlsph::enableDeviceShapedChecks() first\n");
}
} // namespace Impl
} // namespace tlsph

#else
void tlsph::enableDeviceShapedChecks() {}
#endif
