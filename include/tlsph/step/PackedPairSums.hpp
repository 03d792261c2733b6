#pragma once
// The total Lagrangian pair loops on a CPU with 4-wide vectors: the kinematics' sums
// (tlsph/step/KinematicsStress.hpp) and the variational force's (tlsph/step/TotalLagrangianForce.hpp:
// the factored form's f -= Q_J V_J gradW_IJ and gsum += V_J gradW_IJ, and the hourglass term),
// with the stored kernel slope and hourglass weight (tlsph/PairGradient.hpp).
//
// The scalar loops on these problems are bound by their instruction count, not by memory: about
// 110 instructions a pair in the force, half of them addressing and the scalar loads of Q_J, F_J,
// x_J, X_J from four arrays. Here each particle's neighbour data sit in one block, packed once per
// step with the 3 x 3 matrices stored by columns (Q^T, F^T), and a pair's work runs on the
// components: a column of Q_J, F_J, or x_J, X_J, u_J, v_J is one 4-wide load (its fourth lane
// reads the next value and is never used), so that Q_J gradW is three multiply-adds, the
// kinematics' outer products (u_J - u_I) (outer) gradW one multiply-add per column. Pairs stay in
// the scalar loop's order and every sum its operations (but for the hourglass weight, divided by
// |x_IJ|^2 before the stretch is formed): the results are the scalar loop's to round-off
// (tests/tstSolverPatch.hpp compares them). Measured against transposing four pairs' blocks (GROMACS' and LAMMPS-INTEL's
// layout) and against gathers: perf/LOG.md, "packed pair loops".
//
// Written with the GCC / Clang vector extensions (no intrinsics): the compiler lowers them to AVX2
// or wider where -march allows, to narrower vectors elsewhere. CUDA and HIP compilations, and
// compilers without the extensions, keep the scalar loops (TLSPH_PACKED_PAIR_SUMS undefined).
#include <tlsph/Types.hpp>
#include <tlsph/DenseRows.hpp>
#include <tlsph/step/StepLaunch.hpp>

#include <Kokkos_Core.hpp>

#if (defined(__GNUC__) || defined(__clang__)) && !defined(__CUDACC__) && !defined(__HIPCC__) && !defined(__SYCL_DEVICE_ONLY__)
#define TLSPH_PACKED_PAIR_SUMS 1
#endif

namespace tlsph
{
// A particle's block for the force: Q^T (Q by columns), x, X, F^T. The storage holds `padding`
// values after the last block for the fourth lane of its last column.
struct NeighbourBlock
{
    static constexpr int size = 24, Q = 0, x = 9, X = 12, F = 15, padding = 4;
};

// Fills the blocks of particles [0, total) (owned, halo and mirror ghosts: every index a row may
// hold) from the arrays the step keeps; F only where some body has hourglass control. The loop
// runs over the owned particles, as the kick-drift does, so that each thread packs the blocks of
// the particles it moves (see KinematicsBlock); iteration j also packs the ghosts owned + j,
// owned + j + owned, ... (the ghosts' kinematics blocks come from another loop,
// packKinematicsBlocks: their chunks may be written by two threads, the owned ones are not).
template <class ExecSpace, class MemorySpace>
void packNeighbourBlocks(ExecSpace const& space, int owned, int total, DenseTensors<double const> Q,
                         DenseVectors<double const> x, DenseVectors<double const> X, DenseTensors<double const> F,
                         bool withF, Kokkos::View<double*, MemorySpace> const& blocks)
{
    double* const out = blocks.data();
    int const stride = owned > 0 ? owned : total;
    stepFor(
        "tlsph::packNeighbourBlocks", space, 0, stride, KOKKOS_LAMBDA(int first) {
            for (int j = first; j < total; j += stride)
            {
                double* const b = out + PairIndex(NeighbourBlock::size) * j;
                for (int c = 0; c < 9; ++c) // column b = c / 3, row a = c % 3
                {
                    b[NeighbourBlock::Q + c] = Q(j, c % 3, c / 3);
                    if (withF) // read only by the hourglass term
                        b[NeighbourBlock::F + c] = F(j, c % 3, c / 3);
                }
                for (int c = 0; c < 3; ++c)
                {
                    b[NeighbourBlock::x + c] = x(j, c);
                    b[NeighbourBlock::X + c] = X(j, c);
                }
            }
        });
}

// The kinematics' blocks, in the same storage before the force's: X, u and v of a particle at
// 0, 3 and 6 of its 9 values, as densely as the three arrays they come from (a pair loop over
// wider blocks misses the cache more: measured). A 4-wide load at u or v reads one value past
// them (the next field or block, or the storage's padding): that lane is never used.
//
// Where they lie: the particles in chunks of 2^shift, each chunk's kinematics blocks at the start
// of its own force blocks' storage. The two kernels that write the storage, the force's pack and
// the kick-drift, are parallel_for range loops over the owned particles. Kokkos 3.4's OpenMP
// backend hands such a range to the threads in whole chunks of the policy's chunk size (a power of
// two), as Kokkos 4 does with compilers other than GCC (round robin); the solver takes that size
// for the layout's chunks (KinematicsBlock::chunkShift). So the thread that packs a chunk's force
// blocks also writes its kinematics blocks, and no thread writes lines that another core holds
// dirty. (Kokkos 4 with GCC splits a parallel_for evenly, OpenMP's plain static schedule: then
// the one chunk that each boundary between two threads cuts may be written by both.)
// Packed densely from the start of the storage, particle j's kinematics block lay in the force
// block of particle 3j/8: on 2 threads the second thread's kick-drift wrote into what the first
// had packed and read in the force, which made it 3 times slower at 64,000 particles when the two
// cores share no cache. Chunks of 128 particles, not the policy's, cost the kick-drift 40 % at
// 512,000: short runs stream worse. Measured in perf/LOG.md.
struct KinematicsBlock
{
    static constexpr int size = 9, X = 0, u = 3, v = 6;

