#!/usr/bin/env python3
"""particles.png of `tlsph check CASE --write-particles DIR`: the initial particle cloud seen
along z, y and x (3D; one view in 2D, a strip in 1D), coloured by body.

    python3 scripts/plot_particles.py DIR [BODY_NAME ...]

Reads DIR/particles_000000000.h5 (datasets x and body, rows in global-id order).
"""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main():
    out = sys.argv[1]
    names = sys.argv[2:]
    with h5py.File(os.path.join(out, "particles_000000000.h5"), "r") as f:
        x = f["x"][:]
        body = f["body"][:]
        dim = int(f.attrs["dimension"])
    axes = "xyz"
    views = {3: [(0, 1), (0, 2), (1, 2)], 2: [(0, 1)], 1: [(0, 1)]}[dim]
    fig, ax = plt.subplots(1, len(views), figsize=(5.0 * len(views), 4.6), squeeze=False)
    size = max(0.2, min(8.0, 2.0e4 / max(len(x), 1)))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (a, b) in enumerate(views):
        axis = ax[0][k]
        for bi in np.unique(body):
            sel = body == bi
            label = names[bi] if bi < len(names) else "body %d" % bi
            label = label.replace("$", r"\$")  # a name is text, never matplotlib mathtext
            axis.scatter(x[sel, a], x[sel, b], s=size, color=colours[bi % len(colours)],
                         label="%s (%d)" % (label, sel.sum()), linewidths=0)
        axis.set_xlabel(axes[a] + " [m]")
        axis.set_ylabel(axes[b] + " [m]" if dim > 1 else "")
        axis.set_aspect("equal", adjustable="datalim")
        axis.set_title("seen along %s" % axes[3 - a - b] if dim == 3 else "particles")
    ax[0][0].legend(loc="best", fontsize=8, markerscale=max(1.0, 6.0 / size))
    fig.suptitle("%d particles at t = 0" % len(x))
    fig.tight_layout()
    fig.savefig(os.path.join(out, "particles.png"), dpi=110)


if __name__ == "__main__":
    main()
