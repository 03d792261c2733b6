#pragma once
// Compressed-sparse-row neighbour list and the cell-list (uniform grid) search that builds it.
//
// Row I holds the particles J with |x_J - x_I| < radius(I) that pass the body filter. Rows exist for
// the query particles [0, numQuery) (the owned ones); column indices may point at any particle in
// [0, numTotal), ghosts included. Within a row, neighbours appear in cell order, then by index,
// so the list (and every sum over it) is the same at any thread count.
//
// The search is O(N): particles are binned into cells of edge max(radius); each row visits the
// 3^dim cells around its particle. The same search serves the reference configuration (built
// once, TL) and current positions (contact, conventional SPH).
#include <tlsph/KokkosCompat.hpp>
#include <tlsph/Types.hpp>
#include <tlsph/DenseRows.hpp>

#include <Kokkos_Core.hpp>

#include <stdexcept>
#include <string>

namespace tlsph
{
// A list's rows as the loops walk them: row i's pairs sit in the slots begin(i), begin(i) + stride,
// ... below end(i). Two layouts:
// - compressed sparse rows (width 1): row i fills the slots offsets(i) .. offsets(i + 1) - 1;
// - sliced (width C > 1; SELL-C, Kreutzer et al., SIAM J. Sci. Comput. 36 (2014) C401): the rows
//   form slices of C consecutive rows, and pair k of row i sits at slice(i / C) + k C + i % C. A
//   slice is as long as its longest row (the other rows' last slots are padding, never visited).
//   The C rows of a slice read consecutive slots at each k, so the threads of a CUDA warp, one
//   row each, read their k-th pair (index, g) in one coalesced transaction instead of C
//   transactions about a row's length apart. On a CPU thread a row is walked with stride C.
// Every sum over a row visits the same pairs in the same order in both layouts: a run gives the
// same bits with either (tests/tstSolverPatch.hpp).
struct PairRows
{
    DenseScalars<PairIndex const> start; // numRows + 1: each row's first slot, then the slot count
    DenseScalars<int const> length;      // sliced: pairs per row
    int width = 1;

    KOKKOS_INLINE_FUNCTION PairIndex begin(LocalIndex i) const { return start(i); }
    KOKKOS_INLINE_FUNCTION PairIndex end(LocalIndex i) const
    {
        return width == 1 ? start(i + 1) : start(i) + PairIndex(length(i)) * width;
    }
    KOKKOS_INLINE_FUNCTION int stride() const { return width; }
    KOKKOS_INLINE_FUNCTION int count(LocalIndex i) const
    {
        return width == 1 ? int(start(i + 1) - start(i)) : length(i);
    }
};

template <class MemorySpace>
struct NeighborList
{
    using memory_space = MemorySpace;
    Kokkos::View<PairIndex*, MemorySpace> offsets;  // numRows + 1: each row's first slot, then the slot count
    Kokkos::View<LocalIndex*, MemorySpace> indices; // numPairs() slots
    Kokkos::View<int*, MemorySpace> lengths;        // sliced lists: pairs per row (empty: CSR)
    int width = 1;                                  // slice width C (1: CSR, offsets(i + 1) ends row i)

