#include "CaseModel.hpp"
#include "NumberText.hpp"

#include "MeshFill.hpp"
#include "MeshSelfIntersection.hpp"

#include <tlsph/Lattice.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <limits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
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

// A newline or another control character in a name splits the CSV header it heads.
bool hasControlCharacter(std::string const& text)
{
    for (unsigned char c : text)
        if (c < 0x20 || c == 0x7f)
            return true;
    return false;
}

// The name as a message can show it on one line: control characters as \xNN.
std::string printable(std::string const& text)
{
    std::string out;
    for (unsigned char c : text)
        out += (c < 0x20 || c == 0x7f) ? fmt::format("\\x{:02x}", c) : std::string(1, char(c));
    return out.size() > 60 ? out.substr(0, 60) + "..." : out;
}

namespace fs = std::filesystem;

char const* const axisNames[3] = {"x", "y", "z"};

Point3 toPoint(std::vector<double> const& v)
{
    Point3 p{0.0, 0.0, 0.0};
    for (std::size_t d = 0; d < v.size() && d < 3; ++d)
        p[d] = v[d];
    return p;
}

std::string join(std::vector<std::string> const& v)
{
    std::string out;
    for (auto const& s : v)
        out += (out.empty() ? "" : ", ") + s;
    return out;
}

int axisIndex(std::string const& s)
{
    for (int d = 0; d < 3; ++d)
        if (s == axisNames[d])
            return d;
    return -1;
}

std::vector<std::string> axisChoices(int dim)
{
    return std::vector<std::string>(axisNames, axisNames + dim);
}

int bodyIndex(CaseNode const& node, std::string const& key, std::vector<CaseBody> const& bodies)
{
    std::string const name = node.getString(key);
    std::vector<std::string> names;
    for (std::size_t b = 0; b < bodies.size(); ++b)
    {
        if (bodies[b].name == name)
            return int(b);
        names.push_back(bodies[b].name);
    }
    std::string const s = didYouMean(name, names);
    node.fail(key, "'" + name + "'" + (s.empty() ? "" : " (did you mean '" + s + "'?)"),
              "the name of a body (" + join(names) + ")");
}

CaseRegion parseRegion(CaseNode const& parent, std::string const& key, int dim)
{
    auto const r = parent.child(key);
    r.allowOnly({"min", "max"});
    CaseRegion region;
    region.hasBox = true;
    auto const lo = r.getVector("min", dim), hi = r.getVector("max", dim);
    for (int d = 0; d < dim; ++d)
    {
        region.lo[d] = lo[d];
        region.hi[d] = hi[d];
        if (hi[d] < lo[d])
            r.fail("max", fmt::format("{} < min = {} in {}", hi[d], lo[d], axisNames[d]),
                   "max >= min in every component");
    }
    return region;
}

// Moves a material validation message onto the line of the offending field, where there is one.
[[noreturn]] void failMaterial(CaseNode const& node, std::string const& message)
{
    auto const pos = message.find("field '");
    if (pos != std::string::npos && node.yaml().IsMap())
    {
        auto const end = message.find('\'', pos + 7);
        std::string const field = message.substr(pos + 7, end - pos - 7);
        if (auto c = node.optionalChild(field))
            throw CaseError(c->where() + ": key '" + c->path() + "': " + message);
    }
    node.failHere(message);
}

MaterialParameters parseMaterial(CaseNode const& body, std::string const& bodyName,
                                 Material& material)
{
    auto const node = body.child("material");
    MaterialParameters p;
    auto const libraryNames = namedMaterialNames();
    auto fromLibrary = [&](CaseNode const& n, std::string const& key)
    {
        std::string const name = n.getString(key);
        if (std::find(libraryNames.begin(), libraryNames.end(), name) == libraryNames.end())
        {
            std::string const s = didYouMean(name, libraryNames);
            n.fail(key, "'" + name + "'" + (s.empty() ? "" : " (did you mean '" + s + "'?)"),
                   "a library material (" + join(libraryNames) +
                       ") or a map of material parameters");
        }
        return namedMaterialParameters(name);
    };
    if (node.yaml().IsScalar())
    {
        p = fromLibrary(body, "material");
    }
    else
    {
        if (!node.yaml().IsMap())
            body.fail("material", "a list",
                      "a library material name or a map of material parameters");
        if (node.has("library"))
            p = fromLibrary(node, "library");
        p.name = node.getString("name", p.name.empty() ? bodyName : p.name);
        p.strength = node.getChoice(
            "strength", {"elastic", "elastic_perfectly_plastic", "elastic_plastic", "johnson_cook"},
            p.strength);
        p.eos = node.getChoice("eos", {"linear", "linear_polynomial", "mie_gruneisen"}, p.eos);
        std::string const inheritedDamage = p.damage;
        p.damage = node.getChoice("damage", {"none", "johnson_cook"}, p.damage);
        if (inheritedDamage == "johnson_cook" && p.damage == "none")
            for (char const* d : {"D1", "D2", "D3", "D4", "D5"})
                p.values.erase(d); // the library's damage constants go with its damage model
        for (auto it = node.yaml().begin(); it != node.yaml().end(); ++it)
        {
            std::string const key = it->first.as<std::string>();
            if (key == "library" || key == "name" || key == "strength" || key == "eos" ||
                key == "damage")
                continue;
            p.values[key] = node.getDouble(key);
        }
    }
    try
    {
        material = makeMaterial(p);
    }
    catch (std::invalid_argument const& e)
    {
        failMaterial(node, e.what());
    }
    return p;
}

