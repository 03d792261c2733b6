#!/usr/bin/env bash
# Pack what scripts/gpu-check.sh needs on a GPU machine that has only a driver: the CUDA build's
# tlsph, tlsph_perf, Cuda unit tests and Kokkos counters library, every shared library they load
# that such a machine lacks, stripped, two short cases and their host reference checkpoints.
#
#   scripts/gpu-bundle.sh [--host] [OUT_DIR]        (default OUT_DIR: build-gpu-bundle)
#
# Writes OUT_DIR/tlsph-<kind>/ and OUT_DIR/tlsph-<kind>.tar.xz (kind: cuda, or host with --host)
# and fails if the archive is over 48 MiB or a binary needs a library that is neither in the bundle
# nor glibc/libstdc++/the CUDA driver (checked with ldd under env -i).
#   (default) from build-cuda/ (scripts/build-cuda.sh; one rank, sm_90)
#   --host    the same layout from the host builds, for `gpu-check.sh --dry-run`: tlsph and the
#             unit tests of build-device-shaped/ (the GPU's code path), tlsph_perf and the counters
#             library of build/
# The references are the final checkpoints of the two cases run by build-device-shaped/tlsph, the
# host build that takes the GPU's choices (slices of 32 rows, recomputed kernel slopes).
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
kind=cuda
if [ "${1:-}" = "--host" ]; then kind=host; shift; fi
out=${1:-$top/build-gpu-bundle}
cuda=${TLSPH_CUDA_BUILD_DIR:-$top/build-cuda}
shaped=${TLSPH_DEVICE_SHAPED_BUILD_DIR:-$top/build-device-shaped}
main=${TLSPH_BUILD_DIR:-$top/build}
limit_mib=48
say() { printf '[gpu-bundle] %s\n' "$*"; }
die() { printf '[gpu-bundle] ERROR: %s\n' "$*" >&2; exit 1; }

if [ $kind = cuda ]; then
  exes=("$cuda/tlsph" "$cuda/perf/tlsph_perf" "$cuda/tests/tlsph_tests_Cuda")
  counters=$cuda/perf/libtlsph_kokkos_counters.so
else
  exes=("$shaped/tlsph" "$main/perf/tlsph_perf" "$shaped/tests/tlsph_tests_DeviceShaped")
  counters=$main/perf/libtlsph_kokkos_counters.so
fi
for f in "${exes[@]}" "$counters" "$shaped/tlsph"; do
  [ -f "$f" ] || die "$f not found (scripts/test.sh builds it)"
done

dir=$out/tlsph-$kind
rm -rf "$dir" && mkdir -p "$dir/bin" "$dir/lib" "$dir/cases" "$dir/reference"
cp "${exes[@]}" "$dir/bin/"
cp "$counters" "$dir/lib/"

# Shared libraries beyond glibc, the compiler's runtime and the driver.
system_lib() {
  case "$(basename "$1")" in
    libc.so* | libm.so* | libdl.so* | librt.so* | libpthread.so* | libresolv.so* | libutil.so* | \
      libanl.so* | libnss_* | ld-linux* | libstdc++.so* | libgcc_s.so* | libcuda.so* | libnvidia*) return 0 ;;
  esac
  return 1
}
for f in "$dir"/bin/* "$dir"/lib/libtlsph_kokkos_counters.so; do
  ldd "$f" 2>/dev/null | awk '$2 == "=>" && $3 ~ /^\// {print $3}'
done | sort -u | while read -r so; do
  system_lib "$so" || cp -L "$so" "$dir/lib/"
done
strip --strip-unneeded "$dir"/bin/* "$dir"/lib/*.so* 2>/dev/null || true

# Two short cases: the elastic bar (the default case) and the Kalthoff-Winkler plate (pre-cracks
# on a mirror plane), cut to a few hundred steps so that round-off stays near 1e-13.
shorten() { # source, end time, destination
  awk -v t="$2" '/^[a-z_]+:/ {section = $1}
    section == "time:" && /^  end_time:/ {print "  end_time: " t; done++; next}
    section == "output:" && /^  interval:/ {print "  interval: " t; next}
    {print} END {exit done == 1 ? 0 : 1}' "$1" >"$3" || die "could not shorten $1"
}
shorten "$top/cases/wave_bar/wave_bar.yaml" 2.0e-6 "$dir/cases/wave_bar_short.yaml"
shorten "$top/cases/kalthoff_winkler/kalthoff_winkler.yaml" 5.0e-6 "$dir/cases/kalthoff_winkler_short.yaml"
for c in "$dir"/cases/*.yaml; do
  name=$(basename "$c" .yaml)
  run=$(mktemp -d)
  OMP_NUM_THREADS=${OMP_NUM_THREADS:-2} "$shaped/tlsph" run "$c" --no-plot --output "$run/out" >"$run/log" 2>&1 \
    || { cat "$run/log"; die "the reference run of $c failed"; }
  last=$(ls "$run"/out/checkpoint_*.h5 | sort | tail -n 1)
  cp "$last" "$dir/reference/$name.h5"
  rm -rf "$run"
done

{
  echo "tlsph GPU bundle ($kind), made $(date -u +%Y-%m-%dT%H:%M:%SZ)"
  echo "commit $(git -C "$top" rev-parse HEAD 2>/dev/null || echo unknown)$(git -C "$top" diff --quiet 2>/dev/null || echo ' (with local changes)')"
  [ $kind = cuda ] && sed -n 's/^arch /arch /p' "$(bash "$top/scripts/install-deps.sh" --print-prefix --cuda)/.tlsph-complete" 2>/dev/null
  (cd "$dir" && find . -type f | sort | xargs ls -l | awk '{print $5, $9}')
} >"$dir/manifest.txt"

echo "$top" >"$dir/source-dir.txt" # the TLSPH_SOURCE_DIR compiled into the unit tests

# Every library a binary loads is in lib/ or is the system's own.
missing=$(for f in "$dir"/bin/* "$dir"/lib/*.so*; do
  env -i LD_LIBRARY_PATH="$dir/lib" ldd "$f" 2>/dev/null | awk -v f="$(basename "$f")" '/not found/ {print f ": " $1}'
done | while read -r line; do system_lib "${line##* }" || echo "$line"; done)
[ -z "$missing" ] || die "libraries neither bundled nor the system's: $missing"

tar -C "$out" -cJf "$out/tlsph-$kind.tar.xz" "tlsph-$kind"
bytes=$(stat -c %s "$out/tlsph-$kind.tar.xz")
say "$out/tlsph-$kind.tar.xz: $(awk -v b="$bytes" 'BEGIN{printf "%.1f", b/1048576}') MiB ($(du -sh "$dir" | cut -f1) unpacked), ldd closure complete"
[ "$bytes" -le $((limit_mib * 1048576)) ] || die "the archive is over $limit_mib MiB"
