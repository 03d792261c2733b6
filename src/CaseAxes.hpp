#pragma once
// The names of a case's axes ("x", "y", "z"), as its keys and its particle files' columns spell
// them.
#include <string>
#include <vector>

namespace tlsph
{
inline char const* const axisNames[3] = {"x", "y", "z"};

inline int axisIndex(std::string const& s)
{
    for (int d = 0; d < 3; ++d)
        if (s == axisNames[d])
            return d;
    return -1;
}

inline std::vector<std::string> axisChoices(int dim)
{
    return std::vector<std::string>(axisNames, axisNames + dim);
}
} // namespace tlsph
