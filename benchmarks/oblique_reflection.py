#!/usr/bin/env python3
"""Oblique and shear waves through a plane FE/EFG interface (issue 13).

Runs build/spall on parameter_files/oblique-wave-coupled.prm: a 2D plane
strain body 1.8 m x 2.0 m, h = 1 cm, the EFG zone the strip
0.7 <= x <= 0.9 (two plane interfaces, x = 0.7 and x = 0.9), and a plane
P or S pulse v = V d f(t - (x cos th + y sin th) / c), f = sin^2(pi s / T)
on 0 < s < T, prescribed on the faces x = 0, y = 0 and y = 2 m (so the
pure FE run carries that plane wave alone), strikes the interfaces at the
angle th to their normal. Each case runs coupled and
pure FE (and, with --efg, pure EFG) with the same --set overrides and
measures, as tests/coupling/wave_interface.cc does for the bar:

* reflected energy: at the probes 0-2 (x = 0.45 m; y = 0.8, 1.0, 1.2 m),
  int |v_coupled - v_fe|^2 dt over the window from the end of the incident
  pulse (phase + 1.05 T) to the first moment anything but the interfaces'
  reflections can arrive (the reflection off the first interface coming
  back from the driven face x = 0, or the incident's reflection from the
  free far face x = 1.8 m), over the incident
  int |v|^2 dt = 3 T V^2 / 8; the mean of the three probes. Both
  interfaces' reflections arrive inside the window (checked). For a plane
  wave, rho c cos(angle) int |v|^2 dt is the energy flux through the
  interface; the ratio counts a mode-converted wave at its velocity, not
  at its (c cos) weighted flux, which differs from 1 by at most 4 % of the
  ratio in the cases run.
* transmitted amplitude: the peak |v| at the probes 3-5 (x = 1.15 m, in
  the FE beyond the zone) over the transmitted pulse
  (phase .. phase + 1.1 T), coupled over fe, minus 1; the largest of the
  three in magnitude.

  /usr/bin/python3 benchmarks/oblique_reflection.py [--binary build/spall]
      [--sizes 20] [--angles 0,30,60] [--waves P,S] [--set ENTRY=VALUE ...]
      [--label NAME] [--efg] [--csv FILE] [--geometry strip|disc]
      [--spacing H] [--keep DIR]

--geometry disc replaces the strip by a disc zone of radius 0.2 m at
(1.0, 2.0) (Zone shape = sphere): a curved interface that the square mesh
cuts as a staircase; the transmission probes are then at x = 1.5 m behind
it, and the reflection a mean of the disc's back-scatter at x = 0.45 m.
--geometry ball3d (with --spacing 0.02 --waves P --angles 0) is the 3D
counterpart: a ball zone of radius 0.2 m in a 1.7 x 1 x 1 m block.

--set passes extra overrides to the coupled runs only (e.g.
'Coupling/Overlap width=0.05'), so one thing can be varied at a time; the FE
reference does not depend on them. Each run takes 10-40 s on one thread.
"""
import argparse, csv, math, os, tempfile
from spall_csv import read_csv, interpolate, run_spall  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, '..'))
SCENE = os.path.join(ROOT, 'parameter_files', 'oblique-wave-coupled.prm')

