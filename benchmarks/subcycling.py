#!/usr/bin/env python3
"""Subcycling (issue 10, item 5): the same run with and without it.

parameter_files/free-vibration-coupled-graded.prm is the free vibration of
free-vibration-coupled.prm (a free 40 x 8 cm plane-strain beam, EFG zone in
the middle) on a graded far field (meshes/beam-graded-2d.geo: 5 mm cells at
the zone, up to 4 cm at the ends), 20,000 steps. This runs it with
Time/Subcycling = true and = false, in alternating rounds, as coupled and as
pure FE (Discretization = fe, the zone's cells staying FE), and reports:

* the largest energy balance error of each run (statistics.csv, every
  Statistics interval = 100 steps, which is a multiple of every cycle);
* each probe's displacement history against the unsubcycled run's: max |u_sub
  - u_ref| over max |u_ref|, per component. (The velocity and stress
  histories of this scene carry the high-frequency modes of its initial
  field: two unsubcycled runs at safety factors 0.9 and 0.8 differ in them
  by as much as their peaks, so they measure nothing about subcycling; the
  script prints that comparison for the displacements as the floor.)
* the step loop's wall time and its "internal forces" part, medians over the
  rounds, and the speed-up (unsubcycled over subcycled, median of the
  rounds' ratios); the cells per level from the run's banner.

And the case it is for, a far field coarser than the particles: the 3D
Hanchak quarter at 749 m/s with 12 mm far-field cells, 3 particles per cell
edge (the 5.4x-cheaper configuration of doc/performance.md), whose global
step is the particles' and whose far field can take twice it: the step loop,
its internal forces and the residual velocity with and without subcycling
(--threads 2, as there).

  /usr/bin/python3 benchmarks/subcycling.py [--binary build/spall]
      [--repeat 3] [--threads 1] [--output doc/figures] [--smoke]
      [--no-hanchak]

Writes <output>/subcycling.{md,json} and, with matplotlib,
<output>/subcycling.png (probe 2's u_y and the energy error). --smoke (ctest
benchmarks/subcycling) runs 400 steps of the beam and 10 of the slab, one
round, into ./subcycling-smoke.
"""
import argparse, json, os, re, statistics, sys, tempfile
from spall_csv import read_csv, interpolate, run_spall  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, '..'))
SCENE = os.path.join(ROOT, 'parameter_files',
                     'free-vibration-coupled-graded.prm')
HANCHAK = os.path.join(ROOT, 'parameter_files',
                       'hanchak-48MPa-3d-quarter-coupled.prm')
HANCHAK_SET = ['FE/Integration=reduced', 'Geometry/Mesh/Mesh size=0.012',
               'Coupling/Particles per cell edge=3',
               'Coupling/Overlap width=0.0128',
               'Projectile/Striking velocity=749']


def spall(args, out):
    """Run spall with @p args into @p out; its output, summary.json and
    the cells per level of its banner."""
    stdout, summary = run_spall(args, out)
    levels = re.search(r'subcycling: FE cells advancing every ([^\n]*)',
                       stdout)
    return stdout, summary, levels


def run(binary, scratch, name, disc, subcycling, steps, threads, extra=()):
    out = os.path.join(scratch, name)
    args = [binary, SCENE, '--threads', str(threads),
            '--set', 'Discretization=' + disc,
            '--set', 'Time/Subcycling=' + ('true' if subcycling else 'false'),
            '--set', 'Time/Maximum number of steps=%d' % steps,
            '--set', 'Output/Output interval=1',
            '--set', 'Output/Write particles=false',
            '--set', 'Output/Write FE mesh=false',
            '--set', 'Output/Output directory=' + out] + list(extra)
    p, summary, levels = spall(args, out)
    stats = read_csv(os.path.join(out, 'statistics.csv'))
    probes = read_csv(os.path.join(out, 'probes.csv'))
    return {'summary': summary, 'stats': stats, 'probes': probes,
            'levels': levels.group(1) if levels else ''}


