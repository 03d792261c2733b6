#include "NumberText.hpp"

#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdlib>

namespace tlsph
{
namespace
{
bool blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

std::string_view trimmed(std::string_view t)
{
    while (!t.empty() && blank(t.front()))
        t.remove_prefix(1);
    while (!t.empty() && blank(t.back()))
        t.remove_suffix(1);
    return t;
}

// Where the number at the start of `t` ends (0: none), as strtod reads it.
std::size_t numberEnd(std::string const& t, double& value, int& error)
{
    char* end = nullptr;
    errno = 0;
    value = std::strtod(t.c_str(), &end);
    error = errno;
    return std::size_t(end - t.c_str());
}

bool mantissaIsZero(std::string_view t)
{
    for (char c : t)
    {
        if (c == 'e' || c == 'E')
            break;
        if (c >= '1' && c <= '9')
            return false;
    }
    return true;
}
} // namespace

NumberText readNumber(std::string_view text, double& value)
{
    std::string const t(trimmed(text));
    value = 0.0;
    if (t.empty())
        return NumberText::NotANumber;
    int error = 0;
    std::size_t const end = numberEnd(t, value, error);
    if (end == 0)
        return NumberText::NotANumber;
    if (end != t.size())
        return NumberText::TrailingText;
    if (!std::isfinite(value))
        return NumberText::NotFinite;
    if (error == ERANGE && std::fabs(value) > 1.0)
        return NumberText::NotFinite;
    if ((value != 0.0 && std::fabs(value) < DBL_MIN) || (value == 0.0 && !mantissaIsZero(t)))
        return NumberText::Subnormal;
    return NumberText::Number;
}

std::string whyNotANumber(std::string_view text, NumberText what)
{
    std::string const t(trimmed(text));
    switch (what)
    {
    case NumberText::Number:
        return "";
    case NumberText::NotANumber:
        return "not a number";
    case NumberText::TrailingText:
    {
        double v = 0.0;
        int error = 0;
        std::size_t const end = numberEnd(t, v, error);
        std::string rest = t.substr(end);
        if (rest.size() > 20)
            rest = rest.substr(0, 20) + "...";
        return "a number followed by '" + rest + "' (write the number alone, in SI units)";
    }
    case NumberText::NotFinite:
        return "not a finite number";
    case NumberText::Subnormal:
        return "a number below the smallest normal double (2.2e-308)";
    }
    return "not a number";
}
} // namespace tlsph
