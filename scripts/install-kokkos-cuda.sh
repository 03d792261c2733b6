#!/usr/bin/env bash
# Build and install a CUDA Kokkos 3.4.1 + Kokkos Kernels 3.4.1 (Serial host backend, HOPPER90 by
# default, CUDA lambdas, C++17) from Debian's trilinos 13.2 source, patched for CUDA 13 and Hopper.
#
#   scripts/install-kokkos-cuda.sh CACHE TRILINOS_TREE PREFIX
#   scripts/install-kokkos-cuda.sh --print-arch     print the Kokkos arch that would be built, exit
#
# Called by `scripts/install-deps.sh --cuda` (which fetches and extracts TRILINOS_TREE first).
#   CACHE          scratch root; sources are copied and built under CACHE/build/<prefix name>
#   TRILINOS_TREE  extracted trilinos-13.2.0 holding packages/kokkos and packages/kokkos-kernels;
#                  it is only read: the patches in scripts/patches/ are applied to a copy
#   PREFIX         install prefix (normally CACHE/kokkos-3.4.1-cuda-<arch in lower case>, named by
#                  install-deps.sh); PREFIX/bin/nvcc_wrapper is the C++ compiler for everything
#                  built against it
# A finished install leaves PREFIX/.tlsph-complete (its "arch" line: Kokkos arch and sm) and is
# reused as is when it records the same arch (delete PREFIX to rebuild); another arch is an error.
# nvcc is taken from $CUDA_ROOT/bin, $CUDA_HOME/bin, PATH, or /usr/local/cuda*/bin (newest).
# Environment: TLSPH_JOBS (default nproc), TLSPH_CUDA_ARCH (Kokkos arch option, e.g. AMPERE80;
# default HOPPER90, what H100/H200 need: Kokkos 3.4.1 refuses to run on a device whose compute
# capability major differs from the compiled one).
set -euo pipefail

