#pragma once
// The device's rules on the host (a build with TLSPH_DEVICE_SHAPED_HOST; MemorySpaces.hpp): Kokkos
// Tools callbacks that tell when a kernel runs, so that
//  - a View of the device-shaped space read by host code outside a kernel stops the run (on a GPU
//    that reads device memory from the host), and
//  - a deep_copy between Views of two layouts across the device-shaped space and HostSpace stops
//    the run (Kokkos throws "no available copy mechanism" for it between CudaSpace and HostSpace).
// Both stop with Kokkos::abort and a message that says which rule and, for a copy, which Views.
namespace tlsph
{
// Installs the callbacks once (later calls do nothing); callbacks set before, such as a tool of
// KOKKOS_TOOLS_LIBS, are still called. Call it after Kokkos::initialize, before any device-shaped
// View is read. Does nothing in a build without TLSPH_DEVICE_SHAPED_HOST.
void enableDeviceShapedChecks();
} // namespace tlsph
