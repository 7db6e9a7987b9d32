#!/usr/bin/env python3
"""Check the output of `spall study` (the cli tests).

    check_study.py DIRECTORY N_SPACINGS ORDER_LOW ORDER_HIGH [--analytic VALUE]

DIRECTORY/study.csv must have N_SPACINGS finished rows per series whose
quantity is that of the run's own summary.json (when the quantity is a
summary key) and whose error is quantity - reference (VALUE, or the series'
Richardson value of study.json); |error| must fall with the spacing; the
fitted order of each series in study.json must lie in [ORDER_LOW,
ORDER_HIGH], and so must the Richardson order; the Pareto flags must be
those of the (wall time, |error|) points (recomputed here). Exit 1 naming
what is wrong.
"""
import csv
import json
import math
import os
import sys


def fail(message):
    print("check_study: " + message)
    sys.exit(1)


def main():
    args = sys.argv[1:]
    analytic = None
    if "--analytic" in args:
        k = args.index("--analytic")
        analytic = float(args[k + 1])
        del args[k:k + 2]
    directory, n, low, high = args[0], int(args[1]), float(args[2]), float(args[3])
    summary = json.load(open(os.path.join(directory, "study.json")))
    with open(os.path.join(directory, "study.csv"), newline="") as f:
        reader = csv.reader(f)
        header = [h.split(" [")[0] for h in next(reader)]
        quantity = header[5]
        rows = [dict(zip(header, r)) for r in reader]
    if analytic is not None and summary.get("analytic_value") != analytic:
        fail("study.json analytic_value %s, expected %s"
             % (summary.get("analytic_value"), analytic))
    for r in rows:
        if not r[quantity].strip() and (r["error"].strip() or r["pareto"] == "true"):
            fail("%s: no quantity, but an error '%s' or a place on the front"
                 % (r["directory"], r["error"]))
    points = []
    for name, series in summary["series"].items():
        runs = [r for r in rows if r["series"] == name]
        if len(runs) != n or any(r["status"] != "completed" for r in runs):
            fail("series %s: %d rows, statuses %s" %
                 (name, len(runs), [r["status"] for r in runs]))
        reference = analytic if analytic is not None else series["richardson_value"]
        h = [float(r["spacing"]) for r in runs]
        if h != sorted(h):
            fail("series %s: the rows are not finest first: %s" % (name, h))
        errors = []
        for r in runs:
            q = float(r[quantity])
            if quantity.startswith("summary:"):
                own = json.load(open(os.path.join(r["directory"], "summary.json")))
                for key in quantity[len("summary:"):].split("."):
                    own = own[key]
                if abs(q - own) > 1e-9 * abs(own):
                    fail("%s: %s = %s in study.csv, %s in summary.json"
                         % (r["directory"], quantity, q, own))
            e = float(r["error"])
            if abs(e - (q - reference)) > 1e-8 * abs(reference):
                fail("%s: error %s is not q - reference = %s"
                     % (r["directory"], e, q - reference))
            errors.append(abs(e))
            points.append((float(r["wall_time"]), abs(e), r["pareto"] == "true",
                           r["directory"]))
        # Richardson: the finest error is an estimate, the others must fall.
        checked = errors if analytic is not None else errors[1:]
        for a, b in zip(checked, checked[1:]):
            if not a < b:
                fail("series %s: |error| does not fall with the spacing: %s"
                     % (name, errors))
        for key in ("fitted_order", "richardson_order"):
            p = series[key]
            if p is None or not low <= p <= high:
                fail("series %s: %s = %s, expected within [%s, %s]"
                     % (name, key, p, low, high))
        print("%s: fitted order %.3f, Richardson order %.3f, errors %s"
              % (name, series["fitted_order"], series["richardson_order"],
                 ", ".join("%.3g" % e for e in errors)))
    for cost, error, pareto, where in points:
        dominated = any(c <= cost and e <= error and (c < cost or e < error)
                        for c, e, _, _ in points)
        if pareto == dominated:
            fail("%s: pareto %s, but dominated %s" % (where, pareto, dominated))
    print("check_study: %d runs checked" % len(points))


if __name__ == "__main__":
    main()
