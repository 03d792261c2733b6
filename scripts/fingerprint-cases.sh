#!/usr/bin/env bash
# What every case in cases/ computes, for showing that a change alters no result (a refactor, a
# new module layout): run the cases before and after the change, then compare.
#
#   scripts/fingerprint-cases.sh [--steps N] BUILD_DIR OUT_DIR
#       runs each case for N steps (default 200) of its time step at t = 0 with BUILD_DIR/tlsph on
#       one thread, and keeps OUT_DIR/<case>.h5 (the final checkpoint) and
#       OUT_DIR/<case>.timeseries.csv; the gradient study keeps its two CSV files.
#   scripts/fingerprint-cases.sh --compare BEFORE_DIR AFTER_DIR
#       every dataset and numeric attribute of each checkpoint bitwise (scripts/compare-checkpoints.py
#       --rtol 0) and every CSV byte for byte; exits 1 on the first case that differs.
#
# The cases are copied to a scratch folder first (their meshes and particle files with them): the
# checkout is never written. One thread, so that sums run in one order.
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
die() { printf '[fingerprint] ERROR: %s\n' "$*" >&2; exit 1; }
python=python3
/usr/bin/python3 -c 'import h5py' 2>/dev/null && python=/usr/bin/python3

if [ "${1:-}" = "--compare" ]; then
  [ $# -eq 3 ] || die "usage: $0 --compare BEFORE_DIR AFTER_DIR"
  before=$2 after=$3 status=0 n=0
  for ref in "$before"/*; do
    name=$(basename "$ref")
    [ -e "$after/$name" ] || { echo "$name: missing from $after"; status=1; continue; }
    n=$((n + 1))
    case "$name" in
      *.h5)
        if out=$("$python" "$top/scripts/compare-checkpoints.py" --rtol 0 --attributes "$ref" "$after/$name"); then
          echo "$name: $(tail -n 1 <<<"$out" | sed 's/^compare-checkpoints: //')"
        else
          grep -v 'bitwise equal' <<<"$out" | sed "s/^/$name: /"; status=1
        fi ;;
      *) if cmp -s "$ref" "$after/$name"; then echo "$name: byte for byte"; else echo "$name: DIFFERS"; status=1; fi ;;
    esac
  done
  echo "[fingerprint] $n files compared: $([ $status = 0 ] && echo 'all equal' || echo 'some DIFFER')"
  exit $status
fi

steps=200
if [ "${1:-}" = "--steps" ]; then steps=$2; shift 2; fi
[ $# -eq 2 ] || die "usage: $0 [--steps N] BUILD_DIR OUT_DIR (or --compare BEFORE AFTER)"
exe=$1/tlsph out=$2
[ -x "$exe" ] || die "$exe not found (scripts/build.sh builds it)"
mkdir -p "$out"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cp -r "$top/cases/." "$scratch/"
for c in "$scratch"/*/*.yaml; do
  name=$(basename "$c" .yaml)
  run=$scratch/run_$name
  dt=$("$exe" check "$c" | sed -n 's/.*time step at t = 0: \([^ ]*\) s.*/\1/p')
  if [ -n "$dt" ]; then
    end=$(awk -v dt="$dt" -v n="$steps" 'BEGIN {printf "%.6e", dt * n}')
    awk -v t="$end" '/^[a-z_]+:/ {section = $1}
      section == "time:" && /^  end_time:/ {print "  end_time: " t; done++; next}
      section == "output:" && /^  interval:/ {print "  interval: " t; next}
      {print} END {exit done == 1 ? 0 : 1}' "$c" >"$c.short" || die "could not shorten $c"
    mv "$c.short" "$c"
  fi
  t0=$SECONDS
  rc=0
  "$exe" run "$c" --no-plot --threads 1 --output "$run" >"$run.log" 2>&1 || rc=$?
  if [ -n "$dt" ] && [ ! -f "$run/summary.json" ] || [ -z "$dt" ] && [ $rc != 0 ]; then
    cat "$run.log"; die "$name ended with exit $rc"
  fi
  if [ -n "$dt" ]; then
    # A case that stops by design (the difference form goes unstable) keeps its exit and message.
    [ $rc = 0 ] || { echo "exit $rc"; grep '^tlsph: error:' "$run.log"; } >"$out/$name.exit"
    last=$(ls "$run"/checkpoint_*.h5 2>/dev/null | sort | tail -n 1 || true)
    [ -z "$last" ] || cp "$last" "$out/$name.h5"
    cp "$run/timeseries.csv" "$out/$name.timeseries.csv"
    echo "[fingerprint] $name: $steps steps of $dt s to t = $end s in $((SECONDS - t0)) s$([ $rc = 0 ] || echo ", exit $rc")"
  else
    for f in "$run"/*.csv; do cp "$f" "$out/$name.$(basename "$f")"; done
    echo "[fingerprint] $name: its CSV files in $((SECONDS - t0)) s"
  fi
done
