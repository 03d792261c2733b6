#!/usr/bin/env bash
# Configure and build tlsph against a CUDA Kokkos: library, `tlsph` program, tests and perf harness.
# This is also the CUDA compile check for CI (it compiles and links; it runs nothing).
#
#   scripts/build-cuda.sh [--if-nvcc] [BUILD_DIR] [extra cmake args...]   (default BUILD_DIR: build-cuda)
#
#   --if-nvcc   exit 0 with a note when no nvcc is found (for CI machines without CUDA)
#
# The CUDA Kokkos 3.4.1 + Kokkos Kernels 3.4.1 (HOPPER90 for H100/H200, or TLSPH_CUDA_ARCH, e.g.
# AMPERE80; patched for CUDA 13 and Hopper) comes from `scripts/install-deps.sh --cuda`, built once
# per arch (about 10 minutes on 2 cores) into $(scripts/install-deps.sh --print-prefix --cuda).
# To use your own CUDA Kokkos instead, set
# TLSPH_CUDA_KOKKOS_ROOT to its prefix (Kokkos_ROOT is ignored here: it usually names the host
# build's Kokkos). The C++ compiler is that prefix's bin/nvcc_wrapper, unless CMAKE_CXX_COMPILER
# is given in the environment.
# scripts/gpu-bundle.sh packs its executables, with the shared libraries they need, for a GPU
# machine without these Debian packages.
# Then scripts/check-cuda-arch.py checks that tlsph (and the tests and perf executables that
# gpu-check.sh runs) hold SASS for the arch the Kokkos prefix was built for (its .tlsph-complete, or
# the KOKKOS_ARCH_* of its KokkosCore_config.h): Kokkos 3.4.1 aborts in Kokkos::initialize on a
# device whose compute capability major differs. The script fails if they lack it.
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
if_nvcc=0
if [ "${1:-}" = "--if-nvcc" ]; then if_nvcc=1; shift; fi
build=${1:-$top/build-cuda}
[ $# -gt 0 ] && shift
t0=$SECONDS

# shellcheck source=lib/find-nvcc.sh
. "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/lib/find-nvcc.sh"
if ! nvcc=$(find_nvcc); then
  if [ $if_nvcc = 1 ]; then
    echo "[build-cuda] no nvcc found: CUDA compile check skipped"
    exit 0
  fi
  echo "[build-cuda] ERROR: no nvcc found (install the CUDA toolkit, or set CUDA_ROOT)" >&2
  exit 1
fi
# nvcc_wrapper calls the `nvcc` on PATH (or $CUDA_ROOT/bin/nvcc).
CUDA_ROOT=$(cd "$(dirname "$nvcc")/.." && pwd)
export CUDA_ROOT PATH=$CUDA_ROOT/bin:$PATH

if [ -n "${TLSPH_CUDA_KOKKOS_ROOT:-}" ]; then
  kokkos=$TLSPH_CUDA_KOKKOS_ROOT
  env -u Kokkos_ROOT -u CMAKE_PREFIX_PATH Kokkos_ROOT="$kokkos" bash "$top/scripts/install-deps.sh"
else
  env -u Kokkos_ROOT -u CMAKE_PREFIX_PATH bash "$top/scripts/install-deps.sh" --cuda
  kokkos=$(bash "$top/scripts/install-deps.sh" --print-prefix --cuda)
fi
grep -qs 'Kokkos_DEVICES.*CUDA' "$kokkos"/lib*/cmake/Kokkos/KokkosConfigCommon.cmake \
  || { echo "[build-cuda] ERROR: $kokkos is not a CUDA-enabled Kokkos" >&2; exit 1; }
cxx=${CMAKE_CXX_COMPILER:-$kokkos/bin/nvcc_wrapper}
# sm_NN the Kokkos prefix was built for, or nothing when it records none.
kokkos_sm=$(sed -n 's/^arch [A-Z0-9]* \(sm_[0-9a-z]*\)$/\1/p' "$kokkos/.tlsph-complete" 2>/dev/null || true)
[ -n "$kokkos_sm" ] || kokkos_sm=$(sed -nE \
  's/^#define KOKKOS_ARCH_(KEPLER|MAXWELL|PASCAL|VOLTA|TURING|AMPERE|ADA|HOPPER|BLACKWELL)([0-9]+)$/sm_\2/p' \
  "$kokkos/include/KokkosCore_config.h" 2>/dev/null | head -n 1 || true)
t_deps=$((SECONDS - t0))

mkdir -p "$build"
gen=()
command -v ninja >/dev/null 2>&1 && [ ! -f "$build/Makefile" ] && gen=(-G Ninja)
echo "[build-cuda] configuring $build against Kokkos at $kokkos (nvcc $("$nvcc" --version | sed -n 's/.*release \([0-9.]*\).*/\1/p'), CXX $cxx)"
# One rank: the GPU machines run one, and Debian's Open MPI is not CUDA-aware (give
# -DTLSPH_ENABLE_MPI=ON after BUILD_DIR for a many-rank CUDA build with your own MPI).
cmake -S "$top" -B "$build" "${gen[@]}" -DKokkos_ROOT="$kokkos" -DCMAKE_CXX_COMPILER="$cxx" -DTLSPH_ENABLE_MPI=OFF "$@" \
  >"$build/tlsph-configure.log" 2>&1 \
  || { cat "$build/tlsph-configure.log"; echo "[build-cuda] ERROR: cmake configure failed (log above)" >&2; exit 1; }
echo "[build-cuda] building with $(nproc) jobs"
t1=$SECONDS
cmake --build "$build" -j "$(nproc)"
t_build=$((SECONDS - t1))

# The GPU code's arch: SASS for the prefix's arch must be there.
if [ -n "$kokkos_sm" ]; then
  exes=("$build/tlsph")
  for exe in "$build"/tests/tlsph_tests_Cuda "$build"/perf/tlsph_perf; do
    if [ -f "$exe" ]; then exes+=("$exe"); fi
  done
  python3 "$top/scripts/check-cuda-arch.py" --expect "$kokkos_sm" "${exes[@]}" \
    || { echo "[build-cuda] ERROR: GPU code not built for $kokkos_sm, the arch of $kokkos (see above)" >&2; exit 1; }
else
  echo "[build-cuda] WARNING: $kokkos records no NVIDIA arch: the executables' GPU code arch is not checked"
fi
echo "[build-cuda] done: dependencies ${t_deps} s, build ${t_build} s, total $((SECONDS - t0)) s"
