#!/usr/bin/env python3
"""Plot the output of `spall ensemble`.

    plot_ensemble.py DIRECTORY

reads DIRECTORY/samples.csv, DIRECTORY/ensemble.json and
DIRECTORY/running_mean.csv and writes
- DIRECTORY/ensemble-band.png: per striking velocity Vs, the band between the
  5 % and 95 % percentiles of the residual velocity Vr of the samples, their
  median and mean, every sample (dots) and the deterministic run (the scene as
  written, a star) where the ensemble ran it;
- DIRECTORY/running-mean.png: the mean of Vr over the first n finished
  samples against n, with its 95 % confidence interval (Student's t), one
  curve per striking velocity.
spall runs this script itself after writing the tables; run it by hand to
re-plot. The PNGs are written to a temporary name and renamed, so that an
interrupted run never leaves half a file.
"""

import argparse
import json
import os

from matplotlib_or_exit import number, pyplot, read_rows, save_png

plt = pyplot()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("directory", help="the output directory of "
                        "spall ensemble (holds samples.csv, ensemble.json)")
    args = parser.parse_args()
    with open(os.path.join(args.directory, "ensemble.json")) as f:
        summary = json.load(f)
    samples = read_rows(os.path.join(args.directory, "samples.csv"))
    means = read_rows(os.path.join(args.directory, "running_mean.csv"))
    title = "spall ensemble: %s\n%d samples (%s)" % (
        os.path.basename(summary.get("scene", "")), summary["n_samples"],
        summary["sampling"])

    levels = sorted(summary["velocities"].values(),
                    key=lambda v: v["striking_velocity"] or 0.0)
    figure, axis = plt.subplots(figsize=(8, 6))
    vs, low, mid, high, mean = [], [], [], [], []
    for k, level in enumerate(levels):
        v = level["striking_velocity"]
        stats = level["residual_velocity"]
        if stats["n"] == 0:
            continue
        x = v if v is not None else 0.0
        vs.append(x)
        low.append(stats["p5"])
        mid.append(stats["p50"])
        high.append(stats["p95"])
        mean.append(stats["mean"])
        det = level.get("deterministic")
        if det and det.get("residual_velocity") is not None:
            axis.plot([x], [det["residual_velocity"]], "*", color="C3",
                      markersize=14, zorder=5,
                      label="deterministic run (scene as written)"
                      if k == 0 else None)
    finished = [s for s in samples
                if s["status"] in ("completed", "step limit")
                and s["residual_velocity"].strip()]
    axis.plot([number(s["striking_velocity"]) for s in finished],
              [number(s["residual_velocity"])
               if s["perforated"] == "true" else 0.0 for s in finished],
              ".", color="0.5", alpha=0.6,
              label="samples (Vr = 0 if not perforated)")
    if len(vs) > 1:
        axis.fill_between(vs, low, high, color="C0", alpha=0.25,
                          label="5-95 % band")
        axis.plot(vs, mid, "-", color="C0", label="median")
        axis.plot(vs, mean, "--", color="C0", label="mean")
    elif vs:
        axis.errorbar(vs, mid, yerr=[[mid[0] - low[0]], [high[0] - mid[0]]],
                      fmt="o", color="C0", capsize=8,
                      label="median, 5-95 % band")
        axis.plot(vs, mean, "x", color="C0", label="mean")
    axis.set_xlabel("striking velocity Vs [m/s]")
    axis.set_ylabel("residual velocity Vr [m/s]")
    axis.grid(True, alpha=0.3)
    axis.legend(loc="upper left", fontsize="small")
    axis.set_title(title)
    figure.tight_layout()
    save_png(figure, os.path.join(args.directory, "ensemble-band.png"))

    figure, axis = plt.subplots(figsize=(8, 6))
    by_velocity = {}
    for m in means:
        by_velocity.setdefault(m["striking_velocity"], []).append(m)
    for k, (v, points) in enumerate(sorted(by_velocity.items(),
                                           key=lambda p: number(p[0]) or 0)):
        n = [int(p["n"]) for p in points]
        colour = "C%d" % (k % 10)
        label = ("Vs = %.4g m/s" % number(v)) if v.strip() else "mean"
        axis.plot(n, [number(p["mean_residual_velocity"]) for p in points],
                  "-", color=colour, label=label)
        ci = [p for p in points if p["ci95_low"].strip()]
        axis.fill_between([int(p["n"]) for p in ci],
                          [number(p["ci95_low"]) for p in ci],
                          [number(p["ci95_high"]) for p in ci],
                          color=colour, alpha=0.2,
                          label="95 % confidence interval" if k == 0 else None)
    axis.set_xlabel("number of finished samples n")
    axis.set_ylabel("running mean of Vr [m/s]")
    axis.grid(True, alpha=0.3)
    axis.legend(loc="best", fontsize="small")
    axis.set_title(title)
    figure.tight_layout()
    save_png(figure, os.path.join(args.directory, "running-mean.png"))


if __name__ == "__main__":
    main()
