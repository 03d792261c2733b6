// A Kokkos Tools library that counts what a step costs a GPU beside its arithmetic: kernel
// launches (parallel_for, parallel_reduce, parallel_scan; every reduction is also a host
// synchronisation on a GPU), fences, allocations and deep copies (with their bytes), and the
// host waits they add up to: every reduction into a host result, every deep copy (Kokkos'
// two-argument deep_copy fences) and every fence of tlsph's own (tlsph::fence,
// include/tlsph/KokkosCompat.hpp: named "tlsph::...", and on Kokkos 3.4, whose fences call no
// Tools callback, also the profile event "tlsph::fence:<label>"). Kokkos' own fences, inside the
// reductions and copies, are not counted again.
//
//   KOKKOS_PROFILE_LIBRARY=build/perf/libtlsph_kokkos_counters.so tlsph_perf ...   (Kokkos 3.x)
//   KOKKOS_TOOLS_LIBS=build/perf/libtlsph_kokkos_counters.so tlsph_perf ...        (4.x, 5.x)
//
// It counts only inside profiling regions named "tlsph::count:<steps>[:<what>]" (tlsph_perf pushes
// one around its timed steps) and prints, when the region ends, the counts per step and the
// kernels launched most often, to stderr:
//   [counters] <what>: per step 8.00 launches (2.00 for, 6.00 reduce, 0.00 scan), ...
//   [counters] <what>: per step 1.00 host waits (1.00 reductions, 0.00 deep copies, 0.00 fences)
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace
{
struct SpaceHandle
{
    char name[64];
};

struct Counts
{
    long forLaunches = 0, reduceLaunches = 0, scanLaunches = 0, fences = 0, allocations = 0,
         deepCopies = 0;
    double allocatedBytes = 0.0, copiedBytes = 0.0;
    std::map<std::string, long> perLabel;
};

struct Region
{
    std::string name;
    bool counting = false;
    double steps = 1.0;
    std::string what;
};

std::vector<Region> regions;
Counts counts;
int depth = 0; // counting regions open

void launch(char const* name, long Counts::*kind)
{
    if (depth == 0)
        return;
    ++(counts.*kind);
    ++counts.perLabel[name ? name : "?"];
}

void report(Region const& r)
{
    double const s = r.steps > 0 ? r.steps : 1.0;
    long const launches = counts.forLaunches + counts.reduceLaunches + counts.scanLaunches;
    std::fprintf(stderr,
                 "[counters] %s: per step %.2f launches (%.2f for, %.2f reduce, %.2f scan), %.2f "
                 "fences, %.2f allocations (%.0f B), %.2f deep copies (%.0f B) over %.0f steps\n",
                 r.what.c_str(), launches / s, counts.forLaunches / s, counts.reduceLaunches / s,
                 counts.scanLaunches / s, counts.fences / s, counts.allocations / s,
                 counts.allocatedBytes / s, counts.deepCopies / s, counts.copiedBytes / s, s);
    std::fprintf(stderr,
                 "[counters] %s: per step %.2f host waits (%.2f reductions, %.2f deep copies, %.2f "
                 "fences)\n",
                 r.what.c_str(), (counts.reduceLaunches + counts.deepCopies + counts.fences) / s,
                 counts.reduceLaunches / s, counts.deepCopies / s, counts.fences / s);
    std::vector<std::pair<long, std::string>> top;
    for (auto const& [label, n] : counts.perLabel)
        top.emplace_back(n, label);
    std::sort(top.rbegin(), top.rend());
    for (std::size_t k = 0; k < top.size() && k < 16; ++k)
        std::fprintf(stderr, "[counters]   %8.2f per step  %s\n", top[k].first / s,
                     top[k].second.c_str());
}
} // namespace

extern "C"
{
    void kokkosp_init_library(int const, std::uint64_t const, std::uint32_t const, void*) {}
    void kokkosp_finalize_library() {}

    void kokkosp_begin_parallel_for(char const* name, std::uint32_t const, std::uint64_t* id)
    {
        *id = 0;
        launch(name, &Counts::forLaunches);
    }
    void kokkosp_end_parallel_for(std::uint64_t const) {}
    void kokkosp_begin_parallel_reduce(char const* name, std::uint32_t const, std::uint64_t* id)
    {
        *id = 0;
        launch(name, &Counts::reduceLaunches);
    }
    void kokkosp_end_parallel_reduce(std::uint64_t const) {}
    void kokkosp_begin_parallel_scan(char const* name, std::uint32_t const, std::uint64_t* id)
    {
        *id = 0;
        launch(name, &Counts::scanLaunches);
    }
    void kokkosp_end_parallel_scan(std::uint64_t const) {}
    void kokkosp_begin_fence(char const* name, std::uint32_t const, std::uint64_t* id)
    {
        *id = 0;
        if (depth > 0 && name && std::strncmp(name, "tlsph::", 7) == 0)
        {
            ++counts.fences;
            ++counts.perLabel[std::string("fence ") + name];
        }
    }
    void kokkosp_end_fence(std::uint64_t const) {}
    void kokkosp_profile_event(char const* name)
    {
        if (depth > 0 && name && std::strncmp(name, "tlsph::fence:", 13) == 0)
        {
            ++counts.fences;
            ++counts.perLabel[std::string("fence ") + (name + 13)];
        }
    }
    void kokkosp_allocate_data(SpaceHandle const, char const*, void const* const,
                               std::uint64_t const size)
    {
        if (depth == 0)
            return;
        ++counts.allocations;
        counts.allocatedBytes += double(size);
    }
    void kokkosp_deallocate_data(SpaceHandle const, char const*, void const* const,
                                 std::uint64_t const)
    {
    }
    void kokkosp_begin_deep_copy(SpaceHandle, char const*, void const*, SpaceHandle, char const*,
                                 void const*, std::uint64_t size)
    {
        if (depth == 0)
            return;
        ++counts.deepCopies;
        counts.copiedBytes += double(size);
    }
    void kokkosp_end_deep_copy() {}

    void kokkosp_push_profile_region(char const* name)
    {
        Region r;
        r.name = name ? name : "";
        std::string const prefix = "tlsph::count:";
        if (r.name.rfind(prefix, 0) == 0)
        {
            r.counting = true;
            std::string rest = r.name.substr(prefix.size());
            auto const colon = rest.find(':');
            r.steps = std::atof(rest.substr(0, colon).c_str());
            r.what = colon == std::string::npos ? "steps" : rest.substr(colon + 1);
            if (depth++ == 0)
                counts = Counts();
        }
        regions.push_back(r);
    }
    void kokkosp_pop_profile_region()
    {
        if (regions.empty())
            return;
        Region const r = regions.back();
        regions.pop_back();
        if (r.counting && --depth == 0)
            report(r);
    }
}
