#pragma once
// The halo exchange of a many-rank run: every rank sends the rows of a particle field that its
// neighbour ranks need (their halo) and receives the rows of its own halo, with non-blocking MPI
// point-to-point messages (the receives posted first), packed and unpacked by Kokkos kernels.
// One object per communication pattern, made once: the total Lagrangian pairs never change, so
// neither does the halo (tlsph/Decomposition.hpp makes the partition and the lists).
//
// Buffers live in the field's memory space. On the host they go to MPI as they are; for a device
// memory space they are staged through host mirrors unless the MPI library reports that it takes
// device pointers (Open MPI's MPIX_Query_cuda_support), decided at run time (deviceBuffers()).
#ifdef TLSPH_HAVE_MPI
#include <tlsph/KokkosCompat.hpp>
#include <tlsph/Types.hpp>

#include <Kokkos_Core.hpp>
#include <mpi.h>
#if __has_include(<mpi-ext.h>)
#include <mpi-ext.h>
#endif

#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace tlsph
{
// What one rank sends to and receives from one other rank: local row indices, in the order both
// sides agree on (e.g. by global id).
struct HaloNeighbour
{
    int rank = -1;
    std::vector<LocalIndex> send, receive;
};

namespace Impl
{
// One field's rows into (Pack) or out of the exchange buffer, a row of `columns` values at
// column `at` of buffer rows `width` wide.
template <bool Pack, class View, class MemorySpace>
struct HaloRows
{
    using T = typename View::non_const_value_type;
    View field;
    Kokkos::View<LocalIndex*, MemorySpace> index;
    Kokkos::View<double*, MemorySpace> buffer;
    std::size_t width = 0, at = 0;
    int columns = 1, inner = 1;

    KOKKOS_INLINE_FUNCTION void operator()(long k) const
    {
        int const i = index(k);
        double* row = &buffer(std::size_t(k) * width + at);
        for (int c = 0; c < columns; ++c)
        {
            if constexpr (int(View::rank) == 1)
            {
                if constexpr (Pack)
                    row[c] = double(field(i));
                else
                    field(i) = T(row[c]);
            }
            else if constexpr (int(View::rank) == 2)
            {
                if constexpr (Pack)
                    row[c] = double(field(i, c));
                else
                    field(i, c) = T(row[c]);
            }
            else
            {
                if constexpr (Pack)
                    row[c] = double(field(i, c / inner, c % inner));
                else
                    field(i, c / inner, c % inner) = T(row[c]);
            }
        }
    }
};
} // namespace Impl

template <class MemorySpace>
class HaloExchange
{
  public:
    HaloExchange() = default;
    HaloExchange(MPI_Comm comm, std::vector<HaloNeighbour> const& neighbours) : comm_(comm)
    {
        std::vector<LocalIndex> send, receive;
        sendOffset_.push_back(0);
        receiveOffset_.push_back(0);
        for (auto const& n : neighbours)
        {
            ranks_.push_back(n.rank);
            send.insert(send.end(), n.send.begin(), n.send.end());
            receive.insert(receive.end(), n.receive.begin(), n.receive.end());
            sendOffset_.push_back(send.size());
            receiveOffset_.push_back(receive.size());
        }
        sendIndex_ = toDevice("tlsph::HaloExchange::sendIndex", send);
        receiveIndex_ = toDevice("tlsph::HaloExchange::receiveIndex", receive);
        requests_.resize(2 * ranks_.size());
        deviceBuffers_ = Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename MemorySpace::memory_space>::accessible ||
                         mpiTakesDevicePointers();
    }

    // Rows sent and received per exchange.
    std::size_t rowsSent() const { return sendIndex_.extent(0); }
    std::size_t rowsReceived() const { return receiveIndex_.extent(0); }
    int neighbourRanks() const { return int(ranks_.size()); }
    // True when MPI reads and writes the buffers where they are (the host, or a device-aware MPI).
    bool deviceBuffers() const { return deviceBuffers_; }

    // Sends the rows `send` of every field (Views of doubles or ints: one value, a vector or a
    // tensor per row) and writes the rows received into the rows `receive`: all fields in one
    // message per neighbour rank (ints travel as doubles, exactly: they are far below 2^53).
    // An empty View (no rows) is skipped: a caller passes the fields its problem needs.
    template <class... Views>
    void exchange(Views const&... fields)
    {
        std::size_t const width = (std::size_t(0) + ... + rowWidth(fields));
        grow(sendBuffer_, rowsSent() * width, "tlsph::HaloExchange::sendBuffer");
        grow(receiveBuffer_, rowsReceived() * width, "tlsph::HaloExchange::receiveBuffer");
        using exec = typename MemorySpace::execution_space;
        std::size_t offset = 0;
        (copyRows<true>(fields, width, offset), ...);
        tlsph::fence(exec(), "tlsph::HaloExchange::pack"); // the packed buffer is complete before MPI reads it
        double* sendData = sendBuffer_.data();
        double* receiveData = receiveBuffer_.data();
        if (!deviceBuffers_)
        {
            grow(sendHost_, sendBuffer_.extent(0), "tlsph::HaloExchange::sendHost");
            grow(receiveHost_, receiveBuffer_.extent(0), "tlsph::HaloExchange::receiveHost");
            Kokkos::deep_copy(sendHost_, sendBuffer_);
            sendData = sendHost_.data();
            receiveData = receiveHost_.data();
        }
        auto& requests = requests_; // sized once: an exchange allocates nothing on the host
        int const tag = 7301;
        for (std::size_t n = 0; n < ranks_.size(); ++n)
            MPI_Irecv(receiveData + receiveOffset_[n] * width, int((receiveOffset_[n + 1] - receiveOffset_[n]) * width),
                      MPI_DOUBLE, ranks_[n], tag, comm_, &requests[n]);
        for (std::size_t n = 0; n < ranks_.size(); ++n)
            MPI_Isend(sendData + sendOffset_[n] * width, int((sendOffset_[n + 1] - sendOffset_[n]) * width), MPI_DOUBLE,
                      ranks_[n], tag, comm_, &requests[ranks_.size() + n]);
        MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
        if (!deviceBuffers_)
            Kokkos::deep_copy(receiveBuffer_, receiveHost_);
        offset = 0;
        (copyRows<false>(fields, width, offset), ...);
        tlsph::fence(exec(), "tlsph::HaloExchange::unpack");
        bytesSent_ += double(rowsSent() * width * sizeof(double));
        ++exchanges_;
    }

    // Bytes this rank has sent over all exchanges, and the exchanges.
    double bytesSent() const { return bytesSent_; }
    long exchanges() const { return exchanges_; }

  private:
    template <class View>
    static std::size_t rowWidth(View const& field)
    {
        static_assert(std::is_same<typename View::non_const_value_type, double>::value ||
                          std::is_same<typename View::non_const_value_type, int>::value,
                      "tlsph::HaloExchange: fields of doubles or ints");
        static_assert(int(View::rank) >= 1 && int(View::rank) <= 3, "tlsph::HaloExchange: rows of up to 3x3");
        if (field.extent(0) == 0)
            return 0; // not exchanged
        std::size_t w = 1;
        for (int r = 1; r < int(View::rank); ++r)
            w *= field.extent(r);
        return w;
    }
    // Pack (the rows `send` into the send buffer) or unpack (the receive buffer into the rows
    // `receive`) one field at column `offset` of rows `width` wide.
    template <bool Pack, class View>
    void copyRows(View const& field, std::size_t width, std::size_t& offset)
    {
        using exec = typename MemorySpace::execution_space;
        if (rowWidth(field) == 0)
            return;
        Impl::HaloRows<Pack, View, MemorySpace> f;
        f.field = field;
        f.index = Pack ? sendIndex_ : receiveIndex_;
        f.buffer = Pack ? sendBuffer_ : receiveBuffer_;
        f.width = width;
        f.at = offset;
        f.columns = int(rowWidth(field));
        f.inner = int(View::rank) == 3 ? int(field.extent(2)) : 1;
        offset += rowWidth(field);
        Kokkos::parallel_for(Pack ? "tlsph::HaloExchange::pack" : "tlsph::HaloExchange::unpack",
                             Kokkos::RangePolicy<exec>(0, f.index.extent(0)), f);
    }

    static bool mpiTakesDevicePointers()
    {
#if defined(MPIX_CUDA_AWARE_SUPPORT) && MPIX_CUDA_AWARE_SUPPORT
        return MPIX_Query_cuda_support() == 1;
#else
        return false;
#endif
    }
    static Kokkos::View<LocalIndex*, MemorySpace> toDevice(char const* label, std::vector<LocalIndex> const& v)
    {
        Kokkos::View<LocalIndex*, MemorySpace> out(std::string(label), v.size());
        auto h = Kokkos::create_mirror_view(out);
        for (std::size_t k = 0; k < v.size(); ++k)
            h(k) = v[k];
        Kokkos::deep_copy(out, h);
        return out;
    }
    template <class Buffer>
    static void grow(Buffer& b, std::size_t n, char const* label)
    {
        if (b.extent(0) < n)
            b = Buffer(Kokkos::ViewAllocateWithoutInitializing(label), n);
    }

    MPI_Comm comm_ = MPI_COMM_NULL;
    std::vector<int> ranks_;
    std::vector<std::size_t> sendOffset_, receiveOffset_;
    std::vector<MPI_Request> requests_;
    Kokkos::View<LocalIndex*, MemorySpace> sendIndex_, receiveIndex_;
    Kokkos::View<double*, MemorySpace> sendBuffer_, receiveBuffer_;
    Kokkos::View<double*, Kokkos::HostSpace> sendHost_, receiveHost_;
    bool deviceBuffers_ = true;
    double bytesSent_ = 0.0;
    long exchanges_ = 0;
};
} // namespace tlsph
#endif // TLSPH_HAVE_MPI
