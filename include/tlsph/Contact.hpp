#pragma once
// Particle-to-particle contact between bodies, in the spirit of De Vuyst, Vignjevic & Campbell
// (2005): each body keeps its own fixed (reference) TL neighbourhood; particles of different
// bodies interact only through a penalty force when they come closer than the contact distance.
//
// Pair (I, J), I and J in bodies b != c that are switched on for contact:
//   contact distance  d_c = (dx_b + dx_c) / 2                (dx: BodyModel::spacing)
//   penetration       delta = d_c - r,  r = |x_J - x_I|,  n = (x_J - x_I) / r
//   normal force on I f_I = -k delta n  (delta > 0; zero when r >= d_c), f_J = -f_I
//   stiffness         k = s M_bc d_c^(dim-2),  M_bc = 2 M_b M_c / (M_b + M_c),  M = K + 4G/3
// k is the stiffness of a lattice spring of one particle spacing (M A / L with A = dx^(dim-1),
// L = dx) taken in series across the interface, times the scale s (default 1): the contact is as
// stiff as the material between two neighbouring particles. Its potential is k delta^2 / 2.
// Optional Coulomb friction: a tangential force mu k delta along the relative tangential velocity
// v_t of J with respect to I, capped at m_IJ |v_t| / dt (m_IJ the reduced mass) so that it never
// reverses the sliding within one step.
//
// Each particle gathers the force of its own row of the candidate list (no atomics); the pair
// force is computed from exactly negated inputs, so f_JI = -f_IJ bitwise and the run is
// deterministic at any thread count. Each row is sorted by its candidates' keys (8 global id +
// mirror reflection), so the sums are also the same on any number of ranks; there the search
// runs over the local rows and a contact halo of other ranks' particles (tlsph/ContactHalo.hpp).
//
// Candidates: a cell-list search over the current positions (tlsph::buildNeighborList with
// BodyFilter::OtherBody), radius r_I = (1 + eta) (dx_b + max dx of b's partners) / 2 + skin with
// eta = 1/4. With skin = 0 the list is rebuilt every step; with skin > 0 it is rebuilt only when a
// particle has moved more than skin / 2 since the last build (then no pair closer than
// (1 + eta) d_c can be missing). Default: skin = d_c,min / 4 (a 5080-particle plate impact ran
// 1.5x faster per step than with a search every step: tests/tstContact.hpp, the bench case).
// The searches reuse their storage (NeighborSearchBuffers): after the first few, a search
// allocates nothing.
//
// Time step: for the contact springs alone, Gershgorin's theorem on the mass-scaled stiffness
// M^-1/2 K M^-1/2 gives omega_max^2 <= max_I sum_J k_IJ (1/m_I + 1/sqrt(m_I m_J)), so the
// critical step is at least 2 / sqrt of that (sqrt(2 m / sum k) for equal masses). The limit is
// the solver's CFL factor times it, the sum running over the candidates closer than (1 + eta) d_c
// (pairs in contact or about to be) at the last force computation. eta covers a pair closing by
// d_c / 4 in one step (relative speed up to about 0.7 c at CFL 0.3).
#include <tlsph/BodyModel.hpp>
#include <tlsph/ContactHalo.hpp>
#include <tlsph/DeterministicSum.hpp>
#include <tlsph/KokkosCompat.hpp>
#include <tlsph/NeighborList.hpp>
#include <tlsph/ParticleSet.hpp>
#include <tlsph/SolverSettings.hpp>
#include <tlsph/SolverState.hpp>
#include <tlsph/solver/StateRows.hpp>

