#!/usr/bin/env python3
"""Plot the output of `spall study` (the accuracy-cost study).

    plot_study.py DIRECTORY

reads DIRECTORY/study.csv and DIRECTORY/study.json and writes
DIRECTORY/study.png: on the left, |error| of the quantity of interest against
the wall time of each run (log-log), one marker and line per series
(discretisation, zone), the runs on the Pareto front (no other run both
cheaper and more accurate) ringed and joined; on the right, |error| against
the spacing with each series' fitted order in the legend. The reference of
the error is the scene's analytic value or each series' Richardson
extrapolation (study.json "reference"). spall runs this script itself; run
it by hand to re-plot. The PNG is written to a temporary name and renamed.
"""

import argparse
import csv
import json
import os

from matplotlib_or_exit import number, pyplot, save_png

plt = pyplot()

MARKERS = ["o", "s", "^", "D", "v", "P", "*", "X"]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("directory", help="the output directory of "
                        "spall study (holds study.csv and study.json)")
    args = parser.parse_args()
    with open(os.path.join(args.directory, "study.json")) as f:
        summary = json.load(f)
    with open(os.path.join(args.directory, "study.csv"), newline="") as f:
        reader = csv.reader(f)
        header = [h.split(" [")[0] for h in next(reader)]
        quantity = header[5]
        runs = [dict(zip(header, row)) for row in reader]

    figure, (cost_axis, h_axis) = plt.subplots(1, 2, figsize=(13, 5.5))
    names = []
    for r in runs:
        if r["series"] not in names:
            names.append(r["series"])
    for k, name in enumerate(names):
        points = [(number(r["wall_time"]), abs(number(r["error"])),
                   number(r["spacing"]))
                  for r in runs if r["series"] == name and r["error"].strip()
                  and r["wall_time"].strip() and number(r["error"]) != 0]
        if not points:
            continue
        points.sort()
        series = summary["series"].get(name, {})
        order = series.get("fitted_order")
        label = name + (", fitted order %.2f" % order
                        if order is not None else "")
        colour = "C%d" % (k % 10)
        marker = MARKERS[k % len(MARKERS)]
        cost_axis.loglog([p[0] for p in points], [p[1] for p in points],
                         marker + "-", color=colour, label=name)
        by_h = sorted(points, key=lambda p: p[2])
        h_axis.loglog([p[2] for p in by_h], [p[1] for p in by_h],
                      marker + "-", color=colour, label=label)
    front = sorted((number(r["wall_time"]), abs(number(r["error"])))
                   for r in runs if r["pareto"] == "true")
    if front:
        cost_axis.loglog([p[0] for p in front], [p[1] for p in front], "o",
                         markersize=14, markerfacecolor="none",
                         markeredgecolor="k", label="Pareto front")
        cost_axis.loglog([p[0] for p in front], [p[1] for p in front], "k:",
                         linewidth=1)
    reference = summary.get("reference", "")
    cost_axis.set_xlabel("wall time [s]")
    cost_axis.set_ylabel("|error| of %s" % quantity)
    h_axis.set_xlabel("%s [m]" % summary.get("resolution_entry", "spacing"))
    h_axis.set_ylabel("|error| of %s" % quantity)
    for axis in (cost_axis, h_axis):
        axis.grid(True, which="both", alpha=0.3)
        axis.legend(loc="best", fontsize="small")
    figure.suptitle("spall study: %s (reference: %s)"
                    % (os.path.basename(summary.get("scene", "")), reference),
                    fontsize="medium")
    figure.tight_layout()
    save_png(figure, os.path.join(args.directory, "study.png"))


if __name__ == "__main__":
    main()