void parseBodyPhysics(CaseNode const& n, CaseBody& b)
{
    BodyModel& m = b.model;
    m.kernel = parseKernelType(n.getChoice("kernel", {"cubic_spline", "wendland_c2", "wendland_c4"},
                                           std::string("cubic_spline")));
    b.hFactor = n.getDouble("h_factor", 1.2, CaseNode::between(0.5, 3.0));
    m.correction = parseCorrection(
        n.getChoice("correction", correctionNames(), std::string("total_lagrangian")));
    m.formulation = n.getChoice("formulation", {"total_lagrangian", "updated_lagrangian"},
                                std::string("total_lagrangian")) == "total_lagrangian"
                        ? Formulation::TotalLagrangian
                        : Formulation::UpdatedLagrangian;
    m.stressModel = n.getChoice("stress_model", {"hypoelastic", "neo_hookean"},
                                std::string("hypoelastic")) == "hypoelastic"
                        ? StressModel::Hypoelastic
                        : StressModel::NeoHookean;
    m.momentum = n.getChoice("momentum", {"variational", "difference"},
                             std::string("variational")) == "variational"
                     ? MomentumForm::Variational
                     : MomentumForm::Difference;
    if (auto v = n.optionalChild("viscosity"))
    {
        v->allowOnly({"linear", "quadratic"});
        m.viscosityLinear = v->getDouble("linear", m.viscosityLinear, CaseNode::between(0.0, 10.0));
        m.viscosityQuadratic =
            v->getDouble("quadratic", m.viscosityQuadratic, CaseNode::between(0.0, 10.0));
    }
    m.hourglass = n.getDouble("hourglass", 0.0, CaseNode::between(0.0, 100.0));
    m.spacing = b.spacing;
    if (auto f = n.optionalChild("pair_failure"))
    {
        if (m.formulation != Formulation::TotalLagrangian)
            n.fail("pair_failure", "a pair failure criterion in an updated Lagrangian body",
                   "formulation: total_lagrangian (pairs of the reference list break)");
        f->allowOnly({"criterion", "critical_stretch", "fracture_energy", "critical_stress", "detach_damage",
                      "correction_after_break", "softening_onset"});
        m.pairFailure.detachDamage = f->getDouble("detach_damage", 1.0, {0.0, 1.0, true, false});
        m.pairFailure.afterBreak =
            f->getChoice("correction_after_break", {"reference", "recomputed"}, std::string("reference")) == "reference"
                ? CorrectionAfterBreak::Reference
                : CorrectionAfterBreak::Recomputed;
        // s_0 / s_c of the cohesive softening (tlsph/PairFailure.hpp): 1, the default, is brittle.
        m.pairFailure.softeningOnset = f->getDouble("softening_onset", 1.0, {0.0, 1.0, true, false});
        if (f->has("softening_onset") && m.pairFailure.afterBreak != CorrectionAfterBreak::Reference)
            f->fail("softening_onset", "a softening with 'correction_after_break: recomputed'",
                    "correction_after_break: reference (softening pairs need the rows' reference correction)");
        if (f->getChoice("criterion", {"critical_stretch", "pair_stress"}) == "pair_stress")
        {
            if (f->has("softening_onset"))
                f->fail("softening_onset", "'softening_onset' with criterion 'pair_stress'",
                        "criterion: critical_stretch (the softening is a law of the stretch)");
            for (char const* key : {"critical_stretch", "fracture_energy"})
                if (f->has(key))
                    f->fail(key, std::string("'") + key + "' with criterion 'pair_stress'",
                            "'critical_stress' (Pa): the normal stress along a pair that breaks it");
            m.pairFailure.criterion = PairFailureCriterion::PairStress;
            m.pairFailure.criticalStress = f->getDouble("critical_stress", CaseNode::positive());
        }
        else if (f->has("critical_stress"))
            f->fail("critical_stress", "'critical_stress' with criterion 'critical_stretch'",
                    "'critical_stretch' or 'fracture_energy' (or criterion: pair_stress)");
        else if (f->has("critical_stretch") == f->has("fracture_energy"))
            f->failHere(std::string(f->has("critical_stretch") ? "found both" : "found neither") +
                        " 'critical_stretch' and 'fracture_energy', expected one of them");
        else if (f->has("critical_stretch"))
        {
            m.pairFailure.criterion = PairFailureCriterion::CriticalStretch;
            m.pairFailure.criticalStretch = f->getDouble("critical_stretch", CaseNode::positive());
        }
        else
        {
            m.pairFailure.criterion = PairFailureCriterion::CriticalStretch;
            if (b.dim < 2)
                f->fail("fracture_energy", "a fracture energy in 1D",
                        "'critical_stretch' (the fracture-energy relations are 2D and 3D)");
            double const G0 = f->getDouble("fracture_energy", CaseNode::positive());
            double const K = m.material.bulkModulus(), G = m.material.elastic.G;
            double const nu = (3.0 * K - 2.0 * G) / (2.0 * (3.0 * K + G));
            double const delta = 2.0 * b.hFactor * b.spacing; // kernel support 2h
            // The bilinear law's s_c keeps the brittle bond's work (tlsph/PairFailure.hpp).
            m.pairFailure.criticalStretch = softenedCriticalStretch(
                criticalStretchFromFractureEnergy(b.dim, G0, m.youngsModulus(), nu, delta),
                m.pairFailure.softeningOnset);
        }
    }
    if (n.has("pre_cracks"))
    {
        if (b.dim < 2)
            n.fail("pre_cracks", "pre-cracks in 1D",
                   "dimension: 2 (cuts in the plane) or 3 (cuts through the thickness, along z)");
        if (m.formulation != Formulation::TotalLagrangian)
            n.fail("pre_cracks", "pre-cracks in an updated Lagrangian body",
                   "formulation: total_lagrangian (pairs of the reference list are cut)");
        for (auto const& c : n.sequence("pre_cracks"))
        {
            if (!c.yaml().IsMap())
                c.failHere("expected a map {from: [x, y], to: [x, y]}");
            c.allowOnly({"from", "to"});
            auto const from = c.getVector("from", 2), to = c.getVector("to", 2);
            if (from == to)
                c.fail("to", "the same point as 'from'", "a cut of non-zero length");
            PreCrack pc;
            for (int d = 0; d < 2; ++d)
            {
                pc.from[d] = from[d];
                pc.to[d] = to[d];
            }
            b.preCracks.push_back(pc);
            b.preCrackWheres.push_back(c.where());
        }
    }
    if (m.stressModel == StressModel::NeoHookean &&
        b.model.material.strengthModel != StrengthModel::Elastic)
        n.fail("stress_model", "'neo_hookean'",
               "'hypoelastic' for a material with plasticity (neo_hookean is elastic only)");
}

