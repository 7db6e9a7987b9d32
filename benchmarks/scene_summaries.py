#!/usr/bin/env python3
"""Run the shipped scenes and compare their results between two builds.

A refactor must not change any result. `run` runs every scene of
parameter_files/ (the material-point files with `spall material-point`) with
one binary into one directory; `compare` then compares two such directories:
every number of every summary.json (except what measures the machine: wall
time, timers, memory, threads) and every number of statistics.csv,
probes.csv and the material-point CSVs, to a relative tolerance.

  python3 benchmarks/scene_summaries.py run --binary build/spall --out A \
          [--scenes wave-bar-efg-2d,...] [--threads 2] [--set "Sub/Entry=v"]
  python3 benchmarks/scene_summaries.py compare A B [--rtol 1e-12]

`compare` exits 1 if a number differs by more than rtol (relative to the
larger magnitude, with 1e-300 as the floor), a file or a key is present in
one directory only, or a run did not complete; it prints the largest
difference of each file.
"""
import argparse, csv, json, math, os, subprocess, sys, time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(HERE)
# What measures the machine, not the physics.
MACHINE_KEYS = {'wall_time', 'loop_wall_time', 'timers', 'cpu_timers', 'peak_memory_bytes',
                'peak_memory_scope', 'n_threads', 'scene'}


def shipped_scenes():
    files = sorted(f for f in os.listdir(os.path.join(SOURCE, 'parameter_files'))
                   if f.endswith('.prm'))
    return [f[:-4] for f in files]


def run(args):
    names = args.scenes.split(',') if args.scenes else shipped_scenes()
    binary = os.path.abspath(args.binary)
    os.makedirs(args.out, exist_ok=True)
    failed = []
    for name in names:
        scene = os.path.join(SOURCE, 'parameter_files', name + '.prm')
        if not os.path.exists(scene):
            sys.exit('scene_summaries: no scene %s' % scene)
        out = os.path.abspath(os.path.join(args.out, name))
        os.makedirs(out, exist_ok=True)
        sets = []
        for s in args.set or []:
            sets += ['--set', s]
        if name.startswith('material-point'):
            # The driver writes next to the Output prefix it is given.
            cmd = [binary, 'material-point', '--set',
                   'Material point/Output file=%s/point' % out] + sets + [scene]
        else:
            cmd = [binary, '--threads', str(args.threads), '--set',
                   'Output/Output directory=%s' % out] + sets + [scene]
        start = time.time()
        result = subprocess.run(cmd, cwd=out, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True)
        with open(os.path.join(out, 'run.log'), 'w') as log:
            log.write(' '.join(cmd) + '\n' + result.stdout)
        print('%-40s exit %d  %.1f s' % (name, result.returncode,
                                         time.time() - start), flush=True)
        if result.returncode != 0:
            failed.append(name)
    if failed:
        sys.exit('scene_summaries: failed: ' + ', '.join(failed))


def numbers_of_json(value, prefix=''):
    """(key path, value) of every leaf of a summary, machine keys left out."""
    if isinstance(value, dict):
        for k, v in value.items():
            if prefix == '' and k in MACHINE_KEYS:
                continue
            yield from numbers_of_json(v, prefix + '/' + k if prefix else k)
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield from numbers_of_json(v, '%s[%d]' % (prefix, i))
    else:
        yield prefix, value


def rows_of_csv(path):
    with open(path) as f:
        lines = [l for l in f if not l.startswith('#')]
    return list(csv.reader(lines))


def difference(a, b):
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) \
            and not isinstance(a, bool) and not isinstance(b, bool):
        if math.isnan(a) and math.isnan(b):
            return 0.0
        scale = max(abs(a), abs(b), 1e-300)
        return abs(a - b) / scale if a != b else 0.0
    return 0.0 if a == b else math.inf


def as_number(text):
    try:
        return float(text)
    except ValueError:
        return text


def compare_files(a, b):
    """Largest relative difference of two summaries or CSV files, and where."""
    worst, where = 0.0, ''
    if a.endswith('.json'):
        with open(a) as f:
            ja = dict(numbers_of_json(json.load(f)))
        with open(b) as f:
            jb = dict(numbers_of_json(json.load(f)))
        for key in sorted(set(ja) | set(jb)):
            if key not in ja or key not in jb:
                return math.inf, key + ' (in one file only)'
            d = difference(ja[key], jb[key])
            if d > worst:
                worst, where = d, key
        return worst, where
    ra, rb = rows_of_csv(a), rows_of_csv(b)
    if len(ra) != len(rb):
        return math.inf, '%d rows against %d' % (len(ra), len(rb))
    for i, (x, y) in enumerate(zip(ra, rb)):
        if len(x) != len(y):
            return math.inf, 'row %d: %d columns against %d' % (i, len(x), len(y))
        for j, (p, q) in enumerate(zip(x, y)):
            d = difference(as_number(p), as_number(q))
            if d > worst:
                worst, where = d, 'row %d column %d (%s vs %s)' % (i, j, p, q)
    return worst, where


def compared_files(directory):
    found = set()
    for root, _, files in os.walk(directory):
        for f in files:
            if f == 'summary.json' or f.endswith('.csv'):
                found.add(os.path.relpath(os.path.join(root, f), directory))
    return found


def compare(args):
    fa, fb = compared_files(args.a), compared_files(args.b)
    bad = []
    if not fa:
        sys.exit('scene_summaries: no results in %s' % args.a)
    for f in sorted(fa | fb):
        if f not in fa or f not in fb:
            bad.append(f)
            print('%-60s only in %s' % (f, args.a if f in fa else args.b))
            continue
        pa, pb = os.path.join(args.a, f), os.path.join(args.b, f)
        if f.endswith('summary.json'):
            for p in (pa, pb):
                with open(p) as s:
                    status = json.load(s).get('status')
                if status != 'completed':
                    bad.append(f)
                    print('%-60s status %s in %s' % (f, status, p))
        worst, where = compare_files(pa, pb)
        ok = worst <= args.rtol
        if not ok:
            bad.append(f)
        print('%-60s %s max rel. diff %.3g %s' % (f, 'ok  ' if ok else 'DIFF',
                                                  worst, where))
    print('%d files compared, %d differ (rtol %g)' % (len(fa | fb), len(bad),
                                                       args.rtol))
    sys.exit(1 if bad else 0)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    sub = parser.add_subparsers(dest='command', required=True)
    r = sub.add_parser('run')
    r.add_argument('--binary', default=os.path.join(SOURCE, 'build', 'spall'))
    r.add_argument('--out', required=True)
    r.add_argument('--scenes', default='')
    r.add_argument('--threads', type=int, default=2)
    r.add_argument('--set', action='append')
    c = sub.add_parser('compare')
    c.add_argument('a')
    c.add_argument('b')
    c.add_argument('--rtol', type=float, default=1e-12)
    args = parser.parse_args()
    run(args) if args.command == 'run' else compare(args)


if __name__ == '__main__':
    main()
