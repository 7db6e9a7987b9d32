#!/usr/bin/env python3
"""Plot the output of `spall sweep`.

    plot_sweep.py DIRECTORY

reads DIRECTORY/sweep.csv and DIRECTORY/sweep.json and writes
DIRECTORY/sweep.png: the residual velocity Vr of each run against its striking
velocity Vs (filled: perforated; open, at Vr = 0 as the fit counts them: not
perforated; crosses on the axis: failed runs), the Recht-Ipson fit
Vr = a (Vs^p - Vbl^p)^(1/p) with its ballistic limit Vbl and uncertainty, the
reference ballistic-limit band of the scene (Sweep/Reference ballistic limit
band) as a labelled shaded band if it sets one, and the experimental points of
Sweep/Experimental data (from sweep.json), one marker per citation, the
citation in the legend. spall runs this script itself after writing the
tables; run it by hand to re-plot. The PNG is written to a temporary name and
renamed, so that an interrupted run never leaves half a file.
"""

import argparse
import json
import os

from matplotlib_or_exit import number, pyplot, read_rows, save_png

plt = pyplot()

MARKERS = ["s", "^", "D", "v", "P", "*", "X", "<", ">"]


def recht_ipson(a, p, vbl, vs):
    """Vr of the Recht-Ipson form (0 at and below the limit)."""
    if vs <= vbl:
        return 0.0
    return a * vs * (1.0 - (max(vbl, 0.0) / vs) ** p) ** (1.0 / p)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("directory", help="the output directory of "
                        "spall sweep (holds sweep.csv and sweep.json)")
    args = parser.parse_args()
    runs = read_rows(os.path.join(args.directory, "sweep.csv"))
    with open(os.path.join(args.directory, "sweep.json")) as f:
        summary = json.load(f)

    figure, axis = plt.subplots(figsize=(8, 6))
    finished = [r for r in runs if r["status"] in ("completed", "step limit")]
    perforated = [r for r in finished if r["perforated"] == "true"]
    stopped = [r for r in finished if r["perforated"] == "false"]
    failed = [r for r in runs if r not in finished]
    if perforated:
        axis.plot([number(r["striking_velocity"]) for r in perforated],
                  [number(r["residual_velocity"]) for r in perforated],
                  "o", color="C0", label="spall, perforated")
    if stopped:
        axis.plot([number(r["striking_velocity"]) for r in stopped],
                  [0.0] * len(stopped), "o", markerfacecolor="none",
                  color="C0", label="spall, not perforated (Vr counted as 0)")
    if failed:
        axis.plot([number(r["striking_velocity"]) for r in failed],
                  [0.0] * len(failed), "x", color="C3", markersize=9,
                  label="spall, run failed")

    velocities = [number(r["striking_velocity"]) for r in runs]
    experiment = summary.get("experimental_data")
    if experiment:
        velocities += experiment["striking_velocity"]
    band = summary.get("reference_band")
    if band:
        velocities += band
    top = 1.05 * max(velocities) if velocities else 1.0

    fit = summary.get("recht_ipson")
    limit = summary.get("ballistic_limit")
    uncertainty = summary.get("ballistic_limit_uncertainty")
    if fit:
        n = 400
        vs = [top * i / n for i in range(n + 1)]
        axis.plot(vs, [recht_ipson(fit["a"], fit["p"],
                                   fit["ballistic_limit"], v) for v in vs],
                  "-", color="C0",
                  label="Recht-Ipson fit: a = %.3g, p = %.3g%s"
                  % (fit["a"], fit["p"], " (held)" if fit["p_fixed"] else ""))
    if limit is not None:
        text = "spall ballistic limit %.4g m/s" % limit
        if uncertainty is not None:
            text += " ± %.3g" % uncertainty
            axis.axvspan(limit - uncertainty, limit + uncertainty,
                         color="C0", alpha=0.12, linewidth=0)
        axis.axvline(limit, color="C0", linestyle="--", linewidth=1,
                     label=text)

    if band:
        axis.axvspan(band[0], band[1], color="C1", alpha=0.25, linewidth=0,
                     label="%s: %.4g–%.4g m/s"
                     % (summary.get("reference_band_label", "reference"),
                        band[0], band[1]))

    if experiment:
        citations = []
        for c in experiment["citation"]:
            if c not in citations:
                citations.append(c)
        for k, citation in enumerate(citations):
            points = [(s, r) for s, r, c in zip(experiment["striking_velocity"],
                                                experiment["residual_velocity"],
                                                experiment["citation"])
                      if c == citation]
            axis.plot([s for s, _ in points], [r for _, r in points],
                      MARKERS[k % len(MARKERS)], color="C%d" % (2 + k % 7),
                      markerfacecolor="none", label=citation)

    axis.plot([0, top], [0, top], ":", color="0.6", linewidth=1,
              label="Vr = Vs")
    axis.set_xlim(0, top)
    axis.set_ylim(bottom=-0.02 * top)  # the points at Vr = 0 in full
    axis.set_xlabel("striking velocity Vs [m/s]")
    axis.set_ylabel("residual velocity Vr [m/s]")
    axis.grid(True, alpha=0.3)
    axis.legend(loc="upper left", fontsize="small")
    axis.set_title("spall sweep: " + os.path.basename(summary.get("scene", "")))
    figure.tight_layout()
    save_png(figure, os.path.join(args.directory, "sweep.png"))




if __name__ == "__main__":
    main()
