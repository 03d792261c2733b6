// Fuzz target: a body's particle file (CSV: x, y[, z], volume or mass columns), read through a
// fixed 2D case and built into particles with an 8 MiB memory limit.
#include "CaseModel.hpp"
#include "CaseBuild.hpp"
#include "FuzzInput.hpp"

extern "C" int LLVMFuzzerTestOneInput(std::uint8_t const* data, std::size_t size)
{
    tlsph::fuzz::startKokkos();
    static std::string const caseFile = tlsph::fuzz::writeText(
        "particles_case.yaml", "problem: dynamics\n"
                               "dimension: 2\n"
                               "bodies:\n"
                               "  - {name: cloud, shape: file, file: particles.csv, spacing: 0.001,\n"
                               "     material: steel_elastic}\n"
                               "time: {end_time: 1.0e-6}\n");
    tlsph::fuzz::writeInput("particles.csv", data, size);
    try
    {
        auto const c = tlsph::parseDynamicsCase(tlsph::CaseNode::load(caseFile));
        tlsph::buildParticles(c, {8.0 * 1024 * 1024, "the fuzzer's limit"});
    }
    catch (std::exception const&)
    {
    }
    return 0;
}
