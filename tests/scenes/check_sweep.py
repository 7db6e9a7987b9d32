#!/usr/bin/env python3
"""Check the tables of `spall sweep` against the runs' own summaries.

    check_sweep.py DIRECTORY V1 [V2 ...] [--same-as OTHER_DIRECTORY]

DIRECTORY/sweep.csv must have one row per velocity, in the order given, each
completed, its striking velocity V (to 1e-9 relative: the CSV has ten
digits), its residual velocity, perforation flag and wall time those of
DIRECTORY/v<V>/summary.json (the same 1e-9), and DIRECTORY/sweep.json the
same velocities, n_runs, and the keys of the fit and the ballistic limit.
With --same-as, the residual velocities must equal those of the sweep in
OTHER_DIRECTORY exactly (the same serial runs, e.g. started under mpirun).
Exits 1 naming every difference.
"""
import csv
import json
import os
import sys


def near(x, y, tol=1e-9):
    return abs(x - y) <= tol * max(abs(x), abs(y), 1e-300)


def rows(directory):
    with open(os.path.join(directory, "sweep.csv"), newline="") as f:
        reader = csv.reader(f)
        header = [h.split(" [")[0] for h in next(reader)]
        return [dict(zip(header, row)) for row in reader]


def main():
    args = sys.argv[1:]
    other = None
    if "--same-as" in args:
        i = args.index("--same-as")
        other = args[i + 1]
        del args[i:i + 2]
    directory, velocities = args[0], [float(v) for v in args[1:]]
    bad = []
    table = rows(directory)
    if len(table) != len(velocities):
        bad.append("%d rows, expected %d" % (len(table), len(velocities)))
    for row, v in zip(table, velocities):
        vs = float(row["striking_velocity"])
        if not near(vs, v):
            bad.append("row of %g: striking velocity %r" % (v, vs))
        if row["status"] != "completed":
            bad.append("row of %g: status %s" % (v, row["status"]))
        name = "v%g" % v
        if os.path.normpath(row["directory"]) != os.path.join(directory, name):
            bad.append("row of %g: directory %s" % (v, row["directory"]))
        with open(os.path.join(directory, name, "summary.json")) as f:
            summary = json.load(f)
        projectile = summary["projectile"]
        if not near(projectile["striking_velocity"], v):
            bad.append("%s/summary.json: striking velocity %r"
                       % (name, projectile["striking_velocity"]))
        if not near(float(row["residual_velocity"]),
                    projectile["residual_velocity"]):
            bad.append("row of %g: Vr %s, summary.json %r" % (
                v, row["residual_velocity"], projectile["residual_velocity"]))
        if row["perforated"] != ("true" if projectile["perforated"] else "false"):
            bad.append("row of %g: perforated %s" % (v, row["perforated"]))
        if not near(float(row["wall_time"]), summary["wall_time"]):
            bad.append("row of %g: wall time %s" % (v, row["wall_time"]))

    with open(os.path.join(directory, "sweep.json")) as f:
        result = json.load(f)
    if result["n_runs"] != len(velocities) or result["n_failed"] != 0:
        bad.append("sweep.json: n_runs %r, n_failed %r"
                   % (result["n_runs"], result["n_failed"]))
    if result["striking_velocities"] != velocities:
        bad.append("sweep.json: striking_velocities %r"
                   % result["striking_velocities"])
    for key in ("recht_ipson", "ballistic_limit", "ballistic_limit_uncertainty",
                "ballistic_limit_method", "bracket"):
        if key not in result:
            bad.append("sweep.json: no key %s" % key)

    if other is not None:
        theirs = rows(other)
        mine = [r["residual_velocity"] for r in table]
        if mine != [r["residual_velocity"] for r in theirs]:
            bad.append("residual velocities %r differ from %s's %r" % (
                mine, other, [r["residual_velocity"] for r in theirs]))

    for b in bad:
        print("check_sweep: " + b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
