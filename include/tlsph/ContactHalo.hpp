#pragma once
// The contact halo of a many-rank run. Contact candidates come from current positions
// (tlsph/Contact.hpp), so besides its reference halo (tlsph/SolverRanks.hpp) a rank needs the
// particles of other ranks that can come within the search radius of its own. Rebuilt at every
// contact search (when a particle on any rank has moved more than half the skin since the last
// one), collectively:
//   1. every rank's box: the bounding box of its owned contact particles at the search
//      positions, and their largest search radius (MPI_Allgather);
//   2. each rank sends to every other rank the particles it may send - its owned rows and the
//      mirror ghosts of them (tlsph/MirrorGhosts.hpp) in bodies in contact - that lie within that
//      rank's radius of its box: key (8 gid + reflection), body, mass, radius and search position
//      (MPI_Alltoallv);
//   3. the receiver keeps those it does not hold already (its reference halo and their mirrors
//      are local rows) and answers which (MPI_Alltoallv);
//   4. a HaloExchange of the kept rows carries positions and velocities at every contact
//      computation; forces stay gathers on owned rows (nothing is sent back).
// The candidate search then runs over [local rows | contact halo]. Its rows are sorted by the
// candidates' keys (on one rank too), so that each force sum runs in the same order on any
// number of ranks.
//
// The planning runs on the host (a copy of the search positions per search); the per-step
// exchange packs on the device like the reference halo.
#ifdef TLSPH_HAVE_MPI
#include <tlsph/HaloExchange.hpp>
#include <tlsph/Types.hpp>

#include <Kokkos_Core.hpp>
#include <mpi.h>

#include <algorithm>
#include <array>
#include <limits>
#include <memory>
#include <vector>

namespace tlsph
{
template <class MemorySpace>
class ContactHalo
{
  public:
    ContactHalo() = default;
    // keys: 8 gid + reflection of every local row; sendable: the rows this rank may send (owned
    // rows and mirrors of owned rows).
    ContactHalo(MPI_Comm comm, std::vector<long long> keys, std::vector<char> sendable)
        : comm_(comm), keys_(std::move(keys)), sendable_(std::move(sendable)), sortedKeys_(keys_)
    {
        std::sort(sortedKeys_.begin(), sortedKeys_.end());
        MPI_Comm_rank(comm_, &rank_);
        MPI_Comm_size(comm_, &size_);
    }
    bool active() const { return comm_ != MPI_COMM_NULL; }
    double globalMax(double v) const
    {
        MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MAX, comm_);
        return v;
    }
    LocalIndex numLocal() const { return LocalIndex(keys_.size()); }
    LocalIndex numRemote() const { return numRemote_; }
    std::size_t rowsSent() const { return exchange_ ? exchange_->rowsSent() : 0; }

    // [local rows | contact halo], made by build and kept current by refresh. LayoutRight on
    // every backend: a range of rows is contiguous (the halo's rows are copied from the host).
    using Positions = Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace>;
    Positions x, v, xSearch;
    Kokkos::View<double*, MemorySpace> mass, radius;
    Kokkos::View<int*, MemorySpace> body;
    Kokkos::View<long long*, MemorySpace> key;

