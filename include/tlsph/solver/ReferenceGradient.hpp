#pragma once
// The neighbourhood of every row and what the pair loops read of it (tlsph/PairGradient.hpp):
//   list           the pairs within 2 h of the same body: of the reference configuration, built
//                  once (total Lagrangian), each row in global-id order (the same sums on any
//                  number of ranks) and sliced where that coalesces the loops; of the current
//                  configuration, searched every step (updated Lagrangian). A broken pair's index
//                  is -1 - J (tlsph/solver/PairBreaking.hpp).
//   rows           S_I, grad S_I, B_I (tlsph/CorrectedGradient.hpp), read again only where rows
//                  are recorrected (pairs that break, updated Lagrangian searches);
//   factors        A_I, c_I of the factored corrected gradient and Q_I = P_I A_I^T, r_I = P_I c_I
//                  of the last stress (total Lagrangian, ghosts included); c and r empty where no
//                  body takes a Shepard term;
//   stored kernel  per pair, V_J s_IJ, V_J W_IJ (with a Shepard term) and V_J W_IJ / |X_IJ|^2
//                  (with hourglass control), the stored source's reference values, made once.
// Each row takes its own body's kernel and correction (gradientOptions, per body).
#include <tlsph/BodyModel.hpp>
#include <tlsph/CorrectedGradient.hpp>
#include <tlsph/MirrorGhosts.hpp>
#include <tlsph/NeighborList.hpp>
#include <tlsph/PairGradient.hpp>
#include <tlsph/ParticleSet.hpp>
#include <tlsph/SolverSettings.hpp>
#include <tlsph/step/Axisymmetric.hpp>
#include <tlsph/step/StepDispatch.hpp>

#include <Kokkos_Core.hpp>

#include <vector>

namespace tlsph
{
template <class MemorySpace>
class ReferenceGradient
{
  public:
    using execution_space = typename MemorySpace::execution_space;
    using device_type = Kokkos::Device<execution_space, typename MemorySpace::memory_space>;
    using Particles = ParticleSet<MemorySpace>;
    using Scalar = Kokkos::View<double*, MemorySpace>;
    using Selection = Kokkos::View<int const*, MemorySpace>; // rows marked 1 (empty: all rows)

    ReferenceGradient() = default;
    // bodies: all total or all updated Lagrangian (`updatedLagrangian`); source: Stored or
    // Recomputed; p: every particle with a row or factors (owned, halo, mirror ghosts).
    ReferenceGradient(std::vector<BodyModel> const& bodies, int dim, PairGradientSource source, bool updatedLagrangian,
                      bool hourglass, Particles const& p)
        : dim_(dim), source_(source), updatedLagrangian_(updatedLagrangian), hourglass_(hourglass)
    {
        options_ = Kokkos::View<GradientOptions*, MemorySpace>("tlsph::Solver::gradientOptions", bodies.size());
        auto m = Kokkos::create_mirror_view(options_);
        for (std::size_t b = 0; b < bodies.size(); ++b)
        {
            m(b).dim = dim;
            m(b).kernel = bodies[b].kernel;
            m(b).correction = bodies[b].correction;
            shepardTerm_ = shepardTerm_ || bodies[b].correction == Correction::Shepard ||
                           bodies[b].correction == Correction::MixedEulerian;
        }
        Kokkos::deep_copy(options_, m);
        correction_ = bodies.empty() ? Correction::None : bodies[0].correction;
        int const nt = p.numTotal();
        setSearchRadius(p);
        if (!updatedLagrangian)
        {
            A_ = typename Views<MemorySpace>::Tensor("tlsph::Solver::rowA", nt);
            Q_ = typename Views<MemorySpace>::Tensor("tlsph::Solver::stressQ", nt);
            // c_I and r_I = P_I c_I are zero unless a body takes a Shepard term: without one they
            // stay empty (48 bytes a particle less), and every loop that would read them skips them.
            int const withShepard = shepardTerm_ ? nt : 0;
            c_ = typename Views<MemorySpace>::Vector("tlsph::Solver::rowC", withShepard);
            r_ = typename Views<MemorySpace>::Vector("tlsph::Solver::stressR", withShepard);
        }
    }

    // The search radius 2 h of every particle (a kernel's support). A member of its own: a CUDA
    // device lambda cannot live in a constructor.
    void setSearchRadius(Particles const& p)
    {
        int const nt = p.numTotal();
        radius_ = Scalar("tlsph::Solver::radius", nt);
        auto radius = radius_;
        auto h = p.h;
        Kokkos::parallel_for(
            "tlsph::Solver::setup::radius", Kokkos::RangePolicy<execution_space>(execution_space(), 0, nt),
            KOKKOS_LAMBDA(int i) { radius(i) = 2.0 * h(i); });
    }