    LocalIndex numRows() const { return offsets.extent(0) > 0 ? LocalIndex(offsets.extent(0) - 1) : 0; }
    // Slots, padding of a sliced list included: the extent of every per-pair array.
    PairIndex numPairs() const { return PairIndex(indices.extent(0)); }
    bool compressedRows() const { return width == 1; }
    // The pairs in the rows (numPairs() less a sliced list's padding).
    PairIndex numPairsInRows() const
    {
        if (width == 1)
            return numPairs();
        PairIndex sum = 0;
        auto const l = lengths;
        Kokkos::parallel_reduce(
            "tlsph::NeighborList::pairsInRows",
            Kokkos::RangePolicy<typename MemorySpace::execution_space>(0, LocalIndex(l.extent(0))),
            KOKKOS_LAMBDA(int i, PairIndex& s) { s += l(i); }, sum);
        return sum;
    }
    // Raw pointers into this list's Views: not of a temporary (a host copy of a device list is
    // freed at the end of its statement; keep the copy in a variable).
    PairRows rows() && = delete;
    PairRows rows() const&
    {
        PairRows r;
        r.start = offsets;
        if (width > 1)
            r.length = lengths;
        r.width = width;
        return r;
    }
};

enum class BodyFilter
{
    Any,       // every particle within the radius
    SameBody,  // only particles of the row particle's body (TL reference neighbourhoods)
    OtherBody  // only particles of other bodies (contact)
};

struct SearchOptions
{
    int dim = 3;
    bool includeSelf = true; // TL/Eulerian sums include the self pair J = I
    BodyFilter filter = BodyFilter::Any;
};

namespace Impl
{
// The neighbour of a pair in a list whose broken pairs carry the index -1 - J (the solver's
// reference list).
KOKKOS_INLINE_FUNCTION int pairNeighbour(LocalIndex stored) { return stored >= 0 ? stored : -1 - stored; }

struct Grid
{
    double origin[3] = {0.0, 0.0, 0.0};
    double cellSize = 1.0;
    int numCells[3] = {1, 1, 1};

    KOKKOS_INLINE_FUNCTION int cellCoordinate(double x, int d) const
    {
        int c = int(math::floor((x - origin[d]) / cellSize));
        return c < 0 ? 0 : (c >= numCells[d] ? numCells[d] - 1 : c);
    }
    KOKKOS_INLINE_FUNCTION int flatten(int cx, int cy, int cz) const
    {
        return (cz * numCells[1] + cy) * numCells[0] + cx;
    }
    int total() const { return numCells[0] * numCells[1] * numCells[2]; }
};
} // namespace Impl

// Particles sorted into uniform cells: cellOffsets(c) .. cellOffsets(c+1) index into `sorted`,
// which lists particles cell by cell, ascending index within a cell.
template <class MemorySpace>
struct CellList
{
    Impl::Grid grid;
    Kokkos::View<int*, MemorySpace> cellOffsets;
    Kokkos::View<LocalIndex*, MemorySpace> sorted;
};

// Storage that a repeated search (contact, every few steps) reuses: each array grows with a
// quarter to spare when a search needs more, and is never shrunk, so that once it is large enough
// a search allocates nothing (on a GPU an allocation is a device synchronisation and a driver
// call). The lists and cell lists built with it view into it: they are valid until the next
// search with the same buffers.
template <class MemorySpace>
struct NeighborSearchBuffers
{
    Kokkos::View<int*, MemorySpace> cellOf, counts, cellOffsets;
    Kokkos::View<LocalIndex*, MemorySpace> sorted, indices;
    Kokkos::View<PairIndex*, MemorySpace> offsets;
    long allocations = 0; // how often an array had to grow (perf/LOG.md counts them)