say() { printf '[install-kokkos-cuda] %s\n' "$*"; }
die() {
  printf '[install-kokkos-cuda] ERROR: %s\n' "$1" >&2
  [ $# -gt 1 ] && printf '[install-kokkos-cuda]   try: %s\n' "$2" >&2
  exit 1
}

# The one place the default arch is set (install-deps.sh names the prefix after --print-arch).
ARCH=${TLSPH_CUDA_ARCH:-HOPPER90}
[[ "$ARCH" =~ ^[A-Z]+[0-9]{2}$ ]] || die "TLSPH_CUDA_ARCH='$ARCH' is not a Kokkos NVIDIA arch name" \
  "e.g. TLSPH_CUDA_ARCH=HOPPER90 or AMPERE80"
SM=sm_${ARCH//[!0-9]/}
if [ "${1:-}" = "--print-arch" ]; then
  echo "$ARCH"
  exit 0
fi

[ $# -eq 3 ] || die "usage: install-kokkos-cuda.sh CACHE TRILINOS_TREE PREFIX"
CACHE=$1
TREE=$2
PREFIX=$3
JOBS=${TLSPH_JOBS:-$(nproc)}
HERE=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
PATCHES=("$HERE"/patches/kokkos-3.4.1-*.patch)

if [ -f "$PREFIX/.tlsph-complete" ]; then
  # "arch HOPPER90 sm_90"; installs made before that line existed said "CUDA AMPERE80," on line 1.
  have=$(sed -n 's/^arch \([A-Z0-9]*\) .*/\1/p' "$PREFIX/.tlsph-complete")
  [ -n "$have" ] || have=$(sed -n '1s/.*, CUDA \([A-Z0-9]*\),.*/\1/p' "$PREFIX/.tlsph-complete")
  [ "$have" = "$ARCH" ] || die "$PREFIX holds a CUDA Kokkos built for '${have:-an unknown arch}', not $ARCH" \
    "delete $PREFIX, or give another PREFIX"
  say "Kokkos 3.4.1 (CUDA $ARCH): cached at $PREFIX"
  exit 0
fi

# ---------------------------------------------------------------- nvcc
# shellcheck source=lib/find-nvcc.sh
. "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lib/find-nvcc.sh"
NVCC=$(find_nvcc) || die "no nvcc found" "install the CUDA toolkit, or set CUDA_ROOT to it"
CUDA_DIR=$(cd "$(dirname "$NVCC")/.." && pwd)
export PATH=$CUDA_DIR/bin:$PATH CUDA_ROOT=$CUDA_DIR
NVCC_VERSION=$("$NVCC" --version | sed -n 's/.*release \([0-9.]*\).*/\1/p')
say "nvcc $NVCC_VERSION at $NVCC"

[ -f "$TREE/packages/kokkos/CMakeLists.txt" ] && [ -f "$TREE/packages/kokkos-kernels/CMakeLists.txt" ] \
  || die "no Kokkos sources in $TREE/packages" "run scripts/install-deps.sh --cuda (it fetches them)"
command -v patch >/dev/null 2>&1 || die "'patch' is not installed" "apt-get install patch"

# ---------------------------------------------------------------- patched copy of the sources
work=$CACHE/build/$(basename "$PREFIX")
rm -rf "$work" && mkdir -p "$work/src"
cp -a "$TREE/packages/kokkos" "$TREE/packages/kokkos-kernels" "$work/src/"
for p in "${PATCHES[@]}"; do
  [ -f "$p" ] || continue
  say "applying $(basename "$p")"
  patch -p1 -d "$work/src" --forward --quiet <"$p" || die "patch $p did not apply to the copy in $work/src"
done

# ---------------------------------------------------------------- Kokkos
rm -rf "$PREFIX"
say "building Kokkos 3.4.1 (CUDA $ARCH + Serial) into $PREFIX"
t0=$SECONDS
cmake -S "$work/src/kokkos" -B "$work/kokkos" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_INSTALL_PREFIX="$PREFIX" -DCMAKE_CXX_COMPILER="$work/src/kokkos/bin/nvcc_wrapper" \
  -DCMAKE_CXX_STANDARD=17 -DCMAKE_CXX_EXTENSIONS=OFF -DCMAKE_POSITION_INDEPENDENT_CODE=ON \
  -DKokkos_ENABLE_SERIAL=ON -DKokkos_ENABLE_CUDA=ON -DKokkos_ENABLE_CUDA_LAMBDA=ON \
  -DKokkos_ARCH_"$ARCH"=ON -DKokkos_ENABLE_TESTS=OFF -DKokkos_ENABLE_EXAMPLES=OFF \
  >"$work/kokkos-configure.log" 2>&1 || die "Kokkos configure failed (see $work/kokkos-configure.log)"
cmake --build "$work/kokkos" -j "$JOBS" >"$work/kokkos-build.log" 2>&1 \
  || die "Kokkos build failed (see $work/kokkos-build.log)"
cmake --install "$work/kokkos" >"$work/kokkos-install.log" 2>&1 || die "Kokkos install failed"
kokkos_s=$((SECONDS - t0))
say "Kokkos built in $kokkos_s s"

# ---------------------------------------------------------------- Kokkos Kernels
# No explicit instantiation at all: ADD_DEFAULT_ETI=OFF and no INST_<type> turned on. tlsph uses
# header-only KokkosBatched serial solves and KokkosSparse spmv, which then instantiate in tlsph's
# own translation units. (The OpenMP install's double/int/int ETI built for <Cuda,CudaSpace> and
# <Cuda,CudaUVMSpace> is 112 nvcc translation units, well over 15 minutes on 2 cores.)
# No cuBLAS/cuSPARSE TPLs.
say "building Kokkos Kernels 3.4.1 (no ETI) into $PREFIX"
t0=$SECONDS
cmake -S "$work/src/kokkos-kernels" -B "$work/kk" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_INSTALL_PREFIX="$PREFIX" -DCMAKE_CXX_COMPILER="$PREFIX/bin/nvcc_wrapper" \
  -DKokkos_ROOT="$PREFIX" -DCMAKE_POSITION_INDEPENDENT_CODE=ON \
  -DKokkosKernels_ADD_DEFAULT_ETI=OFF -DKokkosKernels_INST_MEMSPACE_CUDAUVMSPACE=OFF \
  -DKokkosKernels_ENABLE_TPL_CUBLAS=OFF -DKokkosKernels_ENABLE_TPL_CUSPARSE=OFF \
  -DKokkosKernels_ENABLE_TESTS=OFF ${KK_EXTRA:-} \
  >"$work/kk-configure.log" 2>&1 || die "Kokkos Kernels configure failed (see $work/kk-configure.log)"
cmake --build "$work/kk" -j "$JOBS" >"$work/kk-build.log" 2>&1 \
  || die "Kokkos Kernels build failed (see $work/kk-build.log)"
cmake --install "$work/kk" >"$work/kk-install.log" 2>&1 || die "Kokkos Kernels install failed"
kk_s=$((SECONDS - t0))
say "Kokkos Kernels built in $kk_s s"

rm -rf "$work"
{
  echo "kokkos 3.4.1 + kokkos-kernels 3.4.1, CUDA $ARCH, from $(basename "$TREE")"
  echo "arch $ARCH $SM"
  echo "nvcc $NVCC_VERSION ($NVCC)"
  for p in "${PATCHES[@]}"; do [ -f "$p" ] && echo "patch $(basename "$p") sha256 $(sha256sum <"$p" | cut -d' ' -f1)"; done
  echo "build seconds: kokkos $kokkos_s, kokkos-kernels $kk_s"
} >"$PREFIX/.tlsph-complete"
say "done: $PREFIX (compiler: $PREFIX/bin/nvcc_wrapper)"
