// The particles of a case: lattices, meshes and particle files streamed into the bodies, with
// the boundary conditions applied and the checks that need the particles (empty bodies and
// regions, overlapping bodies, particles on the wrong side of a symmetry plane, probes that read
// nothing) (CaseModel.hpp).
#include "CaseAxes.hpp"
#include "CaseModel.hpp"
#include "CaseBuild.hpp"
#include "CaseSize.hpp"
#include "NumberText.hpp"

#include "MeshFill.hpp"

#include <tlsph/Lattice.hpp>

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
// The squared distance from p (its x, y) to the segment of a pre-crack.
double distance2ToSegment(Point3 const& p, PreCrack const& c)
{
    double const ex = c.to[0] - c.from[0], ey = c.to[1] - c.from[1];
    double const px = p[0] - c.from[0], py = p[1] - c.from[1];
    double const length2 = ex * ex + ey * ey;
    double const t = length2 > 0.0 ? std::clamp((px * ex + py * ey) / length2, 0.0, 1.0) : 0.0;
    double const dx = px - t * ex, dy = py - t * ey;
    return dx * dx + dy * dy;
}
} // namespace

namespace
{
// A particle file's errors name the case file's `file` key and the CSV file's line.
std::string particleFileError(CaseBody const& b, int line, std::string const& message)
{
    return fmt::format("{}: key '{}.file': {}:{}: {}", b.fileWhere, b.path, b.file, line, message);
}
[[noreturn]] void failParticleFile(CaseBody const& b, int line, std::string const& message)
{
    throw CaseError(particleFileError(b, line, message));
}

// Points binned into cubic cells (hashed, so any coordinates do: cell indices stay doubles).
class PointGrid
{
  public:
    PointGrid(std::vector<Point3> const& points, int dim, double cell)
        : points_(points), dim_(dim), cell_(cell)
    {
        for (std::size_t i = 0; i < points.size(); ++i)
            cells_[cellOf(points[i])].push_back(i);
    }

    // Calls f(j) for the points j != i in the 3^dim cells around point i, until f returns true.
    template <class F>
    bool anyNear(std::size_t i, F f) const
    {
        Cell const c = cellOf(points_[i]);
        int const r[3] = {1, dim_ >= 2 ? 1 : 0, dim_ >= 3 ? 1 : 0};
        for (int a = -r[0]; a <= r[0]; ++a)
            for (int b = -r[1]; b <= r[1]; ++b)
                for (int e = -r[2]; e <= r[2]; ++e)
                {
                    auto const it = cells_.find({c[0] + a, c[1] + b, c[2] + e});
                    if (it == cells_.end())
                        continue;
                    for (std::size_t j : it->second)
                        if (j != i && f(j))
                            return true;
                }
        return false;
    }

  private:
    using Cell = std::array<double, 3>;
    struct CellHash
    {
        std::size_t operator()(Cell const& c) const
        {
            std::hash<double> h;
            return h(c[0]) ^ (h(c[1]) * 0x9e3779b97f4a7c15ULL) ^ (h(c[2]) * 0xc2b2ae3d27d4eb4fULL);
        }
    };
    Cell cellOf(Point3 const& p) const
    {
        return {std::floor(p[0] / cell_), std::floor(p[1] / cell_), std::floor(p[2] / cell_)};
    }
    std::vector<Point3> const& points_;
    int dim_;
    double cell_;
    std::unordered_map<Cell, std::vector<std::size_t>, CellHash> cells_;
};

double distance(Point3 const& a, Point3 const& b)
{
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                     (a[2] - b[2]) * (a[2] - b[2]));
}

std::string formatPoint(Point3 const& p, int dim)
{
    std::string out = "(";
    for (int d = 0; d < dim; ++d)
        out += fmt::format("{}{:.6g}", d == 0 ? "" : ", ", p[d]);
    return out + ")";
}

