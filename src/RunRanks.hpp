#pragma once
// The ranks of a `tlsph run` under mpirun, as the runner sees them: rank 0 writes every file and
// every line; the particle fields of a frame or a checkpoint and the solver's state are gathered
// on rank 0 in global-id order (the files are those of a one-rank run: ParaView and a restart
// on any number of ranks read them the same); probe values and the stop signal are reduced over
// the ranks. One rank (no MPI, or mpirun -np 1): every call returns its argument.
#include "Checkpoint.hpp"
#include "OutputFields.hpp"

#include <tlsph/SolverState.hpp>

#ifdef TLSPH_HAVE_MPI
#include <mpi.h>
#endif

#include <string>
#include <vector>

namespace tlsph
{
class RunRanks
{
  public:
    // MPI_COMM_WORLD when MPI is initialised (and not `alone`), else one rank.
    explicit RunRanks(bool alone = false);
    int rank() const { return rank_; }
    int size() const { return size_; }
    bool root() const { return rank_ == 0; }
    bool many() const { return size_ > 1; }
#ifdef TLSPH_HAVE_MPI
    MPI_Comm comm() const { return comm_; }
#endif

    long sum(long v) const;
    void sum(std::vector<double>& v) const; // in place, element by element
    int max(int v) const;
    long fromRoot(long v) const; // rank 0's value on every rank
    // An error seen on some ranks, on every rank: the first such rank's message ("" if none).
    std::string firstError(std::string const& mine) const;

    // The owned particles of every rank in one set on rank 0, rows in global-id order (an empty
    // set elsewhere). `owned`: this rank's owned rows, in any order, with their global ids.
    HostParticles gather(HostParticles const& owned) const;
    // Every rank's solver state (tlsph::Solver::state) in one, in global-id order, on rank 0.
    SolverState gather(SolverState const& mine) const;

  private:
#ifdef TLSPH_HAVE_MPI
    MPI_Comm comm_ = MPI_COMM_NULL;
#endif
    int rank_ = 0;
    int size_ = 1;
};

// The owned rows of a particle set on the host, in its own order (global ids in `gid`).
template <class MemorySpace>
HostParticles ownedOnHost(ParticleSet<MemorySpace> const& p)
{
    HostParticles h(p.dim, p.numOwned);
    auto src = p; // shallow: views only
    forEachParticleFieldPair(h, src,
                             [&](char const*, auto& to, auto& from)
                             {
                                 auto m = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), from);
                                 for (std::size_t k = 0; k < std::size_t(p.numOwned); ++k)
                                     Impl::copyRow(to, k, m, k);
                             });
    return h;
}
} // namespace tlsph
