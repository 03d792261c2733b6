#pragma once
// A number written as text, read strictly: the whole text (blanks around it allowed) is one
// decimal or scientific number, finite, and inside the normal doubles. "0.0005mm", "1e999" and
// "1e-310" are refused, each with its own reason, where std::stod would take the first's
// 0.0005, and call the others "not a number".
#include <string>
#include <string_view>

namespace tlsph
{
enum class NumberText
{
    Number,
    NotANumber,   // no number at the start
    TrailingText, // a number followed by other text (a unit, a second number)
    NotFinite,    // nan, inf, or beyond the largest double
    Subnormal     // nonzero, below the smallest normal double (2.2e-308), or rounded to zero
};

NumberText readNumber(std::string_view text, double& value);

// Why `text` is not a number, for a message ("" for a number): "a number followed by 'mm'", ...
std::string whyNotANumber(std::string_view text, NumberText what);
} // namespace tlsph