// A particle file's rows, one visit(point, volume, line) each (volume 0 without a volume column).
// Every process reads the whole file (the errors are the same on every rank) and keeps what its
// visit keeps.
void readParticleFile(CaseBody const& b, int dim, std::function<void(Point3 const&, double, int)> const& visit)
{
    std::ifstream in(b.file);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> cols;
    {
        std::stringstream ss(line);
        std::string c;
        while (std::getline(ss, c, ','))
        {
            c.erase(std::remove_if(c.begin(), c.end(),
                                   [](char ch) { return std::isspace((unsigned char)ch); }),
                    c.end());
            cols.push_back(c);
        }
    }
    int col[3] = {-1, -1, -1}, volCol = -1;
    for (std::size_t k = 0; k < cols.size(); ++k)
    {
        if (axisIndex(cols[k]) >= 0)
            col[axisIndex(cols[k])] = int(k);
        if (cols[k] == "volume")
            volCol = int(k);
    }
    for (int d = 0; d < dim; ++d)
        if (col[d] < 0)
            failParticleFile(b, 1,
                             fmt::format("the header needs a column '{}' (found: {}; expected "
                                         "x{}{}[,volume])",
                                         axisNames[d], line, dim > 1 ? ",y" : "",
                                         dim > 2 ? ",z" : ""));
    int lineNo = 1;
    std::vector<double> vals;
    while (std::getline(in, line))
    {
        ++lineNo;
        if (line.find_first_not_of(" \t\r") == std::string::npos)
            continue;
        vals.clear();
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ','))
        {
            double value = 0.0;
            NumberText const read = readNumber(cell, value);
            if (read != NumberText::Number)
            {
                std::string const column =
                    vals.size() < cols.size() ? cols[vals.size()] : "column " + std::to_string(vals.size() + 1);
                std::string const shown = cell.size() > 40 ? cell.substr(0, 40) + "..." : cell;
                failParticleFile(b, lineNo,
                                 fmt::format("found {} = {} ({}), expected a finite number in every column",
                                             column, shown, whyNotANumber(cell, read)));
            }
            vals.push_back(value);
        }
        if (vals.size() != cols.size())
            failParticleFile(b, lineNo,
                             fmt::format("found {} values, expected {} (one per header column)",
                                         vals.size(), cols.size()));
        Point3 p{0, 0, 0};
        for (int d = 0; d < dim; ++d)
            p[d] = vals[col[d]];
        double volume = 0.0;
        if (volCol >= 0)
        {
            if (!(vals[volCol] > 0.0))
                failParticleFile(
                    b, lineNo, fmt::format("found volume {}, expected a number > 0", vals[volCol]));
            volume = vals[volCol];
        }
        visit(p, volume, lineNo);
    }
}

// The points of a body, one visit(point, volume, line) each, in its order (volume 0: the
// lattice's dx^dim; line 0: not from a file). Nothing is stored.
void fillBody(CaseBody const& b, int dim, unsigned seed, std::function<void(Point3 const&, double, int)> const& visit)
{
    double const dx = b.spacing;
    auto lattice = [&](Point3 const& p, std::array<std::int64_t, 3> const&) { visit(p, 0.0, 0); };
    if (b.shape == "box")
        return forEachLatticePoint(dim, b.lo, b.hi, dx, b.jitter, seed, lattice);
    if (b.shape == "file")
        return readParticleFile(b, dim, visit);
    if (b.shape == "mesh")
        return forEachMeshPoint(*b.mesh, dx, b.jitter, seed, [&](Point3 const& p) { visit(p, 0.0, 0); });
    // Cylinder / sphere: a lattice over the bounding box, cut to the shape.
    Point3 lo = b.center, hi = b.center;
    int const along = (b.shape == "cylinder" && dim == 3) ? b.axis : -1;
    for (int d = 0; d < dim; ++d)
    {
        if (d == along)
        {
            hi[d] = b.center[d] + b.length;
            continue;
        }
        lo[d] = b.center[d] - b.radius;
        hi[d] = b.center[d] + b.radius;
    }
    forEachLatticePoint(dim, lo, hi, dx, b.jitter, seed,
                        [&](Point3 const& p, std::array<std::int64_t, 3> const&)
                        {
                            double r2 = 0.0;
                            for (int d = 0; d < dim; ++d)
                                if (d != along)
                                    r2 += (p[d] - b.center[d]) * (p[d] - b.center[d]);
                            if (r2 <= b.radius * b.radius * (1.0 + 1e-12))
                                visit(p, 0.0, 0);
                        });
}

// The first of the errors the ranks found, by `order` (a global id or a line), on every rank.
void agreeOrThrow(RunRanks const& ranks, std::string const& mine, long order)
{
    std::string const first = ranks.firstError(mine, order);
    if (!first.empty())
        throw CaseError(first);
}