#include <Kokkos_Core.hpp>
#include <Kokkos_Timer.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace tlsph
{

// One pair's penalty law: what the force kernel evaluates (copyable, device-callable).
struct PenaltyContactLaw
{
    double stiffness = 0.0; // k [N/m per unit thickness^(3-dim)]
    double distance = 0.0;  // d_c [m]
    double friction = 0.0;  // mu

    // Force on I from J: d = x_J - x_I, w = v_J - v_I, reduced mass mr, step dt (<= 0: no cap).
    // Adds the normal part to fn and the friction part to ft; returns the penalty potential
    // k delta^2 / 2 of the pair (0 when apart).
    KOKKOS_INLINE_FUNCTION double force(double const d[3], double const w[3], double mr, double dt,
                                        double fn[3], double ft[3]) const
    {
        double const r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        if (!(r2 < distance * distance) || r2 <= 0.0)
            return 0.0;
        double const r = math::sqrt(r2);
        double const delta = distance - r;
        double const normal = stiffness * delta;
        double n[3];
        for (int c = 0; c < 3; ++c)
        {
            n[c] = d[c] / r;
            fn[c] -= normal * n[c];
        }
        if (friction > 0.0)
        {
            double const wn = w[0] * n[0] + w[1] * n[1] + w[2] * n[2];
            double t[3];
            for (int c = 0; c < 3; ++c)
                t[c] = w[c] - wn * n[c];
            double const wt = math::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]);
            if (wt > 0.0)
            {
                double tangential = friction * normal;
                if (dt > 0.0 && mr * wt / dt < tangential)
                    tangential = mr * wt / dt;
                for (int c = 0; c < 3; ++c)
                    ft[c] += tangential * t[c] / wt;
            }
        }
        return 0.5 * stiffness * delta * delta;
    }
};

template <class MemorySpace>
class Contact
{
  public:
    using execution_space = typename MemorySpace::execution_space;
    using device_type = Kokkos::Device<execution_space, typename MemorySpace::memory_space>;
    using Particles = ParticleSet<MemorySpace>;
    static constexpr double nearFactor = 1.25; // 1 + eta

    Contact() = default;
    Contact(Particles const& p, std::vector<BodyModel> const& bodies,
            ContactSettings const& settings, int dim);

    bool active() const { return active_; }
    // The keys of the local rows (8 global id + reflection: the order of every candidate row).
    void setRowKeys(Kokkos::View<long long*, MemorySpace> const& key) { key_ = key; }
#ifdef TLSPH_HAVE_MPI
    // Many ranks: the search also sees the other ranks' particles near this rank's.
    void setHalo(ContactHalo<MemorySpace> halo) { halo_ = std::make_shared<ContactHalo<MemorySpace>>(std::move(halo)); }
    ContactHalo<MemorySpace> const* halo() const { return halo_.get(); }
#endif

    // Searches again if needed (current positions) and computes the contact force on each particle
    // (forces(): the force kernel adds f / m to the accelerations); with dt > 0 also accumulates
    // the work dissipated by friction, per particle.
    void apply(Particles const& p, double dt);
    // The same when the largest squared move since the last search is known (the step's
    // kick-drift kernel measures it): no reduction of its own.
    void apply(Particles const& p, double dt, double maxMove2);
    // Fenced timings of the search and force kernels into statistics() (off: no fence).
    void setTiming(bool on) { timing_ = on; }
    // The contact's step limit (see above), times cfl; +max when nothing is near contact.
    double stableTimeStep(Particles const& p, double cfl) const;
    // Penalty potential sum over pairs k delta^2 / 2 at the last force computation [J].
    double potentialEnergy() const;
    // Work dissipated by friction so far (positive) [J]: the per-particle sums, in a fixed order.
    double frictionWork() const;
    double skin() const { return skin_; } // [m] the skin in use

    // Contact force on each particle at the last computation [N] (per unit thickness in 2D).
    typename Views<MemorySpace>::Vector forces() const {
        return force_;
    } NeighborList<device_type> const& candidates() const
    {
        return list_;
    }
    // Contact distance and stiffness of a pair of bodies (0 stiffness: not in contact).
    PenaltyContactLaw law(int b, int c) const
    {
        return active_ ? lawsHost_[std::size_t(b) * numBodies_ + c] : PenaltyContactLaw{};
    }

    struct Statistics
    {
        long searches = 0, updates = 0;
        double searchSeconds = 0.0, forceSeconds = 0.0;
    };
    Statistics const& statistics() const { return stats_; }
    // Bytes of every view the contact holds.
    double allocatedBytes() const
    {
        auto b = [](auto const& v) { return double(v.span()) * sizeof(typename std::decay_t<decltype(v)>::value_type); };
        return b(laws_) + b(radius_) + b(xSearch_) + b(force_) + b(potential_) + b(omega2_) + b(frictionWork_) +
               searchBuffers_.bytes();
    }
    // How often the search had to grow its storage (after the first searches: never).
    long searchAllocations() const { return searchBuffers_.allocations; }

