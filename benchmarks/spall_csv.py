"""What the benchmark scripts share: reading Spall's CSV files and
interpolating a history (one copy, imported from the scripts' folder)."""
import csv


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
