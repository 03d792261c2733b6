#include "Checkpoint.hpp"

#include "AtomicFile.hpp"
#include "Checksum.hpp"
#include "OutputHdf5.hpp"
#include "OutputManifest.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <type_traits>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

namespace tlsph
{
namespace fs = std::filesystem;

namespace
{
// 2: solver state (pair mask, hourglass force, contact), checksums and the physics fingerprint.
int const formatVersion = 7; // 3: per-particle work accumulators, the next step's limit; 4: pair integrity;
                             // 5: reference rows in global-id order (the pair masks of 4 are in search order);
                             // 6: checksums unit by unit (written by every rank of a run); 7: the seal

// The seal: HDF5's user block, the file's first 512 bytes, which HDF5 leaves to the application,
// holds "tlsph checkpoint seal fnv1a64=<16 hex digits> bytes=<n>" of the bytes after it. A restart
// compares it before HDF5 parses anything: libhdf5 1.10 reads past its buffers on some damaged
// files (tests/fuzz found a heap overflow in H5Aopen), so a file that is not byte for byte the
// one tlsph wrote never reaches it. It detects damage, not forgery (Checksum.hpp).
constexpr std::size_t sealBytes = 512;
std::string const sealPrefix = "tlsph checkpoint seal fnv1a64=";

// FNV-1a of the bytes after the seal, and their number.
std::pair<std::string, std::uint64_t> sealedBytesChecksum(std::string const& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw std::runtime_error("cannot open checkpoint '" + path + "'");
    in.seekg(std::streamoff(sealBytes));
    Fnv1a h;
    std::uint64_t n = 0;
    std::vector<char> buffer(1 << 20);
    while (in)
    {
        in.read(buffer.data(), std::streamsize(buffer.size()));
        auto const got = std::size_t(in.gcount());
        h.add(buffer.data(), got);
        n += got;
    }
    return {h.hex(), n};
}

void sealFile(std::string const& path)
{
    auto const [sum, n] = sealedBytesChecksum(path);
    std::string seal = sealPrefix + sum + " bytes=" + std::to_string(n) + "\n";
    seal.resize(sealBytes, '\0');
    int const fd = ::open(path.c_str(), O_WRONLY);
    if (fd < 0)
        throwIoError("open", path, errno);
    ssize_t const w = ::pwrite(fd, seal.data(), seal.size(), 0);
    int const err = errno;
    ::close(fd);
    if (w != ssize_t(seal.size()))
        throwIoError("seal", path, w < 0 ? err : EIO);
}

// Throws unless the file's bytes are those its seal names.
void checkSeal(std::string const& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw std::runtime_error("cannot open checkpoint '" + path + "'");
    std::string head(sealBytes, '\0');
    in.read(head.data(), std::streamsize(head.size()));
    if (std::size_t(in.gcount()) != sealBytes || head.rfind(sealPrefix, 0) != 0)
        throw std::runtime_error("'" + path + "' is not a sealed tlsph checkpoint (format " +
                                 std::to_string(formatVersion) +
                                 "; an older tlsph, another program, or a damaged first block)");
    in.close();
    auto const [sum, n] = sealedBytesChecksum(path);
    std::string const expected = sealPrefix + sum + " bytes=" + std::to_string(n) + "\n";
    if (head.compare(0, expected.size(), expected) != 0)
        throw std::runtime_error("checkpoint '" + path + "' is damaged: its bytes do not match its seal (" +
                                 head.substr(sealPrefix.size(), std::min<std::size_t>(head.find('\n'), 60) - sealPrefix.size()) +
                                 ", found fnv1a64=" + sum + " bytes=" + std::to_string(n) + ")");
}

// The dimensions of a view's rows (after the first).
template <class View>
std::vector<std::size_t> rowDims(View const& v)
{
    std::vector<std::size_t> d;
    for (unsigned r = 1; r < View::rank; ++r)
        d.push_back(v.extent(r));
    return d;
}

void syncFile(std::string const& path)
{
    int const fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0 || ::fsync(fd) != 0)
    {
        int const err = errno;
        if (fd >= 0)
            ::close(fd);
        throw std::runtime_error("could not flush '" + path + "' to disk: " + std::strerror(err));
    }
    ::close(fd);
}

std::size_t product(std::vector<std::size_t> const& d)
{
    std::size_t n = 1;
    for (auto k : d)
        n *= k;
    return n;
}

// Where each unit of fileUnitRows rows of a block ends, in values: rows of `width` values, or
// rows whose values start at `start` (a pair list: start[r] .. start[r + 1]).
std::vector<std::size_t> unitEnds(std::size_t rows, std::size_t width)
{
    std::vector<std::size_t> e;
    for (std::size_t r = fileUnitRows; r < rows + fileUnitRows; r += fileUnitRows)
        e.push_back(std::min(r, rows) * width);
    return e;
}
std::vector<std::size_t> unitEnds(std::vector<long> const& start)
{
    std::size_t const rows = start.size() - 1;
    std::vector<std::size_t> e;
    for (std::size_t r = fileUnitRows; r < rows + fileUnitRows; r += fileUnitRows)
        e.push_back(std::size_t(start[std::min(r, rows)]));
    return e;
}

// A dataset's checksum: FNV-1a over the FNV-1a of each unit (every rank's units, in rank order,
// which is row order), the same on every rank.
template <class T>
std::string checksumOf(T const* data, std::vector<std::size_t> const& ends, RunRanks const& ranks)
{
    std::vector<std::uint64_t> units;
    std::size_t from = 0;
    for (auto to : ends)
    {
        Fnv1a u;
        u.add(data + from, (to - from) * sizeof(T));
        units.push_back(u.h);
        from = to;
    }
    auto const all = ranks.onRoot(units);
    Fnv1a f;
    f.add(all.data(), all.size() * sizeof(std::uint64_t));
    return ranks.fromRoot(ranks.root() ? f.hex() : std::string());
}

// This rank's rows of a dataset, with the checksum of all of them.
template <class T>
void writeChecked(Hdf5File& f, std::string const& name, T const* data, Rows rows, std::vector<std::size_t> const& row,
                  std::vector<std::size_t> const& ends, RunRanks const& ranks)
{
    f.writeRows(name, data, rows, row);
    f.attribute("checksum_" + name, checksumOf(data, ends, ranks));
}

template <class T>
void readChecked(Hdf5File const& f, std::string const& name, T* data, Rows rows, std::vector<std::size_t> const& row,
                 std::vector<std::size_t> const& ends, RunRanks const& ranks)
{
    if (!f.hasDataset(name))
        throw std::runtime_error("checkpoint '" + f.path() + "': no dataset '" + name + "'");
    std::vector<std::size_t> dims{rows.total};
    dims.insert(dims.end(), row.begin(), row.end());
    if (f.dims(name) != dims)
        throw std::runtime_error("checkpoint '" + f.path() + "': dataset '" + name +
                                 "' has the wrong shape");
    f.readRows(name, data, rows);
    if (checksumOf(data, ends, ranks) != f.stringAttribute("checksum_" + name))
        throw std::runtime_error("checkpoint '" + f.path() + "': dataset '" + name +
                                 "' does not match its checksum (the file is damaged)");
}

// The pairs of a block's rows: their place in the file (the rows of lower ranks' blocks come
// first) and where each row's pairs start.
struct PairRows
{
    Rows rows;
    std::vector<long> start;
};

PairRows pairRows(std::vector<long> const& rowLength, std::size_t rows, RunRanks const& ranks)
{
    PairRows p;
    p.start.assign(rows + 1, 0);
    for (std::size_t r = 0; r < rows; ++r)
        p.start[r + 1] = p.start[r] + rowLength[r];
    long const mine = p.start[rows];
    p.rows = {std::size_t(ranks.sumBefore(mine)), std::size_t(mine), std::size_t(ranks.sum(mine))};
    return p;
}

// The checksum of every scalar the file holds beside the datasets.
// (particles: every rank's; integrityPairs: the pair integrities in the file).
std::string scalarChecksum(Checkpoint const& c, long particles, long integrityPairs)
{
    Fnv1a f;
    f.add(long(c.particles.dim));
    f.add(particles);
    f.add(c.caseFile);
    f.add(c.physics);
    f.add(c.counters.time);
    f.add(c.counters.dt);
    f.add(c.counters.firstDt);
    f.add(c.counters.step);
    f.add(c.counters.hourglassWork);
    f.add(c.counters.externalWork);
    f.add(c.counters.nextStepLimit);
    f.add(long(c.counters.nextStepParticle));
    f.add(c.solver.brokenPairs);
    f.add(integrityPairs);
    f.add(c.solver.frictionWork);
    f.add(long(c.solver.contactSearched));
    for (auto const& [k, v] : c.extras)
    {
        f.add(k);
        f.add(v);
    }
    for (auto const& field : c.solver.fields)
    {
        f.add(field.name);
        f.add(long(field.components));
    }
    return f.hex();
}

void checkScalars(std::string const& path, Checkpoint const& c)
{
    auto bad = [&](std::string const& what, double v)
    {
        throw std::runtime_error("checkpoint '" + path + "': " + what + " is " +
                                 fmt::format("{}", v) + " (the file is damaged or not from a run)");
    };
    auto const& k = c.counters;
    if (!(std::isfinite(k.time) && k.time >= 0.0))
        bad("the time", k.time);
    if (!(std::isfinite(k.dt) && k.dt >= 0.0))
        bad("the time step", k.dt);
    if (!(std::isfinite(k.firstDt) && k.firstDt >= 0.0))
        bad("the first time step", k.firstDt);
    if (k.step < 0)
        bad("the step", double(k.step));
    if (k.step > 0 && !(k.dt > 0.0 && k.time > 0.0))
        bad(k.dt > 0.0 ? "the time after a step" : "the time step after a step",
            k.dt > 0.0 ? k.time : k.dt);
    if (!std::isfinite(k.hourglassWork))
        bad("the hourglass work", k.hourglassWork);
    if (!std::isfinite(k.externalWork))
        bad("the external work", k.externalWork);
    if (!(std::isfinite(k.nextStepLimit) && (k.nextStepLimit >= 0.0 || k.nextStepLimit == -1.0)))
        bad("the next step's limit", k.nextStepLimit);
    if (!std::isfinite(c.solver.frictionWork))
        bad("the friction work", c.solver.frictionWork);
    if (c.solver.brokenPairs < 0)
        bad("the broken-pair count", double(c.solver.brokenPairs));
    for (auto const& [name, v] : c.extras)
        if (!std::isfinite(v))
            bad("'" + name + "'", v);
}
} // namespace

