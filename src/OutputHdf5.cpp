#include "OutputHdf5.hpp"

#include <hdf5.h>

#include <sys/resource.h>
#include <sys/statvfs.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace tlsph
{
void startHdf5()
{
    static bool const started = []
    {
        // A file whose write failed (a full disk) cannot be closed, and HDF5's own clean-up at
        // exit, or at MPI_Finalize when the library started after MPI_Init, then crashes on it
        // (exit 139 instead of the error's exit 1). tlsph closes every file it opens itself.
        H5dont_atexit();
        H5open();
        // HDF5 prints its error stack by default; tlsph reports errors itself.
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
        return true;
    }();
    (void)started;
}

namespace
{
void silence()
{
    startHdf5();
}

[[noreturn]] void fail(std::string const& path, std::string const& what)
{
    throw std::runtime_error("HDF5 file '" + path + "': " + what);
}

// The system's reason for the failure just reported by an HDF5 call: the driver's "error message
// = '...'" on HDF5's error stack (the POSIX driver puts strerror there), else errno's text, else
// nothing. Read before the next HDF5 call, which clears the stack.
std::string systemReason(int err)
{
    std::string found;
    auto const walk = [](unsigned, H5E_error2_t const* e, void* data) -> herr_t
    {
        auto& out = *static_cast<std::string*>(data);
        std::string const desc = e->desc ? e->desc : "";
        std::string const key = "error message = '";
        auto const at = desc.find(key);
        if (out.empty() && at != std::string::npos)
        {
            auto const end = desc.find('\'', at + key.size());
            out = desc.substr(at + key.size(), end == std::string::npos ? std::string::npos : end - at - key.size());
        }
        return 0;
    };
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, walk, &found);
    if (found.empty() && err != 0)
        found = std::strerror(err);
    return found.empty() ? "" : " (" + found + ")";
}

// Where a failed write left no reason (MPI-IO reports a short write without errno, and on the
// ranks whose part was written there is none): the disk holding the file nearly full, or the
// file at the process's file-size limit; else nothing.
std::string diskReason(std::string const& path)
{
    namespace fs = std::filesystem;
    std::string const folder = fs::path(path).parent_path().empty() ? "." : fs::path(path).parent_path().string();
    struct statvfs disk{};
    if (statvfs(folder.c_str(), &disk) == 0 && double(disk.f_bavail) * double(disk.f_frsize) < 1048576.0)
        return " (" + std::string(std::strerror(ENOSPC)) + ": " +
               std::to_string((unsigned long long)disk.f_bavail * disk.f_frsize) + " bytes free on the disk of '" +
               folder + "')";
    struct rlimit limit{};
    std::error_code ec;
    auto const size = fs::file_size(path, ec);
    if (getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY && !ec &&
        size + 1048576u >= limit.rlim_cur)
        return " (" + std::string(std::strerror(EFBIG)) + ": the file-size limit is " +
               std::to_string((unsigned long long)limit.rlim_cur) + " bytes)";
    return "";
}

template <class T>
hid_t memType();
template <>
hid_t memType<double>()
{
    return H5T_NATIVE_DOUBLE;
}
template <>
hid_t memType<int>()
{
    return H5T_NATIVE_INT;
}
template <>
hid_t memType<std::int64_t>()
{
    return H5T_NATIVE_INT64;
}
template <class T>
hid_t fileType();
template <>
hid_t fileType<double>()
{
    return H5T_IEEE_F64LE;
}
template <>
hid_t fileType<int>()
{
    return H5T_STD_I32LE;
}
template <>
hid_t fileType<std::int64_t>()
{
    return H5T_STD_I64LE;
}

std::size_t product(std::vector<std::size_t> const& d, std::size_t from = 0)
{
    std::size_t n = 1;
    for (std::size_t k = from; k < d.size(); ++k)
        n *= d[k];
    return n;
}

// A transfer property list: collective MPI-IO on a communicator's file, the default on one process.
struct Transfer
{
    hid_t id = H5P_DEFAULT;
    explicit Transfer(bool parallel)
    {
#ifdef TLSPH_HAVE_MPI
        if (parallel)
        {
            id = H5Pcreate(H5P_DATASET_XFER);
            H5Pset_dxpl_mpio(id, H5FD_MPIO_COLLECTIVE);
        }
#else
        (void)parallel;
#endif
    }
    ~Transfer()
    {
        if (id != H5P_DEFAULT)
            H5Pclose(id);
    }
    Transfer(Transfer const&) = delete;
    Transfer& operator=(Transfer const&) = delete;
};

// A transfer's status, the same on every rank of a communicator's file (a rank that failed alone
// must not leave the others in the next collective call).
herr_t agreed(herr_t status, FileComm comm)
{
#ifdef TLSPH_HAVE_MPI
    if (comm != MPI_COMM_NULL)
    {
        int failed = status < 0;
        MPI_Allreduce(MPI_IN_PLACE, &failed, 1, MPI_INT, MPI_MAX, comm);
        return failed ? -1 : 0;
    }
#else
    (void)comm;
#endif
    return status;
}

// The file space of a dataset with this process's rows selected, and the matching memory space.
struct Selection
{
    hid_t file = -1, memory = -1;
    Selection(hid_t space, Rows rows, std::vector<std::size_t> const& dims) : file(space)
    {
        std::vector<hsize_t> start(dims.size(), 0), count(dims.begin(), dims.end());
        if (!dims.empty())
        {
            start[0] = rows.first;
            count[0] = rows.count;
        }
        if (rows.count > 0 || dims.empty())
        {
            if (!dims.empty())
                H5Sselect_hyperslab(file, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
            memory = H5Screate_simple(int(count.size()), count.data(), nullptr);
        }
        else
        {
            // No rows here: this process still takes part in the collective transfer.
            H5Sselect_none(file);
            memory = H5Scopy(file);
            H5Sselect_none(memory);
        }
    }
    ~Selection() { H5Sclose(memory); }
    Selection(Selection const&) = delete;
    Selection& operator=(Selection const&) = delete;
};

template <class T>
void writeData(hid_t file, FileComm comm, std::string const& path, std::string const& name, T const* data,
               Rows rows, std::vector<std::size_t> const& dims)
{
    std::vector<hsize_t> d(dims.begin(), dims.end());
    hid_t const space = H5Screate_simple(int(d.size()), d.data(), nullptr);
    hid_t const set =
        H5Dcreate2(file, name.c_str(), fileType<T>(), space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    herr_t status = set < 0 ? -1 : 0;
    std::string reason = set < 0 ? systemReason(0) : "";
    if (set >= 0)
    {
        if (product(dims) > 0) // the same on every rank: an empty dataset is not transferred
        {
            Selection const sel(space, rows, dims);
            Transfer const xfer(comm != oneProcess);
            T const dummy{};
            errno = 0;
            status = H5Dwrite(set, memType<T>(), sel.memory, sel.file, xfer.id, data ? data : &dummy);
            if (status < 0)
                reason = systemReason(errno);
        }
        errno = 0;
        if (H5Dclose(set) < 0 && status >= 0) // the data may sit in HDF5's buffer until here
        {
            reason = systemReason(errno);
            status = -1;
        }
    }
    status = agreed(status, comm);
    H5Sclose(space);
    if (status < 0)
        fail(path, "could not write dataset '" + name + "'" + (reason.empty() ? diskReason(path) : reason));
}

template <class T>
void readData(hid_t file, FileComm comm, std::string const& path, std::string const& name, T* data, Rows rows,
              std::vector<std::size_t> const& dims)
{
    hid_t const set = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
    if (set < 0)
        fail(path, "no dataset '" + name + "'");
    herr_t status = 0;
    if (product(dims) > 0)
    {
        hid_t const space = H5Dget_space(set);
        {
            Selection const sel(space, rows, dims);
            Transfer const xfer(comm != oneProcess);
            T dummy{};
            status = agreed(H5Dread(set, memType<T>(), sel.memory, sel.file, xfer.id, data ? data : &dummy), comm);
        }
        H5Sclose(space);
    }
    H5Dclose(set);
    if (status < 0)
        fail(path, "could not read dataset '" + name + "' (truncated or damaged file?)");
}

template <class T>
void writeAttr(hid_t file, std::string const& path, std::string const& name, T value)
{
    hid_t const space = H5Screate(H5S_SCALAR);
    hid_t const a = H5Acreate2(file, name.c_str(), fileType<T>(), space, H5P_DEFAULT, H5P_DEFAULT);
    herr_t status = a < 0 ? -1 : H5Awrite(a, memType<T>(), &value);
    if (a >= 0)
        H5Aclose(a);
    H5Sclose(space);
    if (status < 0)
        fail(path, "could not write attribute '" + name + "'");
}

template <class T>
T readAttr(hid_t file, std::string const& path, std::string const& name)
{
    T value{};
    hid_t const a = H5Aopen(file, name.c_str(), H5P_DEFAULT);
    if (a < 0)
        fail(path, "no attribute '" + name + "'");
    herr_t const status = H5Aread(a, memType<T>(), &value);
    H5Aclose(a);
    if (status < 0)
        fail(path, "could not read attribute '" + name + "'");
    return value;
}
} // namespace

namespace
{
// The file access list: MPI-IO on a communicator (metadata read by one rank and broadcast,
// written collectively), the default driver on one process.
struct Access
{
    hid_t id = H5P_DEFAULT;
    int rank = 0;
    explicit Access(FileComm comm)
    {
#ifdef TLSPH_HAVE_MPI
        if (comm != MPI_COMM_NULL)
        {
            MPI_Comm_rank(comm, &rank);
            id = H5Pcreate(H5P_FILE_ACCESS);
            H5Pset_fapl_mpio(id, comm, MPI_INFO_NULL);
            H5Pset_all_coll_metadata_ops(id, true);
            H5Pset_coll_metadata_write(id, true);
        }
#else
        (void)comm;
#endif
    }
    ~Access()
    {
        if (id != H5P_DEFAULT)
            H5Pclose(id);
    }
    Access(Access const&) = delete;
    Access& operator=(Access const&) = delete;
    bool parallel() const { return id != H5P_DEFAULT; }
};
} // namespace

Hdf5File Hdf5File::create(std::string const& path, FileComm comm, std::size_t userBlock)
{
    silence();
    Access const access(comm);
    hid_t const creation = userBlock > 0 ? H5Pcreate(H5P_FILE_CREATE) : H5P_DEFAULT;
    if (userBlock > 0)
        H5Pset_userblock(creation, hsize_t(userBlock));
    errno = 0;
    hid_t const id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, creation, access.id);
    if (userBlock > 0)
        H5Pclose(creation);
    if (id < 0)
        fail(path, "could not create the file" + systemReason(errno));
    Hdf5File f(id, path);
    f.rank_ = access.rank;
    f.comm_ = access.parallel() ? comm : oneProcess;
    return f;
}

Hdf5File Hdf5File::openReadOnly(std::string const& path, FileComm comm)
{
    silence();
    Access const access(comm);
    hid_t const id = H5Fopen(path.c_str(), H5F_ACC_RDONLY, access.id);
    if (id < 0)
        fail(path, "could not open the file (missing, truncated or not HDF5)");
    Hdf5File f(id, path);
    f.rank_ = access.rank;
    f.comm_ = access.parallel() ? comm : oneProcess;
    return f;
}

Hdf5File::Hdf5File(Hdf5File&& o) noexcept
    : id_(o.id_), rank_(o.rank_), comm_(o.comm_), path_(std::move(o.path_))
{
    o.id_ = -1;
}

Hdf5File::~Hdf5File()
{
    if (id_ >= 0)
        H5Fclose(hid_t(id_));
}

void Hdf5File::close()
{
    if (id_ < 0)
        return;
    errno = 0;
    herr_t const f = H5Fflush(hid_t(id_), H5F_SCOPE_LOCAL);
    std::string reason = f < 0 ? systemReason(errno) : "";
    errno = 0;
    herr_t const c = H5Fclose(hid_t(id_)); // a failed close leaves HDF5's file open: see startHdf5
    if (c < 0 && reason.empty())
        reason = systemReason(errno);
    id_ = -1;
    if (f < 0 || c < 0)
        fail(path_, "could not flush and close the file" + (reason.empty() ? diskReason(path_) : reason));
}

namespace
{
std::vector<std::size_t> rowsShape(Rows rows, std::vector<std::size_t> const& row)
{
    std::vector<std::size_t> d{rows.total};
    d.insert(d.end(), row.begin(), row.end());
    return d;
}
} // namespace

void Hdf5File::writeRows(std::string const& name, double const* data, Rows rows, std::vector<std::size_t> const& row)
{
    writeData(hid_t(id_), comm_, path_, name, data, rows, rowsShape(rows, row));
}
void Hdf5File::writeRows(std::string const& name, int const* data, Rows rows, std::vector<std::size_t> const& row)
{
    writeData(hid_t(id_), comm_, path_, name, data, rows, rowsShape(rows, row));
}
void Hdf5File::writeRows(std::string const& name, std::int64_t const* data, Rows rows,
                         std::vector<std::size_t> const& row)
{
    writeData(hid_t(id_), comm_, path_, name, data, rows, rowsShape(rows, row));
}
void Hdf5File::attribute(std::string const& name, double value)
{
    writeAttr(hid_t(id_), path_, name, value);
}
void Hdf5File::attribute(std::string const& name, long value)
{
    writeAttr(hid_t(id_), path_, name, std::int64_t(value));
}
void Hdf5File::attribute(std::string const& name, std::string const& value)
{
    hid_t const type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, value.size() + 1);
    hid_t const space = H5Screate(H5S_SCALAR);
    hid_t const a = H5Acreate2(hid_t(id_), name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT);
    herr_t const status = a < 0 ? -1 : H5Awrite(a, type, value.c_str());
    if (a >= 0)
        H5Aclose(a);
    H5Sclose(space);
    H5Tclose(type);
    if (status < 0)
        fail(path_, "could not write attribute '" + name + "'");
}

