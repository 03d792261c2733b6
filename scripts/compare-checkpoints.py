#!/usr/bin/env python3
"""Compare two tlsph checkpoints (or frames) field by field: a GPU run against its host reference.

    compare-checkpoints.py REFERENCE.h5 RUN.h5 [--rtol 1e-12] [--attributes]

For every dataset of the reference it prints whether the run's is bitwise equal, else the largest
difference relative to the reference field's largest magnitude. Exits 1 if a dataset is missing,
has another shape, or differs by more than RTOL (integer datasets must be equal), else 0. Rows are
in global-id order in both files, whatever the device or the number of ranks. --attributes also
compares the files' numeric attributes (time, step, the energy and work accounts) bitwise; text
attributes (the build, the case) are not compared.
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
    ap.add_argument("--attributes", action="store_true")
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
        attrs = 0
        if a.attributes:
            for key, r in ref.attrs.items():
                r = np.asarray(r)
                if r.dtype.kind not in "fiub":
                    continue
                attrs += 1
                if key not in run.attrs:
                    print(f"attribute {key}: missing from {a.run}")
                    bad += 1
                elif np.asarray(run.attrs[key]).tobytes() != r.tobytes():
                    print(f"attribute {key}: {np.asarray(run.attrs[key])!r}, reference {r!r}")
                    bad += 1
    if a.attributes:
        print(f"compare-checkpoints: {attrs} numeric attributes compared bitwise")
    print(f"compare-checkpoints: {len(names)} datasets, {bitwise} bitwise equal, {bad} over tolerance or missing")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