    // n elements of `buffer` (grown first if it is shorter), as a View of the same type.
    template <class View>
    View take(View& buffer, std::size_t n, char const* label)
    {
        if (buffer.extent(0) < n)
        {
            buffer = View(Kokkos::ViewAllocateWithoutInitializing(label), n + n / 4 + 16);
            ++allocations;
        }
        return View(buffer.data(), n); // unmanaged: the buffer owns the memory
    }
    double bytes() const
    {
        return 4.0 * double(cellOf.span() + counts.span() + cellOffsets.span() + sorted.span() + indices.span()) +
               8.0 * double(offsets.span());
    }
};

namespace Impl
{
// A new View of n elements, or n elements of `buffers`' array (NeighborSearchBuffers).
template <class View, class Buffers>
View searchArray(Buffers* buffers, View Buffers::*member, std::size_t n, char const* label)
{
    if (buffers)
        return buffers->take(buffers->*member, n, label);
    return View(Kokkos::ViewAllocateWithoutInitializing(label), n);
}
} // namespace Impl

template <class ExecutionSpace, class PositionView>
CellList<typename PositionView::device_type>
buildCellList(ExecutionSpace const& space, PositionView const& x, LocalIndex numTotal, int dim,
              double cellSize, NeighborSearchBuffers<typename PositionView::device_type>* buffers = nullptr)
{
    using Buffers = NeighborSearchBuffers<typename PositionView::device_type>;
    using MemorySpace = typename PositionView::device_type;
    static_assert(accessible<ExecutionSpace, MemorySpace>(), "positions not accessible");
    if (!(cellSize > 0.0))
        throw std::invalid_argument("tlsph::buildCellList: cell size must be positive");
    CellList<MemorySpace> cells;
    auto& grid = cells.grid;
    grid.cellSize = cellSize;
    double lo[3] = {0.0, 0.0, 0.0}, hi[3] = {0.0, 0.0, 0.0};
    for (int d = 0; d < dim; ++d)
    {
        double mn = 0.0, mx = 0.0;
        Kokkos::parallel_reduce(
            "tlsph::CellList::build::bounds", Kokkos::RangePolicy<ExecutionSpace>(space, 0, numTotal),
            KOKKOS_LAMBDA(int i, double& a, double& b) {
                a = x(i, d) < a ? x(i, d) : a;
                b = x(i, d) > b ? x(i, d) : b;
            },
            Kokkos::Min<double>(mn), Kokkos::Max<double>(mx));
        lo[d] = mn;
        hi[d] = mx;
    }
    long total = 1;
    for (int d = 0; d < 3; ++d)
    {
        grid.origin[d] = lo[d];
        double const extent = hi[d] - lo[d];
        long n = d < dim ? long(extent / cellSize) + 1 : 1;
        if (n > 1 << 20)
            n = 1 << 20;
        grid.numCells[d] = int(n);
        total *= n;
    }
    if (total > (1L << 28))
        throw std::runtime_error("tlsph::buildCellList: " + std::to_string(total) +
                                 " cells: the cloud is too sparse for its search radius");
    int const numCells = grid.total();

    auto const cellOf = Impl::searchArray(buffers, &Buffers::cellOf, numTotal, "tlsph::CellList::cellOf");
    auto const counts = Impl::searchArray(buffers, &Buffers::counts, numCells + 1, "tlsph::CellList::counts");
    Kokkos::deep_copy(space, counts, 0);
    Impl::Grid const g = grid;
    Kokkos::parallel_for(
        "tlsph::CellList::build::bin", Kokkos::RangePolicy<ExecutionSpace>(space, 0, numTotal),
        KOKKOS_LAMBDA(int i) {
            int c[3] = {0, 0, 0};
            for (int d = 0; d < dim; ++d)
                c[d] = g.cellCoordinate(x(i, d), d);
            int const flat = g.flatten(c[0], c[1], c[2]);
            cellOf(i) = flat;
            Kokkos::atomic_add(&counts(flat), 1); // atomic_increment: gone in Kokkos 5
        });
    cells.cellOffsets = Impl::searchArray(buffers, &Buffers::cellOffsets, numCells + 1, "tlsph::CellList::cellOffsets");
    auto offsets = cells.cellOffsets;
    Kokkos::parallel_scan(
        "tlsph::CellList::build::scan", Kokkos::RangePolicy<ExecutionSpace>(space, 0, numCells + 1),
        KOKKOS_LAMBDA(int c, int& sum, bool final) {
            int const n = counts(c);
            if (final)
                offsets(c) = sum;
            sum += n;
        });
    cells.sorted = Impl::searchArray(buffers, &Buffers::sorted, numTotal, "tlsph::CellList::sorted");
    auto sorted = cells.sorted;
    Kokkos::deep_copy(space, counts, 0);
    Kokkos::parallel_for(
        "tlsph::CellList::build::fill", Kokkos::RangePolicy<ExecutionSpace>(space, 0, numTotal),
        KOKKOS_LAMBDA(int i) {
            int const c = cellOf(i);
            int const slot = Kokkos::atomic_fetch_add(&counts(c), 1);
            sorted(offsets(c) + slot) = i;
        });
    // The fill order within a cell depends on thread timing: sort each cell by index (cells hold
    // a handful of particles, so insertion sort is the right tool).
    Kokkos::parallel_for(
        "tlsph::CellList::build::sortCells", Kokkos::RangePolicy<ExecutionSpace>(space, 0, numCells),
        KOKKOS_LAMBDA(int c) {
            int const b = offsets(c), e = offsets(c + 1);
            for (int k = b + 1; k < e; ++k)
            {
                LocalIndex const key = sorted(k);
                int m = k - 1;
                while (m >= b && sorted(m) > key)
                {
                    sorted(m + 1) = sorted(m);
                    --m;
                }
                sorted(m + 1) = key;
            }
        });
    return cells;
}

namespace Impl
{
// Visits every candidate J of row I in deterministic order and calls op(j) for those accepted.
template <class PositionView, class RadiusView, class BodyView, class MemorySpace, class Op>
KOKKOS_INLINE_FUNCTION void visitNeighbors(CellList<MemorySpace> const& cells, PositionView const& x,
                                           RadiusView const& radius, BodyView const& body,
                                           SearchOptions const& opt, int i, Op const& op)
{
    Grid const& g = cells.grid;
    double const r = radius(i);
    double const r2 = r * r;
    int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    for (int d = 0; d < opt.dim; ++d)
    {
        lo[d] = g.cellCoordinate(x(i, d) - r, d);
        hi[d] = g.cellCoordinate(x(i, d) + r, d);
    }
    int const bi = body.extent(0) > 0 ? body(i) : 0;
    for (int cz = lo[2]; cz <= hi[2]; ++cz)
        for (int cy = lo[1]; cy <= hi[1]; ++cy)
            for (int cx = lo[0]; cx <= hi[0]; ++cx)
            {
                int const c = g.flatten(cx, cy, cz);
                for (int k = cells.cellOffsets(c); k < cells.cellOffsets(c + 1); ++k)
                {
                    int const j = cells.sorted(k);
                    if (j == i)
                    {
                        if (opt.includeSelf)
                            op(j);
                        continue;
                    }
                    if (opt.filter != BodyFilter::Any)
                    {
                        bool const same = body(j) == bi;
                        if ((opt.filter == BodyFilter::SameBody) != same)
                            continue;
                    }
                    double d2 = 0.0;
                    for (int d = 0; d < opt.dim; ++d)
                    {
                        double const dx = x(j, d) - x(i, d);
                        d2 += dx * dx;
                    }
                    if (d2 < r2)
                        op(j);
                }
            }
}
} // namespace Impl

// Builds the CSR list for rows [0, numQuery) over particles [0, numTotal).
//   x: positions (n x 3); radius: per-particle search radius (rows use their own);
//   body: per-particle body index (may be empty when opt.filter == Any).
template <class ExecutionSpace, class PositionView, class RadiusView, class BodyView>
NeighborList<typename PositionView::device_type>
buildNeighborList(ExecutionSpace const& space, PositionView const& x, RadiusView const& radius,
                  BodyView const& body, LocalIndex numQuery, LocalIndex numTotal,
                  SearchOptions const& opt, NeighborSearchBuffers<typename PositionView::device_type>* buffers = nullptr)
{
    using MemorySpace = typename PositionView::device_type;
    using Buffers = NeighborSearchBuffers<MemorySpace>;
    static_assert(accessible<ExecutionSpace, MemorySpace>(), "data not accessible from the space");
    if (opt.filter != BodyFilter::Any && LocalIndex(body.extent(0)) < numTotal)
        throw std::invalid_argument("tlsph::buildNeighborList: a body filter needs body ids");
    double maxRadius = 0.0;
    Kokkos::parallel_reduce(
        "tlsph::NeighborList::build::maxRadius", Kokkos::RangePolicy<ExecutionSpace>(space, 0, numTotal),
        KOKKOS_LAMBDA(int i, double& m) { m = radius(i) > m ? radius(i) : m; },
        Kokkos::Max<double>(maxRadius));
    NeighborList<MemorySpace> list;
    list.offsets = Impl::searchArray(buffers, &Buffers::offsets, numQuery + 1, "tlsph::NeighborList::offsets");
    if (numTotal == 0)
    {
        Kokkos::deep_copy(space, list.offsets, 0);
        list.indices = Impl::searchArray(buffers, &Buffers::indices, 0, "tlsph::NeighborList::indices");
        return list;
    }
    auto const cells = buildCellList(space, x, numTotal, opt.dim, maxRadius > 0.0 ? maxRadius : 1.0, buffers);
    auto offsets = list.offsets;
    Kokkos::parallel_for(
        "tlsph::NeighborList::build::count", Kokkos::RangePolicy<ExecutionSpace>(space, 0, numQuery),
        KOKKOS_LAMBDA(int i) {
            int n = 0;
            Impl::visitNeighbors(cells, x, radius, body, opt, i, [&](int) { ++n; });
            offsets(i) = n;
        });
    PairIndex total = 0;
    Kokkos::parallel_scan(
        "tlsph::NeighborList::build::scan", Kokkos::RangePolicy<ExecutionSpace>(space, 0, numQuery + 1),
        KOKKOS_LAMBDA(int i, PairIndex& sum, bool final) {
            PairIndex const n = i < numQuery ? offsets(i) : 0;
            if (final)
                offsets(i) = sum;
            sum += n;
        },
        total);
    list.indices = Impl::searchArray(buffers, &Buffers::indices, std::size_t(total), "tlsph::NeighborList::indices");
    auto indices = list.indices;
    Kokkos::parallel_for(
        "tlsph::NeighborList::build::fill", Kokkos::RangePolicy<ExecutionSpace>(space, 0, numQuery),
        KOKKOS_LAMBDA(int i) {
            PairIndex p = offsets(i);
            Impl::visitNeighbors(cells, x, radius, body, opt, i, [&](int j) { indices(p++) = j; });
        });
    tlsph::fence(space, "tlsph::NeighborList::build");
    return list;
}

// A host copy of a list (setup, checkpoints and tests walk it there).
template <class MemorySpace>
NeighborList<Kokkos::HostSpace> hostCopy(NeighborList<MemorySpace> const& list)
{
    NeighborList<Kokkos::HostSpace> h;
    h.offsets = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.offsets);
    h.indices = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.indices);
    h.lengths = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), list.lengths);
    h.width = list.width;
    return h;
}