RHO, E, NU, V = 2440.0, 35.7e9, 0.2, 1.0
CP = math.sqrt(E * (1 - NU) / ((1 + NU) * (1 - 2 * NU)) / RHO)
CS = math.sqrt(E / (2 * (1 + NU)) / RHO)
H = 0.01  # the scene's; --spacing changes it for all runs
LX, LY = 1.8, 4.0
# The geometries: the plane strip of the scene file, and a disc zone (a
# curved interface cut from the square mesh: a staircase) for --geometry
# disc. x0: the interface the incident wave meets first; x1: the x up to
# which the reflections must lie inside the window.
GEOMETRIES = {
    'strip': {'x0': 0.7, 'x1': 0.9, 'sets': [],
              'reflect': [(0.45, 2.4), (0.45, 2.6), (0.45, 2.8)],
              'transmit': [(1.0, 2.4), (1.0, 2.6), (1.0, 2.8)]},
    # The strip in a body 2.2 m high (the cheaper scene of
    # tests/coupling/oblique_interface.cc for 0 and 30 degrees; at 60
    # degrees the face y = 0, driven also where it bounds the zone, would
    # reach the transmission probes within the pulse).
    'strip-short': {'x0': 0.7, 'x1': 0.9, 'ly': 2.2,
                    'sets': ['Geometry/Box/Upper corner=1.8, 2.2'],
                    'reflect': [(0.45, 1.2), (0.45, 1.4), (0.45, 1.6)],
                    'transmit': [(1.0, 1.2), (1.0, 1.4), (1.0, 1.6)]},
    # 3D: a ball zone of radius 0.2 m at (0.9, 0.5, 0.5) in a block
    # 1.7 x 1.0 x 1.0 m (a staircase surface in all three directions), a P
    # pulse along x driven on x = 0 and the four lateral faces; for
    # --spacing 0.02 (10 cells across the radius, 212,500 cells).
    'ball3d': {'x0': 0.7, 'x1': 0.7, 'ly': 1.0, 'lx': 1.7, 'dim': 3,
               'sets': ['Coupling/Zone shape=sphere',
                        'Coupling/Zone base center=0.9, 0.5, 0.5',
                        'Coupling/Zone radius=0.2'],
               'common': ['Dimension=3', 'Geometry/Box/Lower corner=0, 0, 0',
                          'Coupling/Zone lower corner=0.7, -1, -1',
                          'Coupling/Zone upper corner=0.9, 5, 5',
                          'Geometry/Box/Upper corner=1.7, 1.0, 1.0',
                          'Boundary conditions/Velocity boundaries=0, 2, 3, 4, 5',
                          'Boundary conditions/Prescribed velocity/Components=x, y, z',
                          'Boundary conditions/Prescribed velocity/Function expression='
                          'if(t-(x*k+y*s)/c > 0, if(t-(x*k+y*s)/c < T, '
                          'V*a*sin(pi*(t-(x*k+y*s)/c)/T)^2, 0), 0); '
                          'if(t-(x*k+y*s)/c > 0, if(t-(x*k+y*s)/c < T, '
                          'V*b*sin(pi*(t-(x*k+y*s)/c)/T)^2, 0), 0); 0'],
               'reflect': [(0.45, 0.5, 0.5), (0.45, 0.4, 0.5), (0.45, 0.5, 0.4)],
               'transmit': [(1.35, 0.5, 0.5), (1.35, 0.45, 0.5), (1.35, 0.5, 0.45)]},
    'disc': {'x0': 0.8, 'x1': 0.8,
             'sets': ['Coupling/Zone shape=sphere', 'Coupling/Zone base center=1.0, 2.0',
                      'Coupling/Zone radius=0.2'],
             'reflect': [(0.45, 1.8), (0.45, 2.0), (0.45, 2.2)],
             'transmit': [(1.5, 1.9), (1.5, 2.0), (1.5, 2.1)]},
}
GEOMETRY = GEOMETRIES['strip']


