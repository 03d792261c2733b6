#pragma once
// Symmetry planes by mirror ghosts. Every owned particle closer to a symmetry plane than the
// largest kernel radius gets a ghost at its mirror image, appended after the owned particles
// (ParticleSet::numGhost); a particle near two or three perpendicular planes also gets the
// images across each pair / all three (the corner images). Ghosts carry their source's mass,
// volume, smoothing length, body and history, with vectors and tensors reflected:
//   position x' = c + R (x - c), velocity v' = R v, tensors T' = R T R,
// R = diag(+-1) flipping the axes of the planes crossed. Kernel sums near the plane are then
// those of the whole symmetric body, so a plane behaves as a frictionless rigid wall without the
// one-sided support (and the surface-like stress state) of a plain normal-velocity constraint.
// Ghosts are never integrated: the solver refreshes them from their sources after every drift
// (positions, displacements, velocities) and every stress update (F, P, failure). The fields no
// kernel reads on a ghost (Cauchy stress, density, history) keep their initial copies.
//
// One plane per axis is supported per particle: a particle within a kernel radius of two
// parallel planes (a body thinner than two radii between them) is an error.
#include <tlsph/ParticleSet.hpp>
#include <tlsph/SolverSettings.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace tlsph
{

template <class MemorySpace>
struct MirrorGhosts
{
    // The particles before the ghosts, which are their sources: the owned ones (and, on many
    // ranks, the halo: tlsph/RankParticles.hpp); ghost k is particle numSources + k.
    int numSources = 0;
    int numGhost = 0;
    Kokkos::View<int*, MemorySpace> source;        // particle each ghost mirrors
    Kokkos::View<int*, MemorySpace> reflection;    // bit a set: reflected across the axis-a plane
    NativeView<double* [3], MemorySpace> centre; // a point on each crossed plane (per axis)
    // ghostOf(i, m): local index of source particle i's ghost with reflection m (1..7), or -1.
    NativeView<int* [8], MemorySpace> ghostOf;

    bool empty() const { return numGhost == 0; }
};

namespace Impl
{
KOKKOS_INLINE_FUNCTION double mirrorSign(int reflection, int axis)
{
    return (reflection >> axis) & 1 ? -1.0 : 1.0;
}

// Component `axis` of the image of a point with that component xa: reflected across the plane
// through `centre` when the reflection crosses it.
KOKKOS_INLINE_FUNCTION double mirrorCoordinate(int reflection, int axis, double centre, double xa)
{
    return (reflection >> axis) & 1 ? 2.0 * centre - xa : xa;
}
} // namespace Impl

// Finds the ghosts of `planes` for the owned particles of p (reference positions X, kernel
// radius `range` = the largest neighbour radius) and returns the set with them appended,
// their fields filled from their sources. `ghosts` receives the map. Throws
// std::invalid_argument for a particle on or behind a plane, or near two parallel planes.
template <class MemorySpace>
ParticleSet<MemorySpace> addMirrorGhosts(ParticleSet<MemorySpace> const& p,
                                         std::vector<SymmetryPlane> const& planes, double range,
                                         MirrorGhosts<MemorySpace>& ghosts);

// Mirrors the source rows of a position view (numSources + numGhost rows) into its ghost rows.
template <class MemorySpace, class PositionView>
void refreshGhostPositions(MirrorGhosts<MemorySpace> const& ghosts, PositionView const& x)
{
    if (ghosts.empty())
        return;
    using exec = typename MemorySpace::execution_space;
    int const n = ghosts.numSources;
    auto source = ghosts.source;
    auto refl = ghosts.reflection;
    auto centre = ghosts.centre;
    Kokkos::parallel_for(
        "tlsph::MirrorGhosts::refreshPositions", Kokkos::RangePolicy<exec>(0, ghosts.numGhost),
        KOKKOS_LAMBDA(int k) {
            int const s = source(k), g = n + k, m = refl(k);
            for (int a = 0; a < 3; ++a)
                x(g, a) = Impl::mirrorCoordinate(m, a, centre(k, a), x(s, a));
        });
}

// Copies positions, displacements and velocities of the sources into the ghosts.
template <class MemorySpace>
void refreshGhostMotion(MirrorGhosts<MemorySpace> const& ghosts, ParticleSet<MemorySpace> const& p)
{
    if (ghosts.empty())
        return;
    using exec = typename MemorySpace::execution_space;
    int const n = ghosts.numSources;
    auto source = ghosts.source;
    auto refl = ghosts.reflection;
    auto centre = ghosts.centre;
    auto x = p.x;
    auto u = p.u;
    auto v = p.v;
    Kokkos::parallel_for(
        "tlsph::MirrorGhosts::refreshMotion", Kokkos::RangePolicy<exec>(0, ghosts.numGhost),
        KOKKOS_LAMBDA(int k) {
            int const s = source(k), g = n + k, m = refl(k);
            for (int a = 0; a < 3; ++a)
            {
                double const r = Impl::mirrorSign(m, a);
                x(g, a) = Impl::mirrorCoordinate(m, a, centre(k, a), x(s, a));
                u(g, a) = r * u(s, a);
                v(g, a) = r * v(s, a);
            }
        });
}

// Copies what the neighbour loops read of a ghost after a stress update: the deformation
// gradient (hourglass control), the first Piola-Kirchhoff stress (force) and the failure flag
// (pair breaking). Cauchy stress, density and history are never read on ghosts, so they are not
// copied every step.
template <class MemorySpace>
void refreshGhostStress(MirrorGhosts<MemorySpace> const& ghosts, ParticleSet<MemorySpace> const& p)
{
    if (ghosts.empty())
        return;
    using exec = typename MemorySpace::execution_space;
    int const n = ghosts.numSources;
    auto source = ghosts.source;
    auto refl = ghosts.reflection;
    auto F = p.F;
    auto P = p.P;
    auto failed = p.failed;
    Kokkos::parallel_for(
        "tlsph::MirrorGhosts::refreshStress", Kokkos::RangePolicy<exec>(0, ghosts.numGhost),
        KOKKOS_LAMBDA(int k) {
            int const s = source(k), g = n + k, m = refl(k);
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b)
                {
                    double const r = Impl::mirrorSign(m, a) * Impl::mirrorSign(m, b);
                    F(g, a, b) = r * F(s, a, b);
                    P(g, a, b) = r * P(s, a, b);
                }
            failed(g) = failed(s);
        });
}