def run_hanchak(binary, scratch, name, subcycling, steps):
    out = os.path.join(scratch, name)
    args = [binary, HANCHAK, '--threads', '2',
            '--set', 'Time/Subcycling=' + ('true' if subcycling else 'false'),
            '--set', 'Output/Write particles=false',
            '--set', 'Output/Write FE mesh=false',
            '--set', 'Output/Output directory=' + out]
    for entry in HANCHAK_SET:
        args += ['--set', entry]
    if steps:
        args += ['--set', 'Time/Maximum number of steps=%d' % steps]
    p, summary, levels = spall(args, out)
    return summary, levels.group(1) if levels else ''


def displacement_difference(a, b):
    """Per displacement column of probes.csv: max |a - b| / max |b|, b at
    a's times (the runs take the same steps; the output times agree)."""
    result = {}
    for name in a['probes']:
        if not re.match(r'p\d+_u[xyz]$', name):
            continue
        tb, fb = b['probes']['time'], b['probes'][name]
        peak = max(abs(x) for x in fb)
        diff = max(abs(x - interpolate(tb, fb, t))
                   for t, x in zip(a['probes']['time'], a['probes'][name]))
        result[name] = diff / peak if peak > 0 else 0.0
    return result


def max_energy_error(r):
    return max(abs(x) for x in r['stats']['energy_balance_error'])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--binary', default=os.path.join(ROOT, 'build', 'spall'))
    ap.add_argument('--repeat', type=int, default=3)
    ap.add_argument('--threads', type=int, default=1)
    ap.add_argument('--output', default=os.path.join(ROOT, 'doc', 'figures'))
    ap.add_argument('--smoke', action='store_true')
    ap.add_argument('--no-hanchak', action='store_true')
    a = ap.parse_args()
    steps = 400 if a.smoke else 20000
    repeat = 1 if a.smoke else a.repeat
    output = os.path.abspath('subcycling-smoke') if a.smoke else a.output
    os.makedirs(output, exist_ok=True)
    scratch = tempfile.mkdtemp(prefix='spall-subcycling-')

    rows, runs = [], {}
    for disc in ('coupled', 'fe'):
        loop = {True: [], False: []}
        forces = {True: [], False: []}
        ratios = []
        for k in range(repeat):
            # Alternating: the machine's drift hits both alike.
            order = (False, True) if k % 2 == 0 else (True, False)
            this = {}
            for sub in order:
                r = run(a.binary, scratch, '%s-%s-%d' % (disc, sub, k), disc,
                        sub, steps, a.threads)
                this[sub] = r
                loop[sub].append(r['summary']['loop_wall_time'])
                forces[sub].append(r['summary']['timers']['internal forces'])
            ratios.append(this[False]['summary']['loop_wall_time'] /
                          this[True]['summary']['loop_wall_time'])
        runs[disc] = this
        floor = run(a.binary, scratch, '%s-sf08' % disc, disc, False,
                    int(steps * 0.9 / 0.8), a.threads,
                    ['--set', 'Time/Safety factor=0.8'])
        diff = displacement_difference(this[True], this[False])
        floor_diff = displacement_difference(floor, this[False])
        rows.append({
            'discretization': disc,
            'steps': this[True]['summary']['n_steps'],
            'levels': this[True]['levels'],
            'energy_error_subcycled': max_energy_error(this[True]),
            'energy_error_reference': max_energy_error(this[False]),
            'displacement_difference': diff,
            'displacement_difference_safety_0.8': floor_diff,
            'loop_subcycled_s': statistics.median(loop[True]),
            'loop_reference_s': statistics.median(loop[False]),
            'forces_subcycled_s': statistics.median(forces[True]),
            'forces_reference_s': statistics.median(forces[False]),
            'speed_up': statistics.median(ratios),
            'speed_up_rounds': ratios})

    hanchak = None
    if not a.no_hanchak:
        loop = {True: [], False: []}
        forces = {True: [], False: []}
        vr = {True: [], False: []}
        ratios = []
        levels = ''
        for k in range(repeat):
            order = (False, True) if k % 2 == 0 else (True, False)
            this = {}
            for sub in order:
                summary, lv = run_hanchak(a.binary, scratch,
                                          'hanchak-%s-%d' % (sub, k), sub,
                                          10 if a.smoke else 0)
                levels = lv or levels
                this[sub] = summary
                loop[sub].append(summary['loop_wall_time'])
                forces[sub].append(summary['timers']['internal forces'])
                vr[sub].append(summary['projectile']['residual_velocity'])
            ratios.append(this[False]['loop_wall_time'] /
                          this[True]['loop_wall_time'])
        hanchak = {'levels': levels,
                   'loop_subcycled_s': statistics.median(loop[True]),
                   'loop_reference_s': statistics.median(loop[False]),
                   'forces_subcycled_s': statistics.median(forces[True]),
                   'forces_reference_s': statistics.median(forces[False]),
                   'residual_velocity_subcycled': vr[True],
                   'residual_velocity_reference': vr[False],
                   'speed_up': statistics.median(ratios),
                   'speed_up_rounds': ratios}

    with open(os.path.join(output, 'subcycling.json'), 'w') as f:
        json.dump({'beam': rows, 'hanchak_3d_k3': hanchak}, f, indent=1)
    lines = ['| | cells advancing every 1, 2, 4, 8 steps | max energy error '
             'subcycled / not | largest probe displacement difference '
             '(safety 0.8 instead) | step loop subcycled / not [s] | '
             'internal forces subcycled / not [s] | speed-up |',
             '|---|---|---:|---:|---:|---:|---:|']
    for r in rows:
        name, d = max(r['displacement_difference'].items(),
                      key=lambda kv: kv[1])
        floor = max(r['displacement_difference_safety_0.8'].values())
        lines.append('| %s | %s | %.2e / %.2e | %.3f %% (%s) (%.3f %%) | '
                     '%.2f / %.2f | %.2f / %.2f | %.2f |' % (
                         r['discretization'], r['levels'],
                         r['energy_error_subcycled'],
                         r['energy_error_reference'], 100 * d, name,
                         100 * floor, r['loop_subcycled_s'],
                         r['loop_reference_s'], r['forces_subcycled_s'],
                         r['forces_reference_s'], r['speed_up']))
    table = '\n'.join(lines) + '\n'
    if hanchak:
        table += ('\n3D Hanchak quarter at 749 m/s, 12 mm far field, 3 '
                  'particles per cell edge, --threads 2: cells advancing '
                  'every %s; step loop %.2f / %.2f s, internal forces '
                  '%.2f / %.2f s (subcycled / not), speed-up %.2f (rounds '
                  '%s); Vr %s / %s m/s\n' % (
                      hanchak['levels'], hanchak['loop_subcycled_s'],
                      hanchak['loop_reference_s'],
                      hanchak['forces_subcycled_s'],
                      hanchak['forces_reference_s'], hanchak['speed_up'],
                      ', '.join('%.2f' % r for r in hanchak['speed_up_rounds']),
                      ', '.join('%.1f' % v for v in
                                hanchak['residual_velocity_subcycled']),
                      ', '.join('%.1f' % v for v in
                                hanchak['residual_velocity_reference'])))
    with open(os.path.join(output, 'subcycling.md'), 'w') as f:
        f.write('%d steps of %s, --threads %d, medians of %d alternating '
                'rounds\n\n' % (steps, os.path.relpath(SCENE, ROOT),
                                a.threads, repeat) + table)
    print(table)
    try:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
    except ImportError:
        print('benchmarks/subcycling.py: no matplotlib in %s (Debian: '
              'python3-matplotlib, run with /usr/bin/python3): no plot'
              % sys.executable)
        return
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    r = runs['coupled']
    for sub, style in ((False, '-'), (True, '--')):
        p, s = r[sub]['probes'], r[sub]['stats']
        label = 'subcycling' if sub else 'every node every step'
        ax1.plot([1e3 * t for t in p['time']], p['p2_uy'], style, label=label)
        ax2.plot([1e3 * t for t in s['time']], s['energy_balance_error'],
                 style, label=label)
    ax1.set_ylabel('u_y at (0.03, 0.04) m [m]')
    ax2.set_ylabel('energy balance error')
    ax2.set_xlabel('t [ms]')
    ax1.legend()
    ax1.set_title('free-vibration-coupled-graded.prm, coupled')
    fig.tight_layout()
    fig.savefig(os.path.join(output, 'subcycling.png'), dpi=110)


if __name__ == '__main__':
    main()
