#!/usr/bin/env python3
"""Issue 13's block-with-hole must-show: peak stresses at probes inside and
outside a curved (cylindrical) EFG zone, coupled against a pure-FE
reference two refinements finer (doc/coupling.md, "A curved 3D zone on an
O-grid").

Runs build/spall on parameter_files/block-with-hole-curved-coupled.prm
(one thread): coupled, efg and fe at the run's Mesh size h (default the
scene's 1 cm), fe at h/2 (to show how far the reference has converged), and
the pure-FE reference at h / 2^refinements (default h/4). Each mesh keeps the
scene's radial grading per length: Geometry/Mesh/Parameters = q=1.1^(h/1 cm).
Prints, per probe and stress component (sxx, syy, szz, sxy, syz, sxz): the
peak of each run (the largest |value| in probes.csv), its
relative difference to the reference's, (run - ref) / |ref|, whether the
must-show's criterion applies (efg and fe both within 5 % of the reference)
and, where it does, whether the coupled run is within 5 % too.

  /usr/bin/python3 benchmarks/curved_zone.py [--binary build/spall]
      [--spacing 0.01] [--refinements 2] [--keep DIR [--reuse]]
      [--set 'Coupling/Weight profile=depth' ...] [--csv FILE] [--smoke]

--set goes to the coupled run only. --keep DIR keeps the runs in DIR/<run>;
with --reuse a run whose DIR/<run>/summary.json says "completed" and whose
recorded command line is the same is not run again (the reference at h/4
takes about 10 minutes). --smoke (ctest benchmarks/curved_zone): h = 2 cm,
one refinement, no h/2 run, 30 us, so that every line runs in seconds; its
numbers measure nothing.
"""
import argparse, json, math, os, subprocess, sys, tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, '..'))
sys.path.insert(0, HERE)
from spall_csv import read_csv  # noqa: E402

SCENE = os.path.join(ROOT, 'parameter_files', 'block-with-hole-curved-coupled.prm')
COMPONENTS = ['sxx', 'syy', 'szz', 'sxy', 'syz', 'sxz']
BOUND = 0.05  # the must-show's 5 %


def mesh_sets(h):
    """Mesh size h and the O-grid's radial growth factor that keeps the
    scene's grading (q = 1.1 per ray cell at 1 cm) per length."""
    return ['Geometry/Mesh/Mesh size=%g' % h,
            'Geometry/Mesh/Parameters=q=%.6f' % 1.1 ** (h / 0.01)]


def run(binary, name, sets, directory, reuse):
    out = os.path.join(directory, name)
    args = [binary, SCENE, '--threads', '1']
    for s in ['Output/Write particles=false', 'Output/Write FE mesh=false',
              'Output/Output directory=' + out] + sets:
        args += ['--set', s]
    # What the run depends on: the binary, the scene and the entries set,
    # not where its output goes (so that a copied DIR is reused too).
    what = [x for x in args if not x.startswith('Output/Output directory=')]
    record = os.path.join(out, 'command.json')
    summary_file = os.path.join(out, 'summary.json')
    if not (reuse and os.path.exists(summary_file) and os.path.exists(record)
            and json.load(open(record)) == what
            and json.load(open(summary_file)).get('status') == 'completed'):
        subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
        json.dump(what, open(record, 'w'))
    summary = json.load(open(summary_file))
    if summary.get('status') != 'completed':
        sys.exit('%s: %s' % (name, summary.get('message', summary.get('status'))))
    return read_csv(os.path.join(out, 'probes.csv')), summary


def peak(values):
    """The largest magnitude: a component's sign at its peak may differ
    between the runs where tension and compression peaks are alike."""
    return max(abs(v) for v in values)


def relative(value, reference):
    return (value - reference) / abs(reference) if reference != 0 else math.nan


