#pragma once
// The ranks of a `tlsph run` under mpirun, as the runner sees them: rank 0 writes every line and
// the small files; every rank writes and reads its block of the rows of each particle frame and
// checkpoint (parallel HDF5, OutputHdf5.hpp). The particles a rank owns (a bisection of space)
// are moved to the rank whose file block holds their global ids, and back on a restart; the
// files are those of a one-rank run, rows in global-id order, so that ParaView and a restart on
// any number of ranks read them the same. Probe values and the stop signal are reduced over the
// ranks. One rank (no MPI, or mpirun -np 1): the block is every row.
#include "AtomicFile.hpp"
#include "OutputFields.hpp"
#include "OutputHdf5.hpp"

#include <tlsph/SolverState.hpp>

#ifdef TLSPH_HAVE_MPI
#include <mpi.h>
#endif

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace tlsph
{
// Rows per block unit of a file: the blocks of the ranks are whole units, and a checkpoint's
// checksums are taken unit by unit (Checkpoint.cpp), so that a file reads the same whatever
// number of ranks wrote it.
inline constexpr std::size_t fileUnitRows = 1024;

// True when an MPI launcher (mpirun, srun) started this process: its environment names the job's
// ranks. A plain start runs one rank without MPI_Init (an Open MPI singleton start forks a server,
// which a file-size limit or a container may not allow).
bool startedByMpiLauncher();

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

    // The communicator a file of every rank is opened on (oneProcess on one rank).
    FileComm fileComm() const;

    long sum(long v) const;
    void sum(std::vector<double>& v) const; // in place, element by element
    int max(int v) const;
    double max(double v) const;
    void max(std::vector<double>& v) const; // in place, element by element
    long fromRoot(long v) const; // rank 0's value on every rank
    std::string fromRoot(std::string const& v) const;
    long sumBefore(long v) const; // the sum over the lower ranks (0 on rank 0)
    // Every rank's values on rank 0, in rank order (empty elsewhere).
    std::vector<std::uint64_t> onRoot(std::vector<std::uint64_t> const& mine) const;
    // An error seen on some ranks, on every rank: the first such rank's message ("" if none).
    std::string firstError(std::string const& mine) const;
    // The same, first by `order` (ties: the lower rank); a rank without an error passes "".
    std::string firstError(std::string const& mine, long order) const;

    // Runs f on rank 0 only (the small files); what it throws is thrown on every rank, as an
    // IoError (a failed write) or a std::runtime_error with its message, so that no rank waits in
    // a collective call for rank 0.
    template <class F>
    void onRootAgreed(F&& f) const
    {
        std::string error;
        int io = 0;
        if (root())
            try
            {
                f();
            }
            catch (IoError const& e)
            {
                error = e.what();
                io = 1;
            }
            catch (std::exception const& e)
            {
                error = *e.what() ? e.what() : "an error on rank 0";
            }
        error = firstError(error);
        if (!error.empty())
        {
            if (max(io))
                throw IoError(error);
            throw std::runtime_error(error);
        }
    }

    // This rank's rows of a file of `total` rows: whole units of fileUnitRows, dealt out in rank
    // order.
    Rows block(std::size_t total) const;
    // This rank's block of every rank's owned particles, rows in global-id order. `owned`: this
    // rank's rows, in any order, with their global ids (0 .. total - 1 over all ranks).
    HostParticles toBlock(HostParticles const& owned, std::size_t total) const;
    // This rank's block of every rank's solver state (tlsph::Solver::state), rows in global-id
    // order (gid: the block's ids).
    SolverState toBlock(SolverState const& mine, std::size_t total) const;
    // The inverse, for a restart: the rows `wanted` (global ids) from the blocks `rows` of
    // every rank (block: this rank's), in the order of `wanted`.
    HostParticles fetch(HostParticles const& block, Rows rows, std::vector<GlobalId> const& wanted) const;
    // The same for a solver state; `wanted` ascending (the result's gid).
    SolverState fetch(SolverState const& block, Rows rows, std::vector<long> const& wanted) const;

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
