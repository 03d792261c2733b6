#pragma once
// What the solver allocates for a problem in its steady state, per particle and per reference
// pair, from the types of the views each module holds (Kokkos' required_allocation_size): the
// case layer's memory estimate (src/CaseSize.cpp) is this plus
// the runner's host copies. On one rank, for particles with rows (owned) and without mirror
// particles or contact: the halo and the mirror particles add their particle fields and
// factors, contact its search lists. Solver::allocatedBytes() measures the same views, and a test
// holds the two equal.
#include <tlsph/BodyModel.hpp>
#include <tlsph/CorrectedGradient.hpp>
#include <tlsph/ParticleSet.hpp>
#include <tlsph/SolverSettings.hpp>
#include <tlsph/Types.hpp>
#include <tlsph/solver/PackedPairLoops.hpp>
#include <tlsph/step/PackedPairSums.hpp>

#include <Kokkos_Core.hpp>

#include <vector>

namespace tlsph
{
struct SolverBytes
{
    double perParticle = 0.0; // per owned particle
    double perPair = 0.0;     // per reference pair: per slot of the list, where a sliced list
                              // pads each slice of rows to its longest row
    double fixed = 0.0;       // per problem (body models, flags, counters)
    double total(double particles, double pairs) const { return fixed + perParticle * particles + perPair * pairs; }
};

template <class MemorySpace>
SolverBytes solverBytes(SolverSettings const& settings, std::vector<BodyModel> const& bodies)
{
    using V = Views<MemorySpace>;
    // Bytes per entry: Kokkos rounds an allocation up to 8 bytes, so eight entries are measured.
    auto one = [](auto view) { return double(decltype(view)::required_allocation_size(8)) / 8.0; };
    bool updatedLagrangian = false, hourglass = false, shepardTerm = false, failureModels = false,
         pairCriteria = false, cohesive = false;
    for (auto const& b : bodies)
    {
        updatedLagrangian = updatedLagrangian || b.formulation == Formulation::UpdatedLagrangian;
        hourglass = hourglass || b.hourglass > 0.0;
        shepardTerm = shepardTerm || b.correction == Correction::Shepard || b.correction == Correction::MixedEulerian;
        failureModels = failureModels || b.material.canFail();
        pairCriteria = pairCriteria || b.pairFailure.active();
        cohesive = cohesive || b.pairFailure.cohesive();
    }
    bool const hostLike = Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename MemorySpace::memory_space>::accessible;
    SolverSettings resolved = settings;
    if (resolved.pairGradient == PairGradientSource::Automatic)
        resolved.pairGradient = hostLike ? PairGradientSource::Stored : PairGradientSource::Recomputed;
    bool const stored = resolved.pairGradient == PairGradientSource::Stored;
    // The reference list's slice width (Solver::pairSliceWidth); an updated Lagrangian search is
    // never sliced.
    int const width = updatedLagrangian ? 1 : settings.pairSliceWidth > 0 ? settings.pairSliceWidth : hostLike ? 1 : 32;

    SolverBytes s;
    // The particle fields (tlsph/ParticleSet.hpp).
    ParticleSet<MemorySpace> fields;
    ParticleSet<MemorySpace>::forEachField([&](char const*, auto const& v) { s.perParticle += one(v); }, fields);
    // The reference list (tlsph/NeighborList.hpp): a row's offset, a sliced row's length, a
    // pair's neighbour index; the search radius.
    s.perParticle += one(typename V::Offset()) + (width > 1 ? one(typename V::Int()) : 0.0) + one(typename V::Scalar());
    s.fixed += one(typename V::Offset()); // offsets: rows + 1
    s.perPair += one(typename V::Index());
    s.fixed += double(bodies.size()) * double(sizeof(GradientOptions)); // per body
    // The rows' corrections S, grad S, B and status, kept where rows are recorrected
    // (tlsph/solver/ReferenceGradient.hpp, tlsph/solver/PairBreaking.hpp: breaksPairs).
    bool const keepsRows = updatedLagrangian || failureModels || pairCriteria || !settings.preCracks.empty();
    if (keepsRows)
        s.perParticle += one(typename V::Scalar()) + one(typename V::Vector()) + one(typename V::Tensor()) +
                         one(typename V::Int());
    if (updatedLagrangian)
    {
        s.perPair += one(typename V::Vector());        // g per pair
        s.perParticle += one(typename V::Scalar());    // the current volume
    }
    else
    {
        s.perParticle += 2.0 * one(typename V::Tensor()); // A, Q
        if (shepardTerm)
            s.perParticle += 2.0 * one(typename V::Vector()); // c, r
        if (stored) // V_J s_IJ, V_J W_IJ (Shepard term), V_J W_IJ / |X_IJ|^2 (hourglass control)
            s.perPair += one(typename V::Scalar()) * (1.0 + (shepardTerm ? 1.0 : 0.0) + (hourglass ? 1.0 : 0.0));
    }
    // Pair breaking: the row changes, the count; cohesive pairs' phi and its change per pair, a
    // row's change flag and the fracture work.
    s.perParticle += one(typename V::Int());
    s.fixed += double(Kokkos::View<long[1], MemorySpace>::required_allocation_size());
    if (cohesive)
    {
        s.perPair += 2.0 * one(typename V::Scalar());
        s.perParticle += one(typename V::Int()) + one(typename V::Scalar());
    }
    // The work accounts (hourglass force, hourglass and external work), the step limit.
    s.perParticle += one(typename V::Vector()) + 3.0 * one(typename V::Scalar());
    // The host's packed pair loops (tlsph/solver/PackedPairLoops.hpp).
    if (PackedPairLoops<MemorySpace>::apply(resolved, bodies, updatedLagrangian, cohesive, width))
    {
        s.perParticle += double(NeighbourBlock::size) * sizeof(double);
        s.fixed += double(NeighbourBlock::padding) * sizeof(double);
    }
    // The body models on the device and the step's flags.
    s.fixed += double(bodies.size()) * double(sizeof(BodyModel)) +
               double(Kokkos::View<int[2], MemorySpace>::required_allocation_size());
    return s;
}
} // namespace tlsph