class Case:
    def __init__(self, wave, angle, sizes):
        self.wave, self.angle, self.sizes = wave, angle, sizes
        th = math.radians(angle)
        self.k, self.s = math.cos(th), math.sin(th)
        self.c = CP if wave == 'P' else CS
        self.d = (self.k, self.s) if wave == 'P' else (-self.s, self.k)
        self.T = sizes * H / self.c

    def phase(self, x, y):
        return (x * self.k + y * self.s) / self.c

    def window(self, x, y):
        """Reflection window at (x, y): from the end of the incident pulse
        to the first arrival of anything but the interfaces' reflections."""
        t0 = self.phase(x, y) + 1.05 * self.T
        # The first interface's reflection, back from the driven face x = 0.
        ends = [((2 * GEOMETRY['x0'] + x) * self.k + y * self.s) / self.c]
        # A wave of the incident's speed started where the incident front
        # meets the free far face. (The faces y = 0 and y = 4 m are driven
        # with the incident wave, so they send out nothing in the FE run.
        # For S incidence, P waves converted at the far face come earlier;
        # they arrive in both runs alike, and what the interfaces do to them
        # is a reflection of a reflection, so they are let in.)
        n = 4000
        for i in range(n + 1):
            yy = GEOMETRY.get('ly', LY) * i / n
            lx = GEOMETRY.get('lx', LX)
            ends.append(self.phase(lx, yy) + math.hypot(lx - x, yy - y) / self.c)
        t1 = min(ends)
        # Both interfaces' specular reflections must lie inside.
        last = ((2 * GEOMETRY['x1'] - x) * self.k + y * self.s) / self.c + self.T
        assert t1 > last, (self.wave, self.angle, t1, last)
        return t0, t1

    def end_time(self):
        return max(self.window(p[0], p[1])[1] for p in GEOMETRY['reflect']) + 2e-6

    def overrides(self):
        cs = ('V=%g, T=%.10g, c=%.10g, k=%.10g, s=%.10g, a=%.10g, b=%.10g'
              % (V, self.T, self.c, self.k, self.s, self.d[0], self.d[1]))
        return ['Boundary conditions/Prescribed velocity/Function constants=' + cs,
                'Time/End time=%.6g' % self.end_time()]


def run(binary, scratch, case, disc, extra, label):
    name = '%s-%s%g-%g-%s' % (disc, case.wave, case.angle, case.sizes, label)
    if disc == 'fe':
        # One FE reference per case and geometry: reuse it.
        key = (case.wave, case.angle, case.sizes, H, tuple(GEOMETRY['sets']))
        if key in FE_CACHE:
            return FE_CACHE[key]
    out = os.path.join(scratch, name)
    args = [binary, SCENE, '--threads', '1']
    sets = ['Discretization=' + disc, 'Geometry/Particle spacing=%g' % H] + case.overrides() + [
        'Output/Write particles=false', 'Output/Write FE mesh=false',
        'Output/Test mode=true', 'Output/Output directory=' + out,
        'Output/Probe points=' + '; '.join(
            ', '.join('%g' % c for c in p) for p in GEOMETRY['reflect'] + GEOMETRY['transmit'])
    ] + GEOMETRY.get('common', []) + [
        x for x in GEOMETRY['sets'] if disc == 'coupled' or x.startswith('Geometry/')] + extra
    for s in sets:
        args += ['--set', s]
    _, summary = run_spall(args, out, name)
    probes = read_csv(os.path.join(out, 'probes.csv'))
    result = {'probes': probes, 'summary': summary}
    if disc == 'fe':
        FE_CACHE[(case.wave, case.angle, case.sizes, H, tuple(GEOMETRY['sets']))] = result
    return result


FE_CACHE = {}


class _Keep:
    def __init__(self, path):
        self.path = path

    def __enter__(self):
        os.makedirs(self.path, exist_ok=True)
        return self.path

    def __exit__(self, *args):
        return False


def reflection(case, a, b):
    """Mean over the probes 0-2 of int |v_a - v_b|^2 dt / (3 T V^2 / 8)."""
    pa, pb = a['probes'], b['probes']
    total = 0.0
    for p, (x, y, *_) in enumerate(GEOMETRY['reflect']):
        t0, t1 = case.window(x, y)
        n = 4000
        s = 0.0
        for i in range(n + 1):
            t = t0 + (t1 - t0) * i / n
            for comp in ('vx', 'vy'):
                key = 'p%d_%s' % (p, comp)
                d = interpolate(pa['time'], pa[key], t) - interpolate(pb['time'], pb[key], t)
                s += d * d * (t1 - t0) / n
        total += s / (3 * case.T * V * V / 8)
    return total / len(GEOMETRY['reflect'])


def peak(case, r, p, x, y):
    pr = r['probes']
    t0 = case.phase(x, y)
    t1 = t0 + 1.1 * case.T
    m = 0.0
    for t, vx, vy in zip(pr['time'], pr['p%d_vx' % p], pr['p%d_vy' % p]):
        if t0 <= t <= t1:
            m = max(m, math.hypot(vx, vy))
    return m


