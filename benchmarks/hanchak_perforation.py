#!/usr/bin/env python3
"""Perforation of the Hanchak 48 MPa slab, axisymmetric (issue 9).

Runs parameter_files/hanchak-48MPa-axisymmetric-{coupled,efg}.prm and
tabulates, per run, the striking and residual velocity, whether it
perforated, the largest energy-balance error, the fastest point, the cracks
and released particles, and the wall time (from each run's summary.json and
statistics.csv):

  --resolution   Vr at 606 m/s for zone spacings 5, 3.5 and 2.5 mm (coupled):
                 the change between the two finest says whether a result
                 means something;
  --compare      coupled against pure EFG (the seed's set-up) at 434 and
                 749 m/s, with the wall-time ratio efg / coupled.

  python3 benchmarks/hanchak_perforation.py [--binary build/spall]
          (--resolution | --compare) [--threads 2] [--markdown FILE]

--smoke (ctest benchmarks/hanchak_perforation) runs the coupled scene at a
5 mm spacing to 5e-5 s: seconds, and every line of the script, so that it
cannot rot; its numbers mean nothing.
"""
import argparse, csv, json, os, platform, subprocess, sys, tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCENES = os.path.join(HERE, '..', 'parameter_files')


def run(binary, discretization, velocity, spacing, threads, out, end=None):
    scene = os.path.join(SCENES,
                         'hanchak-48MPa-axisymmetric-%s.prm' % discretization)
    # End time = 0.43 / V (the scenes' rule: gap, slab and projectile).
    end = end if end is not None else 0.43 / velocity
    args = [binary, scene, '--threads', str(threads),
            '--set', 'Projectile/Striking velocity=%g' % velocity,
            '--set', 'Time/End time=%g' % end,
            '--set', 'Output/Output directory=%s' % out,
            '--set', 'Output/Write particles=false',
            '--set', 'Output/Write FE mesh=false',
            '--set', 'Output/Test mode=true']
    if spacing is not None:
        args += ['--set', 'Geometry/Mesh/Mesh size=%g' % spacing]
    done = subprocess.run(args, capture_output=True, text=True)
    summary = json.load(open(os.path.join(out, 'summary.json')))
    rows = list(csv.DictReader(open(os.path.join(out, 'statistics.csv'))))
    column = lambda name: [float(r[k]) for r in rows for k in r
                           if k.split(' ')[0] == name]
    p = summary.get('projectile', {})
    f = summary.get('fracture', {})
    return {
        'discretization': discretization,
        'Vs [m/s]': velocity,
        'spacing [mm]': 1e3 * spacing if spacing else None,
        'status': summary['status'],
        'Vr [m/s]': p.get('residual_velocity'),
        'perforated': p.get('perforated'),
        'max energy error': max(column('energy_balance_error')),
        'fastest point [m/s]': max(column('max_velocity')),
        'particles': summary.get('n_particles'),
        'cracks': f.get('n_cracks'),
        'released': f.get('n_released'),
        'wall [s]': summary['wall_time'],
        'returncode': done.returncode,
    }


def table(rows):
    keys = [k for k in rows[0] if k != 'returncode']
    text = '| ' + ' | '.join(keys) + ' |\n|' + '---|' * len(keys) + '\n'
    for r in rows:
        cells = []
        for k in keys:
            v = r[k]
            cells.append('%.4g' % v if isinstance(v, float) else str(v))
        text += '| ' + ' | '.join(cells) + ' |\n'
    return text


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--binary', default='build/spall')
    parser.add_argument('--threads', type=int, default=2)
    parser.add_argument('--resolution', action='store_true')
    parser.add_argument('--compare', action='store_true')
    parser.add_argument('--smoke', action='store_true')
    parser.add_argument('--markdown', default=None)
    a = parser.parse_args()
    work = tempfile.mkdtemp(prefix='spall-hanchak-')
    rows, notes = [], []
    if a.smoke:
        rows.append(run(a.binary, 'coupled', 434, 0.005, a.threads,
                        os.path.join(work, 'smoke'), end=5e-5))
    if a.resolution:
        for h in (0.005, 0.0035, 0.0025):
            rows.append(run(a.binary, 'coupled', 606, h, a.threads,
                            os.path.join(work, 'h%g' % h)))
        v = [r['Vr [m/s]'] for r in rows[-3:]]
        notes.append('Vr change between the two finest: %.2f %%'
                     % (100 * abs(v[2] - v[1]) / abs(v[2])))
    if a.compare:
        for velocity in (434, 749):
            pair = [run(a.binary, d, velocity, None, a.threads,
                        os.path.join(work, '%s-%g' % (d, velocity)))
                    for d in ('coupled', 'efg')]
            rows += pair
            notes.append('%g m/s: Vr efg vs coupled %+.2f %%, wall time '
                         'efg / coupled %.2f' % (
                             velocity,
                             100 * (pair[1]['Vr [m/s]'] / pair[0]['Vr [m/s]']
                                    - 1),
                             pair[1]['wall [s]'] / pair[0]['wall [s]']))
    if not rows:
        parser.error('choose --resolution, --compare or --smoke')
    text = ('Machine: %s, %d cores; threads %d.\n\n' % (
        platform.platform(), os.cpu_count(), a.threads) + table(rows) +
        ''.join('\n' + n + '\n' for n in notes))
    print(text)
    if a.markdown:
        open(a.markdown, 'w').write(text)
    failed = [r for r in rows if r['status'] != 'completed']
    if failed:
        print('failed runs: %s' % failed, file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