    // The contact's part of the checkpoint (tlsph/SolverState.hpp): the last force, penalty
    // potential and spring stiffness sum per particle (the next step's contact limit), the
    // positions at the last search (the skin test, and the list rebuilt from them) and the
    // friction work, of the owned rows `order`, and whether a search was made. The friction
    // total is this rank's: the caller sums it over the ranks.
    static std::vector<std::string> fieldNames()
    {
        return {"contact_force", "contact_potential", "contact_spring_sum", "contact_search_position",
                "contact_friction_work"};
    }
    void save(SolverState& s, std::vector<LocalIndex> const& order) const
    {
        s.fields.push_back(Impl::gatherInGidOrder("contact_force", force_, order));
        s.fields.push_back(Impl::gatherInGidOrder("contact_potential", potential_, order));
        s.fields.push_back(Impl::gatherInGidOrder("contact_spring_sum", omega2_, order));
        s.fields.push_back(Impl::gatherInGidOrder("contact_search_position", xSearch_, order));
        s.fields.push_back(Impl::gatherInGidOrder("contact_friction_work", frictionWork_, order));
        s.contactSearched = built_;
        s.frictionWork = frictionWork();
    }
    // Restart: the first `owned` rows of the fields save() wrote (field(name) finds one; gid
    // holds the rows' global ids on the host). Then the caller fills the search positions' halo
    // and ghost rows and calls restoreSearch, which rebuilds the candidate list at the saved
    // search positions, as the interrupted run had it.
    template <class FindField, class GidHost>
    void restoreFields(FindField const& field, GidHost const& gid, Impl::SavedRows const& saved, std::size_t owned)
    {
        Impl::scatterFromGidOrder(field("contact_force"), force_, gid, saved, owned);
        Impl::scatterFromGidOrder(field("contact_potential"), potential_, gid, saved, owned);
        Impl::scatterFromGidOrder(field("contact_spring_sum"), omega2_, gid, saved, owned);
        Impl::scatterFromGidOrder(field("contact_search_position"), xSearch_, gid, saved, owned);
        Impl::scatterFromGidOrder(field("contact_friction_work"), frictionWork_, gid, saved, owned);
    }
    // The positions at the last search (owned, halo and ghost rows) and the spring stiffness sum
    // per particle, which the step's kernels read.
    typename Views<MemorySpace>::Vector searchPositions() const { return xSearch_; }
    Kokkos::View<double*, MemorySpace> springSums() const { return omega2_; }
    void restoreSearch(Particles const& p, bool searched);

    // Public for CUDA lambdas; not part of the user interface.
    void search(Particles const& p);
    bool needsSearch(Particles const& p) const;
    template <class XView, class MView, class BView>
    void computeForces(XView const& x, XView const& v, MView const& mass, BView const& body, LocalIndex numOwned,
                       double dt);

  private:
    bool distributed() const
    {
#ifdef TLSPH_HAVE_MPI
        return halo_ != nullptr;
#else
        return false;
#endif
    }
    void update(Particles const& p, double dt, bool searchNow);
    bool active_ = false;
    int dim_ = 3;
    int numBodies_ = 0;
    double skin_ = 0.0;
    bool built_ = false;
    bool timing_ = false;
    std::vector<PenaltyContactLaw> lawsHost_;
    Kokkos::View<PenaltyContactLaw*, MemorySpace> laws_; // numBodies^2, row-major
    Kokkos::View<double*, MemorySpace> radius_;
    typename Views<MemorySpace>::Vector xSearch_; // positions at the last search
    typename Views<MemorySpace>::Vector force_;
    Kokkos::View<double*, MemorySpace> potential_, omega2_;
    Kokkos::View<double*, MemorySpace> frictionWork_; // per particle, accumulated
    NeighborList<device_type> list_; // views into searchBuffers_
    NeighborSearchBuffers<device_type> searchBuffers_;
    Statistics stats_;
    DeterministicSum<1, MemorySpace> sum_; // friction work and potential, thread-count independent
    Kokkos::View<long long*, MemorySpace> key_;
#ifdef TLSPH_HAVE_MPI
    std::shared_ptr<ContactHalo<MemorySpace>> halo_;
#endif
};