// shape: mesh: the surface in the case's frame (scale, then rotate about x, y, z, then
// translate), refused at the `file` key when it cannot be read, is not a closed consistently
// oriented surface, or encloses no volume.
TriangleMesh parseMesh(CaseNode const& n, std::string const& given, std::string const& path)
{
    TriangleMesh m;
    try
    {
        m = readTriangleMesh(path);
    }
    catch (std::exception const& e)
    {
        n.fail("file", "'" + given + "', which " + e.what(),
               "a mesh file: STL (ASCII or binary), OBJ, PLY or OFF");
    }
    MeshTransform t;
    t.scale = n.getDouble("scale", 1.0, CaseNode::positive());
    auto const r = n.getVector("rotate", std::vector<double>{0.0, 0.0, 0.0}, CaseNode::between(-360.0, 360.0));
    auto const tr = n.getVector("translate", std::vector<double>{0.0, 0.0, 0.0});
    for (int d = 0; d < 3; ++d)
    {
        t.rotateDegrees[d] = r[d];
        t.translate[d] = tr[d];
    }
    transformMesh(m, t);
    auto const defects = meshDefects(m);
    if (!defects.ok())
        n.fail("file",
               fmt::format("'{}' with {} ({} triangles, coordinates after scale/rotate/translate)",
                           given, defects.describe(), m.triangles.size()),
               "a closed surface whose neighbouring triangles are oriented alike");
    Point3 lo, hi;
    meshBounds(m, lo, hi);
    double const box = (hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]);
    double const v = meshVolume(m);
    if (!(std::fabs(v) > 1e-9 * box))
        n.fail("file", fmt::format("'{}' enclosing a volume of {:.4g} (its bounding box: {:.4g})", given, v, box),
               "a surface that encloses a volume");
    auto const crossing = meshSelfIntersection(m);
    if (crossing.tooCostly)
        n.fail("file",
               fmt::format("'{}', whose {} triangles are of such uneven size that the check for a surface "
                           "that crosses itself needs {:.3g} triangle tests (at most 1e9, about 5 s)",
                           given, m.triangles.size(), crossing.work),
               "a surface of triangles of more even size (remeshed, or with fewer long slivers)");
    if (crossing.crossingPairs > 0)
        n.fail("file",
               fmt::format("'{}', whose surface crosses itself: {} pair(s) of triangles pierce each other, "
                           "the first at ({:.6g}, {:.6g}, {:.6g}) (coordinates after scale/rotate/translate)",
                           given, crossing.crossingPairs, crossing.first[0], crossing.first[1],
                           crossing.first[2]),
               "a surface that does not cross itself (overlapping parts joined by a Boolean union "
               "before export)");
    return m;
}