// A particle file's points (body b's rows in pb, the owned ones checked): no two closer than
// 1e-6 of the spacing (a repeated row), and none without another point within 3 kernel radii
// (3 x 2h: a stray point, a typo or other units, that would have no neighbours and blow up the
// neighbour search's bounding box).
void checkParticleCloud(CaseBody const& b, int bodyIndex, int dim, ParticleBuilder const& pb,
                        std::vector<char> const& owned, RunRanks const& ranks)
{
    std::vector<Point3> points;
    std::vector<int> lines;
    std::vector<char> mine;
    for (std::size_t i = 0; i < pb.size(); ++i)
        if (pb.body[i] == bodyIndex)
        {
            points.push_back(pb.X[i]);
            lines.push_back(pb.line[i]);
            mine.push_back(owned[i]);
        }
    std::string error;
    long at = 0;
    double const same = 1e-6 * b.spacing;
    {
        PointGrid const fine(points, dim, b.spacing);
        for (std::size_t i = 0; i < points.size() && error.empty(); ++i)
        {
            if (!mine[i])
                continue;
            std::size_t other = i;
            bool const repeated = fine.anyNear(i,
                                               [&](std::size_t j)
                                               {
                                                   other = j;
                                                   return distance(points[i], points[j]) < same &&
                                                          lines[j] < lines[i];
                                               });
            if (repeated) // reported at the second of the two rows
            {
                at = lines[i];
                error = particleFileError(
                    b, lines[i],
                    fmt::format("found the point {} again ({} of line {}, {:.3g} m away), "
                                "expected points at least 1e-6 of the spacing ({:.3g} m) "
                                "apart: remove the repeated row",
                                formatPoint(points[i], dim), formatPoint(points[other], dim), lines[other],
                                distance(points[i], points[other]), same));
            }
        }
    }
    agreeOrThrow(ranks, error, at);
    if (ranks.sum(long(std::count(mine.begin(), mine.end(), char(1)))) < 2)
        return;
    double const reach = 3.0 * 2.0 * b.hFactor * b.spacing;
    PointGrid const coarse(points, dim, reach);
    for (std::size_t i = 0; i < points.size() && error.empty(); ++i)
        if (mine[i] &&
            !coarse.anyNear(i, [&](std::size_t j) { return distance(points[i], points[j]) <= reach; }))
        {
            at = lines[i];
            error = particleFileError(
                b, lines[i],
                fmt::format("found the point {} with no other point within 3 kernel radii "
                            "(3 x 2h = {:.4g} m), expected every point near the rest of the body "
                            "(a stray row, a typo, or a coordinate in other units?)",
                            formatPoint(points[i], dim), reach));
        }
    agreeOrThrow(ranks, error, at);
}

// How deep p lies inside the shape of a box, cylinder or sphere body (> 0 inside; the distance
// to the nearest face, or to the curved surface); -1 for other shapes (files, meshes) and outside.
double depthInsideShape(CaseBody const& b, int dim, Point3 const& p)
{
    double depth = std::numeric_limits<double>::infinity();
    if (b.shape == "box")
    {
        for (int d = 0; d < dim; ++d)
            depth = std::min({depth, p[d] - b.lo[d], b.hi[d] - p[d]});
        return depth > 0.0 ? depth : -1.0;
    }
    if (b.shape != "cylinder" && b.shape != "sphere")
        return -1.0;
    int const along = (b.shape == "cylinder" && dim == 3) ? b.axis : -1;
    double r2 = 0.0;
    for (int d = 0; d < dim; ++d)
        if (d == along)
            depth = std::min({depth, p[d] - b.center[d], b.center[d] + b.length - p[d]});
        else
            r2 += (p[d] - b.center[d]) * (p[d] - b.center[d]);
    depth = std::min(depth, b.radius - std::sqrt(r2));
    return depth > 0.0 ? depth : -1.0;
}