// Orders the pairs of every row of a compressed-row list by key(J), ascending (ties keep their
// search order), in place on the device. The search visits cells in an order that depends on the
// grid, which is the bounding box of the particles searched: sorted by a global key (the solver's:
// the global id, mirror particles after their source), a row holds the same pairs in the same
// order whether its neighbours were searched among all particles or among one rank's part of
// them, so every sum over it gives the same bits on any number of ranks.
template <class ExecutionSpace, class MemorySpace, class KeyView>
void sortRowsByKey(ExecutionSpace const& space, NeighborList<MemorySpace> const& list, KeyView const& key)
{
    if (!list.compressedRows())
        throw std::logic_error("tlsph::sortRowsByKey: a sliced list (sort before slicing)");
    auto const offsets = list.offsets;
    auto const indices = list.indices;
    Kokkos::parallel_for(
        "tlsph::NeighborList::sortRows", Kokkos::RangePolicy<ExecutionSpace>(space, 0, list.numRows()),
        KOKKOS_LAMBDA(int i) {
            // Insertion sort: rows are short (tens of pairs) and mostly in order already.
            for (PairIndex p = offsets(i) + 1; p < offsets(i + 1); ++p)
            {
                LocalIndex const j = indices(p);
                auto const k = key(j);
                PairIndex q = p;
                for (; q > offsets(i) && key(indices(q - 1)) > k; --q)
                    indices(q) = indices(q - 1);
                indices(q) = j;
            }
        });
}

