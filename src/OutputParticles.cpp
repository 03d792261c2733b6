#include "OutputParticles.hpp"

#include "AtomicFile.hpp"
#include "OutputHdf5.hpp"

#include <tlsph/SmallMatrix.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace tlsph
{
namespace fs = std::filesystem;

namespace
{
struct FieldShape
{
    int components; // 1, 3 or 9
    bool integer;
};

FieldShape shapeOf(std::string const& f)
{
    if (f == "velocity" || f == "displacement" || f == "acceleration" || f == "reference_position")
        return {3, false};
    if (f == "stress" || f == "pk1_stress" || f == "deformation_gradient")
        return {9, false};
    if (f == "failed" || f == "constraint")
        return {1, true};
    return {1, false};
}

std::vector<double> vec3(HostParticles::V::Vector const& v, std::size_t n)
{
    return std::vector<double>(v.data(), v.data() + 3 * n);
}
std::vector<double> tensor(HostParticles::V::Tensor const& v, std::size_t n)
{
    return std::vector<double>(v.data(), v.data() + 9 * n);
}
std::vector<double> scalar(HostParticles::V::Scalar const& v, std::size_t n)
{
    return std::vector<double>(v.data(), v.data() + n);
}

void writeField(Hdf5File& f, HostParticles const& p, Rows rows, std::string const& name)
{
    std::size_t const n = std::size_t(p.numOwned);
    auto const s = shapeOf(name);
    std::vector<std::size_t> const row =
        s.components == 1 ? std::vector<std::size_t>{} : std::vector<std::size_t>{std::size_t(s.components)};
    if (s.integer)
    {
        auto const& v = name == "failed" ? p.failed : p.constraint;
        f.writeRows(name, v.data(), rows, row);
        return;
    }
    std::vector<double> data;
    if (name == "velocity")
        data = vec3(p.v, n);
    else if (name == "displacement")
        data = vec3(p.u, n);
    else if (name == "acceleration")
        data = vec3(p.a, n);
    else if (name == "reference_position")
        data = vec3(p.X, n);
    else if (name == "stress")
        data = tensor(p.sigma, n);
    else if (name == "pk1_stress")
        data = tensor(p.P, n);
    else if (name == "deformation_gradient")
        data = tensor(p.F, n);
    else if (name == "density")
        data = scalar(p.rho, n);
    else if (name == "specific_energy")
        data = scalar(p.energy, n);
    else if (name == "plastic_strain")
        data = scalar(p.epsP, n);
    else if (name == "plastic_strain_rate")
        data = scalar(p.epsPRate, n);
    else if (name == "temperature")
        data = scalar(p.temperature, n);
    else if (name == "damage")
        data = scalar(p.damage, n);
    else if (name == "pair_damage")
        data = scalar(p.pairDamage, n);
    else if (name == "mass")
        data = scalar(p.mass, n);
    else if (name == "smoothing_length")
        data = scalar(p.h, n);
    else if (name == "pressure" || name == "von_mises")
    {
        data.resize(n);
        for (std::size_t i = 0; i < n; ++i)
        {
            Mat3 const s = loadTensor(p.sigma, int(i));
            double const pr = -(s(0, 0) + s(1, 1) + s(2, 2)) / 3.0;
            if (name == "pressure")
                data[i] = pr;
            else
            {
                Mat3 const d = deviator(s);
                data[i] = std::sqrt(1.5 * ddot(d, d));
            }
        }
    }
    else
        throw std::runtime_error("unknown output field '" + name + "'");
    f.writeRows(name, data.data(), rows, row);
}
} // namespace

ParticleOutput::ParticleOutput(OutputManifest& manifest, std::vector<std::string> fields)
    : manifest_(manifest), dir_(manifest.folder()), fields_(std::move(fields))
{
}

void ParticleOutput::write(HostParticles const& p, long step, double time)
{
    write(p, Rows::all(std::size_t(p.numOwned)), step, time, RunRanks(true));
}

void ParticleOutput::write(HostParticles const& block, Rows rows, long step, double time, RunRanks const& ranks)
{
    std::string const name = fmt::format("particles_{:09d}.h5", step);
    std::string const path = (fs::path(dir_) / name).string();
    numParticles_ = long(rows.total);
    // Written under a temporary name and renamed when complete: a frame with its final name is
    // always whole, whatever stopped the write.
    std::string error;
    try
    {
        auto f = Hdf5File::create(path + ".tmp", ranks.fileComm());
        f.attribute("time", time);
        f.attribute("step", step);
        f.attribute("dimension", long(block.dim));
        f.attribute("layout", std::string("rows in global-id order"));
        f.writeRows("gid", block.gid.data(), rows);
        f.writeRows("body", block.body.data(), rows);
        f.writeRows("x", block.x.data(), rows, {3});
        for (auto const& field : fields_)
            writeField(f, block, rows, field);
        f.close();
    }
    catch (std::exception const& e)
    {
        error = e.what();
    }
    error = ranks.firstError(error);
    if (!error.empty())
    {
        if (ranks.root())
        {
            std::error_code ignored;
            fs::remove(path + ".tmp", ignored);
        }
        throw IoError("could not write particle frame '" + path + "': " + error);
    }
    if (ranks.root())
        try
        {
            commitFile(path + ".tmp", path);
            manifest_.add(name);
            frames_.push_back({step, time, name});
            writeIndex();
            manifest_.add("particles.xdmf");
        }
        catch (std::exception const& e)
        {
            error = e.what();
        }
    error = ranks.firstError(error);
    if (!error.empty())
        throw IoError(error);
}

void ParticleOutput::adoptExisting(long step)
{
    frames_.clear();
    std::error_code ignored;
    for (auto const& e : fs::directory_iterator(dir_))
    {
        std::string const n = e.path().filename().string();
        if (stepInName(n, "particles_", ".h5.tmp") >= 0)
            fs::remove(e.path(), ignored); // a write of tlsph's that was interrupted
    }
    std::vector<std::string> names;
    for (auto const& n : manifest_.names())
        if (stepInName(n, "particles_", ".h5") >= 0)
            names.push_back(n);
    std::sort(names.begin(), names.end());
    std::vector<std::string> later; // written after the checkpoint (or damaged): the rerun writes them again
    for (auto const& n : names)
    {
        std::string const path = (fs::path(dir_) / n).string();
        long s = -1;
        double t = 0.0;
        try
        {
            auto f = Hdf5File::openReadOnly(path);
            s = f.longAttribute("step");
            t = f.doubleAttribute("time");
            numParticles_ = long(f.dims("x")[0]);
        }
        catch (std::exception const&)
        {
            s = -1;
        }
        if (s >= 0 && s <= step)
            frames_.push_back({s, t, n});
        else
            later.push_back(n);
    }
    manifest_.remove(later);
    writeIndex();
}

void ParticleOutput::writeIndex() const
{
    std::ostringstream x;
    {
        x << "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf "
             "Version=\"2.0\">\n"
          << " <Domain>\n  <Grid Name=\"particles\" GridType=\"Collection\" "
             "CollectionType=\"Temporal\">\n";
        long const n = numParticles_;
        auto item = [&](std::string const& file, std::string const& set, std::string const& dims,
                        bool integer, int precision)
        {
            return fmt::format("<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" "
                               "Format=\"HDF\">{}:/{}</DataItem>",
                               dims, integer ? "Int" : "Float", precision, file, set);
        };
        for (auto const& fr : frames_)
        {
            x << fmt::format("   <Grid Name=\"step_{}\" GridType=\"Uniform\">\n", fr.step)
              << fmt::format("    <Time Value=\"{:.17g}\"/>\n", fr.time)
              << fmt::format("    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\" "
                             "NodesPerElement=\"1\"/>\n",
                             n)
              << "    <Geometry GeometryType=\"XYZ\">\n     "
              << item(fr.file, "x", fmt::format("{} 3", n), false, 8) << "\n    </Geometry>\n";
            auto attribute = [&](std::string const& name, int comps, bool integer, int precision)
            {
                std::string const type = comps == 1 ? "Scalar" : comps == 3 ? "Vector" : "Tensor";
                std::string const dims =
                    comps == 1 ? std::to_string(n) : fmt::format("{} {}", n, comps);
                x << fmt::format(
                         "    <Attribute Name=\"{}\" AttributeType=\"{}\" Center=\"Node\">\n     ",
                         name, type)
                  << item(fr.file, name, dims, integer, precision) << "\n    </Attribute>\n";
            };
            attribute("gid", 1, true, 8);
            attribute("body", 1, true, 4);
            for (auto const& f : fields_)
            {
                auto const s = shapeOf(f);
                attribute(f, s.components, s.integer, s.integer ? 4 : 8);
            }
            x << "   </Grid>\n";
        }
        x << "  </Grid>\n </Domain>\n</Xdmf>\n";
    }
    writeFileAtomically((fs::path(dir_) / "particles.xdmf").string(), x.str());
}
} // namespace tlsph
