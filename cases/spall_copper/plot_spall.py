#!/usr/bin/python3
"""Spall of OFHC copper: free-surface velocity of the target vs time for the runs given, and the
damage / largest tension / failure along the target; prints the numbers quoted in README.md.
Works for the 3D column (spall_copper_290/305.yaml; cross-sections averaged) and the 1D runs.

    /usr/bin/python3 cases/spall_copper/plot_spall.py spall_290_out spall_305_out \
        [more runs ...] --png spall_copper.png
"""
import argparse
import csv
import glob
import json
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

RHO0, C0 = 8960.0, 3940.0  # paper section 5.4: density, Mie-Grueneisen C0 (bulk sound speed)
TARGET = (0.0, 0.002)  # [m] target reference extent in the case files
THICK = TARGET[1] - TARGET[0]


def frame_time(h):
    return float(h.attrs["time"])


def analyse(run):
    summary = json.load(open(os.path.join(run, "summary.json")))
    probes = json.load(open(os.path.join(run, "probes.json")))
    v0 = float("nan")
    for p in probes if isinstance(probes, list) else probes.get("probes", []):
        if p.get("name") == "v_free_surface" and p.get("expected") is not None:
            v0 = float(p["expected"])
    rows = list(csv.DictReader(open(os.path.join(run, "timeseries.csv"))))
    t = np.array([float(r["time"]) for r in rows])
    v = np.array([float(r["v_free_surface"]) for r in rows])
    ipk = int(np.argmax(v))
    imin = ipk + int(np.argmin(v[ipk:]))
    frames = sorted(glob.glob(os.path.join(run, "particles_*.h5")))
    with h5py.File(frames[0], "r") as h:  # frame 0: reference positions (rows in gid order)
        X = h["x"][:, 0].copy()
        sel = h["body"][:] == 1
    # Cross-sections of the target: particles with the same reference x.
    xs = np.round(X[sel] / 1e-7).astype(np.int64)
    keys, slice_of = np.unique(xs, return_inverse=True)
    Xslice = keys * 1e-7
    count = np.bincount(slice_of)

    def per_slice(values):
        return np.bincount(slice_of, weights=values) / count

    tension = np.full(len(keys), -np.inf)
    first_fail_t, first_fail_x = None, None
    for f in frames:
        with h5py.File(f, "r") as h:
            tension = np.maximum(tension, per_slice(h["stress"][:, 0][sel]))
            failed = h["failed"][:][sel]
            if first_fail_t is None and failed.any():
                first_fail_t = frame_time(h)
                first_fail_x = float(np.mean(X[sel][failed > 0]))
    with h5py.File(frames[-1], "r") as h:
        damage = per_slice(h["damage"][:][sel])
        failed = h["failed"][:][sel]
        intact = per_slice((failed == 0).astype(float))
        x_end = np.bincount(slice_of, weights=h["x"][:, 0][sel] * (failed == 0), minlength=len(keys))
        x_end = x_end / np.maximum(intact * count, 1)
        t_end = frame_time(h)
    # Separation: the opening between neighbouring cross-sections of intact particles beyond
    # their reference spacing (failed particles have lost every bond and fly freely).
    keep = intact > 0
    opening = np.diff(x_end[keep]) - np.diff(Xslice[keep])
    k = int(np.argmax(opening))
    Xk = Xslice[keep]
    dx = float(np.median(np.diff(Xslice)))
    out = {
        "run": run,
        "dimension": summary["dimension"],
        "particles": summary["particles"],
        "impact_speed": v0,
        "v_peak": float(v[ipk]),
        "t_peak_us": float(t[ipk] * 1e6),
        "v_min_after_peak": float(v[imin]),
        "t_min_us": float(t[imin] * 1e6),
        "ring_up_after_min": float(v[imin:].max() - v[imin]),
        "du_pullback": float(v[ipk] - v[imin]),
        "sigma_sp_from_pullback_GPa": 0.5 * RHO0 * C0 * float(v[ipk] - v[imin]) / 1e9,
        "max_tension_GPa": float(tension.max() / 1e9),
        "max_tension_at_fraction": float((Xslice[int(np.argmax(tension))] - TARGET[0]) / THICK),
        "failed_particles": int(np.sum(failed > 0)),
        "max_damage": float(damage.max()),
        "largest_opening_um": float(opening[k] * 1e6),
        "separated": bool(opening[k] > dx),
        "opening_between_fractions": [float((Xk[k] - TARGET[0]) / THICK), float((Xk[k + 1] - TARGET[0]) / THICK)],
        "at_time_us": t_end * 1e6,
        "energy_error": summary["energy_error"],
        "wall_time_s": summary["wall_time_s"],
        "threads": summary["threads"],
        "particle_steps_per_second": summary["particle_steps_per_second"],
        "steps": summary["steps"],
    }
    if failed.any():
        fx = (X[sel][failed > 0] - TARGET[0]) / THICK
        out["failed_zone_fraction"] = [float(fx.min()), float(fx.max())]
        out["first_failure_us"] = first_fail_t * 1e6
        out["first_failure_at_fraction"] = (first_fail_x - TARGET[0]) / THICK
    return out, t, v, Xslice, damage, tension


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--png", default="spall_copper.png")
    a = ap.parse_args()
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(13, 4.8))
    ax3 = ax2.twinx()
    for run in a.runs:
        res, t, v, Xs, damage, tension = analyse(run)
        print(json.dumps(res, indent=1))
        spacing = THICK / len(Xs)
        label = "%g m/s, %dD, dx %g um%s" % (res["impact_speed"], res["dimension"], spacing * 1e6,
                                            ", spalls" if res["separated"] else "")
        (line,) = ax1.plot(t * 1e6, v, lw=1.2, label=label)
        ax1.axhline(res["impact_speed"], ls=":", lw=0.8, color=line.get_color())
        ax2.plot((Xs - TARGET[0]) / THICK, tension / 1e9, color=line.get_color(), lw=1.0)
        ax3.plot((Xs - TARGET[0]) / THICK, damage, ls="--", color=line.get_color(), lw=1.0)
    ax1.set_xlabel("time [us]")
    ax1.set_ylabel("target free-surface velocity [m/s]")
    ax1.set_title("free surface (dotted: impact speeds)")
    ax1.legend(fontsize=7)
    ax1.grid(alpha=0.3)
    ax2.set_xlabel("position in the target / target thickness (0: impact face)")
    ax2.set_ylabel("largest tensile sigma_xx over the run [GPa] (solid)")
    ax3.set_ylabel("final damage D (dashed; 1 = failed)")
    ax3.set_ylim(-0.02, 1.05)
    ax2.set_title("tension and damage along the target")
    ax2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.png, dpi=100)
    print("wrote", a.png)


if __name__ == "__main__":
    main()