// The same list in the sliced layout of width C (PairRows above): pairs keep their order within a
// row; a padding slot holds -1 - i (a broken self pair of its row: skipped by every test, and
// never visited, being past the row's end). C = 1 returns the list as it is.
template <class ExecutionSpace, class MemorySpace>
NeighborList<MemorySpace> sliceNeighborList(ExecutionSpace const& space, NeighborList<MemorySpace> const& csr, int width)
{
    if (width < 1)
        throw std::invalid_argument("tlsph::sliceNeighborList: the slice width must be at least 1, not " +
                                    std::to_string(width));
    if (width == 1 || !csr.compressedRows())
        return csr;
    LocalIndex const n = csr.numRows();
    LocalIndex const slices = (n + width - 1) / width;
    NeighborList<MemorySpace> out;
    out.width = width;
    out.offsets = Kokkos::View<PairIndex*, MemorySpace>("tlsph::NeighborList::offsets", n + 1);
    out.lengths = Kokkos::View<int*, MemorySpace>("tlsph::NeighborList::lengths", n);
    Kokkos::View<PairIndex*, MemorySpace> sliceStart("tlsph::NeighborList::sliceStart", slices + 1);
    auto const in = csr.offsets;
    auto const lengths = out.lengths;
    Kokkos::parallel_for(
        "tlsph::NeighborList::slice::lengths", Kokkos::RangePolicy<ExecutionSpace>(space, 0, n),
        KOKKOS_LAMBDA(int i) { lengths(i) = int(in(i + 1) - in(i)); });
    PairIndex total = 0;
    Kokkos::parallel_scan(
        "tlsph::NeighborList::slice::scan", Kokkos::RangePolicy<ExecutionSpace>(space, 0, slices + 1),
        KOKKOS_LAMBDA(int s, PairIndex& sum, bool final) {
            int longest = 0;
            if (s < slices)
                for (int i = s * width; i < (s + 1) * width && i < n; ++i)
                    longest = lengths(i) > longest ? lengths(i) : longest;
            if (final)
                sliceStart(s) = sum;
            sum += PairIndex(longest) * width;
        },
        total);
    out.indices = Kokkos::View<LocalIndex*, MemorySpace>(
        Kokkos::ViewAllocateWithoutInitializing("tlsph::NeighborList::indices"), total);
    auto const offsets = out.offsets;
    auto const indices = out.indices;
    auto const from = csr.indices;
    Kokkos::parallel_for(
        "tlsph::NeighborList::slice::fill", Kokkos::RangePolicy<ExecutionSpace>(space, 0, slices),
        KOKKOS_LAMBDA(int s) {
            PairIndex const base = sliceStart(s), slotCount = sliceStart(s + 1) - base;
            for (int l = 0; l < width; ++l)
            {
                int const i = s * width + l;
                PairIndex const first = base + l;
                if (i < n)
                {
                    offsets(i) = first;
                    for (int k = 0; k < lengths(i); ++k)
                        indices(first + PairIndex(k) * width) = from(in(i) + k);
                }
                for (PairIndex k = i < n ? lengths(i) : 0; k * width < slotCount; ++k)
                    indices(first + k * width) = -1 - (i < n ? i : 0); // padding
            }
            if (s == slices - 1)
                offsets(n) = sliceStart(slices);
        });
    tlsph::fence(space, "tlsph::NeighborList::slice");
    return out;
}
} // namespace tlsph