namespace Impl
{
// nvcc allows no KOKKOS_LAMBDA in a constructor: the constructor's radius kernel lives here.
template <class ExecutionSpace, class RadiusView, class ReachView, class BodyView>
void contactRadius(RadiusView const& radius, ReachView const& reach, BodyView const& body, int n)
{
    Kokkos::parallel_for(
        "tlsph::Contact::radius", Kokkos::RangePolicy<ExecutionSpace>(ExecutionSpace(), 0, n),
        KOKKOS_LAMBDA(int i) { radius(i) = reach(body(i)); });
}
} // namespace Impl

template <class MemorySpace>
Contact<MemorySpace>::Contact(Particles const& p, std::vector<BodyModel> const& bodies,
                              ContactSettings const& settings, int dim)
    : dim_(dim), numBodies_(int(bodies.size())), skin_(settings.skin)
{
    if (!settings.enabled())
        return;
    int const nb = numBodies_;
    if (!(settings.stiffnessScale > 0.0))
        throw std::invalid_argument("tlsph::Contact: the stiffness scale must be positive");
    if (!(settings.friction >= 0.0))
        throw std::invalid_argument("tlsph::Contact: the friction coefficient must be >= 0");
    if (!std::isfinite(settings.skin))
        throw std::invalid_argument("tlsph::Contact: the skin distance must be finite");
    std::vector<char> on(std::size_t(nb) * nb, 0);
    for (int b = 0; b < nb; ++b)
        for (int c = 0; c < nb; ++c)
            on[std::size_t(b) * nb + c] = settings.all && b != c;
    for (auto const& [b, c] : settings.pairs)
    {
        if (b < 0 || c < 0 || b >= nb || c >= nb || b == c)
            throw std::invalid_argument("tlsph::Contact: body pair (" + std::to_string(b) + ", " +
                                        std::to_string(c) + ") is not a pair of two of the " +
                                        std::to_string(nb) + " bodies");
        on[std::size_t(b) * nb + c] = on[std::size_t(c) * nb + b] = 1;
    }
    lawsHost_.assign(std::size_t(nb) * nb, PenaltyContactLaw{});
    std::vector<double> reach(nb, 0.0); // (dx_b + max partner dx) / 2
    double minDistance = std::numeric_limits<double>::max();
    for (int b = 0; b < nb; ++b)
        for (int c = 0; c < nb; ++c)
        {
            if (!on[std::size_t(b) * nb + c])
                continue;
            for (int e : {b, c})
                if (!(bodies[e].spacing > 0.0))
                    throw std::invalid_argument("tlsph::Contact: body " + std::to_string(e) +
                                                " is in contact but has no particle spacing");
            auto modulus = [](BodyModel const& m)
            { return m.material.bulkModulus() + 4.0 * m.material.shearModulus() / 3.0; };
            double const Mb = modulus(bodies[b]), Mc = modulus(bodies[c]);
            PenaltyContactLaw& law = lawsHost_[std::size_t(b) * nb + c];
            law.distance = 0.5 * (bodies[b].spacing + bodies[c].spacing);
            law.stiffness = settings.stiffnessScale * 2.0 * Mb * Mc / (Mb + Mc) *
                            std::pow(law.distance, double(dim - 2));
            law.friction = settings.friction;
            if (!(law.stiffness > 0.0))
                throw std::invalid_argument("tlsph::Contact: bodies " + std::to_string(b) +
                                            " and " + std::to_string(c) + " have no stiffness");
            reach[b] = std::max(reach[b], law.distance);
            minDistance = std::min(minDistance, law.distance);
        }
    if (skin_ < 0.0)
        skin_ = 0.25 * minDistance;
    active_ = true;
    laws_ = Kokkos::View<PenaltyContactLaw*, MemorySpace>("tlsph::Contact::laws", lawsHost_.size());
    auto lawsMirror = Kokkos::create_mirror_view(laws_);
    for (std::size_t k = 0; k < lawsHost_.size(); ++k)
        lawsMirror(k) = lawsHost_[k];
    Kokkos::deep_copy(laws_, lawsMirror);

    int const n = p.numTotal();
    Kokkos::View<double*, Kokkos::HostSpace> reachHost("reach", nb);
    for (int b = 0; b < nb; ++b)
        reachHost(b) = reach[b] > 0.0 ? nearFactor * reach[b] + skin_ : 0.0;
    auto reachDevice = Kokkos::create_mirror_view_and_copy(MemorySpace(), reachHost);
    radius_ = Kokkos::View<double*, MemorySpace>("tlsph::Contact::radius", n);
    auto radius = radius_;
    auto body = p.body;
    Impl::contactRadius<execution_space>(radius, reachDevice, body, n);
    xSearch_ = typename Views<MemorySpace>::Vector("tlsph::Contact::xSearch", n);
    force_ = typename Views<MemorySpace>::Vector("tlsph::Contact::force", p.numOwned);
    potential_ = Kokkos::View<double*, MemorySpace>("tlsph::Contact::potential", p.numOwned);
    omega2_ = Kokkos::View<double*, MemorySpace>("tlsph::Contact::omega2", p.numOwned);
    frictionWork_ = Kokkos::View<double*, MemorySpace>("tlsph::Contact::frictionWork", p.numOwned);
}

