#pragma once
// Reduced cases more than one test file runs (host and MPI tests).
#include <string>

namespace tlsph::test
{
// A copper cylinder with hourglass control on a steel anvil, Coulomb friction 0.3, struck
// obliquely so that it slides: contact with friction, the friction work and the contact
// time-step limit. `run`: the case's time, output and checkpoint sections.
inline std::string anvilCase(std::string const& run)
{
    return "problem: dynamics\n"
           "dimension: 3\n"
           "bodies:\n"
           "  - {name: bar, shape: cylinder, center: [0.0, 0.0, 0.00025], radius: 0.0015, axis: z,\n"
           "     length: 0.004, spacing: 5.0e-4, material: ofhc_copper, hourglass: 0.5,\n"
           "     velocity: [40.0, 0.0, -190.0]}\n"
           "  - {name: anvil, shape: box, min: [-0.003, -0.003, -0.0015], max: [0.003, 0.003, 0.0],\n"
           "     spacing: 5.0e-4, material: steel_elastic}\n"
           "contact: {type: particle_to_particle, friction: 0.3}\n" +
           run;
}
} // namespace tlsph::test