// Mirrors a tensor field (T' = R T R) and a vector field (v' = R v) of the sources into their
// ghost rows: what the factored force reads of a ghost (tlsph/PairGradient.hpp). `oddPlanes`
// (bit a: the plane normal to axis a) names planes across which both fields also change sign:
// the axis of an axisymmetric body, across which they carry the radius as a factor
// (tlsph/step/Axisymmetric.hpp).
template <class MemorySpace, class TensorView, class VectorView>
void refreshGhostTensorVector(MirrorGhosts<MemorySpace> const& ghosts, TensorView const& T, VectorView const& v,
                              int oddPlanes = 0)
{
    if (ghosts.empty())
        return;
    using exec = typename MemorySpace::execution_space;
    int const n = ghosts.numSources;
    auto source = ghosts.source;
    auto refl = ghosts.reflection;
    bool const withV = v.extent(0) > 0; // an empty v (no Shepard term's r) is skipped
    Kokkos::parallel_for(
        "tlsph::MirrorGhosts::refreshTensorVector", Kokkos::RangePolicy<exec>(0, ghosts.numGhost),
        KOKKOS_LAMBDA(int k) {
            int const s = source(k), g = n + k, m = refl(k);
            double const odd = (m & oddPlanes) ? -1.0 : 1.0;
            for (int a = 0; a < 3; ++a)
            {
                if (withV)
                    v(g, a) = odd * Impl::mirrorSign(m, a) * v(s, a);
                for (int b = 0; b < 3; ++b)
                    T(g, a, b) = odd * Impl::mirrorSign(m, a) * Impl::mirrorSign(m, b) * T(s, a, b);
            }
        });
}

