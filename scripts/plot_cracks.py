#!/usr/bin/env python3
"""Plot the crack pattern of a 2D run (plane strain or axisymmetric).

    plot_cracks.py DIRECTORY [--title TEXT]

reads DIRECTORY/cracks.csv (written by runs with Effects/Cracking = true:
time formed, particle, reference centre and unit normal, radius of each
crack) and writes DIRECTORY/cracks.png: every crack as its segment in the
reference configuration, coloured by the time it formed. In ParaView the
same cracks are cracks-NNNNN.vtu of solution.pvd, in the current
configuration. The PNG is written to a temporary name and renamed. Needs
matplotlib (Debian: python3-matplotlib, run with /usr/bin/python3).
"""
import argparse
import csv
import os
import sys

from matplotlib_or_exit import pyplot

plt = pyplot()
from matplotlib.collections import LineCollection  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("directory")
    parser.add_argument("--title", default=None)
    a = parser.parse_args()
    name = os.path.join(a.directory, "cracks.csv")
    with open(name) as f:
        rows = list(csv.DictReader(f))
    if rows and "xz" in rows[0]:
        sys.exit("plot_cracks.py: %s is a 3D run; open cracks-NNNNN.vtu in "
                 "ParaView instead" % name)
    segments, times = [], []
    for r in rows:
        x, y = float(r["xx"]), float(r["xy"])
        # The segment is normal to n: along t = (-n_y, n_x).
        tx, ty = -float(r["ny"]), float(r["nx"])
        a_ = float(r["radius"])
        segments.append([(x - a_ * tx, y - a_ * ty), (x + a_ * tx, y + a_ * ty)])
        times.append(1e6 * float(r["time"]))
    fig, ax = plt.subplots(figsize=(6, 7))
    if segments:
        lines = LineCollection(segments, array=times, cmap="viridis",
                               linewidths=1.2)
        ax.add_collection(lines)
        fig.colorbar(lines, ax=ax, label="time formed [us]")
        ax.autoscale()
    ax.set_aspect("equal")
    ax.invert_yaxis()
    ax.set_xlabel("x (r in axisymmetric) [m]")
    ax.set_ylabel("y (z in axisymmetric) [m]")
    ax.set_title(a.title or "%d cracks (reference configuration)" % len(rows))
    out = os.path.join(a.directory, "cracks.png")
    fig.tight_layout()
    fig.savefig(out + ".tmp.png", dpi=120)
    os.replace(out + ".tmp.png", out)
    print("wrote", out)


if __name__ == "__main__":
    main()
