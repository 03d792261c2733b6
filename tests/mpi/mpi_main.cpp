// The MPI tests' main: MPI, then Kokkos, then every test on every rank.
#include <Kokkos_Core.hpp>
#include <gtest/gtest.h>
#include <mpi.h>

#include "OutputHdf5.hpp"

int main(int argc, char** argv)
{
    tlsph::startHdf5(); // before MPI_Init (OutputHdf5.hpp)
    MPI_Init(&argc, &argv);
    Kokkos::initialize(argc, argv);
    ::testing::InitGoogleTest(&argc, argv);
    int const result = RUN_ALL_TESTS();
    Kokkos::finalize();
    MPI_Finalize();
    return result;
}