// Copies the per-row correction of the sources into their ghost rows, reflected: the Shepard
// sum S, its gradient R grad S and the correction matrix R B R. (A ghost's row is that of its
// source seen in the mirror: the gradients g_JI of pairs with a ghost J are evaluated from it.)
template <class MemorySpace, class ScalarView, class VectorView, class TensorView>
void refreshGhostCorrection(MirrorGhosts<MemorySpace> const& ghosts, ScalarView const& S,
                            VectorView const& gS, TensorView const& B)
{
    if (ghosts.empty())
        return;
    using exec = typename MemorySpace::execution_space;
    int const n = ghosts.numSources;
    auto source = ghosts.source;
    auto refl = ghosts.reflection;
    Kokkos::parallel_for(
        "tlsph::MirrorGhosts::refreshCorrection", Kokkos::RangePolicy<exec>(0, ghosts.numGhost),
        KOKKOS_LAMBDA(int k) {
            int const s = source(k), g = n + k, m = refl(k);
            S(g) = S(s);
            for (int a = 0; a < 3; ++a)
            {
                gS(g, a) = Impl::mirrorSign(m, a) * gS(s, a);
                for (int b = 0; b < 3; ++b)
                    B(g, a, b) = Impl::mirrorSign(m, a) * Impl::mirrorSign(m, b) * B(s, a, b);
            }
        });
}

// The key of every particle as a row's neighbour: 8 global id + its reflection (0 for a particle
// that is not a mirror ghost), the order of each reference row (the same sums on any number of
// ranks) and the contact's candidates.
template <class MemorySpace>
Kokkos::View<long long*, MemorySpace> mirrorRowKeys(ParticleSet<MemorySpace> const& p,
                                                    MirrorGhosts<MemorySpace> const& ghosts)
{
    using exec = typename MemorySpace::execution_space;
    Kokkos::View<long long*, MemorySpace> key(Kokkos::ViewAllocateWithoutInitializing("tlsph::Solver::rowKey"),
                                              p.numTotal());
    auto const gid = p.gid;
    int const firstMirror = ghosts.numSources, numMirrors = ghosts.numGhost;
    auto const refl = ghosts.reflection;
    Kokkos::parallel_for(
        "tlsph::Solver::rowKey", Kokkos::RangePolicy<exec>(exec(), 0, p.numTotal()), KOKKOS_LAMBDA(int i) {
            int const m = i - firstMirror;
            key(i) = 8 * (long long)gid(i) + (m >= 0 && m < numMirrors ? refl(m) : 0);
        });
    return key;
}

