#!/usr/bin/env python3
"""Energy reflected by the FE/EFG interfaces of the coupled wave bar.

Runs build/spall on parameter_files/wave-bar-coupled.prm (a smooth velocity
pulse v(t) = V sin^2(pi t / T), t < T, crossing FE -> EFG -> FE in a bar
under uniaxial strain; the EFG zone is 0.8 <= x <= 1.0) with --set
overrides, once coupled and once pure FE per pulse length, and measures
the same two numbers as tests/coupling/wave_interface.cc:

* the reflected energy fraction at probe 0 (x = 0.4 m): the integral of
  (v_coupled - v_fe)^2 over the window from the end of the incident pulse
  (x_A / c + 1.05 T) to the return of the first reflection from the struck
  end ((2 x_zone + x_A) / c), over the pulse's 3 T V^2 / 8. Subtracting the
  FE run removes the dispersive tail that the mesh alone leaves behind the
  pulse; that tail is reported too (FE-only column, the integral of
  v_fe^2 over the same window).
* the transmitted arrival at probe 1 (x = 1.4 m): the time at which the
  compression -s_xx first reaches half its peak, against d'Alembert's
  x_B / c + T / 4.

Sweeps (h = 0.01 m throughout):
  pulse   2D, pulse length c T = 5 ... 40 element sizes, default band
  width   2D, Overlap width = 1, 2, 3, 4, 6 cell sizes, at 10 and 20 sizes
  dilation 2D, EFG/Dilation = 1.4 ... 2.2 at 10 and 20 sizes, with the
          default band (2 support radii, so it widens with the dilation)
          and with the band held at 3.2 cells (the default at 1.6)
  3d      the same bar in 3D, 4 x 4 cells cross-section, symmetry planes
          on the four lateral faces, at 10 and 20 sizes

Writes <name>.csv, <name>.png and <name>.md (a Markdown table) into
--output (default doc/figures/). Each run is a few seconds; --jobs runs
several at once, each on one thread (the numbers do not depend on it).

  /usr/bin/python3 benchmarks/interface_reflection.py [--binary build/spall]
        [--output doc/figures] [--jobs 2] [--only pulse,width,dilation,3d]
        [--smoke]

--smoke (ctest benchmarks/interface_reflection) runs one row of each study at
10 sizes per pulse (with a dilation of 1.4, which is refused, so that the
refused row is written too), and writes into ./interface_reflection-smoke
unless --output says otherwise: every line of the script, so that it cannot
rot, in about ten runs of a few seconds.
"""
import argparse, concurrent.futures, json, math, os, subprocess, tempfile
from spall_csv import read_csv, interpolate, write_csv  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, '..'))
SCENE = os.path.join(ROOT, 'parameter_files', 'wave-bar-coupled.prm')

# Material and geometry of wave-bar-coupled.prm.
RHO, E, NU, V = 2440.0, 35.7e9, 0.2, 1.0
C = math.sqrt(E * (1 - NU) / ((1 + NU) * (1 - 2 * NU)) / RHO)
H = 0.01
X_A, X_B, ZONE_START = 0.4, 1.4, 0.8
DEFAULT_DILATION = 1.6
# The window ends at (2 x_zone + x_A) / c = 4.96e-4 s; run a little past it.
END_TIME = 5.1e-4


def pulse_duration(sizes):
    return sizes * H / C