bool Hdf5File::hasDataset(std::string const& name) const
{
    return H5Lexists(hid_t(id_), name.c_str(), H5P_DEFAULT) > 0;
}

std::vector<std::size_t> Hdf5File::dims(std::string const& name) const
{
    hid_t const set = H5Dopen2(hid_t(id_), name.c_str(), H5P_DEFAULT);
    if (set < 0)
        fail(path_, "no dataset '" + name + "'");
    hid_t const space = H5Dget_space(set);
    int const rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> d(rank > 0 ? rank : 0);
    if (rank > 0)
        H5Sget_simple_extent_dims(space, d.data(), nullptr);
    H5Sclose(space);
    H5Dclose(set);
    if (rank < 0)
        fail(path_, "cannot read the shape of dataset '" + name + "'");
    return std::vector<std::size_t>(d.begin(), d.end());
}

namespace
{
// Every row of the dataset, checked against the count the caller expects.
Rows wholeOf(std::string const& path, std::string const& name, std::vector<std::size_t> const& dims,
             std::size_t count)
{
    if (product(dims) != count)
        fail(path, "dataset '" + name + "' holds " + std::to_string(product(dims)) + " values, expected " +
                       std::to_string(count));
    return Rows::all(dims.empty() ? 1 : dims[0]);
}

void checkRows(std::string const& path, std::string const& name, std::vector<std::size_t> const& dims, Rows rows)
{
    if (dims.empty() || dims[0] != rows.total || rows.first + rows.count > rows.total)
        fail(path, "dataset '" + name + "' holds " + std::to_string(dims.empty() ? 0 : dims[0]) +
                       " rows, expected " + std::to_string(rows.total));
}
} // namespace