    // A new halo for the local search positions xs (rows [0, numOwned) owned) and the local
    // rows' radius (0: a body in no contact), body and mass. Collective.
    template <class XView, class RView, class BView, class MView>
    void build(XView const& xs, RView const& r, BView const& b, MView const& m, LocalIndex numOwned)
    {
        LocalIndex const n = numLocal();
        std::size_t const P = std::size_t(size_);
        auto const xh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), xs);
        auto const rh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), r);
        auto const bh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), b);
        auto const mh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), m);
        // 1. Boxes: lo[3], hi[3], largest radius.
        double const big = std::numeric_limits<double>::max();
        std::array<double, 7> mine{big, big, big, -big, -big, -big, 0.0};
        for (LocalIndex i = 0; i < numOwned; ++i)
            if (rh(i) > 0.0)
            {
                for (int c = 0; c < 3; ++c)
                {
                    mine[std::size_t(c)] = std::min(mine[std::size_t(c)], xh(i, c));
                    mine[std::size_t(3 + c)] = std::max(mine[std::size_t(3 + c)], xh(i, c));
                }
                mine[6] = std::max(mine[6], rh(i));
            }
        std::vector<double> boxes(7 * P);
        MPI_Allgather(mine.data(), 7, MPI_DOUBLE, boxes.data(), 7, MPI_DOUBLE, comm_);
        // 2. The candidates for every other rank: records of key, body, mass, radius, x.
        std::vector<std::vector<LocalIndex>> candidates(P);
        std::vector<double> out;
        std::vector<int> sendCount(P, 0), sendOffset(P, 0);
        for (int q = 0; q < size_; ++q)
        {
            double const* box = &boxes[7 * std::size_t(q)];
            sendOffset[std::size_t(q)] = int(out.size());
            if (q == rank_ || !(box[6] > 0.0))
                continue;
            for (LocalIndex i = 0; i < n; ++i)
            {
                if (!sendable_[std::size_t(i)] || !(rh(i) > 0.0))
                    continue;
                double d2 = 0.0;
                for (int c = 0; c < 3; ++c)
                {
                    double const d = std::max({box[c] - xh(i, c), 0.0, xh(i, c) - box[3 + c]});
                    d2 += d * d;
                }
                if (!(d2 < box[6] * box[6]))
                    continue;
                candidates[std::size_t(q)].push_back(i);
                out.insert(out.end(), {double(keys_[std::size_t(i)]), double(bh(i)), mh(i), rh(i), xh(i, 0), xh(i, 1),
                                       xh(i, 2)});
            }
            sendCount[std::size_t(q)] = int(out.size()) - sendOffset[std::size_t(q)];
        }
        std::vector<int> recvCount(P), recvOffset(P, 0);
        MPI_Alltoall(sendCount.data(), 1, MPI_INT, recvCount.data(), 1, MPI_INT, comm_);
        for (int q = 1; q < size_; ++q)
            recvOffset[std::size_t(q)] = recvOffset[std::size_t(q - 1)] + recvCount[std::size_t(q - 1)];
        std::vector<double> in(std::size_t(recvOffset.back() + recvCount.back()) + 1);
        out.push_back(0.0); // a valid buffer when nothing is sent
        MPI_Alltoallv(out.data(), sendCount.data(), sendOffset.data(), MPI_DOUBLE, in.data(), recvCount.data(),
                      recvOffset.data(), MPI_DOUBLE, comm_);
        // 3. Keep what is not here already; answer which.
        std::vector<int> keep, keepCount(P), keepOffset(P);
        std::vector<std::vector<LocalIndex>> receiveRows(P);
        std::vector<double> kept;
        LocalIndex remote = 0;
        for (int q = 0; q < size_; ++q)
        {
            keepOffset[std::size_t(q)] = int(keep.size());
            for (int k = 0; k < recvCount[std::size_t(q)] / 7; ++k)
            {
                double const* rec = &in[std::size_t(recvOffset[std::size_t(q)] + 7 * k)];
                bool const here = std::binary_search(sortedKeys_.begin(), sortedKeys_.end(), (long long)(rec[0]));
                keep.push_back(!here);
                if (!here)
                {
                    receiveRows[std::size_t(q)].push_back(n + remote++);
                    kept.insert(kept.end(), rec, rec + 7);
                }
            }
            keepCount[std::size_t(q)] = int(keep.size()) - keepOffset[std::size_t(q)];
        }
        std::vector<int> answerCount(P), answerOffset(P, 0);
        MPI_Alltoall(keepCount.data(), 1, MPI_INT, answerCount.data(), 1, MPI_INT, comm_);
        for (int q = 1; q < size_; ++q)
            answerOffset[std::size_t(q)] = answerOffset[std::size_t(q - 1)] + answerCount[std::size_t(q - 1)];
        std::vector<int> answer(std::size_t(answerOffset.back() + answerCount.back()) + 1);
        keep.push_back(0);
        MPI_Alltoallv(keep.data(), keepCount.data(), keepOffset.data(), MPI_INT, answer.data(), answerCount.data(),
                      answerOffset.data(), MPI_INT, comm_);
        // 4. The plan of the per-step exchange: every rank with rows either way, on both sides.
        std::vector<HaloNeighbour> neighbours;
        for (int q = 0; q < size_; ++q)
        {
            HaloNeighbour h;
            h.rank = q;
            auto const& sent = candidates[std::size_t(q)];
            for (std::size_t k = 0; k < sent.size(); ++k)
                if (answer[std::size_t(answerOffset[std::size_t(q)]) + k])
                    h.send.push_back(sent[k]);
            h.receive = receiveRows[std::size_t(q)];
            if (!h.send.empty() || !h.receive.empty())
                neighbours.push_back(std::move(h));
        }
        exchange_ = std::make_shared<HaloExchange<MemorySpace>>(comm_, neighbours);
        numRemote_ = remote;
        fill(xs, r, b, m, kept);
    }

    // Local positions and velocities into the arrays, and the halo's from their owners.
    template <class XView, class VView>
    void refresh(XView const& xLocal, VView const& vLocal)
    {
        auto const local = std::make_pair(std::size_t(0), std::size_t(numLocal()));
        Kokkos::deep_copy(Kokkos::subview(x, local, Kokkos::ALL), Kokkos::subview(xLocal, local, Kokkos::ALL));
        Kokkos::deep_copy(Kokkos::subview(v, local, Kokkos::ALL), Kokkos::subview(vLocal, local, Kokkos::ALL));
        exchange_->exchange(x, v);
    }

  private:
    template <class XView, class RView, class BView, class MView>
    void fill(XView const& xs, RView const& r, BView const& b, MView const& m, std::vector<double> const& kept)
    {
        std::size_t const n = std::size_t(numLocal()), all = n + std::size_t(numRemote_);
        bool const fresh = x.extent(0) < all || x.extent(0) > 2 * all + 64; // grown with room, shrunk when far too big
        if (fresh)
        {
            std::size_t const room = all + all / 4 + 16;
            x = Positions("tlsph::ContactHalo::x", room);
            v = Positions("tlsph::ContactHalo::v", room);
            xSearch = Positions("tlsph::ContactHalo::xSearch", room);
            mass = Kokkos::View<double*, MemorySpace>("tlsph::ContactHalo::mass", room);
            radius = Kokkos::View<double*, MemorySpace>("tlsph::ContactHalo::radius", room);
            body = Kokkos::View<int*, MemorySpace>("tlsph::ContactHalo::body", room);
            key = Kokkos::View<long long*, MemorySpace>("tlsph::ContactHalo::key", room);
        }
        auto const local = std::make_pair(std::size_t(0), n);
        Kokkos::deep_copy(Kokkos::subview(xSearch, local, Kokkos::ALL), Kokkos::subview(xs, local, Kokkos::ALL));
        if (fresh) // the local rows' radius, body, mass and key never change
        {
            Kokkos::deep_copy(Kokkos::subview(radius, local), Kokkos::subview(r, local));
            Kokkos::deep_copy(Kokkos::subview(body, local), Kokkos::subview(b, local));
            Kokkos::deep_copy(Kokkos::subview(mass, local), Kokkos::subview(m, local));
            auto kl = Kokkos::create_mirror_view(Kokkos::subview(key, local));
            for (std::size_t k = 0; k < n; ++k)
                kl(k) = keys_[k];
            Kokkos::deep_copy(Kokkos::subview(key, local), kl);
        }
        auto const remote = std::make_pair(n, all);
        auto xsh = Kokkos::create_mirror_view(Kokkos::subview(xSearch, remote, Kokkos::ALL));
        auto rh = Kokkos::create_mirror_view(Kokkos::subview(radius, remote));
        auto bh = Kokkos::create_mirror_view(Kokkos::subview(body, remote));
        auto mh = Kokkos::create_mirror_view(Kokkos::subview(mass, remote));
        auto kh = Kokkos::create_mirror_view(Kokkos::subview(key, remote));
        for (std::size_t k = 0; k < std::size_t(numRemote_); ++k)
        {
            double const* rec = &kept[7 * k];
            kh(k) = (long long)(rec[0]);
            bh(k) = int(rec[1]);
            mh(k) = rec[2];
            rh(k) = rec[3];
            for (int c = 0; c < 3; ++c)
                xsh(k, c) = rec[4 + c];
        }
        Kokkos::deep_copy(Kokkos::subview(xSearch, remote, Kokkos::ALL), xsh);
        Kokkos::deep_copy(Kokkos::subview(radius, remote), rh);
        Kokkos::deep_copy(Kokkos::subview(body, remote), bh);
        Kokkos::deep_copy(Kokkos::subview(mass, remote), mh);
        Kokkos::deep_copy(Kokkos::subview(key, remote), kh);
    }

    MPI_Comm comm_ = MPI_COMM_NULL;
    int rank_ = 0, size_ = 1;
    std::vector<long long> keys_;
    std::vector<char> sendable_;
    std::vector<long long> sortedKeys_;
    LocalIndex numRemote_ = 0;
    std::shared_ptr<HaloExchange<MemorySpace>> exchange_;
};
} // namespace tlsph
#endif // TLSPH_HAVE_MPI
