#pragma once
// A small wrapper over the HDF5 C API (libhdf5 1.10): datasets of doubles, ints and 64-bit ids
// with up to three dimensions, scalar attributes on the file. hdf5.h stays in the .cpp.
//
// Opened by one process, or by every rank of an MPI communicator (parallel HDF5 over MPI-IO):
// then every rank makes every call, with the same names, shapes and attribute values (HDF5's
// metadata calls are collective), and each rank writes or reads its own rows of a dataset
// (`Rows`) in one collective transfer.
#include <cstdint>
#include <string>
#include <vector>

#ifdef TLSPH_HAVE_MPI
#include <mpi.h>
#endif

namespace tlsph
{
#ifdef TLSPH_HAVE_MPI
using FileComm = MPI_Comm; // MPI_COMM_NULL: one process
inline FileComm const oneProcess = MPI_COMM_NULL;
#else
using FileComm = int;
inline FileComm const oneProcess = 0;
#endif

// Starts HDF5 once, without its clean-up at exit or at MPI_Finalize (which crashes on a file whose
// write failed). Called by every Hdf5File; a program that calls MPI_Init calls it before.
void startHdf5();

// The rows [first, first + count) of a dataset of `total` rows: one process's share.
struct Rows
{
    std::size_t first = 0;
    std::size_t count = 0;
    std::size_t total = 0;
    static Rows all(std::size_t n) { return {0, n, n}; }
};

class Hdf5File
{
  public:
    // Truncates; `userBlock` bytes (0, or a power of 2 from 512) at the start are left to the
    // caller (HDF5's user block).
    static Hdf5File create(std::string const& path, FileComm comm = oneProcess, std::size_t userBlock = 0);
    static Hdf5File openReadOnly(std::string const& path, FileComm comm = oneProcess);
    Hdf5File(Hdf5File&& o) noexcept;
    Hdf5File& operator=(Hdf5File&&) = delete;
    Hdf5File(Hdf5File const&) = delete;
    ~Hdf5File();
    void close(); // flushes; throws on failure

    std::string const& path() const { return path_; }

    // A dataset of rows.total rows of `row` values each (row: the dimensions after the first);
    // this process writes `data`, its rows.count rows.
    void writeRows(std::string const& name, double const* data, Rows rows, std::vector<std::size_t> const& row = {});
    void writeRows(std::string const& name, int const* data, Rows rows, std::vector<std::size_t> const& row = {});
    void writeRows(std::string const& name, std::int64_t const* data, Rows rows,
                   std::vector<std::size_t> const& row = {});
    void attribute(std::string const& name, double value);
    void attribute(std::string const& name, long value);
    void attribute(std::string const& name, std::string const& value);

    bool hasDataset(std::string const& name) const;
    std::vector<std::size_t> dims(std::string const& name) const;
    void read(std::string const& name, double* data, std::size_t count) const;
    void read(std::string const& name, int* data, std::size_t count) const;
    void read(std::string const& name, std::int64_t* data, std::size_t count) const;
    // This process's rows of a dataset of rows.total rows (rows.count x values per row).
    void readRows(std::string const& name, double* data, Rows rows) const;
    void readRows(std::string const& name, int* data, Rows rows) const;
    void readRows(std::string const& name, std::int64_t* data, Rows rows) const;
    double doubleAttribute(std::string const& name) const;
    long longAttribute(std::string const& name) const;
    std::string stringAttribute(std::string const& name) const;

  private:
    Hdf5File(long long id, std::string path) : id_(id), path_(std::move(path)) {}
    long long id_ = -1;
    int rank_ = 0;
    FileComm comm_ = oneProcess; // a communicator's file: every call collective
    std::string path_;
};
} // namespace tlsph