template <class MemorySpace>
bool Contact<MemorySpace>::needsSearch(Particles const& p) const
{
    if (!built_ || skin_ <= 0.0)
        return true;
    auto x = p.x;
    auto xs = xSearch_;
    double maxMove2 = 0.0;
    Kokkos::parallel_reduce(
        "tlsph::Contact::displacement",
        Kokkos::RangePolicy<execution_space>(execution_space(), 0, p.numTotal()),
        KOKKOS_LAMBDA(int i, double& m) {
            double d2 = 0.0;
            for (int c = 0; c < 3; ++c)
                d2 += (x(i, c) - xs(i, c)) * (x(i, c) - xs(i, c));
            m = d2 > m ? d2 : m;
        },
        Kokkos::Max<double>(maxMove2));
#ifdef TLSPH_HAVE_MPI
    if (halo_) // a particle of another rank may have moved into reach
        maxMove2 = halo_->globalMax(maxMove2);
#endif
    return maxMove2 > 0.25 * skin_ * skin_;
}

template <class MemorySpace>
void Contact<MemorySpace>::search(Particles const& p)
{
    Kokkos::deep_copy(execution_space(), xSearch_, p.x);
    restoreSearch(p, true);
    ++stats_.searches;
}

template <class MemorySpace>
void Contact<MemorySpace>::restoreSearch(Particles const& p, bool searched)
{
    built_ = false;
    if (!active_ || !searched)
        return;
    SearchOptions so;
    so.dim = dim_;
    so.includeSelf = false;
    so.filter = BodyFilter::OtherBody;
    execution_space space;
#ifdef TLSPH_HAVE_MPI
    if (halo_)
    {
        auto& h = *halo_;
        h.build(xSearch_, radius_, p.body, p.mass, p.numOwned);
        list_ = buildNeighborList(space, h.xSearch, h.radius, h.body, p.numOwned, h.numLocal() + h.numRemote(), so,
                                  &searchBuffers_);
        sortRowsByKey(space, list_, h.key);
        built_ = true;
        return;
    }
#endif
    list_ = buildNeighborList(space, xSearch_, radius_, p.body, p.numOwned, p.numTotal(), so, &searchBuffers_);
    if (key_.extent(0) > 0)
        sortRowsByKey(space, list_, key_);
    built_ = true;
}