    // Total Lagrangian: the reference list of the first `rows` particles from X, each row sorted
    // by `keys` (tlsph/MirrorGhosts.hpp: mirrorRowKeys) and sliced to `sliceWidth`, and every
    // row's corrected gradient and factors from X and V0.
    void buildReference(Particles const& p, MirrorGhosts<MemorySpace> const& ghosts, LocalIndex rows,
                        Kokkos::View<long long*, MemorySpace> const& keys, int sliceWidth)
    {
        execution_space space;
        list_ = buildNeighborList(space, p.X, radius_, p.body, rows, p.numTotal(), searchOptions());
        sortRowsByKey(space, list_, keys);
        list_ = sliceNeighborList(space, list_, sliceWidth);
        // Per-pair g is not kept: the total Lagrangian loops apply the rows' factors.
        grad_ = allocateCorrectedGradient<device_type>(correction_, p.numTotal(), list_.numPairs(), false);
        grad_.w = Scalar(); // no loop reads the kernel value per pair
        recomputeRows(Selection(), p.X, p.volume0, p, ghosts);
    }

    // Updated Lagrangian: the owned particles' neighbours in x, and their g_IJ from x and the
    // current volumes m / rho.
    void searchCurrent(Particles const& p, MirrorGhosts<MemorySpace> const& ghosts)
    {
        execution_space space;
        int const n = p.numOwned;
        list_ = buildNeighborList(space, p.x, radius_, p.body, n, p.numTotal(), searchOptions());
        if (currentVolume_.extent(0) != std::size_t(n))
            currentVolume_ = Scalar("tlsph::Solver::currentVolume", n);
        auto volume = currentVolume_;
        auto mass = p.mass;
        auto rho = p.rho;
        Kokkos::parallel_for(
            "tlsph::Solver::volume", Kokkos::RangePolicy<execution_space>(space, 0, n),
            KOKKOS_LAMBDA(int i) { volume(i) = mass(i) / rho(i); });
        grad_ = allocateCorrectedGradient<device_type>(correction_, p.numTotal(), list_.numPairs(), true);
        grad_.w = Scalar();
        recomputeRows(Selection(), p.x, currentVolume_, p, ghosts);
    }

    // C, B (and an updated Lagrangian g) and A, c of the rows `selected` marks 1 (all when empty)
    // from x and volume, each row with its body's kernel and correction; then the mirror rows.
    template <class PositionView, class VolumeView>
    void recomputeRows(Selection const& selected, PositionView const& x, VolumeView const& volume, Particles const& p,
                       MirrorGhosts<MemorySpace> const& ghosts)
    {
        GradientOptions opt;
        opt.dim = dim_;
        updateCorrectedGradient(execution_space(), list_, x, volume, p.h, opt, grad_,
                                Kokkos::View<int const*, device_type>(selected), false,
                                Kokkos::View<GradientOptions const*, device_type>(options_),
                                Kokkos::View<int const*, device_type>(p.body));
        refreshGhostCorrection(ghosts, grad_.shepard, grad_.gradShepard, grad_.B);
        if (A_.extent(0) > 0) // the rows recomputed here: the others keep their factors
            factorRowCorrections<MemorySpace>(grad_, p.body, options_, A_, c_, selected);
    }

    // The stored source's per-pair values (the reference geometry and volumes never change).
    void fillPairKernel(Particles const& p)
    {
        if (source_ != PairGradientSource::Stored)
            return;
        auto const make = [&](char const* label, bool need)
        { return need ? Scalar(Kokkos::ViewAllocateWithoutInitializing(label), list_.numPairs()) : Scalar(); };
        slope_ = make("tlsph::Solver::pairSlope", true);
        value_ = make("tlsph::Solver::pairValue", shepardTerm_);
        hourglassWeight_ = make("tlsph::Solver::hourglassWeight", hourglass_);
        withKernels(p,
                    [&](auto const& grad)
                    {
                        tlsph::fillPairKernel(execution_space(), grad, list_.rows(),
                                              Kokkos::View<LocalIndex const*, MemorySpace>(list_.indices), p.numOwned,
                                              slope_, value_, hourglassWeight_);
                    });
    }

    // S, grad S and B are read again only where rows are recorrected: without that, their
    // memory goes (the step reads A and c alone).
    void releaseRowCorrections()
    {
        grad_.shepard = decltype(grad_.shepard)();
        grad_.gradShepard = decltype(grad_.gradShepard)();
        grad_.B = decltype(grad_.B)();
        grad_.status = decltype(grad_.status)();
    }
    bool keepsRowCorrections() const { return grad_.B.extent(0) > 0; }

