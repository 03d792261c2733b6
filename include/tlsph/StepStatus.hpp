#pragma once
// What a step reports: fine, or which particle went wrong, how, and when.
#include <string>

namespace tlsph
{
struct StepStatus
{
    enum Code
    {
        Ok = 0,
        NotFinite,         // NaN or Inf in position, velocity or stress
        InvertedParticle,  // det F <= 0
        TimeStepCollapse,  // dt below the floor
        SingularCorrection // moment matrix could not be inverted at setup
    };
    Code code = Ok;
    long step = 0;
    double time = 0.0;
    int particle = -1;  // local index
    long long gid = -1; // global id
    int body = -1;
    double value = 0.0; // det F, dt, ... the offending number
    int rank = -1;      // many ranks: the rank that owns the particle (-1: one rank)

    bool ok() const { return code == Ok; }
    std::string describe() const
    {
        std::string what;
        switch (code)
        {
        case Ok:
            return "ok";
        case NotFinite:
            what = "NaN or Inf in the state";
            break;
        case InvertedParticle:
            what = "inverted particle (det F = " + std::to_string(value) + " <= 0)";
            break;
        case TimeStepCollapse:
            what = "time step collapsed to " + std::to_string(value) + " s";
            break;
        case SingularCorrection:
            what = "singular correction matrix (too few or coplanar neighbours)";
            break;
        }
        return what + " at step " + std::to_string(step) + ", t = " + std::to_string(time) +
               " s, particle " + std::to_string(particle) + " (id " + std::to_string(gid) + ", body " +
               std::to_string(body) + (rank >= 0 ? ", rank " + std::to_string(rank) : std::string()) + ")";
    }
};
} // namespace tlsph