// x, v, mass, body: of the candidates (the particle set, or [local | contact halo] on many ranks).
template <class MemorySpace>
template <class XView, class MView, class BView>
void Contact<MemorySpace>::computeForces(XView const& x, XView const& v, MView const& mass, BView const& body,
                                         LocalIndex numOwned, double dt)
{
    execution_space space;
    auto offsets = list_.offsets;
    auto indices = list_.indices;
    auto laws = laws_;
    auto force = force_;
    auto potential = potential_;
    auto omega2 = omega2_;
    auto frictionWork = frictionWork_;
    int const nb = numBodies_;
    double const near2 = nearFactor * nearFactor;
    Kokkos::parallel_for(
        "tlsph::Contact::force", Kokkos::RangePolicy<execution_space>(space, 0, numOwned),
        KOKKOS_LAMBDA(int i) {
            int const bi = body(i);
            double f[3] = {0.0, 0.0, 0.0};
            double fFriction[3] = {0.0, 0.0, 0.0};
            double phi = 0.0, w2 = 0.0;
            for (PairIndex q = offsets(i); q < offsets(i + 1); ++q)
            {
                int const j = indices(q);
                PenaltyContactLaw const law = laws(bi * nb + body(j));
                if (!(law.stiffness > 0.0))
                    continue;
                double d[3], w[3];
                for (int c = 0; c < 3; ++c)
                {
                    d[c] = x(j, c) - x(i, c);
                    w[c] = v(j, c) - v(i, c);
                }
                double const r2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if (r2 < near2 * law.distance * law.distance)
                    w2 += law.stiffness * (1.0 / mass(i) + 1.0 / math::sqrt(mass(i) * mass(j)));
                double const mr = mass(i) * mass(j) / (mass(i) + mass(j));
                phi += law.force(d, w, mr, dt, f, fFriction);
            }
            for (int c = 0; c < 3; ++c)
                force(i, c) = f[c] + fFriction[c];
            potential(i) = 0.5 * phi; // each pair appears in both rows
            omega2(i) = w2;
            if (dt > 0.0)
                frictionWork(i) -= dt * (fFriction[0] * v(i, 0) + fFriction[1] * v(i, 1) + fFriction[2] * v(i, 2));
        });
}

template <class MemorySpace>
void Contact<MemorySpace>::apply(Particles const& p, double dt)
{
    if (!active_)
        return;
    update(p, dt, needsSearch(p));
}

template <class MemorySpace>
void Contact<MemorySpace>::apply(Particles const& p, double dt, double maxMove2)
{
    if (!active_)
        return;
#ifdef TLSPH_HAVE_MPI
    if (halo_ && built_ && skin_ > 0.0) // a particle of another rank may have moved into reach
        maxMove2 = halo_->globalMax(maxMove2);
#endif
    update(p, dt, !built_ || skin_ <= 0.0 || maxMove2 > 0.25 * skin_ * skin_);
}

template <class MemorySpace>
void Contact<MemorySpace>::update(Particles const& p, double dt, bool searchNow)
{
    execution_space space;
    Kokkos::Timer timer;
    if (searchNow)
    {
        search(p);
        if (timing_)
            tlsph::fence(space, "tlsph::Contact::search timing");
        stats_.searchSeconds += timer.seconds();
    }
    timer.reset();
#ifdef TLSPH_HAVE_MPI
    if (halo_)
    {
        halo_->refresh(p.x, p.v);
        computeForces(halo_->x, halo_->v, halo_->mass, halo_->body, p.numOwned, dt);
    }
    else
#endif
        computeForces(p.x, p.v, p.mass, p.body, p.numOwned, dt);
    if (timing_)
        tlsph::fence(space, "tlsph::Contact::force timing");
    ++stats_.updates;
    stats_.forceSeconds += timer.seconds();
}

template <class MemorySpace>
double Contact<MemorySpace>::frictionWork() const
{
    if (!active_)
        return 0.0;
    auto w = frictionWork_;
    return sum_("tlsph::Contact::frictionWork", long(w.extent(0)),
                KOKKOS_LAMBDA(long i, double* s) { s[0] += w(i); })[0];
}

template <class MemorySpace>
double Contact<MemorySpace>::stableTimeStep(Particles const& p, double cfl) const
{
    double constexpr none = std::numeric_limits<double>::max();
    if (!active_)
        return none;
    auto omega2 = omega2_;
    double dtMin = none;
    Kokkos::parallel_reduce(
        "tlsph::Contact::stableTimeStep",
        Kokkos::RangePolicy<execution_space>(execution_space(), 0, p.numOwned),
        KOKKOS_LAMBDA(int i, double& m) {
            if (omega2(i) > 0.0)
            {
                double const dt = 2.0 / math::sqrt(omega2(i));
                m = dt < m ? dt : m;
            }
        },
        Kokkos::Min<double>(dtMin));
    return dtMin < none ? cfl * dtMin : none;
}

template <class MemorySpace>
double Contact<MemorySpace>::potentialEnergy() const
{
    if (!active_)
        return 0.0;
    auto potential = potential_;
    return sum_("tlsph::Contact::potentialEnergy", long(potential.extent(0)),
                KOKKOS_LAMBDA(long i, double* s) { s[0] += potential(i); })[0];
}
} // namespace tlsph
