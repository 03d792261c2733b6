#!/usr/bin/env python3
"""Compare two tlsph checkpoints (or frames) field by field: a GPU run against its host reference.

    compare-checkpoints.py REFERENCE.h5 RUN.h5 [--rtol 1e-12]

For every dataset of the reference it prints whether the run's is bitwise equal, else the largest
difference relative to the reference field's largest magnitude. Exits 1 if a dataset is missing,
has another shape, or differs by more than RTOL (integer datasets must be equal), else 0. Rows are
in global-id order in both files, whatever the device or the number of ranks.
"""
import argparse
import sys

import h5py
import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("reference")
    ap.add_argument("run")
    ap.add_argument("--rtol", type=float, default=1e-12)
    a = ap.parse_args()
    bad = 0
    bitwise = 0
    with h5py.File(a.reference, "r") as ref, h5py.File(a.run, "r") as run:
        names = sorted(k for k in ref.keys() if isinstance(ref[k], h5py.Dataset))
        for name in names:
            r = ref[name][()]
            if name not in run:
                print(f"{name}: missing from {a.run}")
                bad += 1
                continue
            x = run[name][()]
            if r.shape != x.shape:
                print(f"{name}: shape {x.shape}, reference {r.shape}")
                bad += 1
                continue
            if r.tobytes() == x.tobytes():
                bitwise += 1
                print(f"{name}: bitwise equal")
                continue
            if not np.issubdtype(r.dtype, np.floating):
                diff = int(np.count_nonzero(r != x))
                print(f"{name}: {diff} of {r.size} integer values differ")
                bad += 1
                continue
            scale = float(np.max(np.abs(r))) if r.size else 0.0
            rel = float(np.max(np.abs(r - x))) / scale if scale > 0 else float("inf")
            ok = rel <= a.rtol
            bad += not ok
            print(f"{name}: max |difference| / max |reference| = {rel:.3e}{'' if ok else '  > ' + str(a.rtol)}")
    print(f"compare-checkpoints: {len(names)} datasets, {bitwise} bitwise equal, {bad} over tolerance or missing")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
