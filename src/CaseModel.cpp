#include "CaseModel.hpp"
#include "CaseAxes.hpp"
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
} // namespace tlsph
