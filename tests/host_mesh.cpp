// Triangle meshes as bodies: reading (STL ASCII / binary, OBJ), the checks of a usable surface,
// and the fill of the lattice inside it, against bodies whose particles are known exactly (a
// cube is the box shape's lattice), against analytic volumes (sphere, torus) and against the same
// mesh in other units. The meshes are written by scripts/make_meshes.py.
#include "CaseModel.hpp"
#include "CaseBuild.hpp"
#include "CaseRun.hpp"
#include "HostRunHelpers.hpp"
#include "MeshFill.hpp"
#include "MeshSelfIntersection.hpp"
#include "OutputHdf5.hpp"
#include "TriangleMesh.hpp"

#include <tlsph/Lattice.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace
{
std::string meshFile(std::string const& name)
{
    return std::string(TLSPH_SOURCE_DIR) + "/tests/data/meshes/" + name;
}

tlsph::TriangleMesh scaled(std::string const& name, double scale)
{
    auto m = tlsph::readTriangleMesh(meshFile(name));
    tlsph::MeshTransform t;
    t.scale = scale;
    tlsph::transformMesh(m, t);
    return m;
}

double const pi = 3.14159265358979323846;

TEST(Mesh, ACubeInEveryFormatIsTheBoxLattice)
{
    // The faces are split along diagonals that whole lattice lines lie on (y = z on the faces
    // x = 0 and x = 1): the case that needs the watertight tie rule.
    auto const box = tlsph::latticeBox(3, {0.0, 0.0, 0.0}, {0.01, 0.01, 0.01}, 0.001);
    ASSERT_EQ(box.size(), 1000u);
    for (std::string const f : {"cube.stl", "cube_binary.stl", "cube.obj", "cube.off", "cube.ply", "cube_le.ply",
                                "cube_be.ply"})
    {
        SCOPED_TRACE(f);
        auto const m = scaled(f, 0.01);
        EXPECT_EQ(m.vertices.size(), 8u); // welded: STL repeats each corner per facet
        EXPECT_EQ(m.triangles.size(), 12u);
        EXPECT_TRUE(tlsph::meshDefects(m).ok());
        EXPECT_NEAR(tlsph::meshVolume(m), 1.0e-6, 1e-18);
        auto const pts = tlsph::fillMesh(m, 0.001, 0.0, 1);
        ASSERT_EQ(pts.size(), box.size());
        for (std::size_t k = 0; k < pts.size(); ++k)
            for (int d = 0; d < 3; ++d)
                ASSERT_EQ(pts[k][d], box[k][d]);
    }
}

TEST(Mesh, ARotatedCubeKeepsItsVolumeAndParticleCount)
{
    // 30 degrees about z and 20 about x, shifted: no lattice line is aligned with an edge any
    // more; the count must still match the volume to the surface-layer error.
    auto m = tlsph::readTriangleMesh(meshFile("cube.stl"));
    tlsph::MeshTransform t;
    t.scale = 0.02;
    t.rotateDegrees = {20.0, 0.0, 30.0};
    t.translate = {0.1, -0.2, 0.3};
    tlsph::transformMesh(m, t);
    EXPECT_NEAR(tlsph::meshVolume(m), 8.0e-6, 8.0e-6 * 1e-12);
    double const dx = 0.001; // 20 particles along an edge
    auto const pts = tlsph::fillMesh(m, dx, 0.0, 1);
    double const v = double(pts.size()) * dx * dx * dx;
    std::printf("[mesh] rotated cube: %zu particles, N dx^3 / V = %.4f\n", pts.size(), v / 8.0e-6);
    EXPECT_NEAR(v / 8.0e-6, 1.0, 0.03); // surface layer ~ 6 faces x 20^2 x 1/2 point scatter
}

TEST(Mesh, ASphereMeshFillsTheSphereShapesLatticeInsideItsPolyhedron)
{
    double const R = 0.005, dx = R / 10.0;
    auto const m = scaled("sphere_m.stl", 1.0);
    EXPECT_TRUE(tlsph::meshDefects(m).ok());
    double const vMesh = tlsph::meshVolume(m), vSphere = 4.0 / 3.0 * pi * R * R * R;
    EXPECT_GT(vMesh, 0.975 * vSphere); // 512 triangles inscribed in the sphere: 0.977
    EXPECT_LT(vMesh, vSphere);
    auto const pts = tlsph::fillMesh(m, dx, 0.0, 1);
    // The sphere shape: the same lattice (the mesh's bounding box is the sphere's, to float
    // precision), cut by the radius.
    std::size_t inSphere = 0, outside = 0;
    for (auto const& p : tlsph::latticeBox(3, {-R, -R, -R}, {R, R, R}, dx))
        inSphere += p[0] * p[0] + p[1] * p[1] + p[2] * p[2] <= R * R;
    for (auto const& p : pts)
        outside += p[0] * p[0] + p[1] * p[1] + p[2] * p[2] > R * R * (1.0 + 1e-6);
    EXPECT_EQ(outside, 0u) << "a particle of the inscribed polyhedron lies outside the sphere";
    std::printf("[mesh] sphere R/dx = 10: mesh %zu, sphere shape %zu particles; N dx^3 / V_mesh = %.4f\n",
                pts.size(), inSphere, double(pts.size()) * dx * dx * dx / vMesh);
    EXPECT_LE(pts.size(), inSphere);
    // The count ratio follows the volume ratio to the surface layer's scatter (R / dx = 10).
    EXPECT_NEAR(double(pts.size()) / double(inSphere), vMesh / vSphere, 0.03);
    EXPECT_NEAR(double(pts.size()) * dx * dx * dx / vMesh, 1.0, 0.03);
}

TEST(Mesh, AMeshInMillimetresScaledToMetresEqualsTheMeshInMetres)
{
    double const dx = 0.0005;
    auto const a = tlsph::fillMesh(scaled("sphere_m.stl", 1.0), dx, 0.0, 1);
    auto const b = tlsph::fillMesh(scaled("sphere_mm.stl", 0.001), dx, 0.0, 1);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t k = 0; k < a.size(); ++k)
        for (int d = 0; d < 3; ++d)
            ASSERT_NEAR(a[k][d], b[k][d], 1e-6 * dx); // float32 vertices in both files
}

