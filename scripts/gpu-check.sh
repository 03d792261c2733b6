#!/usr/bin/env bash
# Settle a GPU machine from a bundle of scripts/gpu-bundle.sh, in at most 8 minutes, building
# nothing: the Cuda unit tests; two short cases (the elastic bar, the Kalthoff-Winkler plate with
# pre-cracks on a mirror plane) compared field by field with their host references; the perf grid
# (64,000 and 512,000 particles x the elastic block and the LAMMPS problem x stored and recomputed
# kernel slopes, 3 repeats each); the kernel launches and copies of one step (Kokkos counters).
#
#   scripts/gpu-check.sh [--dry-run] [BUNDLE]
#
# BUNDLE: an unpacked bundle folder or its .tar.xz (default build-gpu-bundle/tlsph-cuda, or
# build-gpu-bundle/tlsph-host with --dry-run). --dry-run runs the same steps on the host bundle
# (`gpu-bundle.sh --host`) with small perf sizes: CI runs it, so the script is known to work before
# a GPU is lent. Results: at most 8 files in $TLSPH_GPU_OUT (default $OUT, else a new temporary
# folder): gpu-check.log, unit.log, cases.txt, perf.csv, perf.log, counters.txt, summary.txt.
# Exit status 0 when every part passed.
# Environment: TLSPH_GPU_STEPS (perf steps, default 100; 5 in a dry run), TLSPH_GPU_PARTICLES
# (default "64000,512000"; "8000" in a dry run), TLSPH_GPU_RTOL (case tolerance, default 1e-12).
set -uo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
dry=0
if [ "${1:-}" = "--dry-run" ]; then dry=1; shift; fi
kind=$([ $dry = 1 ] && echo host || echo cuda)
bundle=${1:-$top/build-gpu-bundle/tlsph-$kind}
out=${TLSPH_GPU_OUT:-${OUT:-$(mktemp -d)}}
mkdir -p "$out"
log=$out/gpu-check.log
: >"$log"
say() { printf '[gpu-check] %s\n' "$*" | tee -a "$log" >&2; }
show() { sed 's/^/[gpu-check]   /' "$@" | tee -a "$log" >&2; } # a file's lines, indented
t_start=$SECONDS

if [ -f "$bundle" ] && [[ "$bundle" == *.tar.xz ]]; then
  unpacked=$(mktemp -d)
  tar -C "$unpacked" -xJf "$bundle" || { say "ERROR: cannot unpack $bundle"; exit 1; }
  bundle=$(ls -d "$unpacked"/tlsph-*)
fi
[ -d "$bundle/bin" ] || { say "ERROR: $bundle is not a bundle (make one with scripts/gpu-bundle.sh)"; exit 1; }
export LD_LIBRARY_PATH=$bundle/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
tlsph=$bundle/bin/tlsph
perf=$bundle/bin/tlsph_perf
tests=$(ls "$bundle"/bin/tlsph_tests_* | head -n 1)
steps=${TLSPH_GPU_STEPS:-$([ $dry = 1 ] && echo 5 || echo 100)}
sizes=${TLSPH_GPU_PARTICLES:-$([ $dry = 1 ] && echo 8000 || echo 64000,512000)}
rtol=${TLSPH_GPU_RTOL:-1e-12}
python=python3
/usr/bin/python3 -c 'import h5py' 2>/dev/null && python=/usr/bin/python3
say "bundle $bundle ($(head -n 1 "$bundle/manifest.txt")), results in $out"
sed -n '2,3p' "$bundle/manifest.txt" | show
command -v nvidia-smi >/dev/null 2>&1 &&
  nvidia-smi --query-gpu=name,memory.total,driver_version,clocks.max.sm --format=csv,noheader 2>&1 | show
say "host: $(nproc) CPUs; OMP_NUM_THREADS=${OMP_NUM_THREADS:-unset}"