void checkOverlap(DynamicsCase const& c, ParticleBuilder const& pb, std::vector<char> const& owned,
                  RunRanks const& ranks)
{

    // Particles of different bodies closer than half the smaller spacing: the bodies overlap.
    double maxSpacing = 0.0;
    for (auto const& b : c.bodies)
        maxSpacing = std::max(maxSpacing, b.spacing);
    double const cell = 0.5 * maxSpacing;
    auto key = [&](Point3 const& p, int off[3])
    {
        long long k = 0;
        for (int d = 0; d < 3; ++d)
            k = k * 2097152LL + ((long long)std::floor(p[d] / cell) + off[d] + 1048576LL);
        return k;
    };
    std::unordered_map<long long, std::vector<int>> grid;
    int zero[3] = {0, 0, 0};
    for (std::size_t i = 0; i < pb.size(); ++i)
        grid[key(pb.X[i], zero)].push_back(int(i));
    int const r[3] = {1, c.dim >= 2 ? 1 : 0, c.dim >= 3 ? 1 : 0};
    std::string error;
    long at = 0;
    for (std::size_t i = 0; i < pb.size() && error.empty(); ++i)
        for (int a = -r[0]; a <= r[0]; ++a)
            for (int b = -r[1]; b <= r[1]; ++b)
                for (int e = -r[2]; e <= r[2]; ++e)
                {
                    int off[3] = {a, b, e};
                    auto it = grid.find(key(pb.X[i], off));
                    if (it == grid.end() || !error.empty())
                        continue;
                    for (int j : it->second)
                    {
                        int const bi = pb.body[i], bj = pb.body[std::size_t(j)];
                        if (bi >= bj || !(owned[i] || owned[std::size_t(j)]))
                            continue;
                        double const limit =
                            0.5 * std::min(c.bodies[bi].spacing, c.bodies[bj].spacing);
                        double d2 = 0.0;
                        for (int d = 0; d < 3; ++d)
                            d2 += (pb.X[i][d] - pb.X[j][d]) * (pb.X[i][d] - pb.X[j][d]);
                        if (d2 < limit * limit)
                        {
                            // The first by i, and the rank that owns i (it sees every j of i's).
                            at = 2 * long(pb.gid[i]) + (owned[i] ? 0 : 1);
                            error = fmt::format(
                                "{}: key 'bodies': bodies '{}' and '{}' overlap at the start: "
                                "particles at ({:.6g}, "
                                "{:.6g}, {:.6g}) and ({:.6g}, {:.6g}, {:.6g}) are {:.3g} m apart, "
                                "expected at least "
                                "half the smaller spacing ({:.3g} m); move or shrink one of them",
                                c.bodies[bj].where, c.bodies[bi].name, c.bodies[bj].name,
                                pb.X[i][0], pb.X[i][1], pb.X[i][2], pb.X[j][0], pb.X[j][1],
                                pb.X[j][2], std::sqrt(d2), limit);
                            break;
                        }
                    }
                }
    agreeOrThrow(ranks, error, at);
    // A particle more than a quarter of a body's spacing inside that body's box, cylinder or
    // sphere belongs to another body that overlaps it, whatever the two lattices' offsets (two
    // lattices shifted by half a spacing keep their particles half a spacing apart).
    std::string inside;
    long insideAt = 0;
    for (std::size_t i = 0; i < pb.size() && inside.empty(); ++i)
    {
        if (!owned[i])
            continue;
        for (std::size_t a = 0; a < c.bodies.size(); ++a)
        {
            if (int(a) == pb.body[i])
                continue;
            double const depth = depthInsideShape(c.bodies[a], c.dim, pb.X[i]);
            if (depth > 0.25 * c.bodies[a].spacing)
            {
                auto const& other = c.bodies[std::size_t(pb.body[i])];
                insideAt = long(pb.gid[i]);
                inside = fmt::format(
                    "{}: key 'bodies': bodies '{}' and '{}' overlap at the start: a particle of '{}' at ({:.6g}, "
                    "{:.6g}, {:.6g}) lies {:.3g} m inside the {} of '{}', expected at most a quarter of its spacing "
                    "({:.3g} m); move or shrink one of them",
                    c.bodies[std::max(a, std::size_t(pb.body[i]))].where,
                    c.bodies[std::min(a, std::size_t(pb.body[i]))].name,
                    c.bodies[std::max(a, std::size_t(pb.body[i]))].name, other.name, pb.X[i][0],
                    pb.X[i][1], pb.X[i][2], depth, c.bodies[a].shape, c.bodies[a].name, 0.25 * c.bodies[a].spacing);
                break;
            }
        }
    }
    agreeOrThrow(ranks, inside, insideAt);
}
} // namespace

