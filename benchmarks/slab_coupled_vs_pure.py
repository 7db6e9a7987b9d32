#!/usr/bin/env python3
"""The coupled slab's back-face history against pure EFG and pure FE
(issue 13; doc/coupling.md, "Oblique, shear and curved interfaces").

Runs build/spall on parameter_files/slab-impact-zone-3d.prm (5 mm, 129,600
cells, 120 us; one thread) four times: coupled with the default weights
(layers), coupled with Coupling/Weight profile = depth (the rule before
issue 13), efg and fe. Prints, for the probe's v_z (back face, in the EFG
zone): the value at 107 us (where the old coupled run had its late
excursion), and the largest difference over the run of each coupled run
from efg and from fe, also as a fraction of fe's peak |v_z|; and efg
against fe. About a minute in all.

  /usr/bin/python3 benchmarks/slab_coupled_vs_pure.py [--binary build/spall] [--smoke]

--smoke (ctest benchmarks/slab_coupled_vs_pure): the slab at 2 cm cells to
30 us, so that every line runs in seconds; its numbers measure nothing.

--probe-line [--spacing H] [--threads N] instead runs coupled, efg and fe
at the spacing H (default 5 mm) with six probes on particle columns of the
2.5 mm lattice (five on the back face from r = 1.1 to 8.1 cm, one at
mid-depth on the axis: on a corner of the symmetry planes a back-face point
is covered by four particle supports at 2.5 mm, too few for the linear
basis) and prints, per probe, the largest difference over the run of each
pair as a fraction of fe's peak |v_z| there. At 2.5 mm (1,036,800 cells)
the three runs take about 12 minutes on 2 cores and 5 GB.
"""
import argparse, json, os, subprocess, sys, tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, '..'))
sys.path.insert(0, HERE)
from spall_csv import read_csv, interpolate  # noqa: E402

SCENE = os.path.join(ROOT, 'parameter_files', 'slab-impact-zone-3d.prm')
RUNS = [('coupled', []), ('coupled, depth weights', ['Coupling/Weight profile=depth']),
        ('efg', ['Discretization=efg']), ('fe', ['Discretization=fe'])]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--binary', default=os.path.join(ROOT, 'build', 'spall'))
    ap.add_argument('--smoke', action='store_true')
    ap.add_argument('--probe-line', action='store_true')
    ap.add_argument('--spacing', type=float, default=0.005)
    ap.add_argument('--threads', type=int, default=1)
    a = ap.parse_args()
    if a.probe_line:
        probe_line(a)
        return
    smoke = ['Geometry/Particle spacing=0.02', 'Time/End time=6e-5'] if a.smoke else []
    r = {}
    with tempfile.TemporaryDirectory() as scratch:
        for i, (name, sets) in enumerate(RUNS):
            out = os.path.join(scratch, str(i))
            args = [a.binary, SCENE, '--threads', '1']
            for s in ['Output/Write particles=false', 'Output/Write FE mesh=false',
                      'Output/Test mode=true', 'Output/Output directory=' + out] + smoke + sets:
                args += ['--set', s]
            subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
            p = read_csv(os.path.join(out, 'probes.csv'))
            summary = json.load(open(os.path.join(out, 'summary.json')))
            r[name] = (p['time'], p['p0_vz'], summary)
    peak = max(abs(v) for v in r['fe'][1])
    if not peak > 0:
        sys.exit('the wave has not reached the probe (fe peak |v_z| = 0)')

    def difference(a, b):
        ta, va, _ = r[a]
        tb, vb, _ = r[b]
        return max(abs(interpolate(ta, va, t) - interpolate(tb, vb, t)) for t in tb)

    for name, _ in RUNS:
        t, v, s = r[name]
        print('%-24s band cells %5s, tie rows %6s, steps %d, v_z(107 us) = %+.4f m/s, '
              'peak %.4f m/s' % (name, s.get('n_band_cells', 0),
                                  s.get('n_coupling_constraints', 0), s['n_steps'],
                                  interpolate(t, v, 1.07e-4), max(abs(x) for x in v)))
    for a_, b_ in [('coupled', 'efg'), ('coupled, depth weights', 'efg'), ('coupled', 'fe'),
                   ('coupled, depth weights', 'fe'), ('efg', 'fe')]:
        d = difference(a_, b_)
        print('max |%s - %s| over the run: %.4f m/s = %.1f %% of the fe peak'
              % (a_, b_, d, 100 * d / peak))


PROBES = [(0.01125, 0.00125, 0.18), (0.02125, 0.01125, 0.18), (0.03125, 0.02125, 0.18),
          (0.04125, 0.00125, 0.18), (0.08125, 0.00125, 0.18), (0.00125, 0.00125, 0.09)]


def probe_line(a):
    sets = ['Geometry/Particle spacing=%g' % a.spacing,
            'Output/Probe points=' + '; '.join('%g, %g, %g' % p for p in PROBES)]
    if a.smoke:
        sets += ['Time/End time=6e-5']
    r = {}
    with tempfile.TemporaryDirectory() as scratch:
        for name in ['coupled', 'efg', 'fe']:
            out = os.path.join(scratch, name)
            args = [a.binary, SCENE, '--threads', str(a.threads)]
            for s in ['Output/Write particles=false', 'Output/Write FE mesh=false',
                      'Output/Output interval=0', 'Output/Test mode=true',
                      'Output/Output directory=' + out, 'Discretization=' + name] + sets:
                args += ['--set', s]
            subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
            r[name] = read_csv(os.path.join(out, 'probes.csv'))
    print('spacing %g m; largest difference of v_z over the run, %% of the fe peak at the probe'
          % a.spacing)
    print('probe (x, y, z) [m]            fe peak [m/s]  efg-fe  coupled-fe  coupled-efg')
    for k, p in enumerate(PROBES):
        c = 'p%d_vz' % k
        t = r['fe']['time']
        peak = max(abs(v) for v in r['fe'][c])
        if not peak > 0:
            sys.exit('the wave has not reached probe %d' % k)

        def diff(x, y):
            return 100 * max(abs(interpolate(r[x]['time'], r[x][c], tt) -
                                 interpolate(r[y]['time'], r[y][c], tt)) for tt in t) / peak
        print('(%.5f, %.5f, %.3f)  %12.4f  %5.1f %%  %8.1f %%  %9.1f %%'
              % (p + (peak, diff('efg', 'fe'), diff('coupled', 'fe'), diff('coupled', 'efg'))))


if __name__ == '__main__':
    main()
