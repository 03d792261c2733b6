#pragma once
// Counting what a stretch of code asks of Kokkos, through the Kokkos Tools callbacks (in the
// process, no tool library): kernel launches by kind, deep copies and tlsph's own fences
// (tlsph::fence: named "tlsph::..." from Kokkos 3.5 on, the profile event "tlsph::fence:..." on
// 3.4, whose fences call no Tools callback). Each callback passes the event on to the one set
// before (a loaded tool, the device-shaped host checks), and the destructor restores those.
// On a GPU every reduction into a host result, every two-argument deep_copy and every fence is a
// wait of the host for the device.
#include <Kokkos_Core.hpp>

#include <cstdint>
#include <cstring>

namespace tlsph::test
{
struct KokkosEventCounts
{
    long forLaunches = 0, reduceLaunches = 0, scanLaunches = 0, deepCopies = 0, fences = 0;
    long launches() const { return forLaunches + reduceLaunches + scanLaunches; }
    long hostWaits() const { return reduceLaunches + deepCopies + fences; }
};

class CountKokkosEvents
{
  public:
    CountKokkosEvents()
    {
        counts() = KokkosEventCounts();
        previous() = Kokkos::Tools::Experimental::get_callbacks();
        Kokkos::Tools::Experimental::set_begin_parallel_for_callback(begin<&KokkosEventCounts::forLaunches, &EventSet::begin_parallel_for>);
        Kokkos::Tools::Experimental::set_begin_parallel_reduce_callback(
            begin<&KokkosEventCounts::reduceLaunches, &EventSet::begin_parallel_reduce>);
        Kokkos::Tools::Experimental::set_begin_parallel_scan_callback(begin<&KokkosEventCounts::scanLaunches, &EventSet::begin_parallel_scan>);
        Kokkos::Tools::Experimental::set_begin_deep_copy_callback(beginDeepCopy);
        Kokkos::Tools::Experimental::set_begin_fence_callback(beginFence);
        Kokkos::Tools::Experimental::set_profile_event_callback(profileEvent);
    }
    ~CountKokkosEvents() { Kokkos::Tools::Experimental::set_callbacks(previous()); }
    CountKokkosEvents(CountKokkosEvents const&) = delete;
    CountKokkosEvents& operator=(CountKokkosEvents const&) = delete;

    KokkosEventCounts const& result() const { return counts(); }

  private:
    using EventSet = Kokkos::Tools::Experimental::EventSet;
    static KokkosEventCounts& counts()
    {
        static KokkosEventCounts c;
        return c;
    }
    static EventSet& previous()
    {
        static EventSet e;
        return e;
    }

    template <long KokkosEventCounts::*Kind, Kokkos::Tools::beginFunction EventSet::*Previous>
    static void begin(char const* name, std::uint32_t device, std::uint64_t* id)
    {
        ++(counts().*Kind);
        if (auto f = previous().*Previous)
            f(name, device, id);
    }
    static void beginDeepCopy(Kokkos_Profiling_SpaceHandle dst, char const* dstName, void const* dstPtr,
                              Kokkos_Profiling_SpaceHandle src, char const* srcName, void const* srcPtr,
                              std::uint64_t bytes)
    {
        ++counts().deepCopies;
        if (auto f = previous().begin_deep_copy)
            f(dst, dstName, dstPtr, src, srcName, srcPtr, bytes);
    }
    static void beginFence(char const* name, std::uint32_t device, std::uint64_t* id)
    {
        if (name && std::strncmp(name, "tlsph::", 7) == 0)
            ++counts().fences;
        if (auto f = previous().begin_fence)
            f(name, device, id);
    }
    static void profileEvent(char const* name)
    {
        if (name && std::strncmp(name, "tlsph::fence:", 13) == 0)
            ++counts().fences;
        if (auto f = previous().profile_event)
            f(name);
    }
};
} // namespace tlsph::test
