#!/usr/bin/env python3
"""Plot the output of `spall material-point`.

    plot_material_point.py --path PATH [--dif] [--fc FC] PREFIX

reads PREFIX.csv and writes the stress-strain plot PREFIX.png; with --dif
(a rate sweep), also reads PREFIX-dif.csv and writes PREFIX-dif.png: the dynamic
increase factor of the model against the CEB-FIP Model Code 1990 curves for
tension and compression of concrete with compressive strength FC (Pa).
spall runs this script itself after writing the CSV files; run it by hand to
re-plot. Each PNG is written to a temporary name and renamed, so that an
interrupted run never leaves half a file.
"""

import argparse
import csv
import math
import os
import sys

from matplotlib_or_exit import pyplot, save_png

plt = pyplot()


def read_csv(filename):
    """Columns of a spall CSV file by name, without the " [unit]" part."""
    with open(filename, newline="") as f:
        reader = csv.reader(f)
        header = [h.split(" [")[0] for h in next(reader)]
        columns = {name: [] for name in header}
        for row in reader:
            for name, value in zip(header, row):
                columns[name].append(float(value))
    return columns


def ceb_fip_dif(rate, fc, tension):
    """CEB-FIP MC90 dynamic increase factor as quoted in
    data/README.md (the same formulas as
    Spall::Material::ceb_fip_dif, checked against its values below)."""
    fc0 = 10e6
    if tension:
        ratio = rate / 3e-6
        d = 1.0 / (10.0 + 6.0 * fc / fc0)
        if rate <= 30.0:
            return ratio ** (1.016 * d)
        return 10.0 ** (7.11 * d - 2.33) * ratio ** (1.0 / 3.0)
    ratio = rate / 30e-6
    a = 1.0 / (5.0 + 9.0 * fc / fc0)
    if rate <= 30.0:
        return ratio ** (1.026 * a)
    return 10.0 ** (6.156 * a - 2.0) * ratio ** (1.0 / 3.0)




def curves(path, c):
    """(label, x, y) of the stress-strain curves of one run, and the axis
    labels, for the path."""
    MPa = 1e-6
    n = len(c["time"])
    if path == "uniaxial tension" or path == "cycles":
        return ([("", c["eps_xx"], [s * MPa for s in c["sigma_xx"]])],
                "strain eps_xx [-]", "stress sigma_xx [MPa]")
    if path == "uniaxial compression":
        return ([("", [-e for e in c["eps_xx"]],
                  [-s * MPa for s in c["sigma_xx"]])],
                "compressive strain -eps_xx [-]",
                "compressive stress -sigma_xx [MPa]")
    if path == "triaxial compression":
        axial = [-s * MPa for s in c["sigma_xx"]]
        return ([("axial", [-e for e in c["eps_xx"]], axial),
                 ("lateral", [-e for e in c["eps_yy"]], axial)],
                "compressive strain: axial -eps_xx, lateral -eps_yy [-]",
                "axial compressive stress -sigma_xx [MPa]")
    if path == "hydrostatic compression":
        volumetric = [-(c["eps_xx"][i] + c["eps_yy"][i] + c["eps_zz"][i])
                      for i in range(n)]
        return ([("", volumetric, [p * MPa for p in c["pressure"]])],
                "volumetric compressive strain -tr(eps) [-]",
                "pressure [MPa]")
    if path == "pure shear":
        return ([("", [2.0 * e for e in c["eps_xy"]],
                  [s * MPa for s in c["sigma_xy"]])],
                "engineering shear strain 2 eps_xy [-]",
                "shear stress sigma_xy [MPa]")
    raise SystemExit("plot_material_point.py: unknown path '%s'" % path)


def plot_stress_strain(prefix, path):
    columns = read_csv(prefix + ".csv")
    runs = []
    if "strain_rate" in columns:
        rates = columns["strain_rate"]
        for rate in sorted(set(rates)):
            rows = [i for i, r in enumerate(rates) if r == rate]
            runs.append(("%g /s" % rate,
                         {k: [v[i] for i in rows] for k, v in columns.items()}))
    else:
        runs.append(("", columns))

    figure, axes = plt.subplots(figsize=(6.4, 4.8))
    for run_label, c in runs:
        lines, xlabel, ylabel = curves(path, c)
        for line_label, x, y in lines:
            label = ", ".join(s for s in (run_label, line_label) if s)
            axes.plot(x, y, "--" if line_label == "lateral" else "-",
                      label=label or None)
    axes.set_xlabel(xlabel)
    axes.set_ylabel(ylabel)
    axes.set_title("material point: " + path)
    axes.grid(True, alpha=0.3)
    if any(line.get_label() and not line.get_label().startswith("_")
           for line in axes.get_lines()):
        axes.legend()
    save_png(figure, prefix + ".png")


def plot_dif(prefix, path, fc):
    c = read_csv(prefix + "-dif.csv")
    rates = c["strain_rate"]
    # The CSV holds ten significant digits.
    for i, rate in enumerate(rates):
        for column, tension in (("ceb_fip_tension", True),
                                ("ceb_fip_compression", False)):
            expected = ceb_fip_dif(rate, fc, tension)
            if abs(c[column][i] - expected) > 1e-8 * abs(expected):
                raise SystemExit(
                    "plot_material_point.py: %s at %g /s is %.9e in the CSV "
                    "but %.9e by the formula: the two implementations differ"
                    % (column, rate, c[column][i], expected))

    low = math.log10(min(rates)) - 1.0
    high = math.log10(max(rates)) + 1.0
    grid = [10.0 ** (low + (high - low) * k / 200.0) for k in range(201)]
    figure, axes = plt.subplots(figsize=(6.4, 4.8))
    axes.semilogx(grid, [ceb_fip_dif(r, fc, True) for r in grid], "-",
                  color="tab:red", label="CEB-FIP 1990, tension")
    axes.semilogx(grid, [ceb_fip_dif(r, fc, False) for r in grid], "-",
                  color="tab:blue", label="CEB-FIP 1990, compression")
    axes.semilogx(rates, c["dif"], "ko-",
                  label="model, %s (peak / peak at %g /s)" % (path, rates[0]))
    axes.set_xlabel("strain rate [1/s]")
    axes.set_ylabel("dynamic increase factor [-]")
    axes.set_title("rate sweep, CEB-FIP curves for fc = %g MPa" % (fc * 1e-6))
    axes.grid(True, which="both", alpha=0.3)
    axes.legend()
    save_png(figure, prefix + "-dif.png")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("prefix", help="the Output file prefix")
    parser.add_argument("--path", required=True,
                        help="the Path of the material-point file")
    parser.add_argument("--dif", action="store_true",
                        help="also plot PREFIX-dif.csv (a rate sweep)")
    parser.add_argument("--fc", type=float, default=48e6,
                        help="CEB-FIP compressive strength [Pa]")
    arguments = parser.parse_args()
    plot_stress_strain(arguments.prefix, arguments.path)
    if arguments.dif:
        plot_dif(arguments.prefix, arguments.path, arguments.fc)


if __name__ == "__main__":
    sys.exit(main())