def transmission(case, a, b):
    """Largest |peak_a / peak_b - 1| over the probes 3-5, with its sign."""
    worst = 0.0
    for i, (x, y, *_) in enumerate(GEOMETRY['transmit']):
        e = peak(case, a, 3 + i, x, y) / peak(case, b, 3 + i, x, y) - 1
        if abs(e) > abs(worst):
            worst = e
    return worst


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--binary', default=os.path.join(ROOT, 'build', 'spall'))
    ap.add_argument('--sizes', default='20')
    ap.add_argument('--angles', default='0,30,60')
    ap.add_argument('--waves', default='P,S')
    ap.add_argument('--set', action='append', default=[], dest='sets')
    ap.add_argument('--label', default='default')
    ap.add_argument('--geometry', default='strip', choices=sorted(GEOMETRIES))
    ap.add_argument('--spacing', type=float, default=0.01,
                    help='cell size h of all runs (the pulse stays --sizes cells long)')
    ap.add_argument('--efg', action='store_true', help='also run pure EFG')
    ap.add_argument('--csv', default=None, help='append the rows to this file')
    ap.add_argument('--keep', default=None,
                    help='run in this directory and keep the runs (default: a '
                    'temporary one)')
    a = ap.parse_args()
    global GEOMETRY, H
    GEOMETRY = GEOMETRIES[a.geometry]
    H = a.spacing
    rows = []
    with (tempfile.TemporaryDirectory() if a.keep is None
          else _Keep(a.keep)) as scratch:
        for sizes in [float(s) for s in a.sizes.split(',')]:
            for wave in a.waves.split(','):
                for angle in [float(x) for x in a.angles.split(',')]:
                    case = Case(wave, angle, sizes)
                    fe = run(a.binary, scratch, case, 'fe', [], 'ref')
                    c = run(a.binary, scratch, case, 'coupled', a.sets, a.label)
                    row = {'label': a.label, 'geometry': a.geometry, 'h': H, 'wave': wave, 'angle': angle, 'sizes': sizes,
                           'reflection_pct': 100 * reflection(case, c, fe),
                           'transmission_pct': 100 * transmission(case, c, fe),
                           'fe_tail_pct': 100 * reflection(case, fe, {'probes': {
                               k: [0.0] * len(fe['probes']['time']) if k != 'time'
                               else fe['probes']['time'] for k in fe['probes']}}),
                           'n_particles': c['summary']['n_particles'],
                           'n_band_cells': c['summary']['n_band_cells'],
                           'n_tie_rows': c['summary']['n_coupling_constraints'],
                           'dt_coupled': c['summary']['time_step'],
                           'dt_fe': fe['summary']['time_step'],
                           'sets': '; '.join(a.sets)}
                    if a.efg:
                        e = run(a.binary, scratch, case, 'efg', [], 'efg')
                        row['efg_reflection_pct'] = 100 * reflection(case, e, fe)
                        row['efg_transmission_pct'] = 100 * transmission(case, e, fe)
                    rows.append(row)
                    print('%-12s %s %4.0f deg %4.0f sizes: reflected %.4g %%, transmitted '
                          'amplitude %+.3f %% (FE-only tail %.3g %%)%s'
                          % (a.label, wave, angle, sizes, row['reflection_pct'],
                             row['transmission_pct'], row['fe_tail_pct'],
                             ('; efg: %.4g %%, %+.3f %%' % (row['efg_reflection_pct'],
                                                           row['efg_transmission_pct']))
                             if a.efg else ''), flush=True)
    if a.csv:
        new = not os.path.exists(a.csv)
        fields = list(rows[0].keys())
        if not new:
            # Append in the file's own columns (an older file may lack some).
            with open(a.csv) as f:
                fields = next(csv.reader(f))
        with open(a.csv, 'a', newline='') as f:
            w = csv.DictWriter(f, fieldnames=fields, extrasaction='ignore')
            if new:
                w.writeheader()
            for r in rows:
                w.writerow(r)


if __name__ == '__main__':
    main()
