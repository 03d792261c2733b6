// Fuzz target: a mesh body's surface file, read through a fixed 3D case and filled with particles
// with an 8 MiB memory limit. The input's first byte picks the format (STL, OBJ, PLY, OFF), the
// rest is the file.
#include "CaseModel.hpp"
#include "CaseBuild.hpp"
#include "FuzzInput.hpp"

extern "C" int LLVMFuzzerTestOneInput(std::uint8_t const* data, std::size_t size)
{
    tlsph::fuzz::startKokkos();
    if (size == 0)
        return 0;
    char const* const formats[] = {"stl", "obj", "ply", "off"};
    std::string const ext = formats[data[0] % 4];
    std::string const mesh = "part." + ext;
    tlsph::fuzz::writeInput(mesh, data + 1, size - 1);
    std::string const caseFile = tlsph::fuzz::writeText(
        "mesh_case_" + ext + ".yaml", "problem: dynamics\n"
                                      "dimension: 3\n"
                                      "bodies:\n"
                                      "  - {name: part, shape: mesh, file: " +
                                          mesh +
                                          ", spacing: 0.1,\n"
                                          "     material: steel_elastic}\n"
                                          "time: {end_time: 1.0e-6}\n");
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
