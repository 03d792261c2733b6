// Fuzz target: a case file (YAML) read, checked and built into particles, with an 8 MiB memory
// limit. A refusal (CaseError, any std::exception) is the expected end; a crash, a sanitizer
// report, a hang or an allocation over libFuzzer's -malloc_limit_mb is a bug.
#include "CaseModel.hpp"
#include "CaseBuild.hpp"
#include "FuzzInput.hpp"

extern "C" int LLVMFuzzerTestOneInput(std::uint8_t const* data, std::size_t size)
{
    tlsph::fuzz::startKokkos();
    std::string const file = tlsph::fuzz::writeInput("case.yaml", data, size);
    try
    {
        auto const c = tlsph::parseDynamicsCase(tlsph::CaseNode::load(file));
        tlsph::buildParticles(c, {8.0 * 1024 * 1024, "the fuzzer's limit"});
    }
    catch (std::exception const&)
    {
    }
    return 0;
}
