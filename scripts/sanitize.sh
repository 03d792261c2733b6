#!/usr/bin/env bash
# Build tlsph with AddressSanitizer and UndefinedBehaviorSanitizer against the cached Kokkos and run
# the Serial unit tests and the host tests (the bad cases, restarts and runs) under them. Any
# sanitizer report is a bug. About 40 minutes cold on 2 cores, then incremental.
#   scripts/sanitize.sh [BUILD_DIR]        (default: build-asan)
# Kokkos itself is not instrumented (its cached build is used as it is); leaks are not checked
# (Kokkos and HDF5 keep allocations until exit).
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$top/build-asan}
flags="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
bash "$top/scripts/build.sh" "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DTLSPH_ENABLE_PERF=OFF
export ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1 OMP_NUM_THREADS=1
status=0
for t in tlsph_tests_Serial tlsph_host_tests; do
  echo "[sanitize] $t"
  "$build/tests/$t" >"$build/$t.log" 2>&1 || status=1
  if grep -E "runtime error|AddressSanitizer" "$build/$t.log"; then
    echo "[sanitize] $t: sanitizer reports above (log: $build/$t.log)" >&2
    status=1
  fi
  tail -1 "$build/$t.log"
done
exit $status
