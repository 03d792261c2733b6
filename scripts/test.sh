#!/usr/bin/env bash
# Set everything up, build, and run the whole test suite (what CI runs).
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${TLSPH_BUILD_DIR:-$top/build}
shaped=${TLSPH_DEVICE_SHAPED_BUILD_DIR:-$top/build-device-shaped}
t0=$SECONDS
bash "$top/scripts/build.sh" "$build" -DTLSPH_REQUIRE_MPI=ON # the many-rank tests must run
# Where nvcc exists, the CUDA build is compiled too (no run: no GPU here), so a change that breaks
# device code fails here. Cold: about 10 minutes on 2 cores (Kokkos CUDA + tlsph); warm: seconds.
bash "$top/scripts/build-cuda.sh" --if-nvcc "${TLSPH_CUDA_BUILD_DIR:-$top/build-cuda}"
# The GPU's code path on the host (CMakeLists.txt, TLSPH_DEVICE_SHAPED_HOST): one rank, no perf.
bash "$top/scripts/build.sh" "$shaped" -DTLSPH_DEVICE_SHAPED_HOST=ON -DTLSPH_ENABLE_MPI=OFF -DTLSPH_ENABLE_PERF=OFF
echo "[test] running ctest (main build)"
(cd "$build" && ctest --output-on-failure -j "$(nproc)")
echo "[test] running ctest (device-shaped host build: the GPU's code path)"
(cd "$shaped" && ctest --output-on-failure -j "$(nproc)")
# The readers of case, particle, mesh and checkpoint files under libFuzzer, ASan and UBSan: 3000
# inputs per target from a fixed seed (about 2 minutes with the build; tests/fuzz).
echo "[test] fuzzing the readers (scripts/fuzz.sh)"
bash "$top/scripts/fuzz.sh" --runs 3000 "${TLSPH_FUZZ_BUILD_DIR:-$top/build-fuzz}"
# The GPU machine's script, run on the host (scripts/gpu-check.sh --dry-run), and the CUDA bundle
# it would carry there (size and shared-library closure checked) where the CUDA build exists.
echo "[test] gpu-check dry run on the host bundle"
bash "$top/scripts/gpu-bundle.sh" --host
TLSPH_GPU_OUT=$(mktemp -d) bash "$top/scripts/gpu-check.sh" --dry-run
if [ -x "${TLSPH_CUDA_BUILD_DIR:-$top/build-cuda}/tlsph" ]; then
  bash "$top/scripts/gpu-bundle.sh"
fi
echo "[test] setup, build and tests took $((SECONDS - t0)) s"
