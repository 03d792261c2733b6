#!/usr/bin/env bash
# tlsph against LAMMPS' TL-SPH (pair_style smd/tlsph, the MACHDYN package) on the same problem and
# the same cores, in one go: perf/lammps/in.cube (a copper cube on a simple cubic lattice, spacing
# 1 mm, kernel support 2.4 mm, elastic-perfectly plastic at 90 MPa, linear EOS, viscosity,
# hourglass control, a linear velocity field) against `tlsph_perf --peer`, the same problem.
#
#   perf/compare-lammps.sh [BUILD_DIR]        (default: build)
#   LMP=/path/to/lmp  SIZES="20 40 80"  STEPS="200 200 50"  REPEAT=3  perf/compare-lammps.sh
#
# LMP: a LAMMPS binary with MACHDYN (Debian's lammps package has none: build LAMMPS with
# -DPKG_MACHDYN=on; default ~/.cache/tlsph-peer/lmp). Prints, per size and per core count
# (2 ranks vs 2 threads, 1 vs 1), particle-steps per second of both codes and their ratio.
# REPEAT (default 1): each code run that many times per size and core count, the fastest kept
# (LAMMPS' run, tlsph_perf --repeat), for a machine whose runs spread.
set -euo pipefail
top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:-$top/build}
lmp=${LMP:-$HOME/.cache/tlsph-peer/lmp}
perf=$build/perf/tlsph_perf
[ -x "$lmp" ] || { echo "compare-lammps: no LAMMPS binary at $lmp (set LMP; it needs the MACHDYN package)" >&2; exit 1; }
[ -x "$perf" ] || { echo "compare-lammps: no $perf (build tlsph first: scripts/build.sh)" >&2; exit 1; }
read -r -a sizes <<< "${SIZES:-20 40 80}"
read -r -a steps <<< "${STEPS:-200 200 50}"
repeat=${REPEAT:-1}
[[ $repeat =~ ^[1-9][0-9]*$ ]] || { echo "compare-lammps: REPEAT is a count of at least 1, not '$repeat'" >&2; exit 1; }
deck=$top/perf/lammps/in.cube
echo "particles,cores,steps,lammps_particle_steps_per_second,tlsph_stored_particle_steps_per_second,tlsph_recomputed_particle_steps_per_second,ratio_stored,ratio_recomputed"
for k in "${!sizes[@]}"; do
  n=${sizes[$k]}; s=${steps[$k]}; atoms=$((n * n * n))
  for cores in 2 1; do
    loop=
    for ((r = 0; r < repeat; ++r)); do
      l=$(cd /tmp && mpirun --allow-run-as-root --oversubscribe -np "$cores" "$lmp" -in "$deck" -var n "$n" \
          -var nsteps "$s" -log none 2>/dev/null | sed -n 's/^Loop time of \([0-9.e+-]*\) .*/\1/p')
      loop=$(python3 -c "print(min(x for x in [$l, ${loop:-float('inf')}]))")
    done
    lammps=$(python3 -c "print(f'{$atoms * $s / $loop:.4e}')")
    t=()
    for g in stored recomputed; do
      t+=("$(OMP_PROC_BIND=false OMP_NUM_THREADS=$cores "$perf" --peer --gradient "$g" --particles "$atoms" \
             --steps "$s" --repeat "$repeat" --threads "$cores" 2>/dev/null | grep -E '^[0-9]+,[0-9.]+,' | cut -d, -f5)")
    done
    python3 -c "l=$lammps; a=${t[0]}; b=${t[1]}; print(f'$atoms,$cores,$s,{l:.4e},{a:.4e},{b:.4e},{a/l:.2f},{b/l:.2f}')"
  done
done