CaseParticles buildCaseParticles(DynamicsCase const& c, MemoryLimit const& limit, ParticleKeep const& keep,
                                 int ranks)
{
    checkCaseSize(c, limit, ranks);
    CaseParticles out{ParticleBuilder(c.dim), 0, {}};
    auto& pb = out.particles;
    // What the checks count: every rank sees every point (kept or not), so these need no messages.
    struct PlaneCount
    {
        long below = 0, above = 0;
        long near = 0; // particles within their kernel radius 2h of the plane (they get mirrors)
        std::vector<long> nearOther; // particles within 2h of this plane and of earlier plane e
    };
    std::vector<PlaneCount> planes(c.boundaries.size());
    for (std::size_t k = 0; k < c.boundaries.size(); ++k)
        planes[k].nearOther.assign(k, 0);
    std::vector<long> selected(c.boundaries.size(), 0);
    std::vector<ProbeSelection> probes(c.probes.size());
    double maxH = 0.0;
    for (auto const& b : c.bodies)
        maxH = std::max(maxH, b.hFactor * b.spacing);
    GlobalId gid = 0;
    for (std::size_t b = 0; b < c.bodies.size(); ++b)
    {
        auto const& body = c.bodies[b];
        GlobalId const first = gid;
        // The nearest particle to each pre-crack (in x, y): a cut farther than 2h from every
        // particle of its body cuts no pair.
        std::vector<double> crackDistance2(body.preCracks.size(), std::numeric_limits<double>::infinity());
        double const rho0 = body.model.material.rho0;
        double const latticeMass = rho0 * std::pow(body.spacing, c.dim);
        fillBody(body, c.dim, unsigned(b + 1),
                 [&](Point3 const& p, double volume, int line)
                 {
                     GlobalId const g = gid++;
                     if (c.axisymmetric && !(p[0] > 0.0))
                         throw CaseError(fmt::format(
                             "{}: key '{}': body '{}' has a particle at r = x = {} m (found a particle on or "
                             "below the axis in an axisymmetric case, expected every particle at r > 0: "
                             "the axis r = 0 is a mirror plane)",
                             body.shape == "file" ? body.fileWhere : body.where,
                             body.path + (body.shape == "file" ? ".file" : ""), body.name, p[0]));
                     for (std::size_t k = 0; k < c.boundaries.size(); ++k)
                     {
                         auto const& bc = c.boundaries[k];
                         if (bc.type == "symmetry_plane")
                         {
                             planes[k].below += p[bc.axis] <= bc.position;
                             planes[k].above += p[bc.axis] >= bc.position;
                             planes[k].near += std::fabs(p[bc.axis] - bc.position) < 2.0 * body.hFactor * body.spacing;
                             for (std::size_t e = 0; e < k; ++e)
                             {
                                 auto const& other = c.boundaries[e];
                                 planes[k].nearOther[e] += other.type == "symmetry_plane" && other.axis == bc.axis &&
                                                        std::fabs(p[bc.axis] - bc.position) < 2.0 * maxH &&
                                                        std::fabs(p[bc.axis] - other.position) < 2.0 * maxH;
                             }
                         }
                         else
                             selected[k] += bc.region.contains(p, int(b), c.dim);
                     }
                     for (std::size_t k = 0; k < body.preCracks.size(); ++k)
                         crackDistance2[k] = std::min(crackDistance2[k], distance2ToSegment(p, body.preCracks[k]));
                     for (std::size_t k = 0; k < c.probes.size(); ++k)
                     {
                         auto const& q = c.probes[k];
                         auto& s = probes[k];
                         if (q.atPoint)
                         {
                             double d2 = 0.0;
                             for (int d = 0; d < c.dim; ++d)
                                 d2 += (p[d] - q.point[d]) * (p[d] - q.point[d]);
                             if (d2 < s.distance2)
                             {
                                 s.distance2 = d2;
                                 s.nearest = g;
                                 s.nearestX = p;
                                 s.nearestH = body.hFactor * body.spacing;
                                 s.firstBody = int(b);
                             }
                         }
                         else if (q.region.contains(p, int(b), c.dim))
                         {
                             if (s.count++ == 0)
                                 s.firstBody = int(b);
                         }
                     }
                     if (keep && !keep(p, g))
                         return;
                     double const m = (volume > 0.0 ? rho0 * volume : latticeMass) *
                                      (c.axisymmetric ? p[0] : 1.0); // axisymmetric: per radian, rho0 R A
                     pb.add(p, int(b), m, rho0, body.hFactor * body.spacing, body.velocity, g, line);
                 });
        if (gid == first)
            throw CaseError(body.where + ": key 'bodies[" + std::to_string(b) + "]': body '" +
                            body.name + "' has no particles (found a " + body.shape +
                            " smaller than its spacing or an empty file, expected at least one "
                            "particle: make the "
                            "body larger or the spacing smaller)");
        double const reach = 2.0 * body.hFactor * body.spacing;
        for (std::size_t k = 0; k < body.preCracks.size(); ++k)
            if (!(crackDistance2[k] < reach * reach))
                throw CaseError(fmt::format(
                    "{}: key '{}.pre_cracks[{}]': the cut from ({}, {}) to ({}, {}) m passes {:.4g} m from the "
                    "nearest particle of body '{}', farther than its kernel radius 2h = {:.4g} m, so it cuts "
                    "no pair (expected a cut through the body)",
                    body.preCrackWheres[k], body.path, k, body.preCracks[k].from[0], body.preCracks[k].from[1],
                    body.preCracks[k].to[0], body.preCracks[k].to[1], std::sqrt(crackDistance2[k]), body.name,
                    reach));
    }
    out.total = gid;
    for (std::size_t k = 0; k < c.boundaries.size(); ++k)
    {
        auto const& bc = c.boundaries[k];
        if (bc.type == "symmetry_plane")
        {
            if (planes[k].below > 0 && planes[k].above > 0)
                throw CaseError(fmt::format(
                    "{}: key 'boundary_conditions[{}]': symmetry plane '{}' at {} = {} m has {} "
                    "particle(s) at or below it and {} at or above it (expected every particle "
                    "strictly on one side: the plane is the body's mirror, e.g. its face)",
                    bc.where, k, bc.name, axisChoices(c.dim)[bc.axis], bc.position, planes[k].below,
                    planes[k].above));
            if (planes[k].near == 0)
                throw CaseError(fmt::format(
                    "{}: key 'boundary_conditions[{}]': symmetry plane '{}' at {} = {} m is farther than a "
                    "kernel radius (2h) from every particle, so it mirrors nothing (expected the plane at a "
                    "body's face, within 2h of its particles)",
                    bc.where, k, bc.name, axisChoices(c.dim)[bc.axis], bc.position));
            // Mirror particles need one plane per axis within a particle's kernel radius.
            for (std::size_t e = 0; e < k; ++e)
                {
                    auto const& other = c.boundaries[e];
                    if (planes[k].nearOther[e] > 0)
                        throw CaseError(fmt::format(
                            "{}: key 'boundary_conditions[{}]': symmetry planes '{}' and '{}' are "
                            "{} m apart (expected more than two kernel radii, 2 x 2h = {:.4g} m: a "
                            "particle between them must be within reach of only one; make the "
                            "body wider or the spacing smaller)",
                            bc.where, k, other.name, bc.name, std::fabs(bc.position - other.position),
                            4.0 * maxH));
                }
            continue;
        }
        for (std::size_t i = 0; i < pb.size(); ++i)
            if (bc.region.contains(pb.X[i], pb.body[i], c.dim))
                pb.constrain(i, bc.mask, bc.velocity);
        if (selected[k] == 0)
            throw CaseError(
                bc.where + ": key 'boundary_conditions[" + std::to_string(k) +
                "]': boundary condition '" + bc.name +
                "' selects no particles (found an empty region, expected one that holds "
                "reference positions of particles: check min/max and the body)");
    }
    for (std::size_t k = 0; k < c.probes.size(); ++k)
    {
        auto const& p = c.probes[k];
        auto const& s = probes[k];
        if (p.atPoint)
        {
            double const support = s.nearest >= 0 ? 2.0 * s.nearestH : 0.0;
            if (s.nearest < 0 || std::sqrt(s.distance2) > support)
                throw CaseError(fmt::format(
                    "{}: key '{}.at': probe '{}' at {} is {:.4g} m from the nearest particle (global "
                    "id {} at {}), found a point outside the bodies, expected one within a kernel "
                    "support (2h = {:.4g} m) of a particle",
                    p.keyWhere, p.path, p.name, formatPoint(p.point, c.dim), std::sqrt(s.distance2), s.nearest,
                    formatPoint(s.nearestX, c.dim), support));
        }
        else if (s.count == 0)
            throw CaseError(p.keyWhere + ": key '" + p.path + ".region': probe '" + p.name +
                            "' holds no particles (found an empty box, expected one that holds "
                            "reference positions of particles)");
    }
    out.probes = probes;
    return out;
}

