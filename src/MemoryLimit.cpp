#include "MemoryLimit.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace tlsph
{
MemoryLimit memoryLimit(double userBytes)
{
    if (userBytes > 0.0)
        return {userBytes, "the limit --max-memory gives"};
    std::ifstream in("/proc/meminfo");
    for (std::string line; std::getline(in, line);)
    {
        std::istringstream fields(line);
        std::string key, unit;
        double kib = 0.0;
        if (fields >> key >> kib >> unit && key == "MemAvailable:" && unit == "kB")
            return {kib * 1024.0, "the memory available on this machine (MemAvailable in "
                                  "/proc/meminfo; --max-memory sets another limit)"};
    }
    return {std::numeric_limits<double>::infinity(), "no limit (/proc/meminfo is not readable)"};
}

double parseByteSize(std::string const& text)
{
    std::string const expected = "found '" + text +
                                 "', expected a number of bytes > 0 with an optional suffix K, "
                                 "M, G or T (powers of 1024), e.g. 8G or 512M";
    double value = 0.0;
    std::size_t pos = 0;
    try
    {
        value = std::stod(text, &pos);
    }
    catch (std::exception const&)
    {
        throw std::invalid_argument(expected);
    }
    std::string suffix;
    for (char ch : text.substr(pos))
        suffix += char(std::toupper((unsigned char)ch));
    double scale = 1.0;
    if (!suffix.empty())
    {
        std::string const units = "KMGT";
        auto const unit = units.find(suffix[0]);
        std::string const rest = suffix.substr(1);
        if (unit == std::string::npos || !(rest.empty() || rest == "B" || rest == "IB"))
            throw std::invalid_argument(expected);
        scale = std::pow(1024.0, double(unit + 1));
    }
    else if (pos != text.size())
        throw std::invalid_argument(expected);
    double const bytes = value * scale;
    if (!(bytes > 0.0) || !std::isfinite(bytes))
        throw std::invalid_argument(expected);
    return bytes;
}

std::string formatBytes(double bytes)
{
    char const* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    int u = 0;
    while (bytes >= 1024.0 && u < 6)
    {
        bytes /= 1024.0;
        ++u;
    }
    return fmt::format("{:.1f} {}", bytes, units[u]);
}
} // namespace tlsph