TEST(Mesh, ATorusHasItsVolumeAndItsHole)
{
    // Non-convex, genus 1: R = 2, r = 0.75 (scaled to cm), V = 2 pi^2 R r^2.
    double const s = 0.01, R = 2.0 * s, r = 0.75 * s, dx = r / 8.0;
    auto const m = scaled("torus.obj", s);
    EXPECT_TRUE(tlsph::meshDefects(m).ok()) << tlsph::meshDefects(m).describe();
    double const vExact = 2.0 * pi * pi * R * r * r, vMesh = tlsph::meshVolume(m);
    // The facets are inscribed: the tube's 15-gon has (15 / 2 pi) sin(2 pi / 15) of the circle's
    // area, the ring's 30-gon (30 / 2 pi) sin(2 pi / 30) of the circle's length (0.96393).
    double const inscribed = (15.0 / (2.0 * pi)) * std::sin(2.0 * pi / 15.0) * (30.0 / (2.0 * pi)) *
                             std::sin(2.0 * pi / 30.0);
    EXPECT_NEAR(vMesh / vExact, inscribed, 1e-6);
    auto const pts = tlsph::fillMesh(m, dx, 0.0, 1);
    double const v = double(pts.size()) * dx * dx * dx;
    std::printf("[mesh] torus: %zu particles, N dx^3 / V_mesh = %.4f, V_mesh / V_exact = %.4f\n",
                pts.size(), v / vMesh, vMesh / vExact);
    EXPECT_NEAR(v / vMesh, 1.0, 0.03);
    for (auto const& p : pts)
    {
        double const rho = std::sqrt(p[0] * p[0] + p[1] * p[1]);
        ASSERT_GT(rho, R - r - dx) << "a particle in the hole";
        ASSERT_LT(std::hypot(rho - R, p[2]), r + dx) << "a particle outside the tube";
    }
}

