#!/usr/bin/env python3
"""Interface reflection at FE/EFG size ratios 1, 2 and 4 (issue 10).

A far field coarser than the particles: Coupling/Particles per cell edge = k
makes each converted cell k^dim particles. This runs build/spall on
parameter_files/wave-bar-coupled.prm (the smooth pulse v = V sin^2(pi t/T)
crossing FE -> EFG -> FE in a bar in uniaxial strain, the EFG zone
0.8 <= x <= 1.0) with the FE far field fixed at cells of H and the particles
at H / k, and measures what benchmarks/interface_reflection.py measures for
equal sizes:

* the reflected energy fraction at probe 0 (x = 0.4 m): int (v_coupled -
  v_fe)^2 dt over the window from the end of the incident pulse to the
  return of the first reflection from the struck end, over 3 T V^2 / 8; the
  FE reference at H (the far field's own mesh), so that its dispersive tail
  cancels and what is left is the interfaces' reflection;
* the transmitted half-peak arrival at probe 1 (x = 1.4 m) against
  d'Alembert, and the transmitted peak stress against the FE reference's.

The band is the default (two support radii of the zone's cells at the
interface: 2 x 1.6 x H, the same width in metres for every k), so only the
particles' size changes. Pulses of 10 and 20 far-field cells.

  /usr/bin/python3 benchmarks/size_ratio_reflection.py [--binary build/spall]
      [--spacing H] [--ratios 1,2,4] [--sizes 10,20] [--output doc/figures]
      [--dim 2|3] [--smoke]

Writes <output>/size_ratio_reflection.{csv,md} (-3d.{csv,md} with --dim 3). --smoke (ctest
benchmarks/size_ratio_reflection) runs k = 1, 2 at 10 sizes into
./size_ratio_reflection-smoke. Each 2D run takes a second or two.
"""
import argparse, os, tempfile
from spall_csv import read_csv, run_spall, write_csv  # noqa: E402
# The same scene, material, window and arrival as the equal-size study.
from interface_reflection import (window_energy, arrival, ROOT, SCENE, C, V,  # noqa: E402
                                  X_B)
END_TIME = 5.1e-4


def run(binary, scratch, dim, disc, H, k, sizes):
    T = sizes * H / C
    name = '%dd-%s-%g-%d-%g' % (dim, disc, H, k, sizes)
    out = os.path.join(scratch, name)
    args = [binary, SCENE, '--threads', '1',
            '--set', 'Discretization=' + disc,
            '--set', 'Geometry/Particle spacing=%.10g' % (H / k if disc == 'coupled' else H),
            '--set', 'Coupling/Particles per cell edge=%d' % k,
            '--set', 'Boundary conditions/Prescribed velocity/Function constants='
                     'V=%g, T=%.10g' % (V, T),
            '--set', 'Time/End time=%g' % END_TIME,
            '--set', 'Output/Write particles=false',
            '--set', 'Output/Write FE mesh=false',
            '--set', 'Output/Test mode=true',
            '--set', 'Output/Output directory=' + out]
    if dim == 3:
        args += ['--set', 'Dimension=3',
                 '--set', 'Geometry/Box/Lower corner=0, 0, 0',
                 '--set', 'Geometry/Box/Upper corner=2.0, %g, %g' % (2 * H, 2 * H),
                 '--set', 'Coupling/Zone lower corner=0.8, -1, -1',
                 '--set', 'Coupling/Zone upper corner=1.0, 1, 1',
                 '--set', 'Boundary conditions/Symmetry boundaries=2, 3, 4, 5',
                 '--set', 'Boundary conditions/Prescribed velocity/Function expression='
                          'if(t < T, V*sin(pi*t/T)^2, 0); 0; 0',
                 '--set', 'Output/Probe points=0.4, %g, %g; 1.4, %g, %g' % (H, H, H, H)]
    else:
        args += ['--set', 'Geometry/Box/Upper corner=2.0, %g' % (2 * H),
                 '--set', 'Output/Probe points=0.4, %g; 1.4, %g' % (H, H)]
    _, summary = run_spall(args, out, name)
    probes = read_csv(os.path.join(out, 'probes.csv'))
    return {'t': probes['time'], 'vA': probes['p0_vx'], 'sB': probes['p1_sxx'],
            'n_particles': summary['n_particles'], 'n_fe_cells': summary['n_fe_cells'],
            'dt': summary['time_step'], 'steps': summary['n_steps'],
            'loop': summary['timers'].get('internal forces', 0.0)
            + summary['timers'].get('time integration', 0.0)}