def percent(x):
    """A relative difference in %; beyond 999 % (a component that is
    nearly zero in the reference) only its sign."""
    if math.isnan(x):
        return '-'
    return '%+.1f' % (100 * x) if abs(x) < 9.99 else ('>+999' if x > 0 else '<-999')


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--binary', default=os.path.join(ROOT, 'build', 'spall'))
    ap.add_argument('--spacing', type=float, default=0.01)
    ap.add_argument('--refinements', type=int, default=2)
    ap.add_argument('--keep')
    ap.add_argument('--reuse', action='store_true')
    ap.add_argument('--set', action='append', default=[], dest='sets')
    ap.add_argument('--csv')
    ap.add_argument('--smoke', action='store_true')
    a = ap.parse_args()
    h, refinements, common, half = a.spacing, a.refinements, [], True
    if a.smoke:
        h, refinements, half = 0.02, 1, False
        common = ['Time/End time=3e-5']
    h_ref = h / 2 ** refinements
    runs = [('coupled', mesh_sets(h) + a.sets), ('efg', mesh_sets(h) + ['Discretization=efg']),
            ('fe', mesh_sets(h) + ['Discretization=fe'])]
    if half and refinements > 1:
        runs.append(('fe h/2', mesh_sets(h / 2) + ['Discretization=fe']))
    runs.append(('reference', mesh_sets(h_ref) + ['Discretization=fe']))

    results = {}
    with tempfile.TemporaryDirectory() as scratch:
        directory = a.keep or scratch
        os.makedirs(directory, exist_ok=True)
        for name, sets in runs:
            results[name] = run(a.binary, name.replace(' ', '_').replace('/', ''),
                                common + sets, directory, a.reuse)

    print('block with hole, curved zone: runs at h = %g m, reference fe at h = %g m'
          % (h, h_ref))
    for name, (_, s) in results.items():
        print('  %-9s particles %6d, FE cells %7d, band cells %5d, tie rows %6d, '
              'steps %4d, wall %7.1f s' % (name, s.get('n_particles', 0), s.get('n_fe_cells', 0),
                                           s.get('n_band_cells', 0),
                                           s.get('n_coupling_constraints', 0), s['n_steps'],
                                           s['wall_time']))
    reads = results['coupled'][1].get('probe_reads', [])
    names = [n for n, _ in runs if n != 'reference']
    header = (['probe', 'reads', 'comp', 'reference [MPa]'] +
              ['%s [MPa]' % n for n in names] + ['%s vs ref [%%]' % n for n in names] +
              ['applies', 'holds'])
    rows = []
    n_probes = len(reads) or sum(1 for k in results['reference'][0] if k.endswith('_sxx'))
    for p in range(n_probes):
        for c in COMPONENTS:
            column = 'p%d_%s' % (p, c)
            ref = peak(results['reference'][0][column])
            values = [peak(results[n][0][column]) for n in names]
            diffs = [relative(v, ref) for v in values]
            d = dict(zip(names, diffs))
            applies = abs(d['efg']) <= BOUND and abs(d['fe']) <= BOUND
            holds = abs(d['coupled']) <= BOUND if applies else None
            rows.append([p, reads[p] if p < len(reads) else '', c, ref] + values + diffs +
                        [applies, holds])

    print('| ' + ' | '.join(header) + ' |')
    print('|' + '---|' * len(header))
    for r in rows:
        k = len(names)
        cells = ([str(r[0]), r[1], r[2], '%.3f' % (r[3] / 1e6)] +
                 ['%.3f' % (v / 1e6) for v in r[4:4 + k]] +
                 [percent(x) for x in r[4 + k:4 + 2 * k]] +
                 ['yes' if r[-2] else 'no', '-' if r[-1] is None else
                  ('yes' if r[-1] else '**no**')])
        print('| ' + ' | '.join(cells) + ' |')
    applying = [r for r in rows if r[-2]]
    failing = [r for r in applying if not r[-1]]
    print('criterion applies to %d of %d probe components; the coupled run is within '
          '%g %% of the reference in %d of them'
          % (len(applying), len(rows), 100 * BOUND, len(applying) - len(failing)))
    if a.csv:
        with open(a.csv, 'w') as f:
            f.write(','.join(h_.replace(' ', '_') for h_ in header) + '\n')
            for r in rows:
                f.write(','.join(str(x) for x in r) + '\n')


if __name__ == '__main__':
    main()
