#pragma once
// The run-time choices that the step's kernels take as template parameters: the dimension and
// the on/off features. f is called with std::integral_constant<int, Dim> or std::bool_constant,
// so that each kernel is instantiated once per choice and reads no flag per pair.
#include <type_traits>

namespace tlsph
{
template <class Function>
void withDimension(int dim, Function&& f)
{
    switch (dim)
    {
    case 1:
        f(std::integral_constant<int, 1>());
        break;
    case 2:
        f(std::integral_constant<int, 2>());
        break;
    default:
        f(std::integral_constant<int, 3>());
        break;
    }
}

template <class Function>
void withFlag(bool on, Function&& f)
{
    if (on)
        f(std::true_type());
    else
        f(std::false_type());
}
} // namespace tlsph