void sealCheckpoint(std::string const& path)
{
    sealFile(path);
}

std::string checkpointName(long step)
{
    return fmt::format("checkpoint_{:09d}.h5", step);
}

void writeCheckpoint(std::string const& path, Checkpoint const& c, RunRanks const& ranks)
{
    Rows const rows = c.rows.total > 0 ? c.rows : Rows::all(std::size_t(c.particles.numOwned));
    std::string const tmp = path + ".tmp";
    // The shapes of this rank's block, checked on every rank before the file exists (a rank that
    // stopped alone would leave the others in a collective call).
    bool const pairList = ranks.max(int(!c.solver.rowLength.empty())) != 0; // a block may hold no rows
    bool const integrity = ranks.max(int(!c.solver.pairIntegrity.empty())) != 0;
    std::string error;
    if (std::size_t(c.particles.numOwned) != rows.count)
        error = "the particles hold " + std::to_string(c.particles.numOwned) + " rows, not " + std::to_string(rows.count);
    for (auto const& field : c.solver.fields)
        if (field.values.size() != rows.count * std::size_t(field.components))
            error = "solver field '" + field.name + "' has the wrong size";
    long pairsHere = 0;
    if (pairList && c.solver.rowLength.size() != rows.count)
        error = "the pair list has " + std::to_string(c.solver.rowLength.size()) + " rows, not " +
                std::to_string(rows.count);
    else if (pairList)
    {
        for (long length : c.solver.rowLength)
            pairsHere += length;
        if (c.solver.pairMask.size() != std::size_t(pairsHere) ||
            (integrity && c.solver.pairIntegrity.size() != std::size_t(pairsHere)))
            error = "the pair mask or integrity does not match the rows' lengths";
    }
    error = ranks.firstError(error);
    if (!error.empty())
        throw std::runtime_error("could not write checkpoint '" + path + "': " + error);
    try
    {
        auto f = Hdf5File::create(tmp, ranks.fileComm(), sealBytes);
        f.attribute("format", std::string("tlsph checkpoint"));
        f.attribute("format_version", long(formatVersion));
        f.attribute("layout", std::string("rows in global-id order"));
        f.attribute("dimension", long(c.particles.dim));
        f.attribute("particles", long(rows.total));
        f.attribute("case_file", c.caseFile);
        f.attribute("case_physics", c.physics);
        f.attribute("time", c.counters.time);
        f.attribute("dt", c.counters.dt);
        f.attribute("first_dt", c.counters.firstDt);
        f.attribute("step", c.counters.step);
        f.attribute("hourglass_work", c.counters.hourglassWork);
        f.attribute("external_work", c.counters.externalWork);
        f.attribute("next_step_limit", c.counters.nextStepLimit);
        f.attribute("next_step_particle", long(c.counters.nextStepParticle));
        f.attribute("broken_pairs", c.solver.brokenPairs);
        f.attribute("friction_work", c.solver.frictionWork);
        f.attribute("contact_searched", long(c.solver.contactSearched));
        std::string names;
        for (auto const& [k, v] : c.extras)
        {
            f.attribute("extra_" + k, v);
            names += (names.empty() ? "" : ",") + k;
        }
        f.attribute("extras", names);
        auto p = c.particles;
        forEachParticleField(
            p,
            [&](char const* name, auto& view)
            {
                // Host views are contiguous in LayoutRight: rows of 1, 3 or 9 values.
                static_assert(std::is_same_v<typename std::decay_t<decltype(view)>::array_layout,
                                             Kokkos::LayoutRight>);
                auto const row = rowDims(view);
                writeChecked(f, name, view.data(), rows, row, unitEnds(rows.count, product(row)), ranks);
            });
        std::string fields;
        for (auto const& field : c.solver.fields)
        {
            std::size_t const w = std::size_t(field.components);
            writeChecked(f, "solver_" + field.name, field.values.data(), rows, {w}, unitEnds(rows.count, w), ranks);
            fields += (fields.empty() ? "" : ",") + field.name;
        }
        f.attribute("solver_fields", fields);
        f.attribute("pair_list", long(pairList));
        long integrityPairs = 0;
        if (pairList)
        {
            std::vector<std::int64_t> const length(c.solver.rowLength.begin(), c.solver.rowLength.end());
            writeChecked(f, "pair_row_length", length.data(), rows, {}, unitEnds(rows.count, 1), ranks);
            auto const pairs = pairRows(c.solver.rowLength, rows.count, ranks);
            std::vector<int> const mask(c.solver.pairMask.begin(), c.solver.pairMask.end());
            writeChecked(f, "pair_mask", mask.data(), pairs.rows, {}, unitEnds(pairs.start), ranks);
            f.attribute("pair_integrity", long(integrity));
            if (integrity)
            {
                writeChecked(f, "pair_integrity", c.solver.pairIntegrity.data(), pairs.rows, {},
                             unitEnds(pairs.start), ranks);
                integrityPairs = long(pairs.rows.total);
            }
        }
        // Every rank wrote the same scalars (a collective write): a disagreement is a bug.
        std::string const scalars = scalarChecksum(c, long(rows.total), integrityPairs);
        std::string const disagree = ranks.firstError(
            ranks.fromRoot(scalars) == scalars ? "" : "rank " + std::to_string(ranks.rank()) +
                                                          " holds other scalars (time, counters, extras) than rank 0");
        if (!disagree.empty())
            throw std::runtime_error(disagree);
        f.attribute("checksum_scalars", scalars);
        f.attribute("complete", long(1)); // written last
        f.close();
        if (ranks.root())
        {
            sealFile(tmp);
            syncFile(tmp);
        }
    }
    catch (std::exception const& e)
    {
        error = e.what();
    }
    error = ranks.firstError(error);
    if (error.empty() && ranks.root())
    {
        std::error_code ec;
        fs::rename(tmp, path, ec);
        if (ec)
            error = "could not rename checkpoint '" + tmp + "' to '" + path + "': " + ec.message();
    }
    error = ranks.firstError(error);
    if (error.empty())
        return;
    if (ranks.root())
    {
        std::error_code ignored;
        fs::remove(tmp, ignored);
    }
    throw IoError(error.rfind("could not rename", 0) == 0 ? error
                                                          : "could not write checkpoint '" + path + "': " + error);
}

