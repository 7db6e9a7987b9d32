#!/usr/bin/env python3
"""Plot the output of `spall compare`.

    plot_compare.py DIRECTORY

reads DIRECTORY/compare.csv and, for each discretisation in it, the run's
DIRECTORY/<discretization>/probes.csv (or, for a scene without probe points,
its statistics.csv), and writes DIRECTORY/compare.png: on the left the probe
histories of the three runs overlaid (sigma_xx above, velocity v_x below; the
kinetic and internal energy without probes), on the right bars of the wall
time, the peak memory and the largest energy balance error (a failed run's bar
hatched, and the title says so only then). Lines: one colour per run, one line
style per probe. It prints the title and the legend it drew. spall runs this
script itself after writing compare.csv; run it by hand to re-plot (with an
interpreter that has matplotlib, e.g. /usr/bin/python3 on Debian). The PNG is
written to a temporary name and renamed, so that an interrupted run never
leaves half a file.
"""

import argparse
import csv
import math
import os

from matplotlib_or_exit import number, pyplot, save_png

plt = pyplot()

# One colour per discretisation (lines and bars), one line style per probe.
COLOURS = {"coupled": "C0", "efg": "C1", "fe": "C2"}
STYLES = ["-", "--", ":", "-."]


def read_columns(filename):
    """Columns of a spall CSV file by name, without the " [unit]" part;
    None if the file does not exist."""
    if not os.path.exists(filename):
        return None
    with open(filename, newline="") as f:
        reader = csv.reader(f)
        header = [h.split(" [")[0] for h in next(reader)]
        columns = {name: [] for name in header}
        for row in reader:
            if len(row) != len(header):
                break  # a row cut off by a crash
            for name, value in zip(header, row):
                columns[name].append(float(value))
    return columns


def read_compare(filename):
    """The rows of compare.csv as dicts by column name (without units)."""
    with open(filename, newline="") as f:
        reader = csv.reader(f)
        header = [h.split(" [")[0] for h in next(reader)]
        return [dict(zip(header, row)) for row in reader]


def plot_histories(axes, directory, rows):
    """The probe (or energy) histories of every run that wrote them; returns
    the numbers of the probes drawn."""
    sigma, velocity = axes
    plotted = False
    drawn = set()
    for row in rows:
        name = row["discretization"]
        colour = COLOURS.get(name, "C7")
        probes = read_columns(os.path.join(directory, name, "probes.csv"))
        if probes is not None:
            t = [x * 1e6 for x in probes["time"]]
            p = 0
            while "p%d_sxx" % p in probes:
                style = STYLES[p % len(STYLES)]
                sigma.plot(t, [s * 1e-6 for s in probes["p%d_sxx" % p]],
                           style, color=colour, label="%s p%d" % (name, p))
                velocity.plot(t, probes["p%d_vx" % p], style, color=colour,
                              label="%s p%d" % (name, p))
                drawn.add(p)
                p += 1
            plotted = True
            continue
        statistics = read_columns(
            os.path.join(directory, name, "statistics.csv"))
        if statistics is not None:
            t = [x * 1e6 for x in statistics["time"]]
            sigma.plot(t, statistics["kinetic_energy"], color=colour,
                       label=name)
            velocity.plot(t, statistics["internal_energy"], color=colour,
                          label=name)
            plotted = True
    if any(read_columns(os.path.join(directory, r["discretization"],
                                     "probes.csv")) is not None
           for r in rows):
        sigma.set_ylabel("probe sigma_xx [MPa]")
        velocity.set_ylabel("probe v_x [m/s]")
    else:
        sigma.set_ylabel("kinetic energy [J]")
        velocity.set_ylabel("internal energy [J]")
    velocity.set_xlabel("time [us]")
    for a in axes:
        a.grid(True, alpha=0.3)
        if plotted:
            a.legend(fontsize="x-small", ncol=2)
    if drawn:
        sigma.set_title("histories (colour: run; line style: " + ", ".join(
            "p%d %s" % (p, STYLES[p % len(STYLES)]) for p in sorted(drawn))
            + ")")
    else:
        sigma.set_title("histories (colour: run)")
    return drawn


def plot_bars(axis, rows, column, label, log=False):
    """One bar per discretisation; a failed run's bar is hatched, a missing
    value is left out."""
    names, values, failed = [], [], []
    for row in rows:
        value = number(row.get(column, ""))
        names.append(row["discretization"])
        values.append(value if value is not None and math.isfinite(value)
                      else 0.0)
        failed.append(row["status"] == "failed")
    bars = axis.bar(names, values,
                    color=[COLOURS.get(n, "C7") for n in names])
    for bar, f in zip(bars, failed):
        if f:
            bar.set_hatch("//")
            bar.set_alpha(0.4)
    positive = [v for v in values if v > 0]
    if log and positive and max(positive) > 10 * min(positive):
        axis.set_yscale("log")  # only where the values span decades
    axis.set_ylabel(label)
    axis.grid(True, axis="y", alpha=0.3)




def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("directory", help="the output directory of "
                        "spall compare (holds compare.csv)")
    args = parser.parse_args()
    rows = read_compare(os.path.join(args.directory, "compare.csv"))

    figure = plt.figure(figsize=(13, 7.5))
    grid = figure.add_gridspec(6, 2, width_ratios=[2.2, 1])
    sigma = figure.add_subplot(grid[0:3, 0])
    velocity = figure.add_subplot(grid[3:6, 0], sharex=sigma)
    plot_histories((sigma, velocity), args.directory, rows)
    plot_bars(figure.add_subplot(grid[0:2, 1]), rows, "wall_time",
              "wall time [s]")
    plot_bars(figure.add_subplot(grid[2:4, 1]), rows, "peak_memory",
              "peak memory [MB]")
    plot_bars(figure.add_subplot(grid[4:6, 1]), rows,
              "max_energy_balance_error", "max energy balance error [-]",
              log=True)
    title = "spall compare: " + os.path.basename(
        os.path.normpath(args.directory))
    if any(row["status"] == "failed" for row in rows):
        title += " (hatched: failed)"
    figure.suptitle(title)
    figure.tight_layout()
    png = os.path.join(args.directory, "compare.png")
    legend = sigma.get_legend_handles_labels()[1]
    save_png(figure, png)
    # What the plot shows, for a reader of the log (and the tests).
    print("%s: title '%s'; %s; legend: %s" % (
        png, title, sigma.get_title(), ", ".join(legend) or "none"))


if __name__ == "__main__":
    main()