    // f(Gradient): the total Lagrangian pair gradient of this problem's dimension and source
    // (StoredKernel or RecomputedGradient, tlsph/PairGradient.hpp).
    template <class Function>
    void withKernels(Particles const& p, Function&& f) const
    {
        withDimension(dim_,
                      [&](auto dimTag)
                      {
                          constexpr int Dim = decltype(dimTag)::value;
                          if (source_ == PairGradientSource::Stored)
                          {
                              StoredKernel<Dim, MemorySpace> g;
                              setFactors(g, p);
                              g.slope = slope_;
                              g.value = value_;
                              g.hgWeight = hourglassWeight_;
                              f(g);
                          }
                          else
                          {
                              RecomputedGradient<Dim, MemorySpace> g;
                              setFactors(g, p);
                              f(g);
                          }
                      });
    }

    // Q = P A^T and r = P c of the rows `rowChange` marks `marker` (their A and c changed: pairs
    // broke between the stress update and the force), then the mirror particles'.
    void refactorStress(Kokkos::View<int const*, MemorySpace> const& rowChange, int marker, Particles const& p,
                        LocalIndex rows, Axisymmetry const& axisymmetric, MirrorGhosts<MemorySpace> const& ghosts)
    {
        if (Q_.extent(0) == 0)
            return;
        auto P = p.P;
        auto A = A_;
        auto c = c_;
        auto Q = Q_;
        auto r = r_;
        Kokkos::parallel_for(
            "tlsph::Solver::refactorStress", Kokkos::RangePolicy<execution_space>(execution_space(), 0, rows),
            KOKKOS_LAMBDA(int i) {
                if (rowChange(i) == marker)
                {
                    factorStress(i, P, A, c, Q, r);
                    if (axisymmetric.on)
                        axisymmetric.ringWeightFactors(i, Q, r);
                }
            });
        refreshGhostFactors(ghosts, axisymmetric.on);
    }
    // Q, r of the mirror particles; the axis of an axisymmetric body is odd for them (they carry
    // the radius, R P).
    void refreshGhostFactors(MirrorGhosts<MemorySpace> const& ghosts, bool axisymmetric) const
    {
        if (Q_.extent(0) > 0)
            refreshGhostTensorVector(ghosts, Q_, r_, axisymmetric ? 1 : 0);
    }

    // Per pair of the list, 1 intact and 0 broken, made on request.
    Kokkos::View<int*, MemorySpace> pairMask() const
    {
        Kokkos::View<int*, MemorySpace> mask("tlsph::Solver::pairMask", list_.numPairs());
        auto indices = list_.indices;
        Kokkos::parallel_for(
            "tlsph::Solver::pairMask", Kokkos::RangePolicy<execution_space>(execution_space(), 0, list_.numPairs()),
            KOKKOS_LAMBDA(PairIndex q) { mask(q) = indices(q) >= 0 ? 1 : 0; });
        return mask;
    }

    NeighborList<device_type> const& list() const { return list_; }
    CorrectedGradient<device_type> const& gradient() const { return grad_; }
    typename Views<MemorySpace>::Tensor const& Q() const { return Q_; }
    typename Views<MemorySpace>::Vector const& r() const { return r_; }
    Scalar const& currentVolume() const { return currentVolume_; }
    bool updatedLagrangian() const { return updatedLagrangian_; }
    PairGradientSource source() const { return source_; }

    double allocatedBytes() const
    {
        auto b = [](auto const& v) { return double(v.span()) * sizeof(typename std::decay_t<decltype(v)>::value_type); };
        return b(list_.offsets) + b(list_.indices) + b(list_.lengths) + b(slope_) + b(value_) + b(hourglassWeight_) +
               b(grad_.g) + b(grad_.w) + b(grad_.shepard) + b(grad_.gradShepard) + b(grad_.B) + b(grad_.status) +
               b(A_) + b(c_) + b(Q_) + b(r_) + b(options_) + b(radius_) + b(currentVolume_);
    }

  private:
    SearchOptions searchOptions() const
    {
        SearchOptions so;
        so.dim = dim_;
        so.includeSelf = true;
        so.filter = BodyFilter::SameBody;
        return so;
    }
    template <class Gradient>
    void setFactors(Gradient& g, Particles const& p) const
    {
        g.X = p.X;
        g.h = p.h;
        g.body = p.body;
        g.options = options_;
        g.A = A_;
        g.c = c_;
        g.volume = p.volume0;
        g.shepardTerm = shepardTerm_;
    }

    int dim_ = 3;
    PairGradientSource source_ = PairGradientSource::Stored;
    bool updatedLagrangian_ = false;
    bool hourglass_ = false;
    bool shepardTerm_ = false;
    Correction correction_ = Correction::None;
    Kokkos::View<GradientOptions*, MemorySpace> options_; // per body
    Scalar radius_;                                       // the search radius 2 h, per particle
    NeighborList<device_type> list_;
    CorrectedGradient<device_type> grad_; // rows sized for the ghosts too (mirrors of their sources)
    Scalar currentVolume_;                // updated Lagrangian: m / rho at the last search
    typename Views<MemorySpace>::Tensor A_, Q_;
    typename Views<MemorySpace>::Vector c_, r_;
    Scalar slope_, value_, hourglassWeight_;
};
} // namespace tlsph