// The neighbour search bins the particles into cells of the largest support 2h over their bounding
// box (tlsph/NeighborList.hpp: at most 2^28 cells): bodies far apart for their spacings make that
// grid too large. The message names the two bodies that span the widest extent ("" if it fits).
std::string searchGridError(DynamicsCase const& c, ParticleBuilder const& pb)
{
    if (pb.size() == 0)
        return "";
    double support = 0.0;
    for (auto const& b : c.bodies)
        support = std::max(support, 2.0 * b.hFactor * b.spacing);
    double cells = 1.0;
    int widest = 0;
    double widestExtent = -1.0;
    std::size_t lowest = 0, highest = 0;
    for (int d = 0; d < c.dim; ++d)
    {
        std::size_t lo = 0, hi = 0;
        for (std::size_t i = 1; i < pb.size(); ++i)
        {
            lo = pb.X[i][d] < pb.X[lo][d] ? i : lo;
            hi = pb.X[i][d] > pb.X[hi][d] ? i : hi;
        }
        double const extent = pb.X[hi][d] - pb.X[lo][d];
        cells *= std::floor(extent / support) + 1.0;
        if (extent / support > widestExtent)
        {
            widestExtent = extent / support;
            widest = d;
            lowest = lo;
            highest = hi;
        }
    }
    if (cells <= double(1L << 28))
        return "";
    auto const& a = c.bodies[std::size_t(pb.body[lowest])];
    auto const& b = c.bodies[std::size_t(pb.body[highest])];
    return fmt::format(
        "{}: key 'bodies': the particles span {:.4g} m in {} (from body '{}' to body '{}'), {:.3g} cells of the "
        "largest kernel support ({:.3g} m) over the whole case: found more than the 2^28 cells the neighbour "
        "search holds, expected bodies nearer to each other for their spacings (or separate cases)",
        c.bodies.back().where, pb.X[highest][widest] - pb.X[lowest][widest], "xyz"[widest], a.name, b.name, cells,
        support);
}

