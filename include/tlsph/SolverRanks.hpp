#pragma once
// What the solver's step asks of the other ranks of a many-rank run (MPI), in one object: the
// halo exchange of the fields the next kernel reads, the step's one global reduction (the next
// time step with the particle that sets it, and the first rank with a problem), the sums of the
// energies and momenta, and the broadcast of a problem's report. On one rank (no halo, or a
// build without MPI) every call is a no-op or returns its argument.
//
// A rank's particles are [owned | halo | mirror ghosts] (tlsph/RankParticles.hpp builds them):
// the halo's first layer are the particles the owned rows reach; the second layer, the particles
// the first layer's rows reach. The rank keeps the reference rows of the first layer too and
// updates them with the same rules and the same data as their owners (pair breaking, recomputed
// corrections), so that the neighbours' corrections (A_J in Q_J) and the pair states of every
// owned row are those of one rank without sending anything per pair.
#include <tlsph/StepStatus.hpp>
#include <tlsph/Types.hpp>
#ifdef TLSPH_HAVE_MPI
#include <tlsph/HaloExchange.hpp>
#include <mpi.h>
#endif

#include <Kokkos_Core.hpp>

#include <cstring>
#include <limits>
#include <memory>
#include <vector>

namespace tlsph
{
// The halo a rank's particle set holds after its owned particles (empty: one rank).
struct RankHalo
{
    LocalIndex rows = 0;      // first-layer halo particles: rows of the reference list
    LocalIndex particles = 0; // all halo particles (both layers)
#ifdef TLSPH_HAVE_MPI
    MPI_Comm comm = MPI_COMM_NULL;
    std::vector<HaloNeighbour> neighbours;
#endif
};

// The step's global reduction: the smallest time-step limit and the rank of its particle (ties:
// the smaller rank), and the first rank whose step found a problem (none: noProblem).
struct StepReduction
{
    static constexpr int noProblem = std::numeric_limits<int>::max();
    double limit = std::numeric_limits<double>::max();
    int limitRank = 0;
    int problemRank = noProblem;
};

template <class MemorySpace>
class SolverRanks
{
  public:
    SolverRanks() = default; // one rank
    explicit SolverRanks(RankHalo const& halo) : halo_(halo)
    {
#ifdef TLSPH_HAVE_MPI
        if (halo.comm != MPI_COMM_NULL)
        {
            MPI_Comm_rank(halo.comm, &rank_);
            MPI_Comm_size(halo.comm, &size_);
            exchange_ = std::make_shared<HaloExchange<MemorySpace>>(halo.comm, halo.neighbours);
        }
#endif
    }

    bool distributed() const { return size_ > 1; }
    int rank() const { return rank_; }
    int size() const { return size_; }
    RankHalo const& halo() const { return halo_; }

    // Sends the owners' rows of the fields to the ranks whose halo holds them (all in one message
    // per neighbour rank).
    template <class... Views>
    void exchange(Views const&... fields)
    {
#ifdef TLSPH_HAVE_MPI
        if (exchange_)
            exchange_->exchange(fields...);
#else
        ((void)fields, ...);
#endif
    }

    // The reduction over all ranks of every rank's own (limit, gid, problem).
    StepReduction reduce(StepReduction mine) const
    {
        mine.limitRank = rank_;
        if (mine.problemRank != StepReduction::noProblem)
            mine.problemRank = rank_;
#ifdef TLSPH_HAVE_MPI
        if (distributed())
        {
            StepReduction all;
            MPI_Allreduce(&mine, &all, 1, stepType(), stepOp(), halo_.comm);
            return all;
        }
#endif
        return mine;
    }

    // In-place sums over all ranks.
    void sum(double* values, int n) const
    {
#ifdef TLSPH_HAVE_MPI
        if (distributed())
            MPI_Allreduce(MPI_IN_PLACE, values, n, MPI_DOUBLE, MPI_SUM, halo_.comm);
#else
        (void)values;
        (void)n;
#endif
    }
    long sum(long value) const
    {
#ifdef TLSPH_HAVE_MPI
        if (distributed())
            MPI_Allreduce(MPI_IN_PLACE, &value, 1, MPI_LONG, MPI_SUM, halo_.comm);
#endif
        return value;
    }

    // True on every rank when it is true on any.
    bool anyRank(bool mine) const
    {
        int v = mine;
#ifdef TLSPH_HAVE_MPI
        if (distributed())
            MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_MAX, halo_.comm);
#endif
        return v != 0;
    }

    // A step's report, as the rank `from` made it, on every rank.
    void broadcast(StepStatus& status, int from) const
    {
#ifdef TLSPH_HAVE_MPI
        if (distributed())
            MPI_Bcast(&status, int(sizeof(StepStatus)), MPI_BYTE, from, halo_.comm);
#else
        (void)status;
        (void)from;
#endif
    }

    double bytesSent() const
    {
#ifdef TLSPH_HAVE_MPI
        return exchange_ ? exchange_->bytesSent() : 0.0;
#else
        return 0.0;
#endif
    }
    long exchanges() const
    {
#ifdef TLSPH_HAVE_MPI
        return exchange_ ? exchange_->exchanges() : 0;
#else
        return 0;
#endif
    }

  private:
#ifdef TLSPH_HAVE_MPI
    // One StepReduction as one MPI element (MPI may split a buffer between elements only).
    static MPI_Datatype stepType()
    {
        static MPI_Datatype type = []
        {
            MPI_Datatype t;
            MPI_Type_contiguous(int(sizeof(StepReduction)), MPI_BYTE, &t);
            MPI_Type_commit(&t);
            return t;
        }();
        return type;
    }
    static void combine(void* in, void* inout, int* len, MPI_Datatype*)
    {
        for (int k = 0; k < *len; ++k) // len: reductions
        {
            StepReduction a, b;
            std::memcpy(&a, static_cast<char*>(in) + k * sizeof(StepReduction), sizeof a);
            std::memcpy(&b, static_cast<char*>(inout) + k * sizeof(StepReduction), sizeof b);
            if (a.limit < b.limit || (a.limit == b.limit && a.limitRank < b.limitRank))
            {
                b.limit = a.limit;
                b.limitRank = a.limitRank;
            }
            b.problemRank = a.problemRank < b.problemRank ? a.problemRank : b.problemRank;
            std::memcpy(static_cast<char*>(inout) + k * sizeof(StepReduction), &b, sizeof b);
        }
    }
    static MPI_Op stepOp()
    {
        static MPI_Op op = []
        {
            MPI_Op o;
            MPI_Op_create(&combine, 1, &o);
            return o;
        }();
        return op;
    }
    std::shared_ptr<HaloExchange<MemorySpace>> exchange_;
#endif
    RankHalo halo_;
    int rank_ = 0;
    int size_ = 1;
};
} // namespace tlsph
