#!/usr/bin/env python3
"""Large deformation with re-basing against pure FE (issue 9; doc/theory.md §17).

Runs parameter_files/block-compression-rebasing.prm (a neo-Hookean block of
concrete stiffness, 20 x 20 particles of 2 mm) compressed by several strokes,
and the same block in simple shear to gamma = 1 (bottom fixed, top moved), each
as efg with re-basing, efg without, and fe. Reported per case and run: how it
ended, the energy-balance error, the re-basings, and the largest relative
difference of the probe's stress components from the fe run (relative to the
largest component of the fe stress).

  python3 benchmarks/large_deformation.py [--binary build/spall]
          [--markdown FILE] [--smoke]

--smoke (ctest benchmarks/large_deformation) runs the 25 % compression at
4 mm particles only, and fails (exit 1) unless the re-based run completes
with an energy error under 1e-4 and its stress within 1e-3 of fe: the
re-basing path of a real run, in seconds.
"""
import argparse, csv, json, os, subprocess, sys, tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, '..', 'parameter_files',
                     'block-compression-rebasing.prm')
PULSE = 'Boundary conditions/Prescribed velocity/'


def compression(stroke):
    return ['--set', PULSE + 'Function constants=D=%g, T=2e-4' % stroke]


SHEAR = ['--set', 'Boundary conditions/Symmetry boundaries=',
         '--set', 'Boundary conditions/Fixed boundaries=2',
         '--set', PULSE + 'Function constants=D=0.04, T=2e-4',
         '--set', PULSE + 'Function expression='
         'if(t < T, 2*D/T*sin(pi*t/T)^2, 0); 0',
         '--set', PULSE + 'Components=x, y',
         '--set', 'Output/Probe points=0.02, 0.02']

RUNS = {'efg, re-basing': ['--set', 'Discretization=efg',
                           '--set', 'EFG/Re-basing=true'],
        'efg, Lagrangian': ['--set', 'Discretization=efg',
                            '--set', 'EFG/Re-basing=false'],
        'fe': ['--set', 'Discretization=fe']}


def run(binary, extra, directory):
    args = [binary, SCENE] + extra + [
        '--set', 'Output/Output directory=' + directory]
    subprocess.run(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(os.path.join(directory, 'summary.json')) as f:
        summary = json.load(f)
    with open(os.path.join(directory, 'probes.csv')) as f:
        rows = list(csv.reader(f))
    header, last = rows[0], rows[-1]
    stress = [float(last[k]) for k, name in enumerate(header)
              if name.startswith('p0_s')]
    return summary, stress


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--binary', default='build/spall')
    parser.add_argument('--markdown')
    parser.add_argument('--smoke', action='store_true')
    a = parser.parse_args()

    if a.smoke:
        cases = [('compressed 25 %', compression(0.01) +
                  ['--set', 'Geometry/Particle spacing=0.004'])]
    else:
        cases = [('compressed %d %%' % round(s / 0.04 * 100), compression(s))
                 for s in (0.01, 0.014, 0.016, 0.018, 0.02)]
        cases.append(('sheared to gamma = 1', SHEAR))

    lines = ['| case | run | status | energy error | re-based rows | '
             'stress vs fe |', '|---|---|---|---:|---:|---:|']
    failed = False
    with tempfile.TemporaryDirectory() as scratch:
        for name, extra in cases:
            results = {}
            for run_name, options in RUNS.items():
                directory = os.path.join(
                    scratch, '%s-%s' % (name, run_name)).replace(' ', '_')
                results[run_name] = run(a.binary, extra + options, directory)
            fe_stress = results['fe'][1]
            scale = max(abs(s) for s in fe_stress)
            for run_name, (summary, stress) in results.items():
                difference = max(abs(s - r) for s, r in
                                 zip(stress, fe_stress)) / scale
                rebased = summary.get('rebasing', {}).get('n_rebased_rows', 0)
                lines.append('| %s | %s | %s at %.3g s | %.2g | %d | %.2g |' % (
                    name, run_name, summary['status'],
                    summary['simulated_time'],
                    summary['energy_balance_error'], rebased, difference))
                if a.smoke and run_name == 'efg, re-basing':
                    failed = (summary['status'] != 'completed' or
                              summary['energy_balance_error'] > 1e-4 or
                              difference > 1e-3 or rebased == 0)
    table = '\n'.join(lines)
    print(table)
    if a.markdown:
        with open(a.markdown, 'w') as f:
            f.write(table + '\n')
    if failed:
        print('smoke check failed: the re-based run must complete, re-base, '
              'and agree with fe', file=sys.stderr)
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