// Refused at the `bodies` key (on many ranks: the particles each rank holds, the verdict agreed).
void checkSearchGrid(DynamicsCase const& c, ParticleBuilder const& pb, RunRanks const& ranks)
{
    agreeOrThrow(ranks, searchGridError(c, pb), 0);
}

void checkParticleNeighbours(DynamicsCase const& c, ParticleBuilder const& pb, std::vector<char> const& owned,
                             RunRanks const& ranks)
{
    checkSearchGrid(c, pb, ranks);
    if (c.bodies.size() > 1)
        checkOverlap(c, pb, owned, ranks);
    for (std::size_t b = 0; b < c.bodies.size(); ++b)
        if (c.bodies[b].shape == "file")
            checkParticleCloud(c.bodies[b], int(b), c.dim, pb, owned, ranks);
}

double neighbourCheckReach(DynamicsCase const& c)
{
    double reach = 0.0;
    for (auto const& b : c.bodies)
        if (b.shape == "file")
            reach = std::max(reach, 3.0 * 2.0 * b.hFactor * b.spacing);
    return reach;
}

CaseParticles buildWholeCase(DynamicsCase const& c, MemoryLimit const& limit)
{
    auto built = buildCaseParticles(c, limit);
    checkParticleNeighbours(c, built.particles, std::vector<char>(built.particles.size(), 1), RunRanks(true));
    return built;
}

ParticleBuilder buildParticles(DynamicsCase const& c, MemoryLimit const& limit)
{
    return std::move(buildWholeCase(c, limit).particles);
}

bool ProbeSelection::holds(CaseProbe const& p, Point3 const& X, int b, GlobalId gid, int dim) const
{
    return p.atPoint ? gid == nearest : p.region.contains(X, b, dim);
}
} // namespace tlsph
