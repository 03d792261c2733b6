#!/usr/bin/env bash
# Fuzz the readers of what tlsph is handed by others: case files, particle files, mesh files and
# checkpoints (tests/fuzz: libFuzzer with AddressSanitizer and UndefinedBehaviorSanitizer, built
# with clang against the same Kokkos as the main build), each from a corpus seeded with cases/
# and tests/data.
#   scripts/fuzz.sh [--runs N | --seconds S] [BUILD_DIR]        (default --runs 3000, build-fuzz)
# --runs N: N inputs per target from a fixed seed, the same inputs every time (what CI runs).
# --seconds S: S seconds per target from a random seed, the corpus kept between searches in
#   BUILD_DIR/corpus-search/<target>.
# Fails on a crash, a sanitizer report, an input that takes more than 10 s, more than 2 GiB of
# memory or one allocation of more than 1 GiB; the input is kept in BUILD_DIR/findings/<target>/
# and replayed with: BUILD_DIR/fuzz_<target> FILE
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
runs=3000
seconds=0
build=$top/build-fuzz
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    -*) echo "fuzz: unknown option '$1' (try --help)" >&2; exit 2 ;;
    *) build=$1; shift ;;
  esac
done
bash "$top/scripts/install-deps.sh" --fuzz
kokkos=${Kokkos_ROOT:-$(bash "$top/scripts/install-deps.sh" --print-prefix)}
gen=()
command -v ninja >/dev/null 2>&1 && [ ! -f "$build/Makefile" ] && gen=(-G Ninja)
mkdir -p "$build"
echo "[fuzz] configuring $build (clang, libFuzzer, ASan, UBSan) against Kokkos at $kokkos"
cmake -S "$top/tests/fuzz" -B "$build" "${gen[@]}" -DCMAKE_BUILD_TYPE=None -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DKokkos_ROOT="$kokkos" >"$build/configure.log" 2>&1 \
  || { cat "$build/configure.log"; echo "[fuzz] ERROR: cmake configure failed (log above)" >&2; exit 1; }
cmake --build "$build" -j "$(nproc)"

# The seeds, written afresh each time (a fixed-seed run then sees the same corpus).
seeds=$build/seeds
rm -rf "$seeds"
mkdir -p "$seeds"/{case_file,particle_file,mesh_file,checkpoint_file}
cp "$top"/cases/*/*.yaml "$top"/tests/data/bad_cases/*.yaml "$seeds/case_file/"
cp "$top"/tests/data/bad_cases/*.csv "$seeds/particle_file/"
for f in "$top"/cases/*/*.csv; do head -n 200 "$f" >"$seeds/particle_file/$(basename "$f")"; done
for f in "$top"/tests/data/meshes/*; do
  case "${f##*.}" in stl) b='\000' ;; obj) b='\001' ;; ply) b='\002' ;; off) b='\003' ;; *) continue ;; esac
  { printf "$b"; cat "$f"; } >"$seeds/mesh_file/$(basename "$f")" # the first byte picks the format
done
cp "$top"/tests/data/fuzz/*.h5 "$seeds/checkpoint_file/"

export ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1 OMP_NUM_THREADS=1
status=0
for target in case_file particle_file mesh_file checkpoint_file; do
  findings=$build/findings/$target
  mkdir -p "$findings"
  limits=(-timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 -max_len=65536 -artifact_prefix="$findings/")
  if [ "$seconds" != 0 ]; then
    corpus=$build/corpus-search/$target
    mkdir -p "$corpus"
    how=(-max_total_time="$seconds" "$corpus" "$seeds/$target")
  else
    corpus=$build/corpus/$target
    rm -rf "$corpus" && mkdir -p "$corpus"
    how=(-runs="$runs" -seed=1 "$corpus" "$seeds/$target")
  fi
  log=$build/fuzz_$target.log
  t0=$SECONDS
  if "$build/fuzz_$target" "${limits[@]}" -print_final_stats=1 "${how[@]}" >"$log" 2>&1; then
    echo "[fuzz] $target: $(grep -m1 -o 'stat::number_of_executed_units: [0-9]*' "$log" | grep -o '[0-9]*$') inputs in $((SECONDS - t0)) s, nothing found"
  else
    status=1
    echo "[fuzz] $target: FOUND a failure (log: $log; input in $findings):" >&2
    grep -E "^==[0-9]+==ERROR|SUMMARY|runtime error|ALARM|out-of-memory|malloc\(" "$log" | head -5 >&2 || true
  fi
done
exit $status