CaseBody parseBody(CaseNode const& n, int dim, std::string const& caseDir,
                   std::vector<CaseBody> const& earlier)
{
    static std::vector<std::string> const common = {
        "name",     "shape",     "spacing",    "material",    "velocity",
        "kernel",   "h_factor",  "correction", "formulation", "stress_model",
        "momentum", "viscosity", "hourglass",  "jitter",      "pair_failure",
        "pre_cracks"};
    CaseBody b;
    b.where = n.where();
    b.path = n.path();
    b.dim = dim;
    if (!n.yaml().IsMap())
        n.failHere("expected a map of body keys (name, shape, spacing, material, ...)");
    b.name = n.getString("name");
    if (b.name.empty() || hasControlCharacter(b.name))
        n.fail("name", "'" + printable(b.name) + "'",
               "a name of printable characters (it heads columns and labels plots)");
    for (auto const& e : earlier)
        if (e.name == b.name)
            n.fail("name", "'" + b.name + "'",
                   "a name no other body has ('" + b.name + "' is used at " + e.where + ")");
    std::vector<std::string> shapes = {"box", "file"};
    if (dim >= 2)
        shapes.push_back("cylinder");
    if (dim == 3)
        shapes.insert(shapes.end(), {"sphere", "mesh"});
    if (dim < 3 && n.has("shape") && n.getString("shape") == "mesh")
        n.fail("shape", "'mesh'", fmt::format("one of {} in {}D (a mesh is a 3D surface)", join(shapes), dim));
    if (dim < 3 && n.has("shape") && n.getString("shape") == "sphere")
        n.fail("shape", "'sphere'",
               fmt::format("one of {} in {}D (in 2D plane strain a disc is a cylinder along z)",
                           join(shapes), dim));
    if (dim == 1 && n.has("shape") && n.getString("shape") == "cylinder")
        n.fail("shape", "'cylinder'", "one of box, file in 1D");
    b.shape = n.getChoice("shape", shapes);
    std::vector<std::string> allowed = common;
    auto add = [&](std::initializer_list<char const*> keys)
    {
        for (auto k : keys)
            allowed.push_back(k);
    };
    if (b.shape == "box")
        add({"min", "max"});
    else if (b.shape == "sphere")
        add({"center", "radius"});
    else if (b.shape == "cylinder")
        dim == 3 ? add({"center", "radius", "axis", "length"}) : add({"center", "radius"});
    else if (b.shape == "mesh")
        add({"file", "scale", "rotate", "translate"});
    else
        add({"file"});
    n.allowOnly(allowed);

    b.spacing = n.getDouble("spacing", CaseNode::positive());
    b.spacingWhere = n.child("spacing").where();
    b.jitter = n.getDouble("jitter", 0.0, CaseNode::between(0.0, 0.3));
    if (b.shape == "box")
    {
        b.lo = toPoint(n.getVector("min", dim));
        b.hi = toPoint(n.getVector("max", dim));
        for (int d = 0; d < dim; ++d)
            if (b.hi[d] <= b.lo[d])
                n.fail("max", fmt::format("{} <= min = {} in {}", b.hi[d], b.lo[d], axisNames[d]),
                       "max > min in every component");
    }
    else if (b.shape == "sphere" || b.shape == "cylinder")
    {
        b.center = toPoint(n.getVector("center", dim));
        b.radius = n.getDouble("radius", CaseNode::positive());
        if (b.shape == "cylinder" && dim == 3)
        {
            b.axis = axisIndex(n.getChoice("axis", {"x", "y", "z"}, std::string("z")));
            b.length = n.getDouble("length", CaseNode::positive());
        }
    }
    else
    {
        std::string const f = n.getString("file");
        fs::path p(f);
        if (p.is_relative())
            p = fs::path(caseDir) / p;
        std::string const expected =
            b.shape == "mesh" ? "a mesh file (STL, OBJ, PLY or OFF)" : "a particle CSV file";
        if (!fs::exists(p))
            n.fail("file", "'" + printable(f) + "' (no such file: " + printable(p.string()) + ")", expected);
        // A pipe or a device (/dev/zero) was read without end.
        if (!fs::is_regular_file(p))
            n.fail("file", "'" + printable(f) + "' (not a regular file: a folder, a pipe or a device)", expected);
        b.file = p.string();
        b.fileWhere = n.child("file").where();
        if (b.shape == "mesh")
            b.mesh = std::make_shared<TriangleMesh const>(parseMesh(n, f, b.file));
    }
    b.velocity = toPoint(n.getVector("velocity", std::vector<double>(dim, 0.0)));
    b.materialParameters = parseMaterial(n, b.name, b.model.material);
    parseBodyPhysics(n, b);
    return b;
}

