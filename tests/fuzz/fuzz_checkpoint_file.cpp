// Fuzz target: a checkpoint (HDF5) read and checked as a restart reads it (tlsph::readCheckpoint:
// format, completeness, checksums, shapes before allocation). libhdf5 itself is not instrumented:
// a crash inside it still stops the fuzzer.
#include "Checkpoint.hpp"
#include "FuzzInput.hpp"

extern "C" int LLVMFuzzerTestOneInput(std::uint8_t const* data, std::size_t size)
{
    tlsph::fuzz::startKokkos();
    std::string const file = tlsph::fuzz::writeInput("checkpoint.h5", data, size);
    try
    {
        tlsph::readCheckpoint(file);
    }
    catch (std::exception const&)
    {
    }
    return 0;
}
