#pragma once
// How the step's kernels launch. Kokkos' CUDA backend passes a functor to its kernel in one of
// three ways, by the functor's size and the policy's work-item property
// (DeduceCudaLaunchMechanism in Cuda/Kokkos_Cuda_KernelLaunch.hpp, the same rule in Kokkos 3.4
// through 5.x): as a kernel argument below 512 B; else through a constant-memory buffer, which
// the host may refill only after the previous launch that used it has finished (a host wait,
// cudaEventSynchronize, in every such launch); with WorkItemProperty::HintLightWeight, as a
// kernel argument up to 4 KiB (CudaTraits::KernelArgumentLimit), with no host wait. The
// kinematics-stress and force-kick functors hold 20 to 30 Views (550 to 810 B in the host build):
// every launch here asks for HintLightWeight, and the size is checked at compile time, so no
// step kernel waits for the host at launch. On the host backends the property changes nothing.
#include <Kokkos_Core.hpp>

#include <cstddef>
#include <string>
#include <utility>

namespace tlsph
{
// Kokkos' CUDA kernel-argument limit (CudaTraits::KernelArgumentLimit without grid constants).
inline constexpr std::size_t kernelArgumentLimit = 4096;
// What Kokkos' driver object holds beside the functor: the policy, the reducer, scratch pointers.
inline constexpr std::size_t launchDriverReserve = 256;

template <class Functor>
inline constexpr bool passesAsKernelArgument = sizeof(Functor) + launchDriverReserve < kernelArgumentLimit;

template <class ExecutionSpace>
auto stepPolicy(ExecutionSpace const& space, int begin, int end)
{
    return Kokkos::Experimental::require(Kokkos::RangePolicy<ExecutionSpace>(space, begin, end),
                                         Kokkos::Experimental::WorkItemProperty::HintLightWeight);
}

// Whether a policy asks for the light-weight launch (the functor as a kernel argument).
template <class Policy>
inline constexpr bool isLightWeight =
    (typename Policy::work_item_property() & Kokkos::Experimental::WorkItemProperty::HintLightWeight) ==
    Kokkos::Experimental::WorkItemProperty::HintLightWeight;

template <class ExecutionSpace, class Functor>
void stepFor(std::string const& name, ExecutionSpace const& space, int begin, int end, Functor const& f)
{
    static_assert(passesAsKernelArgument<Functor>,
                  "a step functor must fit a CUDA kernel argument (4 KiB), else it launches through global memory");
    Kokkos::parallel_for(name, stepPolicy(space, begin, end), f);
}

// A reduction into a host result: on a device, a host wait for its result.
template <class ExecutionSpace, class Functor, class Reducer>
void stepReduce(std::string const& name, ExecutionSpace const& space, int begin, int end, Functor const& f,
                Reducer&& reducer)
{
    static_assert(passesAsKernelArgument<Functor>,
                  "a step functor must fit a CUDA kernel argument (4 KiB), else it launches through global memory");
    Kokkos::parallel_reduce(name, stepPolicy(space, begin, end), f, std::forward<Reducer>(reducer));
}
} // namespace tlsph