CaseBoundary parseBoundary(CaseNode const& n, int dim, std::vector<CaseBody> const& bodies,
                           double& rampTime, std::string& rampWhere)
{
    CaseBoundary bc;
    bc.where = n.where();
    if (!n.yaml().IsMap())
        n.failHere("expected a map (type, region and/or body, ...)");
    bc.type = n.getChoice("type", {"fixed", "velocity", "symmetry", "symmetry_plane"});
    if (bc.type == "symmetry_plane")
    {
        // A plane X_axis = position with mirror ghosts; it acts on every body.
        n.allowOnly({"name", "type", "normal", "position"});
        bc.name = n.getString("name", bc.type);
        bc.axis = axisIndex(n.getChoice("normal", axisChoices(dim)));
        bc.position = n.getDouble("position");
        return bc;
    }
    std::vector<std::string> allowed = {"name", "type", "region", "body"};
    if (bc.type == "velocity")
        allowed.insert(allowed.end(), {"velocity", "components", "ramp_time"});
    if (bc.type == "symmetry")
        allowed.push_back("normal");
    n.allowOnly(allowed);
    bc.name = n.getString("name", bc.type);
    if (!n.has("region") && !n.has("body"))
        n.failHere(
            "found neither 'region' nor 'body', expected a 'region' (min, max), a 'body', or both");
    if (n.has("region"))
        bc.region = parseRegion(n, "region", dim);
    if (n.has("body"))
        bc.region.body = bodyIndex(n, "body", bodies);
    int const all = (1 << dim) - 1;
    if (bc.type == "fixed")
        bc.mask = all;
    else if (bc.type == "symmetry")
        bc.mask = 1 << axisIndex(n.getChoice("normal", axisChoices(dim)));
    else
    {
        bc.velocity = toPoint(n.getVector("velocity", dim));
        if (auto c = n.optionalChild("components"))
        {
            if (c->yaml().IsSequence() && c->yaml().size() == 0)
                n.fail("components", "an empty list (the condition would prescribe nothing)",
                       "a list of one or more of: " + join(axisChoices(dim)) + " (or the key left out: all of them)");
            for (auto const& e : n.sequence("components"))
            {
                if (!e.yaml().IsScalar() || axisIndex(e.yaml().Scalar()) < 0 ||
                    axisIndex(e.yaml().Scalar()) >= dim)
                    e.failHere("found '" +
                               (e.yaml().IsScalar() ? e.yaml().Scalar() : std::string("a list")) +
                               "', expected one of: " + join(axisChoices(dim)));
                bc.mask |= 1 << axisIndex(e.yaml().Scalar());
            }
        }
        else
            bc.mask = all;
        if (n.has("ramp_time"))
        {
            double const r = n.getDouble("ramp_time", CaseNode::nonNegative());
            if (!rampWhere.empty() && r != rampTime)
                n.fail("ramp_time", fmt::format("{} s", r),
                       fmt::format("the same ramp_time as the other velocity condition ({} s at "
                                   "{}): the solver "
                                   "ramps every prescribed velocity together",
                                   rampTime, rampWhere));
            rampTime = r;
            rampWhere = n.child("ramp_time").where();
        }
    }
    return bc;
}

CaseProbe parseProbe(CaseNode const& n, int dim, std::vector<CaseProbe> const& earlier)
{
    CaseProbe p;
    p.where = n.where();
    p.path = n.path();
    if (!n.yaml().IsMap())
        n.failHere("expected a map (name, quantity, at or region)");
    n.allowOnly({"name", "quantity", "at", "region", "arrival_from", "expected"});
    p.name = n.getString("name");
    if (p.name.find_first_of(", \t\"") != std::string::npos || hasControlCharacter(p.name))
        n.fail("name", "'" + printable(p.name) + "'",
               "a name without spaces, commas, quotes or control characters (it is a CSV column)");
    for (auto const& e : earlier)
        if (e.name == p.name)
            n.fail("name", "'" + p.name + "'", "a name no other probe has");
    p.quantity = n.getChoice("quantity", probeQuantityNames());
    if (n.has("at") == n.has("region"))
        n.failHere(std::string("found ") +
                   (n.has("at") ? "both 'at' and 'region'" : "neither 'at' nor 'region'") +
                   ", expected exactly one of 'at' (the particle nearest a point) or 'region' (an "
                   "average over a box)");
    if (n.has("at"))
    {
        p.point = toPoint(n.getVector("at", dim));
        p.keyWhere = n.child("at").where();
    }
    else
    {
        p.atPoint = false;
        p.region = parseRegion(n, "region", dim);
        p.keyWhere = n.child("region").where();
    }
    if (n.has("arrival_from"))
        p.arrivalFrom = toPoint(n.getVector("arrival_from", dim));
    if (n.has("expected"))
        p.expected = n.getDouble("expected");
    return p;
}

