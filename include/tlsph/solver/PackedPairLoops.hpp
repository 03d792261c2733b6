#pragma once
// The host's packed pair loops (tlsph/step/PackedPairSums.hpp): per particle (owned, halo and
// mirror ghosts) a block of what a neighbour's pair term reads (Q, x, X, F for the force; X, u, v
// for the kinematics, which the kick-drift writes as it moves a particle), so that a row's pair
// loop reads one contiguous block per neighbour. They serve the compressed rows of a 3D total
// Lagrangian problem with the stored kernel, some variational body and no cohesive pairs, on the
// host; elsewhere they are empty and active() is false.
#include <tlsph/BodyModel.hpp>
#include <tlsph/SolverSettings.hpp>
#include <tlsph/step/PackedPairSums.hpp>

#include <Kokkos_Core.hpp>

#include <type_traits>
#include <vector>

namespace tlsph
{
template <class MemorySpace>
class PackedPairLoops
{
  public:
    using execution_space = typename MemorySpace::execution_space;

    // Whether the force takes the packed pair sums for this problem.
    static bool apply(SolverSettings const& settings, std::vector<BodyModel> const& bodies, bool updatedLagrangian,
                      bool cohesive, int listWidth)
    {
#ifdef TLSPH_PACKED_PAIR_SUMS
        bool variational = false;
        for (auto const& b : bodies)
            variational = variational || b.momentum == MomentumForm::Variational;
        return settings.packedPairSums && variational && settings.dim == 3 && !settings.axisymmetric &&
               !updatedLagrangian && !cohesive && settings.pairGradient == PairGradientSource::Stored &&
               listWidth == 1 && std::is_same<typename MemorySpace::memory_space, Kokkos::HostSpace>::value;
#else
        (void)settings, (void)bodies, (void)updatedLagrangian, (void)cohesive, (void)listWidth;
        return false;
#endif
    }

    PackedPairLoops() = default;
    // on: apply(...); the blocks of `total` particles, the kinematics blocks' chunks those in
    // which the step's range loops over the `owned` particles reach the threads.
    PackedPairLoops(bool on, int total, int owned)
    {
        if (on) // zeroed: the padding, read by the unused fourth lane of the last loads, is defined
            blocks_ = Kokkos::View<double*, MemorySpace>("tlsph::Solver::neighbourBlocks",
                                                         std::size_t(NeighbourBlock::size) * total + NeighbourBlock::padding);
        chunkShift_ = KinematicsBlock::chunkShift(
            long(Kokkos::RangePolicy<execution_space>(execution_space(), 0, owned).chunk_size()));
    }

    bool active() const { return blocks_.extent(0) > 0; }
    double* data() const { return blocks_.data(); }
    int chunkShift() const { return chunkShift_; }

    // The kinematics blocks of particles [begin, end) (those the kick-drift did not write).
    template <class Vectors>
    void packKinematics(int begin, int end, Vectors const& X, Vectors const& u, Vectors const& v) const
    {
        if (begin < end)
            packKinematicsBlocks(execution_space(), begin, end, X, u, v, blocks_, chunkShift_);
    }
    // The force blocks of every particle; F only with hourglass control.
    template <class Tensors, class Vectors>
    void packForce(int owned, int total, Tensors const& Q, Vectors const& x, Vectors const& X, Tensors const& F,
                   bool withF) const
    {
        packNeighbourBlocks(execution_space(), owned, total, Q, x, X, F, withF, blocks_);
    }

    double allocatedBytes() const { return double(blocks_.span()) * sizeof(double); }

  private:
    Kokkos::View<double*, MemorySpace> blocks_;
    int chunkShift_ = 0;
};
} // namespace tlsph