namespace
{
std::vector<std::string> splitNames(std::string const& names)
{
    std::vector<std::string> out;
    std::size_t pos = 0;
    while (pos < names.size())
    {
        auto const end = std::min(names.find(',', pos), names.size());
        out.push_back(names.substr(pos, end - pos));
        pos = end + 1;
    }
    return out;
}
} // namespace

Checkpoint readCheckpoint(std::string const& path, RunRanks const& ranks)
{
    std::string sealed;
    if (ranks.root())
        try
        {
            checkSeal(path);
        }
        catch (std::exception const& e)
        {
            sealed = e.what();
        }
    sealed = ranks.firstError(sealed);
    if (!sealed.empty())
        throw std::runtime_error(sealed);
    auto f = Hdf5File::openReadOnly(path, ranks.fileComm());
    Checkpoint c;
    if (f.stringAttribute("format") != "tlsph checkpoint")
        throw std::runtime_error("'" + path + "' is not a tlsph checkpoint");
    if (f.longAttribute("format_version") != formatVersion)
        throw std::runtime_error("checkpoint '" + path + "' has format version " +
                                 std::to_string(f.longAttribute("format_version")) +
                                 ", this tlsph reads " + std::to_string(formatVersion) +
                                 " (older files lack the solver state a bitwise restart needs)");
    if (f.longAttribute("complete") != 1)
        throw std::runtime_error("checkpoint '" + path + "' is incomplete");
    int const dim = int(f.longAttribute("dimension"));
    long const n = f.longAttribute("particles");
    if (dim < 1 || dim > 3 || n < 1)
        throw std::runtime_error("checkpoint '" + path + "' has " + std::to_string(n) +
                                 " particles in " + std::to_string(dim) + "D");
    // The count against the file's own rows before anything is allocated: an edited 'particles'
    // of 3e6 cost 1.4 GB before the shape check refused it, and 2e9 made Kokkos try 15 GiB.
    auto const gidDims = f.hasDataset("gid") ? f.dims("gid") : std::vector<std::size_t>{};
    if (gidDims.size() != 1 || gidDims[0] != std::size_t(n))
        throw std::runtime_error("checkpoint '" + path + "': its attribute 'particles' is " + std::to_string(n) +
                                 " but its dataset 'gid' has " +
                                 (gidDims.empty() ? std::string("no rows") : std::to_string(gidDims[0]) + " rows") +
                                 " (the file is damaged)");
    c.caseFile = f.stringAttribute("case_file");
    c.physics = f.stringAttribute("case_physics");
    c.counters.time = f.doubleAttribute("time");
    c.counters.dt = f.doubleAttribute("dt");
    c.counters.firstDt = f.doubleAttribute("first_dt");
    c.counters.step = f.longAttribute("step");
    c.counters.hourglassWork = f.doubleAttribute("hourglass_work");
    c.counters.externalWork = f.doubleAttribute("external_work");
    c.counters.nextStepLimit = f.doubleAttribute("next_step_limit");
    c.counters.nextStepParticle = int(f.longAttribute("next_step_particle"));
    c.solver.brokenPairs = f.longAttribute("broken_pairs");
    c.solver.frictionWork = f.doubleAttribute("friction_work");
    c.solver.contactSearched = f.longAttribute("contact_searched") != 0;
    for (auto const& k : splitNames(f.stringAttribute("extras")))
        c.extras[k] = f.doubleAttribute("extra_" + k);
    Rows const rows = ranks.block(std::size_t(n));
    c.rows = rows;
    c.particles = HostParticles(dim, LocalIndex(rows.count));
    forEachParticleField(c.particles,
                         [&](char const* name, auto& view)
                         {
                             auto const row = rowDims(view);
                             readChecked(f, name, view.data(), rows, row, unitEnds(rows.count, product(row)), ranks);
                         });
    for (std::size_t k = 0; k < rows.count; ++k)
        c.solver.gid.push_back(long(rows.first + k));
    for (auto const& name : splitNames(f.stringAttribute("solver_fields")))
    {
        std::string const set = "solver_" + name;
        auto const d = f.hasDataset(set) ? f.dims(set) : std::vector<std::size_t>{};
        if (d.size() != 2 || d[0] != std::size_t(n) || d[1] < 1 || d[1] > 9)
            throw std::runtime_error("checkpoint '" + path + "': dataset '" + set +
                                     "' is missing or not a table of one row of 1 to 9 values per particle");
        SolverState::Field field;
        field.name = name;
        field.components = int(d[1]);
        field.values.resize(rows.count * d[1]);
        readChecked(f, set, field.values.data(), rows, {d[1]}, unitEnds(rows.count, d[1]), ranks);
        c.solver.fields.push_back(std::move(field));
    }
    long integrityPairs = 0;
    if (f.longAttribute("pair_list") != 0)
    {
        std::vector<std::int64_t> length(rows.count);
        readChecked(f, "pair_row_length", length.data(), rows, {}, unitEnds(rows.count, 1), ranks);
        c.solver.rowLength.assign(length.begin(), length.end());
        std::string bad;
        for (std::size_t r = 0; r < rows.count && bad.empty(); ++r)
            if (length[r] < 0)
                bad = "checkpoint '" + path + "': particle " + std::to_string(rows.first + r) + " has " +
                      std::to_string(length[r]) + " reference pairs (the file is damaged)";
        bad = ranks.firstError(bad);
        if (!bad.empty())
            throw std::runtime_error(bad);
        auto const pairs = pairRows(c.solver.rowLength, rows.count, ranks);
        auto const maskDims = f.hasDataset("pair_mask") ? f.dims("pair_mask") : std::vector<std::size_t>{};
        if (maskDims.size() != 1 || maskDims[0] != pairs.rows.total)
            throw std::runtime_error("checkpoint '" + path + "': its rows hold " + std::to_string(pairs.rows.total) +
                                     " reference pairs but its dataset 'pair_mask' has " +
                                     (maskDims.empty() ? std::string("none") : std::to_string(maskDims[0])) +
                                     " (the file is damaged)");
        std::vector<int> mask(pairs.rows.count);
        readChecked(f, "pair_mask", mask.data(), pairs.rows, {}, unitEnds(pairs.start), ranks);
        c.solver.pairMask.assign(mask.begin(), mask.end());
        if (f.longAttribute("pair_integrity") != 0)
        {
            c.solver.pairIntegrity.resize(mask.size());
            readChecked(f, "pair_integrity", c.solver.pairIntegrity.data(), pairs.rows, {}, unitEnds(pairs.start),
                        ranks);
            integrityPairs = long(pairs.rows.total);
        }
    }
    if (scalarChecksum(c, n, integrityPairs) != f.stringAttribute("checksum_scalars"))
        throw std::runtime_error("checkpoint '" + path +
                                 "': its scalars (time, step, counters) do not match their "
                                 "checksum (the file is damaged)");
    checkScalars(path, c);
    return c;
}

std::string latestCheckpoint(std::string const& dir, std::vector<std::string>* skipped, RunRanks const& ranks)
{
    std::vector<std::string> files;
    if (!fs::is_directory(dir))
        return "";
    for (auto const& e : fs::directory_iterator(dir))
    {
        // Only names tlsph alone writes: a user's checkpoint_final.h5 is not taken for the newest.
        std::string const name = e.path().filename().string();
        if (stepInName(name, "checkpoint_", ".h5") >= 0)
            files.push_back(e.path().string());
        else if (skipped && stepInName(name, "checkpoint_", ".h5.tmp") >= 0)
            skipped->push_back(e.path().string() + " (an interrupted write)");
    }
    std::sort(files.begin(), files.end()); // zero-padded step numbers
    for (auto it = files.rbegin(); it != files.rend(); ++it)
    {
        try
        {
            readCheckpoint(*it, ranks); // the same verdict on every rank
            return *it;
        }
        catch (std::exception const& e)
        {
            if (skipped)
                skipped->push_back(*it + " (" + e.what() + ")");
        }
    }
    return "";
}
} // namespace tlsph