    // 24 C k + 9 (j - C k) for j in chunk k = j >> shift, written as 9 j + 15 C k: no multiply by a
    // run-time value in the pair loop (that form cost the kinematics 10 %).
    KOKKOS_INLINE_FUNCTION static PairIndex offset(int j, int shift)
    {
        int const chunkStart = j & ~((1 << shift) - 1);
        return PairIndex(size) * j + PairIndex(NeighbourBlock::size - size) * chunkStart;
    }

    // The chunks' shift for a range policy's chunk size (the largest power of two not above it).
    static int chunkShift(long chunkSize)
    {
        int shift = 0;
        while (shift < 30 && (2L << shift) <= chunkSize)
            ++shift;
        return shift;
    }
};
static_assert(KinematicsBlock::size <= NeighbourBlock::size, "a chunk's kinematics blocks fit in its force blocks");

// Component c of particle j's kinematics block (the kick-drift writes the owned particles' blocks
// as it moves them: tlsph/step/KickDrift.hpp).
KOKKOS_INLINE_FUNCTION void storeKinematicsBlock(double* blocks, int shift, int j, int c, double X, double u,
                                                 double v)
{
    double* const b = blocks + KinematicsBlock::offset(j, shift);
    b[KinematicsBlock::X + c] = X;
    b[KinematicsBlock::u + c] = u;
    b[KinematicsBlock::v + c] = v;
}

// The blocks of particles [begin, end): all of them after a state set from outside, else the
// ghosts and the halo, which the kick-drift does not move.
template <class ExecSpace, class MemorySpace>
void packKinematicsBlocks(ExecSpace const& space, int begin, int end, DenseVectors<double const> X,
                          DenseVectors<double const> u, DenseVectors<double const> v,
                          Kokkos::View<double*, MemorySpace> const& blocks, int shift)
{
    double* const out = blocks.data();
    stepFor(
        "tlsph::packKinematicsBlocks", space, begin, end, KOKKOS_LAMBDA(int j) {
            for (int c = 0; c < 3; ++c)
                storeKinematicsBlock(out, shift, j, c, X(j, c), u(j, c), v(j, c));
        });
}

#ifdef TLSPH_PACKED_PAIR_SUMS
namespace Impl
{
typedef double Double4 __attribute__((vector_size(32)));
} // namespace Impl

// Row i's pairs [begin, end) (compressed rows) in the kinematics (tlsph/step/KinematicsStress.hpp):
// H = sum_J (u_J - u_I) (outer) V_J gradW_IJ and Hd the same with v, from the kinematics' blocks.
// Here the vector runs over the components, not the pairs: a pair's du and dv are one 4-wide load
// and subtraction each, and each column b of H and Hd one multiply-add with V_J gradW_IJ,b. Every
// sum keeps the scalar loop's order, so the results are its bits. Broken pairs (index < 0) and the
// self pair contribute nothing.
inline void packedKinematicsSums(int i, PairIndex begin, PairIndex end, LocalIndex const* indices,
                                 double const* slope, double const* blocks, int shift, double (&H)[3][3],
                                 double (&Hd)[3][3])
{
    using Impl::Double4;
    double const* const own = blocks + KinematicsBlock::offset(i, shift);
    double Xi[3];
    Double4 ui, vi;
    for (int a = 0; a < 3; ++a)
        Xi[a] = own[KinematicsBlock::X + a];
    __builtin_memcpy(&ui, own + KinematicsBlock::u, sizeof(Double4));
    __builtin_memcpy(&vi, own + KinematicsBlock::v, sizeof(Double4));
    Double4 h[3] = {}, hd[3] = {}; // column b of H and Hd in lanes 0-2
    for (PairIndex p = begin; p < end; ++p)
    {
        int const j = indices[p];
        if (j < 0 || j == i)
            continue;
        double const s = slope[p];
        double const* const other = blocks + KinematicsBlock::offset(j, shift);
        Double4 uj, vj;
        __builtin_memcpy(&uj, other + KinematicsBlock::u, sizeof(Double4));
        __builtin_memcpy(&vj, other + KinematicsBlock::v, sizeof(Double4));
        Double4 const du = uj - ui, dv = vj - vi;
        for (int b = 0; b < 3; ++b)
        {
            double const g = s * (other[KinematicsBlock::X + b] - Xi[b]);
            h[b] += du * g;
            hd[b] += dv * g;
        }
    }
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
        {
            H[a][b] += h[b][a];
            Hd[a][b] += hd[b][a];
        }
}

// Row i's pairs [begin, end) (compressed rows) in the variational force: adds to f the sum
// -Q_J V_J gradW_IJ, to gsum V_J gradW_IJ, and (Hourglass) to fhg the sum of V_J W_IJ / |X_IJ|^2
// times the stretch (eps_I + eps_J) . x_IJ / |x_IJ|^2 times x_IJ, from the force's blocks. Broken
// pairs (index < 0) and the self pair contribute nothing; coincident particles no hourglass force.
template <bool Hourglass>
inline void packedPairSums(int i, PairIndex begin, PairIndex end, LocalIndex const* indices, double const* slope,
                           double const* hgWeight, double const* blocks, double (&f)[3], double (&gsum)[3],
                           double (&fhg)[3])
{
    using Impl::Double4;
    constexpr int B = NeighbourBlock::size;
    auto load = [](double const* at)
    {
        Double4 v;
        __builtin_memcpy(&v, at, sizeof(Double4));
        return v;
    };
    double const* const own = blocks + PairIndex(B) * i;
    Double4 const Xi = load(own + NeighbourBlock::X), xi = load(own + NeighbourBlock::x);
    Double4 Fi[3]; // the columns of F_I
    for (int b = 0; b < 3; ++b)
        Fi[b] = load(own + NeighbourBlock::F + 3 * b);
    Double4 fs = {}, gs = {}, hs = {};
    for (PairIndex p = begin; p < end; ++p)
    {
        int const j = indices[p];
        if (j < 0 || j == i)
            continue;
        double const* const other = blocks + PairIndex(B) * j;
        Double4 const d = load(other + NeighbourBlock::X) - Xi;
        Double4 const gw = slope[p] * d;
        gs += gw;
        fs -= load(other + NeighbourBlock::Q) * gw[0] + load(other + NeighbourBlock::Q + 3) * gw[1] +
              load(other + NeighbourBlock::Q + 6) * gw[2];
        if constexpr (Hourglass)
        {
            Double4 const xc = load(other + NeighbourBlock::x) - xi;
            double const rc2 = xc[0] * xc[0] + xc[1] * xc[1] + xc[2] * xc[2];
            if (rc2 <= 0.0)
                continue;
            // Divided before the stretch is formed, so that the division overlaps the F_J loads
            // and products instead of ending the pair's chain (the force-kick 3 % faster than
            // hgWeight (delta / rc2); the results differ from that order by round-off).
            double const w = hgWeight[p] / rc2;
            Double4 eps = -2.0 * xc;
            for (int b = 0; b < 3; ++b)
                eps += (Fi[b] + load(other + NeighbourBlock::F + 3 * b)) * d[b];
            double const delta = eps[0] * xc[0] + eps[1] * xc[1] + eps[2] * xc[2];
            hs += (w * delta) * xc;
        }
    }
    for (int c = 0; c < 3; ++c)
    {
        f[c] += fs[c];
        gsum[c] += gs[c];
        fhg[c] += hs[c];
    }
}
#endif
} // namespace tlsph
