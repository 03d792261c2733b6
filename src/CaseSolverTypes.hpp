#pragma once
// A case as the solver takes it: its settings and one model per body.
#include "CaseModel.hpp"

#include <tlsph/BodyModel.hpp>
#include <tlsph/SolverSettings.hpp>

#include <vector>

namespace tlsph
{
SolverSettings solverSettings(DynamicsCase const& c);
std::vector<BodyModel> bodyModels(DynamicsCase const& c);
} // namespace tlsph