CaseContact parseContact(CaseNode const& n, std::vector<CaseBody> const& bodies)
{
    CaseContact c;
    c.present = true;
    n.allowOnly({"enabled", "type", "distance_factor", "penalty_factor", "friction", "pairs"});
    c.enabled = n.getBool("enabled", true);
    c.type = n.getChoice("type", {"particle_to_particle"}, std::string("particle_to_particle"));
    c.distanceFactor = n.getDouble("distance_factor", 1.0, {0.0, 4.0, true, false});
    // The solver's contact distance is fixed at d_c = (dx_b + dx_c) / 2 (tlsph/Contact.hpp):
    // the key is kept for the documented format, but only its default is accepted.
    if (n.has("distance_factor") && c.distanceFactor != 1.0)
        n.fail("distance_factor", std::to_string(c.distanceFactor),
               "1.0 (the solver's contact distance is (dx_b + dx_c) / 2; change the spacings "
               "instead)");
    c.penaltyFactor = n.getDouble("penalty_factor", 1.0, CaseNode::positive());
    c.friction = n.getDouble("friction", 0.0, CaseNode::between(0.0, 10.0));
    if (n.has("pairs"))
        for (auto const& pair : n.sequence("pairs"))
        {
            if (!pair.yaml().IsSequence() || pair.yaml().size() != 2)
                pair.failHere("expected a pair of body names [a, b]");
            int ab[2];
            auto const items = pair.elements();
            for (int k = 0; k < 2; ++k)
            {
                std::string const name = items[k].yaml().IsScalar() ? items[k].yaml().Scalar() : "";
                ab[k] = -1;
                for (std::size_t b = 0; b < bodies.size(); ++b)
                    if (bodies[b].name == name)
                        ab[k] = int(b);
                if (ab[k] < 0)
                {
                    std::vector<std::string> names;
                    for (auto const& b : bodies)
                        names.push_back(b.name);
                    items[k].failHere("found '" + name + "', expected the name of a body (" +
                                      join(names) + ")");
                }
            }
            if (ab[0] == ab[1])
                pair.failHere("found the body '" + bodies[std::size_t(ab[0])].name +
                              "' paired with itself, expected two different bodies (a body's own particles "
                              "interact through its reference pairs, not through contact)");
            c.pairs.push_back({ab[0], ab[1]});
        }
    return c;
}
} // namespace

bool CaseRegion::contains(Point3 const& X, int b, int dim) const
{
    if (body >= 0 && b != body)
        return false;
    if (!hasBox)
        return true;
    double const tol = 1e-12 * (1.0 + std::fabs(hi[0] - lo[0]));
    for (int d = 0; d < dim; ++d)
        if (X[d] < lo[d] - tol || X[d] > hi[d] + tol)
            return false;
    return true;
}

std::vector<std::string> outputFieldNames()
{
    return {"velocity",
            "displacement",
            "acceleration",
            "reference_position",
            "stress",
            "pk1_stress",
            "deformation_gradient",
            "density",
            "specific_energy",
            "plastic_strain",
            "plastic_strain_rate",
            "temperature",
            "damage",
            "failed",
            "pair_damage",
            "mass",
            "smoothing_length",
            "pressure",
            "von_mises",
            "constraint"};
}

std::vector<std::string> probeQuantityNames()
{
    return {
        "velocity_x",     "velocity_y",      "velocity_z",     "displacement_x", "displacement_y",
        "displacement_z", "acceleration_x",  "acceleration_y", "acceleration_z", "position_x",
        "position_y",     "position_z",      "stress_xx",      "stress_yy",      "stress_zz",
        "stress_xy",      "stress_yz",       "stress_xz",      "pressure",       "von_mises",
        "density",        "specific_energy", "plastic_strain", "temperature",    "damage"};
}