void Hdf5File::read(std::string const& name, double* data, std::size_t count) const
{
    auto const d = dims(name);
    readData(hid_t(id_), comm_, path_, name, data, wholeOf(path_, name, d, count), d);
}
void Hdf5File::read(std::string const& name, int* data, std::size_t count) const
{
    auto const d = dims(name);
    readData(hid_t(id_), comm_, path_, name, data, wholeOf(path_, name, d, count), d);
}
void Hdf5File::read(std::string const& name, std::int64_t* data, std::size_t count) const
{
    auto const d = dims(name);
    readData(hid_t(id_), comm_, path_, name, data, wholeOf(path_, name, d, count), d);
}
void Hdf5File::readRows(std::string const& name, double* data, Rows rows) const
{
    auto const d = dims(name);
    checkRows(path_, name, d, rows);
    readData(hid_t(id_), comm_, path_, name, data, rows, d);
}
void Hdf5File::readRows(std::string const& name, int* data, Rows rows) const
{
    auto const d = dims(name);
    checkRows(path_, name, d, rows);
    readData(hid_t(id_), comm_, path_, name, data, rows, d);
}
void Hdf5File::readRows(std::string const& name, std::int64_t* data, Rows rows) const
{
    auto const d = dims(name);
    checkRows(path_, name, d, rows);
    readData(hid_t(id_), comm_, path_, name, data, rows, d);
}
double Hdf5File::doubleAttribute(std::string const& name) const
{
    return readAttr<double>(hid_t(id_), path_, name);
}
long Hdf5File::longAttribute(std::string const& name) const
{
    return long(readAttr<std::int64_t>(hid_t(id_), path_, name));
}
std::string Hdf5File::stringAttribute(std::string const& name) const
{
    hid_t const a = H5Aopen(hid_t(id_), name.c_str(), H5P_DEFAULT);
    if (a < 0)
        fail(path_, "no attribute '" + name + "'");
    hid_t const type = H5Aget_type(a);
    std::size_t const size = H5Tget_size(type);
    std::string s(size, '\0');
    hid_t const mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, size);
    herr_t const status = H5Aread(a, mem, s.data());
    H5Tclose(mem);
    H5Tclose(type);
    H5Aclose(a);
    if (status < 0)
        fail(path_, "could not read attribute '" + name + "'");
    s.resize(s.find('\0') == std::string::npos ? s.size() : s.find('\0'));
    return s;
}
} // namespace tlsph