template <class MemorySpace>
ParticleSet<MemorySpace> addMirrorGhosts(ParticleSet<MemorySpace> const& p,
                                         std::vector<SymmetryPlane> const& planes, double range,
                                         MirrorGhosts<MemorySpace>& ghosts)
{
    int const n = p.numTotal(); // every particle of p is a source (owned, and halo on many ranks)
    int const dim = p.dim;
    ghosts = MirrorGhosts<MemorySpace>();
    ghosts.numSources = n;
    if (planes.empty())
        return p;
    char const axisName[3] = {'x', 'y', 'z'};
    auto Xh = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), p.X);
    for (auto const& pl : planes)
    {
        if (pl.axis < 0 || pl.axis >= dim)
            throw std::invalid_argument("tlsph: symmetry plane normal to axis " +
                                        std::to_string(pl.axis) + " in a " + std::to_string(dim) +
                                        "D problem");
        long below = 0, above = 0, on = 0;
        for (int i = 0; i < n; ++i)
        {
            double const d = Xh(i, pl.axis) - pl.position;
            below += d < 0.0;
            above += d > 0.0;
            on += d == 0.0;
        }
        if (on > 0 || (below > 0 && above > 0))
            throw std::invalid_argument(
                std::string("tlsph: symmetry plane ") + axisName[pl.axis] + " = " +
                std::to_string(pl.position) + " m has particles on both sides or on it (" +
                std::to_string(below) + " below, " + std::to_string(above) + " above, " +
                std::to_string(on) + " on it): the body must lie on one side");
    }
    // Per particle and axis: the plane within range (at most one).
    std::vector<int> srcs, refls;
    std::vector<double> centres;
    // The host mirror of the device view (same layout on every backend).
    ghosts.ghostOf = NativeView<int* [8], MemorySpace>("tlsph::MirrorGhosts::ghostOf", n);
    auto ghostOfH = Kokkos::create_mirror_view(ghosts.ghostOf);
    Kokkos::deep_copy(ghostOfH, -1);
    for (int i = 0; i < n; ++i)
    {
        int near = 0;
        double c[3] = {0.0, 0.0, 0.0};
        for (auto const& pl : planes)
        {
            if (std::fabs(Xh(i, pl.axis) - pl.position) >= range)
                continue;
            if (near & (1 << pl.axis))
                throw std::invalid_argument(
                    std::string("tlsph: particle ") + std::to_string(i) +
                    " is within a kernel radius (" + std::to_string(range) +
                    " m) of two symmetry planes normal to " + axisName[pl.axis] +
                    ": the body is too thin between them for mirror ghosts");
            near |= 1 << pl.axis;
            c[pl.axis] = pl.position;
        }
        for (int m = 1; m < 8; ++m)
            if ((m & near) == m)
            {
                ghostOfH(i, m) = n + int(srcs.size());
                srcs.push_back(i);
                refls.push_back(m);
                centres.insert(centres.end(), {c[0], c[1], c[2]});
            }
    }
    int const ng = int(srcs.size());
    ghosts.numGhost = ng;
    ghosts.source = Kokkos::View<int*, MemorySpace>("tlsph::MirrorGhosts::source", ng);
    ghosts.reflection = Kokkos::View<int*, MemorySpace>("tlsph::MirrorGhosts::reflection", ng);
    ghosts.centre = NativeView<double* [3], MemorySpace>("tlsph::MirrorGhosts::centre", ng);
    Kokkos::deep_copy(ghosts.ghostOf, ghostOfH);
    {
        auto sh = Kokkos::create_mirror_view(ghosts.source);
        auto rh = Kokkos::create_mirror_view(ghosts.reflection);
        auto ch = Kokkos::create_mirror_view(ghosts.centre);
        for (int k = 0; k < ng; ++k)
        {
            sh(k) = srcs[k];
            rh(k) = refls[k];
            for (int a = 0; a < 3; ++a)
                ch(k, a) = centres[3 * k + a];
        }
        Kokkos::deep_copy(ghosts.source, sh);
        Kokkos::deep_copy(ghosts.reflection, rh);
        Kokkos::deep_copy(ghosts.centre, ch);
    }
    ParticleSet<MemorySpace> out = p.withMoreGhosts(ng);
    // Fields that never change: copied once (the reference position mirrored).
    using exec = typename MemorySpace::execution_space;
    auto source = ghosts.source;
    auto refl = ghosts.reflection;
    auto centre = ghosts.centre;
    auto q = out;
    Kokkos::parallel_for(
        "tlsph::MirrorGhosts::fill", Kokkos::RangePolicy<exec>(0, ng), KOKKOS_LAMBDA(int k) {
            int const s = source(k), g = n + k, m = refl(k);
            q.gid(g) = q.gid(s);
            q.body(g) = q.body(s);
            q.mass(g) = q.mass(s);
            q.volume0(g) = q.volume0(s);
            q.rho0(g) = q.rho0(s);
            q.h(g) = q.h(s);
            q.energy(g) = q.energy(s);
            q.temperature(g) = q.temperature(s);
            for (int a = 0; a < 3; ++a)
                q.X(g, a) = Impl::mirrorCoordinate(m, a, centre(k, a), q.X(s, a));
        });
    refreshGhostMotion(ghosts, out);
    refreshGhostStress(ghosts, out);
    return out;
}
} // namespace tlsph
