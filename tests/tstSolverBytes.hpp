// The memory model of the case layer's estimate (tlsph/solver/SolverBytes.hpp: per particle and
// per pair, from the modules' view types) against what the solver allocates
// (Solver::allocatedBytes: the spans of the views it holds), for the features that change the
// count: both gradient sources, Shepard terms, hourglass control, failure models, breaking and
// cohesive pairs, updated Lagrangian bodies, 2D and 3D.
#include "SolverSetup.hpp"
#include "TestHelpers.hpp"

#include <tlsph/solver/SolverBytes.hpp>

#include <gtest/gtest.h>

#include <string>

namespace
{
using MemSpace = TEST_MEMSPACE;
using namespace tlsph;

struct Variant
{
    std::string name;
    int dim = 3;
    PairGradientSource source = PairGradientSource::Automatic;
    Correction correction = Correction::TotalLagrangian;
    Formulation formulation = Formulation::TotalLagrangian;
    double hourglass = 0.0;
    bool spall = false;     // a failure model: the rows' corrections stay
    bool stretch = false;   // a pair failure criterion
    bool cohesive = false;  // cohesive pairs (phi, its change, the fracture work)
};

TEST(TLSPH_SUITE(SolverBytes), TheEstimateIsWhatTheSolverAllocates)
{
    Variant const variants[] = {
        {"elastic 3D"},
        {"recomputed source", 3, PairGradientSource::Recomputed},
        {"Shepard term with hourglass control", 3, PairGradientSource::Stored, Correction::MixedEulerian,
         Formulation::TotalLagrangian, 1.0},
        {"spall failure", 3, PairGradientSource::Automatic, Correction::TotalLagrangian,
         Formulation::TotalLagrangian, 0.0, true},
        {"critical stretch 2D", 2, PairGradientSource::Automatic, Correction::TotalLagrangian,
         Formulation::TotalLagrangian, 0.0, false, true},
        {"cohesive 2D, hourglass control", 2, PairGradientSource::Stored, Correction::TotalLagrangian,
         Formulation::TotalLagrangian, 1.0, false, true, true},
        {"updated Lagrangian 2D", 2, PairGradientSource::Automatic, Correction::None,
         Formulation::UpdatedLagrangian},
    };
    for (auto const& v : variants)
    {
        double const dx = 0.1;
        ParticleBuilder pb(v.dim);
        pb.addBody(latticeBox(v.dim, {0, 0, 0}, {0.6, 0.5, v.dim == 3 ? 0.4 : 0.0}, dx, 0.0, 1), 0, dx, 1000.0,
                   1.3);
        BodyModel body = tlsph::test::elasticBody(1000.0, 1e9, 0.3, dx);
        body.correction = v.correction;
        body.formulation = v.formulation;
        body.hourglass = v.hourglass;
        if (v.spall)
        {
            body.material.spall.criterion = SpallCriterion::MaxPrincipalStress;
            body.material.spall.limit = 1e7;
        }
        if (v.stretch)
        {
            body.pairFailure.criterion = PairFailureCriterion::CriticalStretch;
            body.pairFailure.criticalStretch = 0.01;
        }
        // Cohesive pairs are those of rows that keep their reference correction (tlsph/PairFailure.hpp).
        body.pairFailure.afterBreak = v.cohesive ? CorrectionAfterBreak::Reference : CorrectionAfterBreak::Recomputed;
        SolverSettings s;
        s.dim = v.dim;
        s.pairGradient = v.source;
        Solver<MemSpace> solver(pb.build<MemSpace>(), {body}, s);
        ASSERT_EQ(solver.pairIntegrity().extent(0) > 0, v.cohesive) << v.name;
        double const n = solver.particles().numOwned;
        double const pairs = double(solver.referenceList().numPairs());
        SolverBytes const model = solverBytes<MemSpace>(s, {body});
        // Contact is off: its arrays are not in the model (a contact case adds its search lists).
        double const measured = solver.allocatedBytes() - solver.contact().allocatedBytes();
        std::printf("[solver bytes] %s: %.0f particles, %.0f pairs: %.1f B per particle + %.1f B per pair + %.0f B; "
                    "model %.0f B, allocated %.0f B\n",
                    v.name.c_str(), n, pairs, model.perParticle, model.perPair, model.fixed, model.total(n, pairs),
                    measured);
        EXPECT_DOUBLE_EQ(model.total(n, pairs), measured) << v.name;
    }
}
} // namespace
