#!/usr/bin/env python3
"""Issue 13's damage must-show: the energy a crack dissipates must be the
same in particles, in finite elements and coupled, and must not change with
the spacing (doc/coupling.md, "Damage across the overlap band").

Runs build/spall on the two damage scenes, each as efg, fe and coupled, at
the scene's spacing h and at h/2 (one thread):

- notch: parameter_files/notched-plate-damage-coupled.prm, a 2D notched
  plate in tension whose crack crosses the overlap band (J per metre of
  thickness);
- spall: parameter_files/spall-block-damage-3d-coupled.prm, a 3D block hit
  by a pressure pulse that spalls it, the spall plane crossing the band (J).

Prints and writes (--csv, --plot) the dissipated energy of every run
(summary.json's dissipated_energy), the spread of efg, fe and coupled at one
spacing, (max - min) / mean, and each one's change from h to h/2,
(E(h/2) - E(h)) / E(h/2); and whether the must-show's 10 % holds for both.
Exit status 1 if it does not (with --check).

  /usr/bin/python3 benchmarks/damage_consistency.py [--binary build/spall]
      [--scenes notch,spall] [--no-half] [--set ENTRY=VALUE ...]
      [--csv FILE] [--plot FILE.png] [--keep DIR] [--check] [--smoke]

--set goes to every run (e.g. 'Material/Viscous damage/Softening law=seed').
--smoke (ctest benchmarks/damage_consistency): each scene at its spacing
to a fifth of its time, so that every line runs in seconds; its numbers
measure nothing. (At twice the spacing the block's FE run stops on the
energy balance guard: 1 cm cells do not resolve the pulse's 2 us ramps.)
"""
import argparse, csv, json, os, subprocess, sys, tempfile, time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, '..'))

BOUND = 0.10  # the must-show's 10 %
DISCRETIZATIONS = ['efg', 'fe', 'coupled']
SCENES = {
    # name: (file, the entry that sets the spacing, its value, end time)
    'notch': ('notched-plate-damage-coupled.prm', 'Geometry/Mesh/Mesh size', 0.005, 1.5e-3),
    'spall': ('spall-block-damage-3d-coupled.prm', 'Geometry/Particle spacing', 0.005, 1.5e-4),
}


def run(binary, scene, discretization, h, sets, directory, threads):
    out = os.path.join(directory, '%s-%s-%g' % (scene, discretization, h))
    f, entry, _, _ = SCENES[scene]
    args = [binary, os.path.join(ROOT, 'parameter_files', f), '--threads', str(threads)]
    for s in ['Output/Write particles=false', 'Output/Write FE mesh=false',
              'Output/Test mode=true', 'Output/Output directory=' + out,
              'Discretization=' + discretization, '%s=%g' % (entry, h)] + sets:
        args += ['--set', s]
    start = time.time()
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
    wall = time.time() - start
    summary = json.load(open(os.path.join(out, 'summary.json')))
    if summary.get('status') != 'completed':
        sys.exit('%s %s h=%g: %s' % (scene, discretization, h, summary.get('status')))
    return summary['dissipated_energy'], summary.get('n_band_cells', 0), wall


def spread(values):
    mean = sum(values) / len(values)
    return (max(values) - min(values)) / mean if mean > 0 else float('inf')


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--binary', default=os.path.join(ROOT, 'build', 'spall'))
    ap.add_argument('--scenes', default='notch,spall')
    ap.add_argument('--no-half', action='store_true', help='the scenes\' spacing only')
    ap.add_argument('--set', action='append', default=[], dest='sets')
    ap.add_argument('--csv')
    ap.add_argument('--plot')
    ap.add_argument('--keep')
    ap.add_argument('--threads', type=int, default=1)
    ap.add_argument('--check', action='store_true')
    ap.add_argument('--smoke', action='store_true')
    a = ap.parse_args()
    scenes = a.scenes.split(',')
    for s in scenes:
        if s not in SCENES:
            sys.exit('unknown scene %s (have %s)' % (s, ', '.join(SCENES)))

    rows = []
    with tempfile.TemporaryDirectory() as scratch:
        directory = a.keep or scratch
        os.makedirs(directory, exist_ok=True)
        for scene in scenes:
            _, _, h0, end = SCENES[scene]
            sets = list(a.sets)
            spacings = [h0] if a.no_half else [h0, h0 / 2]
            if a.smoke:
                spacings = [h0]
                sets += ['Time/End time=%g' % (end / 5)]
            for h in spacings:
                for d in DISCRETIZATIONS:
                    e, band, wall = run(a.binary, scene, d, h, sets, directory, a.threads)
                    rows.append(dict(scene=scene, discretization=d, h=h, dissipated=e,
                                     band_cells=band, wall=wall))
                    print('%-6s %-8s h = %-7g dissipated %.5g J, band cells %s, %.1f s'
                          % (scene, d, h, e, band, wall), flush=True)

    def energy(scene, d, h):
        return next(r['dissipated'] for r in rows
                    if r['scene'] == scene and r['discretization'] == d and r['h'] == h)

    holds = True
    print()
    print('| scene | h [mm] | efg [J] | fe [J] | coupled [J] | spread [%] |')
    print('|---|---:|---:|---:|---:|---:|')
    for scene in scenes:
        for h in sorted({r['h'] for r in rows if r['scene'] == scene}, reverse=True):
            e = [energy(scene, d, h) for d in DISCRETIZATIONS]
            s = spread(e)
            holds = holds and s <= BOUND
            print('| %s | %g | %.5g | %.5g | %.5g | %.1f |' % (scene, 1e3 * h, *e, 100 * s))
    for scene in scenes:
        hs = sorted({r['h'] for r in rows if r['scene'] == scene}, reverse=True)
        if len(hs) < 2:
            continue
        changes = []
        for d in DISCRETIZATIONS:
            coarse, fine = energy(scene, d, hs[0]), energy(scene, d, hs[1])
            change = (fine - coarse) / fine if fine > 0 else float('inf')
            holds = holds and abs(change) <= BOUND
            changes.append('%s %+.1f %%' % (d, 100 * change))
        print('%s, h -> h/2, (E(h/2) - E(h)) / E(h/2): %s' % (scene, ', '.join(changes)))
    print('must-show (every spread and every change within %g %%): %s'
          % (100 * BOUND, 'holds' if holds else 'does not hold'))

    if a.csv:
        with open(a.csv, 'w', newline='') as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0].keys()) + ['sets'])
            w.writeheader()
            for r in rows:
                w.writerow(dict(r, sets='; '.join(a.sets)))
    if a.plot:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, len(scenes), figsize=(4.5 * len(scenes), 3.6),
                                 squeeze=False)
        for ax, scene in zip(axes[0], scenes):
            for d, marker in zip(DISCRETIZATIONS, 'osd'):
                pts = sorted((r['h'], r['dissipated']) for r in rows
                             if r['scene'] == scene and r['discretization'] == d)
                ax.plot([1e3 * p[0] for p in pts], [p[1] for p in pts], marker=marker,
                        label=d)
            ax.set_xlabel('spacing h [mm]')
            ax.set_ylabel('dissipated energy [%s]' % ('J/m' if scene == 'notch' else 'J'))
            ax.set_title(scene)
            ax.set_ylim(bottom=0)
            ax.legend()
        fig.tight_layout()
        fig.savefig(a.plot, dpi=120)
    if a.check and not holds:
        sys.exit(1)


if __name__ == '__main__':
    main()
