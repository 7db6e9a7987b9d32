#!/usr/bin/env python3
"""Throughput of Spall's 3D elastic step loop (issue 2 benchmark).

Runs the spall binary on a free 3D concrete box (linear elastic, small
strain, a smooth initial velocity, no boundary conditions) at about 1e4, 1e5
and 1e6 particles, on 1 and 2 threads, with and without the pair-penalty
stabilisation, and reports particle-steps per second of the step loop (the
timers "internal forces" + "time integration" of summary.json; set-up
excluded), neighbours per particle and memory per particle (the subdomain's
arrays, and the process's peak resident memory divided by the particle
count). Each configuration runs --repeat times; the median is reported.

  python3 benchmarks/step_loop.py [--binary build/spall] [--repeat 3]
          [--sizes 1e4,1e5,1e6] [--markdown doc/performance-table.md]
          [--steps N] [--smoke]

--smoke (ctest benchmarks/step_loop) runs every configuration once on about
500 particles for 10 steps: seconds, and every line of the script, so that it
cannot rot; its numbers measure nothing.
"""
import argparse, json, os, statistics, subprocess, sys, tempfile

def run(binary, n_target, threads, stabilization, out, steps=None):
    h = 0.01
    # A cube-ish box with about n_target particles at spacing h.
    side = round(n_target ** (1.0 / 3.0))
    nx, ny, nz = side, side, max(1, round(n_target / side / side))
    n = nx * ny * nz
    # About 2e7 particle-steps per run unless told.
    steps = steps or max(10, int(2e7 / n))
    dt = 1e-6  # below the stable step of concrete at h = 1 cm (2.2e-6 s)
    args = [binary, '--threads', str(threads),
            '--set', 'Geometry/Particle spacing=%g' % h,
            '--set', 'Geometry/Box/Lower corner=0,0,0',
            '--set', 'Geometry/Box/Upper corner=%g,%g,%g' % (nx * h, ny * h, nz * h),
            '--set', 'Boundary conditions/Symmetry boundaries=',
            '--set', 'Boundary conditions/Velocity boundaries=',
            '--set', 'Initial conditions/Velocity expression=sin(3*x); sin(5*y); sin(7*z)',
            '--set', 'Material/Linear elastic/Kinematics=small strain',
            '--set', 'EFG/Stabilization=' + stabilization,
            '--set', 'Time/Time step=%g' % dt,
            '--set', 'Time/End time=%g' % (steps * dt),
            '--set', 'Time/Eigenvalue iterations=3',
            '--set', 'Output/Write particles=false',
            '--set', 'Output/Write FE mesh=false',
            '--set', 'Output/Statistics interval=1000000',
            '--set', 'Output/Test mode=true',
            '--set', 'Output/Output directory=' + out]
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
    s = json.load(open(os.path.join(out, 'summary.json')))
    t = s['timers']
    loop = t['internal forces'] + t.get('time integration', 0)
    return {'n': s['n_particles'], 'steps': s['n_steps'],
            'rate': s['n_particles'] * s['n_steps'] / loop,
            'neighbors': s['neighbors_per_particle'],
            'bytes': s['bytes_per_particle'],
            'rss': s['peak_memory_bytes'] / s['n_particles'],
            'setup': t['discretization']}

def main():
    p = argparse.ArgumentParser()
    here = os.path.dirname(os.path.abspath(__file__))
    p.add_argument('--binary', default=os.path.join(here, '..', 'build', 'spall'))
    p.add_argument('--repeat', type=int, default=3)
    p.add_argument('--sizes', default='1e4,1e5,1e6')
    p.add_argument('--markdown', default=None)
    p.add_argument('--steps', type=int, default=None,
                   help='steps per run (default: about 2e7 particle-steps)')
    p.add_argument('--smoke', action='store_true',
                   help='tiny runs that only check that the script works')
    a = p.parse_args()
    if a.smoke:
        a.repeat, a.sizes, a.steps = 1, '500', a.steps or 10
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for size in [int(float(x)) for x in a.sizes.split(',')]:
            for stabilization in ['none', 'pair penalty']:
                for threads in [1, 2]:
                    results = [run(a.binary, size, threads, stabilization,
                                   os.path.join(tmp, 'run'), a.steps)
                               for _ in range(a.repeat)]
                    r = dict(results[0])
                    r['rate'] = statistics.median(x['rate'] for x in results)
                    r['setup'] = statistics.median(x['setup'] for x in results)
                    r['threads'] = threads
                    r['stabilization'] = stabilization
                    rows.append(r)
                    print('%8d particles  %-12s %d thread(s): %.3e particle-steps/s'
                          '  (%d steps, %.1f neighbours, %.0f B/particle arrays, '
                          '%.0f B/particle peak RSS, set-up %.2f s)'
                          % (r['n'], stabilization, threads, r['rate'], r['steps'],
                             r['neighbors'], r['bytes'], r['rss'], r['setup']),
                          flush=True)
    table = ['| particles | stabilisation | threads | particle-steps/s | per thread | '
             'neighbours | bytes/particle (arrays) | bytes/particle (peak RSS) | set-up [s] |',
             '|---:|---|---:|---:|---:|---:|---:|---:|---:|']
    for r in rows:
        table.append('| %d | %s | %d | %.2e | %.2e | %.1f | %.0f | %.0f | %.2f |'
                     % (r['n'], r['stabilization'], r['threads'], r['rate'],
                        r['rate'] / r['threads'], r['neighbors'], r['bytes'],
                        r['rss'], r['setup']))
    print('\n'.join(table))
    if a.markdown:
        open(a.markdown, 'w').write('\n'.join(table) + '\n')

if __name__ == '__main__':
    main()