namespace
{
// What an axisymmetric case asks of a body: total Lagrangian, on the side r = x >= 0 of the axis,
// and no fracture energy (its relation to the critical stretch is the plane-strain one).
void checkAxisymmetricBody(CaseNode const& n, CaseBody const& b)
{
    if (b.model.formulation != Formulation::TotalLagrangian)
        n.fail("formulation", "'updated_lagrangian' in an axisymmetric case",
               "total_lagrangian (the hoop stretch is measured against the reference radius)");
    if (b.shape == "box" && b.lo[0] < 0.0)
        n.fail("min", fmt::format("x = {} m, below the axis, in an axisymmetric case", b.lo[0]),
               "min x >= 0 (x is the radius r; the axis r = 0 is a mirror plane)");
    if (b.shape == "cylinder" && b.center[0] - b.radius < 0.0)
        n.fail("center", fmt::format("a disc reaching x = {} m, below the axis, in an axisymmetric case",
                                     b.center[0] - b.radius),
               "center x >= radius (x is the radius r: the disc is the cross-section of a torus)");
    if (auto f = n.optionalChild("pair_failure"); f && f->has("fracture_energy"))
        f->fail("fracture_energy", "a fracture energy in an axisymmetric case",
                "'critical_stretch' (the fracture-energy relation is the plane-strain one)");
}
} // namespace

DynamicsCase parseDynamicsCase(CaseNode const& root)
{
    root.allowOnly({"problem", "description", "dimension", "axisymmetric", "bodies", "boundary_conditions",
                    "time", "output", "checkpoint", "probes", "contact", "gravity"});
    DynamicsCase c;
    c.file = root.file();
    c.directory = fs::absolute(fs::path(root.file())).parent_path().string();
    c.description = root.getString("description", "");
    c.dim = int(root.getInt("dimension", 1, 3));
    c.axisymmetric = root.getBool("axisymmetric", false);
    if (c.axisymmetric && c.dim != 2)
        root.fail("axisymmetric", fmt::format("true in a {}D case", c.dim),
                  "dimension: 2 (an axisymmetric case is 2D: x = r, y = z)");

    auto const bodies = root.sequence("bodies");
    if (bodies.empty())
        root.fail("bodies", "an empty list", "at least one body");
    for (auto const& b : bodies)
        c.bodies.push_back(parseBody(b, c.dim, c.directory, c.bodies));
    {
        int ul = 0;
        for (auto const& b : c.bodies)
            ul += b.model.formulation == Formulation::UpdatedLagrangian;
        if (ul != 0 && ul != int(c.bodies.size()))
            bodies.back().fail("formulation",
                               "a mix of total_lagrangian and updated_lagrangian bodies",
                               "one formulation for every body");
    }

    if (c.axisymmetric)
        for (std::size_t k = 0; k < bodies.size(); ++k)
            checkAxisymmetricBody(bodies[k], c.bodies[k]);

    std::string rampWhere;
    if (root.has("boundary_conditions"))
        for (auto const& n : root.sequence("boundary_conditions"))
            c.boundaries.push_back(parseBoundary(n, c.dim, c.bodies, c.rampTime, rampWhere));
    if (c.axisymmetric && root.has("boundary_conditions"))
    {
        auto const bcs = root.sequence("boundary_conditions");
        for (std::size_t k = 0; k < bcs.size(); ++k)
            if (c.boundaries[k].type == "symmetry_plane" && c.boundaries[k].axis == 0)
                bcs[k].fail("normal", "x in an axisymmetric case",
                            "y (the axis r = 0 is a mirror plane already: x = r, y = z)");
    }

    auto const time = root.child("time");
    time.allowOnly({"end_time", "cfl", "max_steps", "dt_floor"});
    c.endTime = time.getDouble("end_time", CaseNode::positive());
    c.cfl = time.getDouble("cfl", 0.3, {0.0, 1.0, true, false});
    c.maxSteps = time.getInt("max_steps", 1000000000L, 1, 1000000000000L);
    c.dtFloor = time.getDouble("dt_floor", 0.0, CaseNode::nonNegative());
    if (root.has("gravity"))
    {
        c.gravity = toPoint(root.getVector("gravity", c.dim));
        c.gravityWhere = root.child("gravity").where();
    }
    if (c.axisymmetric && c.gravity[0] != 0.0)
        root.fail("gravity", fmt::format("a radial component {} m/s^2 in an axisymmetric case", c.gravity[0]),
                  "[0, g_z] (a body force along r breaks the symmetry)");

    c.output.interval = c.endTime / 20.0;
    c.output.fields = {"velocity",  "displacement", "stress",         "pressure",
                       "von_mises", "density",      "plastic_strain", "damage"};
    if (auto o = root.optionalChild("output"))
    {
        o->allowOnly({"interval", "fields", "timeseries_interval", "plot"});
        c.output.interval = o->getDouble("interval", c.output.interval, CaseNode::positive());
        c.output.timeseriesInterval =
            o->getDouble("timeseries_interval", 0.0, CaseNode::nonNegative());
        c.output.plot = o->getBool("plot", true);
        if (o->has("fields"))
        {
            c.output.fields.clear();
            auto const names = outputFieldNames();
            for (auto const& f : o->sequence("fields"))
            {
                std::string const v = f.yaml().IsScalar() ? f.yaml().Scalar() : "";
                if (std::find(names.begin(), names.end(), v) == names.end())
                {
                    std::string const s = didYouMean(v, names);
                    f.failHere("found '" + v + "'" +
                               (s.empty() ? "" : " (did you mean '" + s + "'?)") +
                               ", expected one of: " + join(names));
                }
                if (std::find(c.output.fields.begin(), c.output.fields.end(), v) ==
                    c.output.fields.end())
                    c.output.fields.push_back(v);
            }
        }
    }
    if (auto k = root.optionalChild("checkpoint"))
    {
        k->allowOnly({"interval", "keep"});
        c.checkpoint.interval = k->getInt("interval", 0, 0, 1000000000000L);
        c.checkpoint.keep = int(k->getInt("keep", 2, 1, 1000));
    }
    if (root.has("probes"))
        for (auto const& n : root.sequence("probes"))
            c.probes.push_back(parseProbe(n, c.dim, c.probes));
    if (auto n = root.optionalChild("contact"))
    {
        c.contact = parseContact(*n, c.bodies);
        if (c.axisymmetric && c.contact.enabled)
            root.fail("contact", "contact between bodies in an axisymmetric case",
                      "no contact section (or enabled: false): the penalty contact is not verified per radian");
    }
    return c;
}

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

