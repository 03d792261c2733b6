#include <tlsph/DeviceShapedHost.hpp>

#include <Kokkos_Core.hpp>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

int main(int argc, char* argv[])
{
    // Start an empty determinism record for this run (see TestHelpers.hpp).
    if (char const* file = std::getenv("TLSPH_DETERMINISM_FILE"))
        std::ofstream(file, std::ios::trunc);
    Kokkos::initialize(argc, argv);
    tlsph::enableDeviceShapedChecks();
    ::testing::InitGoogleTest(&argc, argv);
    int const result = RUN_ALL_TESTS();
    Kokkos::finalize();
    return result;
}
