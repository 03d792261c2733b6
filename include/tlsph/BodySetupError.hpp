#pragma once
// An error of the solver's set-up that one body's particles cause (a singular correction matrix:
// too few or coplanar neighbours), with the body's index, so that the case layer can name the
// body's key in the case file. -1: the body is on another rank.
#include <stdexcept>
#include <string>

namespace tlsph
{
class BodySetupError : public std::runtime_error
{
  public:
    BodySetupError(int body, std::string const& what) : std::runtime_error(what), body_(body) {}
    int body() const { return body_; }

  private:
    int body_;
};
} // namespace tlsph