// Memory per particle and per reference pair: the arrays the solver allocates
// (Solver::allocatedBytes, which tlsph_perf prints), plus the host copies a run makes. On the host
// the step reads a stored kernel slope (tlsph/PairGradient.hpp): per pair 28 B (neighbour index
// 4 B, slope 8 B, hourglass weight 8 B, and the reverse-pair index 8 B while the setup cuts the
// pre-cracks); per particle about 840 B of solver arrays (measured: 1908 B at 53.6 pairs with
// hourglass control, 64,000 particles), the gid-ordered host copy each output frame and
// checkpoint makes of the particle fields (about 500 B) and the host-side ParticleBuilder
// (104 B). A GPU build recomputes the slope: 4 B per pair, 830 B per particle (1050 B measured at
// 53.6 pairs). Not counted: contact search lists, mirror particles, temporaries of the neighbour
// build and HDF5 buffers, so this is an estimate, not a bound.
constexpr double bytesPerParticleBase = 1450.0;
constexpr double bytesPerPair = 28.0;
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

double estimatedSolverBytes(double particles, double pairs)
{
    return particles * bytesPerParticleBase + pairs * bytesPerPair;
}

BodySize estimateBodySize(CaseBody const& b, int dim)
{
    BodySize s;
    s.pairsPerParticle = latticeNeighbours(dim, b.hFactor);
    s.bytesPerParticle = bytesPerParticleBase + bytesPerPair * s.pairsPerParticle;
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
        sizes.push_back(estimateBodySize(c.bodies[b], c.dim));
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

SolverSettings solverSettings(DynamicsCase const& c)
{
    SolverSettings s;
    s.dim = c.dim;
    s.axisymmetric = c.axisymmetric;
    s.cfl = c.cfl;
    s.dtFloor = c.dtFloor;
    s.rampTime = c.rampTime;
    for (int d = 0; d < 3; ++d)
        s.bodyForce[d] = c.gravity[d];
    if (c.contact.present && c.contact.enabled)
    {
        s.contact.all = c.contact.pairs.empty(); // no pairs listed: every pair of bodies
        s.contact.pairs = c.contact.pairs;
        s.contact.stiffnessScale = c.contact.penaltyFactor;
        s.contact.friction = c.contact.friction;
    }
    for (auto const& bc : c.boundaries)
        if (bc.type == "symmetry_plane")
            s.symmetryPlanes.push_back({bc.axis, bc.position});
    for (std::size_t b = 0; b < c.bodies.size(); ++b)
        for (auto pc : c.bodies[b].preCracks)
        {
            pc.body = int(b);
            s.preCracks.push_back(pc);
        }
    return s;
}

std::vector<BodyModel> bodyModels(DynamicsCase const& c)
{
    std::vector<BodyModel> m;
    for (auto const& b : c.bodies)
        m.push_back(b.model);
    return m;
}

bool ProbeSelection::holds(CaseProbe const& p, Point3 const& X, int b, GlobalId gid, int dim) const
{
    return p.atPoint ? gid == nearest : p.region.contains(X, b, dim);
}
} // namespace tlsph
