#pragma once
// 64-bit FNV-1a (Fowler, Noll, Vo) over raw bytes: the checksum of checkpoint datasets and of
// the files a case reads. Not cryptographic: it detects damage, not tampering.
#include <fmt/format.h>

#include <cstdint>
#include <string>
#include <type_traits>

namespace tlsph
{
struct Fnv1a
{
    std::uint64_t h = 14695981039346656037ull;
    void add(void const* data, std::size_t bytes)
    {
        auto const* b = static_cast<unsigned char const*>(data);
        for (std::size_t k = 0; k < bytes; ++k)
            h = (h ^ b[k]) * 1099511628211ull;
    }
    template <class T>
    void add(T const& v)
    {
        static_assert(std::is_arithmetic_v<T>);
        add(&v, sizeof(T));
    }
    void add(std::string const& s)
    {
        add(s.size());
        add(s.data(), s.size());
    }
    std::string hex() const { return fmt::format("{:016x}", h); }
};
} // namespace tlsph
