#include "GradientStudy.hpp"

#include <tlsph/CorrectedGradient.hpp>
#include <tlsph/FieldGradient.hpp>

#include <fmt/format.h>

#include <fstream>
#include <map>

namespace tlsph
{
GradientStudyResult runGradientStudy(CaseNode const& root)
{
    root.allowOnly({"problem", "description", "particles", "kernel", "fields", "report"});
    auto const particles = root.child("particles");
    particles.allowOnly({"spacing", "count", "volume"});
    double const dx = particles.getDouble("spacing", CaseNode::positive());
    long const n = particles.getInt("count", 6, 100000);
    double const volume = particles.getDouble("volume", dx, CaseNode::positive());
    auto const kernelNode = root.child("kernel");
    kernelNode.allowOnly({"type", "h_factor"});
    KernelType kernel;
    try
    {
        kernel = parseKernelType(kernelNode.getString("type", "cubic_spline"));
    }
    catch (std::invalid_argument const& e)
    {
        kernelNode.fail("type", "'" + kernelNode.getString("type") + "'", "cubic_spline, wendland_c2 or wendland_c4");
    }
    double const hFactor = kernelNode.getDouble("h_factor", 1.2, CaseNode::between(0.5, 3.0));
    auto const fields = root.child("fields");
    fields.allowOnly({"linear", "constant"});
    auto const lin = fields.child("linear");
    lin.allowOnly({"value_at_origin", "slope"});
    double const v0 = lin.getDouble("value_at_origin");
    double const slope = lin.getDouble("slope");
    double const constant = fields.getDouble("constant");
    long report = 3;
    if (auto r = root.optionalChild("report"))
    {
        r->allowOnly({"particles"});
        report = r->getInt("particles", 3, 1, n);
    }

    using Space = Kokkos::DefaultHostExecutionSpace;
    using Mem = Space::memory_space;
    Space space;
    typename Views<Mem>::Vector x("tlsph::GradientStudy::x", n);
    Kokkos::View<double*, Mem> V("tlsph::GradientStudy::V", n), h("tlsph::GradientStudy::h", n),
        radius("tlsph::GradientStudy::radius", n), fLin("tlsph::GradientStudy::linear", n),
        fConst("tlsph::GradientStudy::constant", n);
    for (long i = 0; i < n; ++i)
    {
        x(i, 0) = i * dx;
        V(i) = volume;
        h(i) = hFactor * dx;
        radius(i) = 2.0 * hFactor * dx;
        fLin(i) = v0 + slope * x(i, 0);
        fConst(i) = constant;
    }
    SearchOptions so;
    so.dim = 1;
    auto const list = buildNeighborList(space, x, radius, Kokkos::View<int*, Mem>(), n, n, so);

    GradientStudyResult result;
    result.exactLinearSlope = slope;
    std::map<std::string, Correction> const methods = {
        {"A", Correction::MixedEulerian}, {"B", Correction::TotalLagrangian}, {"C", Correction::None}};
    for (auto const& [name, corr] : methods)
    {
        GradientOptions opt;
        opt.dim = 1;
        opt.kernel = kernel;
        opt.correction = corr;
        auto const cg = computeCorrectedGradient(space, list, x, V, h, opt);
        for (int i = 0; i < report; ++i)
            for (PairIndex p = list.offsets(i); p < list.offsets(i + 1); ++p)
                result.pairs.push_back({name, i + 1, list.indices(p) + 1, cg.g(p, 0)});
        for (auto const& [field, values] : {std::pair{"linear", fLin}, std::pair{"constant", fConst}})
            for (auto form : {GradientForm::Plain, GradientForm::Difference})
            {
                auto const grad = scalarGradient(space, list, cg, V, values, form);
                for (int i = 0; i < report; ++i)
                    result.gradients.push_back({name, field, form == GradientForm::Plain ? "plain" : "difference",
                                                i + 1, grad(i, 0)});
            }
    }
    return result;
}

void writeGradientStudy(GradientStudyResult const& r, std::string const& directory)
{
    std::ofstream pairs(directory + "/pairs.csv");
    pairs << "method,particle,neighbour,value\n";
    for (auto const& p : r.pairs)
        pairs << fmt::format("{},{},{},{:.10g}\n", p.method, p.particle, p.neighbour, p.value);
    std::ofstream grads(directory + "/gradients.csv");
    grads << "method,field,form,particle,value\n";
    for (auto const& g : r.gradients)
        grads << fmt::format("{},{},{},{},{:.10g}\n", g.method, g.field, g.form, g.particle, g.value);
    if (!pairs || !grads)
        throw std::runtime_error("could not write pairs.csv / gradients.csv in " + directory);
}

std::string formatGradientStudy(GradientStudyResult const& r)
{
    std::string out = "Kernel-derivative values g_IJ (x-component), paper Tables 2-4\n";
    out += fmt::format("{:>6} {:>3} {:>3} {:>14}\n", "method", "I", "J", "g_IJ");
    for (auto const& p : r.pairs)
        out += fmt::format("{:>6} {:>3} {:>3} {:>14.4f}\n", p.method, p.particle, p.neighbour, p.value);
    out += fmt::format("\nGradient approximations (exact: linear {}, constant 0)\n", r.exactLinearSlope);
    out += fmt::format("{:>6} {:>9} {:>11} {:>3} {:>14}\n", "method", "field", "form", "I", "dv/dx");
    for (auto const& g : r.gradients)
        out += fmt::format("{:>6} {:>9} {:>11} {:>3} {:>14.6f}\n", g.method, g.field, g.form, g.particle, g.value);
    return out;
}
} // namespace tlsph
