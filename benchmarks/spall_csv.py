"""What the benchmark scripts share: running spall, reading and writing
CSV files and interpolating a history (one copy, imported from the
scripts' folder)."""
import csv
import json
import os
import subprocess


def read_csv(filename):
    """The columns of a statistics.csv or probes.csv, by name without the
    unit ("p0_vz [m/s]" -> "p0_vz"); rows of another length (a run that
    stopped mid-row) are skipped."""
    with open(filename) as f:
        rows = list(csv.reader(f))
    names = [n.split(' [')[0].strip() for n in rows[0]]
    cols = {n: [] for n in names}
    for r in rows[1:]:
        if len(r) != len(names):
            continue
        for n, x in zip(names, r):
            cols[n].append(float(x))
    return cols


def interpolate(t, f, x):
    """f at x from the samples f(t) (t ascending): linear, clamped at the
    ends (as in tests/coupling/wave_interface.cc)."""
    lo, hi = 0, len(t)
    while lo < hi:
        mid = (lo + hi) // 2
        if t[mid] < x:
            lo = mid + 1
        else:
            hi = mid
    k = lo
    if k == 0:
        return f[0]
    if k >= len(t):
        return f[-1]
    a = (x - t[k - 1]) / (t[k] - t[k - 1])
    return (1 - a) * f[k - 1] + a * f[k]


def run_spall(args, out, name=None):
    """Run the command @p args (a spall run writing into @p out); raise
    RuntimeError with the command and its output if it fails. Returns its
    output (stdout and stderr) and the parsed <out>/summary.json."""
    p = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       text=True)
    if p.returncode != 0:
        raise RuntimeError('spall failed (%d) for %s:\n%s\n%s'
                           % (p.returncode, name or out, ' '.join(args),
                              p.stdout[-3000:]))
    with open(os.path.join(out, 'summary.json')) as f:
        return p.stdout, json.load(f)


def write_csv(filename, fields, rows):
    """The columns @p fields of the dicts @p rows into @p filename, floats
    with 6 significant digits."""
    with open(filename, 'w', newline='') as f:
        w = csv.writer(f)
        w.writerow(fields)
        for r in rows:
            w.writerow([('%.6g' % r[k]) if isinstance(r[k], float) else r[k]
                        for k in fields])