TEST(Mesh, BadMeshesAreNamedWithTheirDefect)
{
    auto const open = tlsph::meshDefects(tlsph::readTriangleMesh(meshFile("bad_open_box.stl")));
    EXPECT_EQ(open.openEdges, 4); // the missing face's four sides
    EXPECT_NE(open.describe().find("4 open edge(s), the first at ("), std::string::npos) << open.describe();
    auto const flipped = tlsph::meshDefects(tlsph::readTriangleMesh(meshFile("bad_flipped_triangle.stl")));
    EXPECT_EQ(flipped.misorientedEdges, 3); // the turned triangle's three edges
    EXPECT_EQ(flipped.openEdges, 0);
    auto const flat = tlsph::readTriangleMesh(meshFile("bad_flat.stl"));
    EXPECT_TRUE(tlsph::meshDefects(flat).ok()); // closed and consistent ...
    EXPECT_EQ(tlsph::meshVolume(flat), 0.0);    // ... but no volume
    EXPECT_THROW(tlsph::readTriangleMesh(meshFile("bad_not_a_mesh.stl")), std::runtime_error);
    EXPECT_THROW(tlsph::readTriangleMesh(meshFile("no_such_file.stl")), std::runtime_error);
}

// Two overlapping cubes in one file, [0,1]^3 and [0.5,1.5]x[0.3,1.3]x[0.2,1.2]: each closed and
// consistently oriented, so every edge check passes. Where they cross, the point lies on a face of
// each cube; the surfaces that do not cross themselves (cube, sphere, torus, the Taylor bar's
// 64-gon of long slivers) have no crossing.
TEST(Mesh, OverlappingPartsInOneFileAreFoundWhereTheirFacesCross)
{
    auto const m = tlsph::readTriangleMesh(meshFile("bad_self_intersecting.stl"));
    ASSERT_TRUE(tlsph::meshDefects(m).ok());
    EXPECT_NEAR(tlsph::meshVolume(m), 2.0, 1e-12); // the parity fill would leave the overlap a hole
    auto const x = tlsph::meshSelfIntersection(m);
    ASSERT_FALSE(x.tooCostly);
    EXPECT_GT(x.crossingPairs, 0);
    auto onFace = [](std::array<double, 3> const& p, std::array<double, 3> const& lo,
                     std::array<double, 3> const& hi)
    {
        bool inside = true, onPlane = false;
        for (int d = 0; d < 3; ++d)
        {
            inside = inside && p[d] > lo[d] - 1e-12 && p[d] < hi[d] + 1e-12;
            onPlane = onPlane || std::fabs(p[d] - lo[d]) < 1e-12 || std::fabs(p[d] - hi[d]) < 1e-12;
        }
        return inside && onPlane;
    };
    EXPECT_TRUE(onFace(x.first, {0.0, 0.0, 0.0}, {1.0, 1.0, 1.0}));
    EXPECT_TRUE(onFace(x.first, {0.5, 0.3, 0.2}, {1.5, 1.3, 1.2}));

    // The same cubes apart (the second moved 1 to +x beyond the first's far face): no crossing.
    auto apart = m;
    for (std::size_t v = 8; v < apart.vertices.size(); ++v)
        apart.vertices[v][0] += 1.0;
    EXPECT_EQ(tlsph::meshSelfIntersection(apart).crossingPairs, 0);

    for (std::string const f : {"cube.stl", "sphere_m.stl", "torus.obj"})
    {
        SCOPED_TRACE(f);
        auto const clean = tlsph::meshSelfIntersection(tlsph::readTriangleMesh(meshFile(f)));
        EXPECT_FALSE(clean.tooCostly);
        EXPECT_EQ(clean.crossingPairs, 0);
    }
    auto const bar = tlsph::meshSelfIntersection(tlsph::readTriangleMesh(
        std::string(TLSPH_SOURCE_DIR) + "/cases/taylor_bar/taylor_bar_cylinder_mm.stl"));
    EXPECT_EQ(bar.crossingPairs, 0);
    // A work budget below what any grid needs: refused as too costly, never half checked.
    EXPECT_TRUE(tlsph::meshSelfIntersection(m, 10.0).tooCostly);
}

