#!/usr/bin/python3
"""Kalthoff-Winkler: the pair damage at the end of a run (particle scatter at the reference
positions, mirrored to the whole plate) and the crack angle, printed and drawn.

    /usr/bin/python3 cases/kalthoff_winkler/plot_kalthoff_winkler.py kw_out \
        --png kalthoff_winkler.png [--tip 0.05 0.025] [--radius 0.03]

Crack angle (the method README.md and tests/host_cases_regression.cpp use):
  1. the damage the run added, dD = pair_damage(end) - pair_damage(t = 0) per particle (the first
     frame holds only the pre-broken notch pairs, so the notch itself drops out);
  2. the particles with dD >= 0.2 whose reference positions lie within `radius` of the notch tip;
  3. the total-least-squares line through those reference positions (principal axis);
  4. the angle between the notch direction (+x) and that line, oriented away from the tip.
"""
import argparse
import glob
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def frame(path):
    with h5py.File(path, "r") as h:
        x = h["x"][:]
        X = x - h["displacement"][:]
        return X, h["pair_damage"][:], float(h.attrs["time"]), x


def crack_angle(X, dD, tip, radius, threshold=0.2):
    """Angle [deg] of the crack from the notch direction, points used, crack length [m]."""
    r = X[:, :2] - np.asarray(tip)
    d = np.hypot(r[:, 0], r[:, 1])
    sel = (dD >= threshold) & (d <= radius)
    if sel.sum() < 3:
        return float("nan"), int(sel.sum()), 0.0
    P = X[sel, :2]
    c = P.mean(axis=0)
    _, _, vt = np.linalg.svd(P - c)
    axis = vt[0]
    if np.dot(axis, c - np.asarray(tip)) < 0:
        axis = -axis
    return float(np.degrees(np.arctan2(axis[1], axis[0]))), int(sel.sum()), float(d[sel].max())


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--png", default="kalthoff_winkler.png")
    ap.add_argument("--tip", type=float, nargs=2, default=[0.05, 0.025])
    ap.add_argument("--radius", type=float, default=0.03)
    a = ap.parse_args()
    files = sorted(glob.glob(os.path.join(a.run, "particles_*.h5")))
    X0, D0, _, _ = frame(files[0])
    X, D, t, x = frame(files[-1])
    dD = D - D0
    angle, used, length = crack_angle(X, dD, a.tip, a.radius)
    print("t = %.3g us: crack angle %.1f deg from %d particles (dD >= 0.2 within %.0f mm of the tip), "
          "crack reaches %.1f mm from the tip; max pair damage %.3f"
          % (t * 1e6, angle, used, a.radius * 1e3, length * 1e3, D.max()))
    fig, ax = plt.subplots(figsize=(5.5, 9))
    for sign in (1.0, -1.0):  # the half model and its mirror image across y = 0
        sc = ax.scatter(X[:, 0] * 1e3, sign * X[:, 1] * 1e3, c=D, s=1.0, cmap="inferno_r",
                        vmin=0, vmax=0.6, linewidths=0)
    tip = np.asarray(a.tip)
    if np.isfinite(angle):
        e = np.array([np.cos(np.radians(angle)), np.sin(np.radians(angle))])
        for sign in (1.0, -1.0):
            line = np.array([tip, tip + length * e]) * 1e3
            ax.plot(line[:, 0], sign * line[:, 1], "c--", lw=1.0)
    ax.set_title("pair damage at t = %.0f us (reference positions)\ncrack angle %.1f deg "
                 "(experiment about 70 deg)" % (t * 1e6, angle), fontsize=9)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm] (impact direction)")
    ax.set_ylabel("y [mm]")
    fig.colorbar(sc, ax=ax, label="broken fraction of the reference pairs", shrink=0.6, extend="max")
    fig.savefig(a.png, dpi=110, bbox_inches="tight")
    print("wrote", a.png)


if __name__ == "__main__":
    main()
