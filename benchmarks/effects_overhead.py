#!/usr/bin/env python3
"""What the effects switchboard costs when every effect is off (issue 4).

Runs the spall binary on one 3D scene, a free concrete box of about 1e5
particles with a smooth initial velocity (the scene of step_loop.py), with
(a) the linear elastic model, corotational kinematics, and (b) the viscous
damage model (Hanchak 48 MPa preset) with Damage, Rate effect and Pressure
function off, both with the preset's density and elastic constants, so that
the two runs take the same steps of the same size. The runs alternate
(a, b, a, b, ...) so that a change of the machine's load hits both alike.
Reported: the median step-loop time of each (the timers "internal forces" +
"time integration" of summary.json; set-up excluded) and their ratio b / a,
which the issue wants within 3 % of 1, for the wall time ("timers") and the
process's CPU time ("cpu_timers"). On a machine shared with other jobs the
wall time of a run also counts the time the others held the cores (it varied
by a factor of two between identical runs here), so the verdict is taken on
the CPU time, which with --threads 1 is what the run itself spent. Exits
with 1 if that ratio is not within 3 % of 1.

  python3 benchmarks/effects_overhead.py [--binary build/spall] [--repeat 5]
          [--particles 1e5] [--steps 200] [--threads 1] [--smoke]

--smoke (ctest benchmarks/effects_overhead) runs each model once on about
1000 particles for 10 steps: seconds, and every line of the script, so that
it cannot rot. Its times measure nothing, so it reports the ratio without
failing on it (it still fails if an effect is on).
"""
import argparse, json, os, platform, statistics, subprocess, sys, tempfile

# Hanchak 48 MPa preset of the viscous damage model (doc/material-viscous-
# damage.md §8), given to the linear elastic model as well.
DENSITY, YOUNGS, POISSON = 2440, 3.6268e10, 0.2

MODELS = {
    'linear elastic': [
        '--set', 'Material/Model name=linear elastic',
        '--set', 'Material/Linear elastic/Density=%g' % DENSITY,
        '--set', "Material/Linear elastic/Young's modulus=%g" % YOUNGS,
        '--set', "Material/Linear elastic/Poisson's ratio=%g" % POISSON,
        '--set', 'Material/Linear elastic/Kinematics=corotational'],
    'viscous damage, effects off': [
        '--set', 'Material/Model name=viscous damage',
        '--set', 'Material/Viscous damage/Preset=hanchak 48 MPa',
        '--set', 'Material/Viscous damage/Density=%g' % DENSITY,
        '--set', "Material/Viscous damage/Young's modulus=%g" % YOUNGS,
        '--set', "Material/Viscous damage/Poisson's ratio=%g" % POISSON,
        '--set', 'Effects/Damage=false',
        '--set', 'Effects/Rate effect=false',
        '--set', 'Effects/Pressure function=false'],
}


def run(binary, n_target, steps, threads, model, out):
    h = 0.01
    side = round(n_target ** (1.0 / 3.0))
    nx, ny, nz = side + 1, side + 1, max(1, round(n_target / side / side))
    dt = 1e-6  # below the stable step at h = 1 cm (about 2.2e-6 s)
    args = [binary, '--threads', str(threads),
            '--set', 'Geometry/Particle spacing=%g' % h,
            '--set', 'Geometry/Box/Lower corner=0,0,0',
            '--set', 'Geometry/Box/Upper corner=%g,%g,%g' % (nx * h, ny * h, nz * h),
            '--set', 'Boundary conditions/Symmetry boundaries=',
            '--set', 'Boundary conditions/Velocity boundaries=',
            '--set', 'Initial conditions/Velocity expression=sin(3*x); sin(5*y); sin(7*z)',
            '--set', 'Time/Time step=%g' % dt,
            '--set', 'Time/End time=%g' % (steps * dt),
            '--set', 'Time/Eigenvalue iterations=3',
            '--set', 'Output/Write particles=false',
            '--set', 'Output/Write FE mesh=false',
            '--set', 'Output/Statistics interval=1000000',
            '--set', 'Output/Test mode=true',
            '--set', 'Output/Output directory=' + out] + MODELS[model]
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
    s = json.load(open(os.path.join(out, 'summary.json')))
    def loop(t):
        return t['internal forces'] + t.get('time integration', 0)
    return {'n': s['n_particles'], 'steps': s['n_steps'],
            'effects': s['active_effects'],
            'wall': loop(s['timers']), 'cpu': loop(s['cpu_timers']),
            'bytes': s['bytes_per_particle']}


def main():
    p = argparse.ArgumentParser()
    here = os.path.dirname(os.path.abspath(__file__))
    p.add_argument('--binary', default=os.path.join(here, '..', 'build', 'spall'))
    p.add_argument('--repeat', type=int, default=5)
    p.add_argument('--particles', type=float, default=1e5)
    p.add_argument('--steps', type=int, default=200)
    p.add_argument('--threads', type=int, default=1)
    p.add_argument('--smoke', action='store_true',
                   help='tiny runs that only check that the script works')
    a = p.parse_args()
    if a.smoke:
        a.repeat, a.particles, a.steps = 1, 1e3, 10
    times = {m: {'wall': [], 'cpu': []} for m in MODELS}
    with tempfile.TemporaryDirectory() as tmp:
        for rep in range(a.repeat):
            for model in MODELS:
                r = run(a.binary, int(a.particles), a.steps, a.threads, model,
                        os.path.join(tmp, 'run'))
                if r['effects']:
                    sys.exit('%s: effects %s are on' % (model, r['effects']))
                for kind in ('wall', 'cpu'):
                    times[model][kind].append(r[kind])
                print('repetition %d  %-28s step loop wall %.3f s, CPU %.3f s  '
                      '(%d particles, %d steps, %.0f B/particle)'
                      % (rep + 1, model, r['wall'], r['cpu'], r['n'], r['steps'],
                         r['bytes']), flush=True)
    print('machine: %s, %d cores, %s; load average before the last run %.2f'
          % (platform.platform(), os.cpu_count(),
             platform.processor() or platform.machine(), os.getloadavg()[0]))
    ratio = {}
    for kind in ('wall', 'cpu'):
        elastic = statistics.median(times['linear elastic'][kind])
        damage = statistics.median(times['viscous damage, effects off'][kind])
        ratio[kind] = damage / elastic
        print('median step loop, %s time: linear elastic %.3f s, viscous damage '
              '(effects off) %.3f s, ratio %.4f' % (kind, elastic, damage, ratio[kind]))
        for model in MODELS:
            print('  %-28s %s' % (model, ', '.join('%.3f' % t
                                                  for t in times[model][kind])))
    if abs(ratio['cpu'] - 1) > 0.03:
        if a.smoke:
            print('the CPU-time ratio is not within 3 % of 1 (a smoke run: '
                  'no verdict)')
            return 0
        print('FAILED: the CPU-time ratio is not within 3 % of 1')
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