// The Taylor bar from its STL (cases/taylor_bar/taylor_bar_mesh.yaml) against the same bar as
// `shape: cylinder` (taylor_bar_coarse.yaml): the same particles (the 64-gon is inscribed, and
// at 12 particles across no lattice point falls between it and the circle) and, run for 1 us
// (22 steps), the same energies and momentum.
TEST(Mesh, TheTaylorBarFromItsStlEqualsTheCylinderShape)
{
    namespace fs = std::filesystem;
    std::string const dir = std::string(TLSPH_SOURCE_DIR) + "/cases/taylor_bar/";
    auto const out = fs::path(TLSPH_BINARY_DIR) / "test-output" / "host_mesh";
    fs::create_directories(out);
    std::vector<std::vector<double>> last;
    int momentumZ = -1; // its column in timeseries.csv
    std::vector<std::vector<std::array<double, 3>>> particles;
    for (std::string const name : {"taylor_bar_mesh", "taylor_bar_coarse"})
    {
        std::ifstream in(dir + name + ".yaml");
        std::stringstream ss;
        ss << in.rdbuf();
        std::string text = ss.str();
        text.replace(text.find("end_time: 8.0e-5"), 16, "end_time: 1.0e-6");
        auto const mesh = text.find("file: taylor_bar_cylinder_mm.stl");
        if (mesh != std::string::npos)
            text.replace(mesh, 32, "file: " + dir + "taylor_bar_cylinder_mm.stl");
        std::string const file = (out / (name + ".yaml")).string();
        std::ofstream(file) << text;
        auto const c = tlsph::parseDynamicsCase(tlsph::CaseNode::load(file));
        auto const pb = tlsph::buildParticles(c);
        particles.push_back(pb.X);
        std::ostringstream log;
        tlsph::RunOptions o;
        o.output = (out / name).string();
        o.overwrite = true;
        o.plot = false;
        o.progress = false;
        o.log = &log;
        auto const s = tlsph::runDynamicsCase(tlsph::CaseNode::load(file), o);
        ASSERT_EQ(s.status, "finished") << s.message;
        std::ifstream ts(o.output + "/timeseries.csv");
        std::string header, line, previous;
        std::getline(ts, header);
        std::stringstream hs(header);
        int column = 0;
        for (std::string name; std::getline(hs, name, ','); ++column)
            if (name == "momentum_z")
                momentumZ = column;
        while (std::getline(ts, line))
            previous = line;
        std::vector<double> row;
        std::stringstream rs(previous);
        for (std::string cell; std::getline(rs, cell, ',');)
            row.push_back(std::stod(cell));
        last.push_back(row);
    }
    ASSERT_EQ(particles[0].size(), particles[1].size());
    ASSERT_GT(particles[0].size(), 4000u);
    for (std::size_t k = 0; k < particles[0].size(); ++k)
        for (int d = 0; d < 3; ++d)
            ASSERT_NEAR(particles[0][k][d], particles[1][k][d], 1e-9); // float32 STL vertices
    // Columns: step, time, dt, kinetic, internal, ..., momentum_z (found by its name).
    ASSERT_GT(momentumZ, 4);
    EXPECT_EQ(last[0][0], last[1][0]);
    EXPECT_NEAR(last[0][3] / last[1][3], 1.0, 1e-6) << "kinetic energy";
    EXPECT_NEAR(last[0][4] / last[1][4], 1.0, 1e-5) << "internal energy";
    EXPECT_NEAR(last[0][momentumZ] / last[1][momentumZ], 1.0, 1e-6) << "momentum z";
    EXPECT_LT(last[0][momentumZ], 0.0); // still moving towards the wall, slowed: |p| < m v0
}

// `tlsph check --write-particles`: the initial particles as a run's first frame, and the picture.
TEST(Mesh, CheckWritesTheInitialParticlesBeforeAnyRun)
{
    namespace fs = std::filesystem;
    auto const dir = fs::path(TLSPH_BINARY_DIR) / "test-output" / "host_mesh" / "particles";
    fs::remove_all(dir);
    std::string const log = dir.string() + ".log";
    std::string const cmd = std::string(TLSPH_EXE) + " check " + TLSPH_SOURCE_DIR +
                            "/cases/taylor_bar/taylor_bar_mesh.yaml --write-particles " + dir.string() +
                            " > " + log + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << tlsph::test::slurp(log);
    auto const text = tlsph::test::slurp(log);
    EXPECT_NE(text.find("mesh of 4480 particles"), std::string::npos) << text;
    auto f = tlsph::Hdf5File::openReadOnly((dir / "particles_000000000.h5").string());
    EXPECT_EQ(f.dims("x"), (std::vector<std::size_t>{4480, 3}));
    EXPECT_EQ(f.longAttribute("step"), 0);
    EXPECT_TRUE(fs::exists(dir / "particles.xdmf"));
    EXPECT_TRUE(fs::exists(dir / "particles.png")) << text; // python3 + matplotlib + h5py
    // A folder that is not empty is not written into.
    EXPECT_NE(std::system(cmd.c_str()), 0);
}
} // namespace
