#pragma once
// How much memory a case may use: the machine's available memory (MemAvailable in
// /proc/meminfo), or the limit the user gives (`--max-memory`, e.g. 8G).
#include <string>

namespace tlsph
{
struct MemoryLimit
{
    double bytes = 0.0; // infinite when /proc/meminfo cannot be read
    std::string source; // for messages: where the limit comes from
};

// `userBytes` > 0: that limit (from --max-memory); otherwise MemAvailable of /proc/meminfo.
MemoryLimit memoryLimit(double userBytes = 0.0);

// "8G", "512M", "64k", "1.5GiB", "4096", "1e9": bytes, suffixes K, M, G, T (powers of 1024,
// any case, an optional "B" or "iB" after them). Throws std::invalid_argument naming the text
// and what was expected.
double parseByteSize(std::string const& text);

// 1536 -> "1.5 KiB".
std::string formatBytes(double bytes);
} // namespace tlsph