# Tests that read files of the source tree find them at the path compiled in.
src_dir=$(cat "$bundle/source-dir.txt" 2>/dev/null)
if [ -n "$src_dir" ] && [ ! -e "$src_dir" ]; then
  mkdir -p "$(dirname "$src_dir")" 2>/dev/null && ln -s "$top" "$src_dir" 2>/dev/null &&
    say "linked $src_dir -> $top (the source path compiled into the tests)"
fi

declare -A result
part() { # name, function: runs it, records pass/fail and its time (each binary has its own timeout)
  local name=$1 t0=$SECONDS rc
  "$2"
  rc=$?
  result[$name]="$([ $rc = 0 ] && echo pass || echo "FAIL (exit $rc)") in $((SECONDS - t0)) s"
  say "$name: ${result[$name]}"
}

# 1. Unit tests.
unit() {
  timeout 240 "$tests" --gtest_color=no >"$out/unit.log" 2>&1
  local rc=$?
  tail -n 3 "$out/unit.log" | show
  return $rc
}
part unit unit

# 2. Short cases against the host references.
cases_check() {
  local bad=0 c name run
  for c in "$bundle"/cases/*.yaml; do
    name=$(basename "$c" .yaml)
    run=$(mktemp -d)
    echo "== $name"
    if ! timeout 120 "$tlsph" run "$c" --no-plot --output "$run/out" >"$run/log" 2>&1; then
      tail -n 5 "$run/log"
      bad=1
      continue
    fi
    grep '^finished' "$run/log"
    "$python" "$top/scripts/compare-checkpoints.py" --rtol "$rtol" "$bundle/reference/$name.h5" \
      "$(ls "$run"/out/checkpoint_*.h5 | sort | tail -n 1)" || bad=1
    rm -rf "$run"
  done
  return $bad
}
cases() {
  cases_check >"$out/cases.txt" 2>&1
  local rc=$?
  grep -E '^== |^finished|^compare-checkpoints' "$out/cases.txt" | show
  return $rc
}
part cases cases

# 3. The perf grid: elastic block and LAMMPS problem x stored and recomputed slopes.
perf_grid() {
  local problem gradient one=$out/perf_one.tmp
  : >"$out/perf.log"
  echo "problem,gradient,particles,neighbours_per_particle,steps,seconds,particle_steps_per_second,interactions_per_second" >"$out/perf.csv"
  for problem in elastic peer; do
    for gradient in stored recomputed; do
      timeout 120 "$perf" --particles "$sizes" --steps "$steps" --repeat 3 --gradient "$gradient" \
        $([ $problem = peer ] && echo --peer) >"$one" 2>&1 || { cat "$one" >>"$out/perf.log"; rm -f "$one"; return 1; }
      cat "$one" >>"$out/perf.log"
      grep -E '^[0-9]+,[0-9.]+,' "$one" | sed "s/^/$problem,$gradient,/" >>"$out/perf.csv"
    done
  done
  rm -f "$one"
  show "$out/perf.csv"
}
part perf perf_grid

# 4. Launches, host waits (reductions, copies, fences) and copies of one step (perf/counters), on the GPU's default source.
counters() {
  KOKKOS_PROFILE_LIBRARY=$bundle/lib/libtlsph_kokkos_counters.so KOKKOS_TOOLS_LIBS=$bundle/lib/libtlsph_kokkos_counters.so \
    timeout 60 "$perf" --particles "${sizes%%,*}" --steps 20 --gradient recomputed >"$out/counters.txt" 2>&1
  local rc=$?
  grep -E 'counters|^[0-9]+,' "$out/counters.txt" | show
  grep -q '\[counters\]' "$out/counters.txt" || { say "no counts: the counters library did not load"; return 1; }
  return $rc
}
part counters counters

{
  echo "gpu-check $([ $dry = 1 ] && echo '(dry run on the host)') in $((SECONDS - t_start)) s"
  for k in unit cases perf counters; do echo "$k: ${result[$k]:-not run}"; done
} >"$out/summary.txt"
show "$out/summary.txt"
for k in unit cases perf counters; do
  [[ "${result[$k]:-}" == pass* ]] || exit 1
done
exit 0
