// The size of a case before anything is built: each body's particles and pairs, the memory the
// solver will allocate for them, and the refusal of a case that does not fit (CaseModel.hpp).
#include "CaseModel.hpp"
#include "CaseSize.hpp"
#include "CaseSolverTypes.hpp"
#include "NumberText.hpp"

#include "MeshFill.hpp"

#include <tlsph/Lattice.hpp>
#include <tlsph/MemorySpaces.hpp>
#include <tlsph/ParticleBuilder.hpp>
#include <tlsph/solver/SolverBytes.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_map>

namespace tlsph
{
namespace
{
// Data rows of a particle CSV file (non-blank lines after the header), counted without
// storing them.
double countParticleRows(std::string const& file)
{
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    double rows = 0.0;
    while (std::getline(in, line))
        rows += line.find_first_not_of(" \t\r") != std::string::npos;
    return rows;
}

// Lattice points within a kernel support (2h = 2 hFactor dx) of an inner lattice point, itself
// included: the reference pairs per particle (57 in 3D at h = 1.2 dx; 21 in 2D, 5 in 1D).
double latticeNeighbours(int dim, double hFactor)
{
    double const r = 2.0 * hFactor;
    int const m = int(std::floor(r));
    int const reach[3] = {m, dim >= 2 ? m : 0, dim >= 3 ? m : 0};
    double count = 0.0;
    for (int i = -reach[0]; i <= reach[0]; ++i)
        for (int j = -reach[1]; j <= reach[1]; ++j)
            for (int k = -reach[2]; k <= reach[2]; ++k)
                count += double(i * i + j * j + k * k) <= r * r;
    return count;
}

// The mesh fill (MeshFill.cpp) keeps, per lattice line along x, a CSR offset (8 B) and a vector
// of crossings (24 B): two small meshes far apart in y and z make many lines and few particles.
constexpr double fillBytesPerLine = 32.0;
// Particle indices are 32-bit (LocalIndex, maxLatticePoints); CSR positions are 64-bit.
constexpr double pi = 3.14159265358979323846;

std::string formatCount(double n)
{
    return fmt::format("{:.3g}", n);
}
} // namespace

double hostCopyBytesPerParticle(int dim)
{
    // The gid-ordered copy of the particle fields that each output frame and checkpoint makes,
    // and the ParticleBuilder that makes the particles.
    double bytes = 0.0;
    ParticleSet<Kokkos::HostSpace> const fields;
    ParticleSet<Kokkos::HostSpace>::forEachField(
        [&](char const*, auto const& v) { bytes += double(std::decay_t<decltype(v)>::required_allocation_size(8)) / 8.0; },
        fields);
    ParticleBuilder const pb(dim);
    auto entry = [](auto const& v) { return double(sizeof(typename std::decay_t<decltype(v)>::value_type)); };
    return bytes + entry(pb.X) + entry(pb.v) + entry(pb.prescribedV) + entry(pb.mass) + entry(pb.rho0) + entry(pb.h) +
           entry(pb.body) + entry(pb.constraint) + entry(pb.gid) + entry(pb.line);
}

SolverBytes runBytes(DynamicsCase const& c)
{
    SolverBytes r = solverBytes<DeviceMemorySpace>(solverSettings(c), bodyModels(c));
    r.perParticle += hostCopyBytesPerParticle(c.dim);
    return r;
}

BodySize estimateBodySize(DynamicsCase const& c, std::size_t body)
{
    CaseBody const& b = c.bodies[body];
    int const dim = c.dim;
    BodySize s;
    s.pairsPerParticle = latticeNeighbours(dim, b.hFactor);
    SolverBytes const bytes = runBytes(c);
    s.bytesPerParticle = bytes.perParticle + bytes.perPair * s.pairsPerParticle;
    std::string const at = fmt::format(" at spacing {:.4g} m", b.spacing);
    if (b.shape == "file")
    {
        s.latticePoints = s.particles = countParticleRows(b.file);
        s.shape = "a particle file of " + formatCount(s.particles) + " rows";
        return s;
    }
    Point3 lo = b.lo, hi = b.hi;
    double keep = 1.0; // fraction of the bounding box the shape keeps
    int const along = (b.shape == "cylinder" && dim == 3) ? b.axis : -1;
    if (b.shape == "mesh")
    {
        meshBounds(*b.mesh, lo, hi);
        double const box = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
        keep = box > 0.0 ? std::min(1.0, std::fabs(meshVolume(*b.mesh)) / box) : 1.0;
    }
    else if (b.shape != "box")
    {
        for (int d = 0; d < dim; ++d)
        {
            lo[d] = b.center[d] - (d == along ? 0.0 : b.radius);
            hi[d] = b.center[d] + (d == along ? b.length : b.radius);
        }
        keep = b.shape == "sphere" ? pi / 6.0 : pi / 4.0;
    }
    auto const cells = latticeCells(dim, lo, hi, b.spacing);
    s.latticePoints = cells[0] * cells[1] * cells[2];
    if (b.shape == "mesh")
        s.fillBytes = cells[1] * cells[2] * fillBytesPerLine;
    s.particles = std::max(1.0, keep * s.latticePoints);
    std::string extent;
    for (int d = 0; d < dim; ++d)
        extent += fmt::format("{}{:.4g}", d == 0 ? "" : " x ", hi[d] - lo[d]);
    s.shape =
        (b.shape == "box" ? "a box of " : "a " + b.shape + " in a box of ") + extent + " m" + at;
    return s;
}

void checkCaseSize(DynamicsCase const& c, MemoryLimit const& limit, int ranks)
{
    double particles = 0.0, pairs = 0.0, bytes = 0.0;
    std::vector<BodySize> sizes;
    std::size_t largest = 0;
    for (std::size_t b = 0; b < c.bodies.size(); ++b)
    {
        sizes.push_back(estimateBodySize(c, b));
        auto const& s = sizes.back();
        particles += s.particles;
        pairs += s.particles * s.pairsPerParticle;
        bytes += s.particles * s.bytesPerParticle;
        if (s.particles * s.bytesPerParticle >
            sizes[largest].particles * sizes[largest].bytesPerParticle)
            largest = b;
    }
    auto refuse = [&](std::size_t b, std::string const& found, std::string const& expected)
    {
        auto const& body = c.bodies[b];
        auto const& s = sizes[b];
        std::string const total =
            c.bodies.size() > 1
                ? fmt::format(" (all {} bodies: about {} particles, {})", c.bodies.size(),
                              formatCount(particles), formatBytes(bytes))
                : "";
        // The key that sets the count: the spacing, or a particle file's rows.
        bool const file = body.shape == "file";
        throw CaseError(fmt::format(
            "{}: key '{}.{}': body '{}' would have about {} particles ({}) needing about {} "
            "({} per particle at {:.0f} neighbours){}: found {}, expected {}",
            file ? body.fileWhere : body.spacingWhere, body.path, file ? "file" : "spacing",
            body.name, formatCount(s.particles), s.shape,
            formatBytes(s.particles * s.bytesPerParticle), formatBytes(s.bytesPerParticle),
            s.pairsPerParticle, total, found, expected));
    };
    std::string const smaller = "a larger spacing, a smaller body or fewer particle file rows";
    for (std::size_t b = 0; b < c.bodies.size(); ++b)
        if (!(sizes[b].latticePoints <= maxLatticePoints))
            refuse(b, fmt::format("{} lattice points", formatCount(sizes[b].latticePoints)),
                   fmt::format("at most {:.0f} (32-bit particle indices): {}", maxLatticePoints,
                               smaller));
    for (std::size_t b = 0; b < c.bodies.size(); ++b)
        if (!(sizes[b].fillBytes <= limit.bytes))
            throw CaseError(fmt::format(
                "{}: key '{}.spacing': filling the mesh of body '{}' ({}) needs about {} for its {} "
                "lattice lines before it makes a particle: found more than the {} of {}, expected a "
                "case that fits: a larger spacing, or the mesh's parts as separate bodies (its "
                "bounding box is mostly empty: {} particles of {} lattice points)",
                c.bodies[b].spacingWhere, c.bodies[b].path, c.bodies[b].name, sizes[b].shape,
                formatBytes(sizes[b].fillBytes), formatCount(sizes[b].fillBytes / fillBytesPerLine),
                formatBytes(limit.bytes), limit.source, formatCount(sizes[b].particles),
                formatCount(sizes[b].latticePoints)));
    if (!(particles <= maxLatticePoints))
        refuse(
            largest, fmt::format("{} particles in all", formatCount(particles)),
            fmt::format("at most {:.0f} (32-bit particle indices): {}", maxLatticePoints, smaller));
    if (!(bytes <= limit.bytes * double(ranks)))
        refuse(largest,
               ranks > 1 ? fmt::format("more than {} ranks' {} each of {}", ranks, formatBytes(limit.bytes), limit.source)
                         : fmt::format("more than the {} of {}", formatBytes(limit.bytes), limit.source),
               "a case that fits: " + smaller);
}
} // namespace tlsph