def arrival_and_peak(s):
    """Half-peak arrival of -s_xx at probe 1 and its peak."""
    return arrival(s), max(-x for x in s['sB'])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--binary', default=os.path.join(ROOT, 'build', 'spall'))
    ap.add_argument('--spacing', type=float, default=0.02, help='far-field cell size H [m]')
    ap.add_argument('--ratios', default='1,2,4')
    ap.add_argument('--sizes', default='10,20')
    ap.add_argument('--dim', type=int, default=2)
    ap.add_argument('--output', default=None)
    ap.add_argument('--smoke', action='store_true')
    a = ap.parse_args()
    if a.smoke:
        a.ratios, a.sizes = '1,2', '10'
    if a.output is None:
        a.output = ('size_ratio_reflection-smoke' if a.smoke
                    else os.path.join(ROOT, 'doc', 'figures'))
    ratios = [int(x) for x in a.ratios.split(',')]
    sizes = [float(x) for x in a.sizes.split(',')]
    rows = []
    with tempfile.TemporaryDirectory() as scratch:
        for s in sizes:
            T = s * a.spacing / C
            fe = run(a.binary, scratch, a.dim, 'fe', a.spacing, 1, s)
            t_fe, peak_fe = arrival_and_peak(fe)
            for k in ratios:
                c = run(a.binary, scratch, a.dim, 'coupled', a.spacing, k, s)
                t_c, peak_c = arrival_and_peak(c)
                exact = X_B / C + T / 4
                rows.append({'dim': a.dim, 'H': a.spacing, 'sizes': s, 'ratio': k,
                             'n_particles': c['n_particles'], 'n_fe_cells': c['n_fe_cells'],
                             'reflection': window_energy(c, fe, T),
                             'arrival_error': t_c / exact - 1,
                             'fe_arrival_error': t_fe / exact - 1,
                             'peak_vs_fe': peak_c / peak_fe - 1,
                             'dt_ratio': c['dt'] / fe['dt'],
                             'steps': c['steps'], 'fe_steps': fe['steps']})
                r = rows[-1]
                print('%dD, %g FE cells per pulse, h = H/%d: %d particles, reflected %.3g %%, '
                      'arrival %+.2f %% (FE %+.2f %%), peak vs FE %+.2f %%, dt / FE dt %.3f'
                      % (a.dim, s, k, r['n_particles'], 100 * r['reflection'],
                         100 * r['arrival_error'], 100 * r['fe_arrival_error'],
                         100 * r['peak_vs_fe'], r['dt_ratio']), flush=True)
    os.makedirs(a.output, exist_ok=True)
    base = os.path.join(a.output, 'size_ratio_reflection' + ('-3d' if a.dim == 3 else ''))
    fields = list(rows[0].keys())
    write_csv(base + '.csv', fields, rows)
    md = ['| dim | FE cells per pulse | H / h | particles | reflected energy [%] '
          '| arrival error [%] (FE) | transmitted peak vs FE [%] | step / FE step |',
          '|---:|---:|---:|---:|---:|---:|---:|---:|']
    for r in rows:
        md.append('| %d | %g | %d | %d | %.3g | %+.2f (%+.2f) | %+.2f | %.3f |'
                  % (r['dim'], r['sizes'], r['ratio'], r['n_particles'],
                     100 * r['reflection'], 100 * r['arrival_error'],
                     100 * r['fe_arrival_error'], 100 * r['peak_vs_fe'], r['dt_ratio']))
    open(base + '.md', 'w').write('\n'.join(md) + '\n')
    print('\n'.join(md))


if __name__ == '__main__':
    main()
