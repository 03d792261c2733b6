// A case as the solver takes it: its settings and its bodies' models (CaseModel.hpp).
#include "CaseModel.hpp"
#include "CaseSolverTypes.hpp"

#include <vector>

namespace tlsph
{
SolverSettings solverSettings(DynamicsCase const& c)
{
    SolverSettings s;
    s.dim = c.dim;
    s.axisymmetric = c.axisymmetric;
    s.cfl = c.cfl;
    s.dtFloor = c.dtFloor;
    s.rampTime = c.rampTime;
    for (int d = 0; d < 3; ++d)
        s.bodyForce[d] = c.gravity[d];
    if (c.contact.present && c.contact.enabled)
    {
        s.contact.all = c.contact.pairs.empty(); // no pairs listed: every pair of bodies
        s.contact.pairs = c.contact.pairs;
        s.contact.stiffnessScale = c.contact.penaltyFactor;
        s.contact.friction = c.contact.friction;
    }
    for (auto const& bc : c.boundaries)
        if (bc.type == "symmetry_plane")
            s.symmetryPlanes.push_back({bc.axis, bc.position});
    for (std::size_t b = 0; b < c.bodies.size(); ++b)
        for (auto pc : c.bodies[b].preCracks)
        {
            pc.body = int(b);
            s.preCracks.push_back(pc);
        }
    return s;
}

std::vector<BodyModel> bodyModels(DynamicsCase const& c)
{
    std::vector<BodyModel> m;
    for (auto const& b : c.bodies)
        m.push_back(b.model);
    return m;
}
} // namespace tlsph
