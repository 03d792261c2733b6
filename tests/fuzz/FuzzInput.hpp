#pragma once
// What the fuzz targets share: the input written to a file in a scratch folder of this process
// (the readers take paths), and Kokkos started once (the mesh fill runs a host parallel_for).
#include <tlsph/KokkosCompat.hpp>

#include <Kokkos_Core.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace tlsph::fuzz
{
inline std::filesystem::path scratch()
{
    static std::filesystem::path const dir = []
    {
        auto const p = std::filesystem::temp_directory_path() / ("tlsph-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(p);
        return p;
    }();
    return dir;
}

inline std::string writeInput(std::string const& name, std::uint8_t const* data, std::size_t size)
{
    auto const path = (scratch() / name).string();
    std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<char const*>(data),
                                                                 std::streamsize(size));
    return path;
}

inline std::string writeText(std::string const& name, std::string const& text)
{
    return writeInput(name, reinterpret_cast<std::uint8_t const*>(text.data()), text.size());
}

inline void startKokkos()
{
    static bool const started = []
    {
        initializeKokkos(1);
        scratch(); // made before the clean-up is registered, so destroyed after it
        std::atexit([] { std::filesystem::remove_all(scratch()); });
        return true;
    }();
    (void)started;
}
} // namespace tlsph::fuzz