def run(binary, scratch, key):
    """One spall run; key = (dim, discretization, sizes, width_cells,
    dilation). width_cells None: the default band (Overlap width = 0)."""
    dim, disc, sizes, width, dilation = key
    T = pulse_duration(sizes)
    name = '%dd-%s-%g-%s-%g' % (dim, disc, sizes, 'auto' if width is None else '%g' % width,
                                dilation)
    out = os.path.join(scratch, name)
    args = [binary, SCENE, '--threads', '1',
            '--set', 'Discretization=' + disc,
            '--set', 'Geometry/Particle spacing=%g' % H,
            '--set', 'EFG/Dilation=%g' % dilation,
            '--set', 'Coupling/Overlap width=%g' % (0 if width is None else width * H),
            '--set', 'Boundary conditions/Prescribed velocity/Function constants='
                     'V=%g, T=%.10g' % (V, T),
            '--set', 'Time/End time=%g' % END_TIME,
            # At 5 sizes the pulse lasts 5.5 steps, and the work of the
            # prescribed velocity, integrated to O(dt^2), leaves a 5-6 %
            # energy-balance error in FE and coupled alike; the default
            # guard (5 %) would stop those runs.
            '--set', 'Time/Energy error bound=0.2',
            '--set', 'Output/Write particles=false',
            '--set', 'Output/Write FE mesh=false',
            '--set', 'Output/Test mode=true',
            '--set', 'Output/Output directory=' + out]
    if dim == 3:
        args += ['--set', 'Dimension=3',
                 '--set', 'Geometry/Box/Lower corner=0, 0, 0',
                 '--set', 'Geometry/Box/Upper corner=2.0, 0.04, 0.04',
                 '--set', 'Coupling/Zone lower corner=0.8, -1, -1',
                 '--set', 'Coupling/Zone upper corner=1.0, 1, 1',
                 '--set', 'Boundary conditions/Symmetry boundaries=2, 3, 4, 5',
                 '--set', 'Boundary conditions/Prescribed velocity/Function expression='
                          'if(t < T, V*sin(pi*t/T)^2, 0); 0; 0',
                 '--set', 'Output/Probe points=0.4, 0.02, 0.02; 1.4, 0.02, 0.02']
    p = subprocess.run(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if p.returncode == 1:
        # Invalid input (e.g. a dilation too small for the MLS basis at the
        # zone's faces): a row of the table, not a failure of the study.
        lines = [l for l in p.stdout.splitlines() if 'error:' in l]
        return {'error': lines[-1].split('error:', 1)[1].strip() if lines else p.stdout[-300:]}
    if p.returncode != 0:
        raise RuntimeError('spall failed (%d) for %s:\n%s\n%s'
                           % (p.returncode, name, ' '.join(args), p.stdout[-3000:]))
    probes = read_csv(os.path.join(out, 'probes.csv'))
    summary = json.load(open(os.path.join(out, 'summary.json')))
    return {'t': probes['time'], 'vA': probes['p0_vx'], 'sB': probes['p1_sxx'],
            'n_particles': summary['n_particles'], 'n_fe_cells': summary['n_fe_cells'],
            'n_band_cells': summary['n_band_cells'], 'dt': summary['time_step']}


def window_energy(a, b, T):
    """int (v_a - v_b)^2 dt over the reflection window / (3 T V^2 / 8);
    b None: int v_a^2 dt."""
    t0, t1 = X_A / C + 1.05 * T, (2 * ZONE_START + X_A) / C
    n = 4000
    s = 0.0
    for i in range(n + 1):
        t = t0 + (t1 - t0) * i / n
        d = interpolate(a['t'], a['vA'], t) - (interpolate(b['t'], b['vA'], t) if b else 0.0)
        s += d * d * (t1 - t0) / n
    return s / (3 * T * V * V / 8)


def arrival(s):
    """Time at which -s_xx at probe 1 first reaches half its peak."""
    peak = max(-x for x in s['sB'])
    t, f = s['t'], s['sB']
    for k in range(1, len(t)):
        if -f[k] >= 0.5 * peak:
            return t[k - 1] + (0.5 * peak + f[k - 1]) / (f[k - 1] - f[k]) * (t[k] - t[k - 1])
    return float('nan')


def cases(only, smoke=False):
    """(study, dim, sizes, width_cells, dilation) of each row; smoke: one
    pulse length and the fewest values that still reach every branch."""
    pulses = [10] if smoke else [5, 7, 10, 14, 20, 28, 40]
    sizes = [10] if smoke else [10, 20]
    widths = [2] if smoke else [1, 2, 3, 4, 6]
    dilations = [1.4, 1.6] if smoke else [1.4, 1.6, 1.8, 2.0, 2.2]
    rows = []
    if 'pulse' in only:
        rows += [('pulse', 2, s, None, DEFAULT_DILATION) for s in pulses]
    if 'width' in only:
        rows += [('width', 2, s, w, DEFAULT_DILATION) for s in sizes for w in widths]
    if 'dilation' in only:
        rows += [('dilation', 2, s, None, d) for s in sizes for d in dilations]
        rows += [('dilation, band 3.2 h', 2, s, 3.2, d) for s in sizes for d in dilations]
    if '3d' in only:
        rows += [('3d', 3, s, None, DEFAULT_DILATION) for s in sizes]
    return rows


def plot(rows, filename):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    fig, ax = plt.subplots(2, 2, figsize=(9, 7))
    pct = lambda r: 100 * r['reflection']

    a = ax[0][0]
    p = [r for r in rows if r['study'] == 'pulse']
    if p:
        a.semilogy([r['sizes'] for r in p], [pct(r) for r in p], 'o-', label='2D coupled')
        a.semilogy([r['sizes'] for r in p], [100 * r['fe_tail'] for r in p], 's:', color='grey',
                   label='2D FE-only tail (not subtracted)')
    q = [r for r in rows if r['study'] == '3d']
    if q:
        a.semilogy([r['sizes'] for r in q], [pct(r) for r in q], 'D', color='C3', ms=8,
                   label='3D coupled')
    # The 1D bridging-domain reference of the issue (equal spacings).
    for s, lo, hi in [(10, 1, 5), (20, 0.1, 0.3)]:
        a.plot([s, s], [lo, hi], '-', color='k', lw=6, alpha=0.25,
               label='1D reference (issue)' if s == 10 else None)
    a.set_xscale('log')
    a.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    a.set_xticks([5, 7, 10, 14, 20, 28, 40])
    a.set_xticklabels(['5', '7', '10', '14', '20', '28', '40'])
    a.set_xlabel('pulse length c T / h')
    a.set_ylabel('reflected energy [%]')
    a.set_title('(a) pulse length (band 2 support radii)')
    a.legend(fontsize=7)

    for a, study, xlabel, title in [
            (ax[0][1], 'width', 'Overlap width / h', '(b) overlap width (dilation 1.6)'),
            (ax[1][0], 'dilation', 'EFG/Dilation', '(c) dilation (1.4 refused: MLS singular)')]:
        for s, colour in [(10, 'C0'), (20, 'C1')]:
            for st, style in [(study, 'o-'), ('dilation, band 3.2 h', 's--')]:
                if study != 'dilation' and st != study:
                    continue
                rr = [r for r in rows if r['study'] == st and r['sizes'] == s]
                if not rr:
                    continue
                x = [r['width'] if study == 'width' else r['dilation'] for r in rr]
                lab = '%d sizes' % s + ('' if st == study else ', band 3.2 h')
                if study == 'dilation' and st == study:
                    lab += ', band 2 support radii'
                a.semilogy(x, [pct(r) for r in rr], style, color=colour, label=lab)
        a.set_xlabel(xlabel)
        a.set_ylabel('reflected energy [%]')
        a.set_title(title)
        a.legend(fontsize=7)

    a = ax[1][1]
    if p:
        a.plot([r['sizes'] for r in p], [100 * r['arrival_error'] for r in p], 'o-',
               label='2D coupled')
        a.plot([r['sizes'] for r in p], [100 * r['fe_arrival_error'] for r in p], 's:',
               color='grey', label='2D FE')
    if q:
        a.plot([r['sizes'] for r in q], [100 * r['arrival_error'] for r in q], 'D', color='C3',
               ms=8, label='3D coupled')
    a.axhline(0, color='k', lw=0.5)
    a.set_xscale('log')
    a.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    a.set_xticks([5, 7, 10, 14, 20, 28, 40])
    a.set_xticklabels(['5', '7', '10', '14', '20', '28', '40'])
    a.set_xlabel('pulse length c T / h')
    a.set_ylabel('transmitted arrival error [%]')
    a.set_title("(d) half-peak arrival at x = 1.4 m vs d'Alembert")
    a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(filename, dpi=80)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--binary', default=os.path.join(ROOT, 'build', 'spall'))
    ap.add_argument('--output', default=None,
                    help='where to write (default: doc/figures)')
    ap.add_argument('--name', default='interface_reflection')
    ap.add_argument('--jobs', type=int, default=2)
    ap.add_argument('--only', default='pulse,width,dilation,3d')
    ap.add_argument('--smoke', action='store_true',
                    help='few runs that only check that the script works')
    a = ap.parse_args()
    if a.output is None:
        a.output = ('interface_reflection-smoke' if a.smoke
                    else os.path.join(ROOT, 'doc', 'figures'))
    only = a.only.split(',')
    table = cases(only, a.smoke)
    # Every distinct run: the coupled one of each row and the FE reference
    # of each (dim, sizes); FE depends on neither band nor dilation.
    keys = set()
    for study, dim, s, w, d in table:
        keys.add((dim, 'coupled', s, w, d))
        keys.add((dim, 'fe', s, None, DEFAULT_DILATION))
    keys = sorted(keys, key=lambda k: (k[0], k[1], k[2], -1 if k[3] is None else k[3], k[4]))
    results = {}
    with tempfile.TemporaryDirectory() as scratch:
        with concurrent.futures.ThreadPoolExecutor(max_workers=a.jobs) as pool:
            futures = {pool.submit(run, a.binary, scratch, k): k for k in keys}
            for n, f in enumerate(concurrent.futures.as_completed(futures)):
                results[futures[f]] = f.result()
                print('%3d/%d %s' % (n + 1, len(keys), futures[f]), flush=True)
    rows = []
    for study, dim, s, w, d in table:
        T = pulse_duration(s)
        c = results[(dim, 'coupled', s, w, d)]
        fe = results[(dim, 'fe', s, None, DEFAULT_DILATION)]
        exact = X_B / C + T / 4
        width = w if w is not None else 2 * d  # the default: 2 support radii
        if 'error' in c:
            print('%s, %d sizes, band %g h, dilation %g: refused: %s'
                  % (study, s, width, d, c['error']))
            nan = float('nan')
            rows.append({'study': study, 'dim': dim, 'sizes': s, 'width': width,
                         'dilation': d, 'T': T, 'reflection': nan,
                         'fe_tail': window_energy(fe, None, T), 'arrival_error': nan,
                         'fe_arrival_error': arrival(fe) / exact - 1, 'n_particles': 0,
                         'n_band_cells': 0, 'dt_coupled': nan, 'dt_fe': fe['dt']})
            continue
        rows.append({'study': study, 'dim': dim, 'sizes': s, 'width': width,
                     'dilation': d, 'T': T,
                     'reflection': window_energy(c, fe, T),
                     'fe_tail': window_energy(fe, None, T),
                     'arrival_error': arrival(c) / exact - 1,
                     'fe_arrival_error': arrival(fe) / exact - 1,
                     'n_particles': c['n_particles'], 'n_band_cells': c['n_band_cells'],
                     'dt_coupled': c['dt'], 'dt_fe': fe['dt']})
    os.makedirs(a.output, exist_ok=True)
    base = os.path.join(a.output, a.name)
    fields = ['study', 'dim', 'sizes', 'width', 'dilation', 'T', 'reflection', 'fe_tail',
              'arrival_error', 'fe_arrival_error', 'n_particles', 'n_band_cells',
              'dt_coupled', 'dt_fe']
    write_csv(base + '.csv', fields, rows)
    md = ['| study | dim | c T / h | band / h | dilation | band cells | reflected energy [%] '
          '| FE-only tail [%] | arrival error coupled [%] | arrival error FE [%] |',
          '|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|']
    for r in rows:
        if math.isnan(r['reflection']):
            md.append('| %s | %d | %g | %.3g | %g | - | refused (MLS basis singular at '
                      'the zone faces) | %.3g | - | %+.2f |'
                      % (r['study'], r['dim'], r['sizes'], r['width'], r['dilation'],
                         100 * r['fe_tail'], 100 * r['fe_arrival_error']))
            continue
        md.append('| %s | %d | %g | %.3g | %g | %d | %.3g | %.3g | %+.2f | %+.2f |'
                  % (r['study'], r['dim'], r['sizes'], r['width'], r['dilation'],
                     r['n_band_cells'], 100 * r['reflection'], 100 * r['fe_tail'],
                     100 * r['arrival_error'], 100 * r['fe_arrival_error']))
    open(base + '.md', 'w').write('\n'.join(md) + '\n')
    print('\n'.join(md))
    plot(rows, base + '.png')


if __name__ == '__main__':
    main()
