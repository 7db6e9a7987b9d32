#!/usr/bin/env python3
"""Random valid scenes that try to break Spall (issue 12, label "stability").

Scene I of seed S depends only on (S, I): its generator is seeded with the
string "S-I". A scene draws its dimension (plane strain, axisymmetric, 3D),
its discretisation (efg, fe, coupled), its region (a lattice box, a 3D
cylinder, or a gmsh mesh whose inner nodes are jittered by up to 30 % of the
spacing in each component), its size and resolution, its material (linear
elastic in both kinematics, neo-Hookean, viscous damage with the 48 or
140 MPa preset, Holmquist-Johnson-Cook) with each effect on or off, its
boundary conditions, and its load: a rigid projectile at 50 to 2000 m/s
(log-uniform; any nose; obliquity up to 45 degrees in 3D and plane strain;
cracking and friction on or off), a pressure pulse, or an initial velocity
field. The safety factor of the automatic step is drawn from 0.5 to 0.95.

    random_scenes.py generate --seed S --index I --out DIR
        write DIR/scene.prm (and DIR/jittered.msh) and print what it drew
    random_scenes.py run --spall BIN --seed S --index I --work DIR
        generate, run, and check the outputs (exit 0 when the scene passed)
    random_scenes.py check DIR
        check the outputs of a run in DIR
    random_scenes.py case --spall BIN --scene FILE --work DIR [--set E=V]...
            [--jittered-mesh 2:40,20:0.2,0.1] [--max-energy-error X]
            [--min-steps N] [--expect-failure REGEX]
        one fixed hard case: the run must complete (or, with
        --expect-failure, stop with a matching message), with no non-finite
        output, at most that energy balance error and at least N steps
    random_scenes.py self-test
        the checker finds a NaN planted in each kind of output file

A scene passes when the run completed (or reached its step limit) or
stopped with one of the guard messages (exit status 2, the reason in
summary.json), and when no output file (summary.json, every CSV, every VTU
data array, deal.II's compressed ones included) holds a NaN or an infinity.
A crash (any other exit status, a signal, no summary.json), a hang (the
timeout) or a non-finite output value fails it.
"""

import argparse
import base64
import json
import math
import os
import random
import re
import shutil
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
import zlib

# Messages of the guards and of a material point that failed: a run that
# stops with one of them stopped on purpose (doc/user-guide.md §6).
GUARD_MESSAGES = (
    "non-finite",
    "energy balance error",
    "time step collapsed",
    "faster than Time/Speed limit",
    "material update failed",
    "inverted",
)

MATERIALS = {
    "linear elastic": ("Linear elastic", False),
    "neo-Hookean": ("Neo-Hookean", False),
    "viscous damage": ("Viscous damage", True),
    "holmquist johnson cook": ("Holmquist johnson cook", True),
}


def fmt(x):
    return "%.6g" % x


def vector(values):
    return ", ".join(fmt(v) for v in values)


class Scene:
    """One random scene: its parameter file's lines and what it drew."""

    def __init__(self, seed, index):
        self.rng = random.Random("%d-%d" % (seed, index))
        self.seed, self.index = seed, index
        self.lines = []
        self.drawn = []
        self.mesh = None

    def draw(self, name, value):
        self.drawn.append("%s=%s" % (name, value))
        return value

    def build(self):
        r = self.rng
        dim = self.draw("dim", r.choice([2, 2, 3]))
        ideal = "plane strain"
        if dim == 2:
            ideal = self.draw("model", r.choice(["plane strain", "axisymmetric"]))
        disc = self.draw("disc", r.choice(["efg", "fe", "coupled"]))
        region = r.choices(["box", "mesh", "cylinder"], [6, 3, 1])[0]
        if region == "cylinder" and (dim != 3 or disc != "efg"):
            region = "box"
        self.draw("region", region)
        self.dim, self.ideal, self.disc, self.region = dim, ideal, disc, region

        # Size and resolution: 300 to 2500 cells in 2D, 300 to 4000 in 3D,
        # at least 4 across every axis.
        extent = [r.uniform(0.03, 0.2) for _ in range(dim)]
        n_cells = r.randint(300, 2500 if dim == 2 else 4000)
        h = (math.prod(extent) / n_cells) ** (1.0 / dim)
        h = min(h, min(extent) / 4)
        if region == "cylinder":
            radius, length = 0.5 * min(extent[:2]), extent[2]
            h = min(h, radius / 3, length / 4)
        self.h = self.draw("h", float(fmt(h)))
        self.extent = extent
        n_axis = [max(4, round(e / self.h)) for e in extent]
        dilation = r.uniform(1.6, 2.2) if region != "mesh" else r.uniform(2.4, 2.8)

        add = self.lines.append
        add("set Dimension = %d" % dim)
        if dim == 2:
            add("set Two-dimensional model = %s" % ideal)
        add("set Discretization = %s" % disc)
        add("subsection Geometry")
        add("  set Region = %s" % region)
        add("  set Particle spacing = %s" % fmt(self.h))
        if region == "box":
            add("  subsection Box")
            add("    set Lower corner = %s" % vector([0] * dim))
            add("    set Upper corner = %s" % vector(extent))
            add("  end")
        elif region == "cylinder":
            add("  subsection Cylinder")
            add("    set Base center = %s" % vector([radius, radius, 0]))
            add("    set Axis = z")
            add("    set Radius = %s" % fmt(radius))
            add("    set Length = %s" % fmt(length))
            add("  end")
        else:
            self.mesh = jittered_mesh(r, dim, extent, n_axis, 0.3)
            add("  subsection Mesh")
            add("    set File name = jittered.msh")
            add("  end")
        add("end")
        add("subsection EFG")
        add("  set Dilation = %s" % fmt(dilation))
        add("  set Kernel = %s" % r.choice(["exponential", "cubic spline"]))
        add("  set Stabilization = %s"
            % r.choices(["none", "pair penalty"], [4, 1])[0])
        add("  set Force blocks = %d" % r.randint(1, 4))
        add("end")
        if disc == "coupled":
            self.coupling()
        model = self.material()
        self.loads(model)
        self.time()
        add("subsection Output")
        add("  set Output directory = output")
        add("  set Test mode = true")
        add("  set Statistics interval = %d" % r.choice([1, 5, 10]))
        add("  set Output interval = %s" % fmt(self.end_time / 2))
        add("  set Probe points = %s" % vector(self.probe))
        add("end")
        self.lines[:0] = [
            "# Random stability scene %d of seed %d (tests/stability/"
            "random_scenes.py):" % (self.index, self.seed),
            "# " + " ".join(self.drawn)]
        return self

    # Ids of the faces normal to axis d: lower, upper. The jittered mesh
    # tags them like the box, plus one (gmsh tags are positive).
    def face(self, d, upper):
        if self.region == "cylinder":
            return {(2, False): 1, (2, True): 2}.get((d, upper), 0)
        return 2 * d + int(upper) + (1 if self.region == "mesh" else 0)

    def coupling(self):
        r, dim = self.rng, self.dim
        # A box zone around the struck point (the centre of the front face
        # at axis dim-1 = 0) through the whole thickness, at least 12
        # spacings wide, or the whole width when the body is narrower.
        lower, upper = [], []
        for d in range(dim):
            e = self.extent[d]
            if d == dim - 1:
                lower.append(-1.0)
                upper.append(e + 1)
                continue
            # At least 12 spacings, but never the whole width along x: a
            # zone that covers the body is refused (use efg).
            width = max(r.uniform(0.4, 0.8) * e, 12 * self.h)
            if d == 0:
                width = min(width, 0.7 * e)
            centre = 0 if (self.ideal == "axisymmetric" and d == 0) else e / 2
            lower.append(centre - width / 2)
            upper.append(centre + width / 2)
        self.lines += [
            "subsection Coupling",
            "  set Zone lower corner = %s" % vector(lower),
            "  set Zone upper corner = %s" % vector(upper),
            "end",
        ]

    def material(self):
        r = self.rng
        model = r.choices(list(MATERIALS), [3, 2, 4, 2])[0]
        self.draw("material", model.replace(" ", "_"))
        section, has_damage = MATERIALS[model]
        add = self.lines.append
        add("subsection Material")
        add("  set Model name = %s" % model)
        add("  subsection %s" % section)
        if model in ("linear elastic", "neo-Hookean"):
            add("    set Density = %s" % fmt(r.uniform(2200, 2600)))
            add("    set Young's modulus = %s" % fmt(r.uniform(20e9, 50e9)))
            add("    set Poisson's ratio = %s" % fmt(r.uniform(0.15, 0.3)))
            if model == "linear elastic":
                add("    set Kinematics = %s"
                    % r.choice(["small strain", "corotational"]))
        elif model == "viscous damage":
            add("    set Preset = %s"
                % r.choice(["hanchak 48 MPa", "hanchak 140 MPa"]))
        add("  end")
        add("end")
        self.effects = {}
        if has_damage:
            # Rate effect and pressure function act on the damage: with it
            # off they must be off (the models refuse them otherwise).
            damage = r.random() < 0.8
            self.effects["Damage"] = damage
            for effect in ("Rate effect", "Pressure function"):
                self.effects[effect] = damage and r.random() < 0.6
        return model

    def loads(self, model):
        r, dim, add = self.rng, self.dim, self.lines.append
        axial = dim - 1  # the projectile flies along +y (2D) or +z (3D)
        kind = self.draw("load", r.choices(
            ["projectile", "pressure", "velocity"], [6, 2, 2])[0])
        if self.region == "cylinder":
            radius = 0.5 * min(self.extent[:2])
            centre = [radius, radius]
        else:
            centre = [e / 2 for e in self.extent[:axial]]
            if self.ideal == "axisymmetric":
                centre = [0.0]
        front = centre + [0.0]
        self.probe = centre + [self.extent[axial] / 2]
        if self.region == "cylinder":
            self.probe = [radius, radius, self.extent[2] / 2]

        fixed, symmetry, pressure = [], [], []
        # The back face fixed or free, a lateral face sometimes symmetric.
        if r.random() < 0.5:
            fixed.append(self.face(axial, True))
        if self.region != "cylinder" and self.ideal != "axisymmetric" and \
                r.random() < 0.3:
            symmetry.append(self.face(0, False))
        effects = dict(self.effects)
        if kind == "projectile":
            effects["Contact"] = True
            speed = self.draw("speed", round(math.exp(r.uniform(
                math.log(50), math.log(2000))), 1))
            width = min(self.extent[:axial]) if self.ideal != "axisymmetric" \
                else 2 * self.extent[0]
            if self.region == "cylinder":
                width = 2 * radius
            diameter = max(3 * self.h, r.uniform(0.15, 0.4) * width)
            nose = r.choice(["ogive", "hemispherical", "flat", "sphere"])
            obliquity = 0
            if self.ideal != "axisymmetric" and r.random() < 0.5:
                obliquity = round(r.uniform(0, 45), 1)
            cracking = (self.disc != "fe" and effects.get("Damage", False)
                        and r.random() < 0.9)
            friction = r.random() < 0.25
            effects["Cracking"] = cracking
            effects["Friction"] = friction
            # Start just outside the body: a tilted body's foremost point
            # is up to D/2 sin(obliquity) ahead of its nose tip.
            position = list(front)
            position[axial] = -1e-5 - 0.5 * diameter * math.sin(
                math.radians(obliquity))
            add("subsection Projectile")
            add("  set Nose shape = %s" % nose)
            add("  set Diameter = %s" % fmt(diameter))
            if nose != "sphere":
                add("  set Length = %s" % fmt(diameter * r.uniform(2, 5)))
            add("  set Mass = 0")
            add("  set Density = %s" % fmt(r.uniform(2000, 18000)))
            add("  set Striking velocity = %s" % fmt(speed))
            add("  set Obliquity = %s" % fmt(obliquity))
            add("  set Nose position = %s" % vector(position))
            add("  set Contact damping = %s" % r.choice(["0", "0.5", "1"]))
            if friction:
                add("  set Friction coefficient = %s" % fmt(r.uniform(0, 0.5)))
            add("end")
            self.drawn.append("nose=%s obliquity=%s cracking=%s" %
                              (nose, obliquity, cracking))
        elif kind == "pressure":
            amplitude = math.exp(r.uniform(math.log(1e6), math.log(3e8)))
            pressure.append(self.face(axial, False))
            # 20 to 60 steps of the lattice's stable step: a pulse resolved
            # by fewer than 10 is warned about as implausible.
            self.pulse = (amplitude, r.uniform(20, 60) * 0.5 * self.h / 4500)
        else:
            speed = math.exp(r.uniform(math.log(0.1), math.log(50)))
            add("subsection Initial conditions")
            add("  set Velocity expression = %s" % "; ".join(
                ["%s * sin(%s * x)" % (fmt(speed), fmt(math.pi / self.extent[0]))]
                + ["0"] * (dim - 2) + [fmt(speed * r.uniform(-1, 1))]))
            add("end")
        add("subsection Boundary conditions")
        add("  set Fixed boundaries = %s" % ", ".join(map(str, fixed)))
        add("  set Symmetry boundaries = %s" % ", ".join(map(str, symmetry)))
        add("  set Pressure boundaries = %s" % ", ".join(map(str, pressure)))
        if pressure:
            p, t = self.pulse
            add("  subsection Pressure")
            add("    set Function expression = t < %s ? %s * sin(pi * t / %s)"
                " : 0" % (fmt(t), fmt(p), fmt(t)))
            add("  end")
        add("end")
        add("subsection Effects")
        for name, on in effects.items():
            add("  set %s = %s" % (name, "true" if on else "false"))
        add("end")

    def time(self):
        r = self.rng
        safety = self.draw("safety", r.choice([0.5, 0.7, 0.9, 0.95]))
        # About 150 to 400 steps of the stable step of a lattice, h / c.
        c = 4500.0
        steps = r.randint(150, 400)
        self.end_time = steps * safety * 0.5 * self.h / c
        self.lines += [
            "subsection Time",
            "  set End time = %s" % fmt(self.end_time),
            "  set Safety factor = %s" % fmt(safety),
            "  set Maximum number of steps = 1500",
            "end",
        ]

    def write(self, directory):
        os.makedirs(directory, exist_ok=True)
        with open(os.path.join(directory, "scene.prm"), "w") as f:
            f.write("\n".join(self.lines) + "\n")
        if self.mesh is not None:
            with open(os.path.join(directory, "jittered.msh"), "w") as f:
                f.write(self.mesh)


def jittered_mesh(r, dim, extent, n, fraction):
    """A structured quad/hex mesh of the box [0, extent] with n cells per
    axis (gmsh format 2.2), whose inner nodes move by up to fraction of the
    cell size in each component (boundary nodes move along their faces
    only, corners not at all). Faces normal to axis d are tagged 2d+1
    (lower) and 2d+2 (upper); the cells form physical volume 1."""
    h = [extent[d] / n[d] for d in range(dim)]
    shape = [n[d] + 1 for d in range(dim)]
    index = {}
    nodes = []

    def jitter(ijk, amount):
        x = []
        for d in range(dim):
            base = ijk[d] * h[d]
            if 0 < ijk[d] < n[d]:
                base += r.uniform(-amount, amount) * h[d]
            x.append(base)
        return x + [0.0] * (3 - dim)
    for ijk in grid(shape):
        index[ijk] = len(nodes) + 1
        nodes.append(jitter(ijk, fraction))
    if dim == 2:
        corners = [(0, 0), (1, 0), (1, 1), (0, 1)]
    else:
        corners = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0),
                   (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
    # A cell folded by the jitter (a corner's Jacobian below a tenth of the
    # undistorted one) has its nodes drawn again, a few times at most, then
    # with half the amplitude: the mesh must be valid.
    volume = math.prod(h)
    for attempt in range(40):
        amount = fraction if attempt < 20 else fraction / 2
        bad = set()
        for cell in grid(n):
            ids = [tuple(c + o for c, o in zip(cell, corner))
                   for corner in corners]
            x = [nodes[index[i] - 1] for i in ids]
            if min(corner_jacobians(x, dim)) < 0.1 * volume:
                bad.update(ids)
        if not bad:
            break
        for ijk in sorted(bad):
            nodes[index[ijk] - 1] = jitter(ijk, amount)
    else:
        raise RuntimeError("could not jitter the mesh without folding it")
    elements = []
    if dim == 2:
        for i, j in grid([n[0], n[1]]):
            elements.append((3, 1, [index[(i + a, j + b)] for a, b in corners]))
        for d in range(2):
            other = 1 - d
            for upper in (0, 1):
                for k in range(n[other]):
                    ends = []
                    for s in (0, 1) if not upper else (1, 0):
                        ijk = [0, 0]
                        ijk[d] = upper * n[d]
                        ijk[other] = k + s
                        ends.append(index[tuple(ijk)])
                    elements.append((1, 2 * d + 1 + upper, ends))
    else:
        for i, j, k in grid(n):
            elements.append((5, 1, [index[(i + a, j + b, k + c)]
                                    for a, b, c in corners]))
        for d in range(3):
            a1, a2 = [e for e in range(3) if e != d]
            for upper in (0, 1):
                for p, q in grid([n[a1], n[a2]]):
                    quad = []
                    for s, t in [(0, 0), (1, 0), (1, 1), (0, 1)]:
                        ijk = [0, 0, 0]
                        ijk[d] = upper * n[d]
                        ijk[a1], ijk[a2] = p + s, q + t
                        quad.append(index[tuple(ijk)])
                    elements.append((3, 2 * d + 1 + upper, quad))
    lines = ["$MeshFormat", "2.2 0 8", "$EndMeshFormat", "$Nodes",
             str(len(nodes))]
    lines += ["%d %.12g %.12g %.12g" % (i + 1, *x) for i, x in enumerate(nodes)]
    lines += ["$EndNodes", "$Elements", str(len(elements))]
    for e, (kind, tag, conn) in enumerate(elements):
        lines.append("%d %d 2 %d %d %s" % (e + 1, kind, tag, tag,
                                           " ".join(map(str, conn))))
    lines += ["$EndElements", ""]
    return "\n".join(lines)


def corner_jacobians(x, dim):
    """The Jacobian determinants at the corners of a quadrilateral (4
    points, counter-clockwise) or hexahedron (8, gmsh order), from the
    edges to each corner's neighbours: all positive for a valid cell."""
    def minus(a, b):
        return [a[k] - b[k] for k in range(3)]
    values = []
    if dim == 2:
        for i in range(4):
            a = minus(x[(i + 1) % 4], x[i])
            b = minus(x[(i + 3) % 4], x[i])
            values.append(a[0] * b[1] - a[1] * b[0])
        return values
    for i in range(8):
        ring, base = i % 4, 4 * (i // 4)
        if i < 4:
            a, b, c = (ring + 1) % 4, (ring + 3) % 4, ring + 4
        else:
            a, b, c = base + (ring + 3) % 4, base + (ring + 1) % 4, ring
        e1, e2, e3 = minus(x[a], x[i]), minus(x[b], x[i]), minus(x[c], x[i])
        values.append(e1[0] * (e2[1] * e3[2] - e2[2] * e3[1])
                      - e1[1] * (e2[0] * e3[2] - e2[2] * e3[0])
                      + e1[2] * (e2[0] * e3[1] - e2[1] * e3[0]))
    return values


def grid(shape):
    if len(shape) == 1:
        for i in range(shape[0]):
            yield (i,)
        return
    for head in range(shape[0]):
        for tail in grid(shape[1:]):
            yield (head,) + tail


# ---------------------------------------------------------------------------
# The checks of a run's outputs.

NON_FINITE = re.compile(r"(?<![A-Za-z_])[-+]?(nan|inf|infinity)(?![A-Za-z_])",
                        re.IGNORECASE)


def check_text(path, problems):
    with open(path, errors="replace") as f:
        for number, line in enumerate(f, 1):
            if NON_FINITE.search(line):
                problems.append("%s:%d: a non-finite value: %s"
                                % (path, number, line.strip()[:120]))
                return


def check_json(path, problems):
    def visit(value, where):
        if isinstance(value, float) and not math.isfinite(value):
            problems.append("%s: %s is %r" % (path, where, value))
        elif isinstance(value, dict):
            for k, v in value.items():
                visit(v, where + "." + k)
        elif isinstance(value, list):
            for i, v in enumerate(value):
                visit(v, "%s[%d]" % (where, i))
    try:
        with open(path) as f:
            data = json.load(f, parse_constant=lambda c: float(c))
    except ValueError as e:
        problems.append("%s: not valid JSON: %s" % (path, e))
        return None
    visit(data, "")
    return data


FLOAT_TYPES = {"Float32": "f", "Float64": "d"}
HEADER_TYPES = {"UInt32": ("I", 4), "UInt64": ("Q", 8)}


def vtu_arrays(path):
    """(name, values) of every Float32/Float64 DataArray of a VTU file:
    ascii, binary (base64 with a size header) or zlib-compressed binary."""
    root = ET.parse(path).getroot()
    header_code, header_size = HEADER_TYPES[root.get("header_type", "UInt32")]
    compressed = root.get("compressor") is not None
    for array in root.iter("DataArray"):
        kind = array.get("type")
        if kind not in FLOAT_TYPES:
            continue
        text = (array.text or "").strip()
        fmt_ = array.get("format", "ascii")
        code = FLOAT_TYPES[kind]
        if fmt_ == "ascii":
            yield array.get("Name"), [float(v) for v in text.split()]
            continue
        if fmt_ != "binary":
            raise ValueError("%s: DataArray format %s" % (path, fmt_))
        if not compressed:
            raw = base64.b64decode(text)
            n = struct.unpack("<" + header_code, raw[:header_size])[0]
            data = raw[header_size:header_size + n]
        else:
            # A base64 header (n_blocks, block size, last block size,
            # compressed sizes), then the base64 of the blocks.
            first = base64.b64decode(text[:_b64_length(3 * header_size)])
            n_blocks = struct.unpack("<" + header_code, first[:header_size])[0]
            head_len = _b64_length((3 + n_blocks) * header_size)
            head = base64.b64decode(text[:head_len])
            sizes = struct.unpack("<%d%s" % (3 + n_blocks, header_code), head)
            body = base64.b64decode(text[head_len:])
            data, offset = b"", 0
            for size in sizes[3:]:
                data += zlib.decompress(body[offset:offset + size])
                offset += size
        count = len(data) // struct.calcsize(code)
        yield array.get("Name"), struct.unpack("<%d%s" % (count, code),
                                               data[:count * struct.calcsize(code)])


def _b64_length(n_bytes):
    return 4 * ((n_bytes + 2) // 3)


def check_vtu(path, problems):
    try:
        for name, values in vtu_arrays(path):
            for v in values:
                if not math.isfinite(v):
                    problems.append("%s: DataArray '%s' holds %r"
                                    % (path, name, v))
                    return
    except (ET.ParseError, ValueError, struct.error, zlib.error) as e:
        problems.append("%s: cannot be read: %s" % (path, e))


def check_outputs(directory):
    """Problems found in the outputs of the run in @p directory (a list of
    strings, empty when every file is sound) and its summary (or None)."""
    problems, summary = [], None
    path = os.path.join(directory, "summary.json")
    if not os.path.exists(path):
        return ["no summary.json in %s" % directory], None
    summary = check_json(path, problems)
    n_files = 0
    for root, _, files in os.walk(directory):
        for name in sorted(files):
            full = os.path.join(root, name)
            n_files += 1
            if name.endswith(".csv") or name.endswith(".pvd") or \
                    name.endswith(".pvtu"):
                check_text(full, problems)
            elif name.endswith(".vtu"):
                check_vtu(full, problems)
            elif name.endswith(".json") and name != "summary.json":
                check_json(full, problems)
    stats = os.path.join(directory, "statistics.csv")
    if os.path.exists(stats):
        with open(stats) as f:
            rows = [line.rstrip("\n").split(",") for line in f if line.strip()]
        widths = {len(row) for row in rows}
        if len(widths) > 1:
            problems.append("%s: rows of different lengths %s"
                            % (stats, sorted(widths)))
    else:
        problems.append("no statistics.csv in %s" % directory)
    return problems, summary


def verdict(returncode, summary, problems):
    """'' when the run passed, else why not."""
    if problems:
        return "; ".join(problems[:5])
    if summary is None:
        return "no summary"
    status = summary.get("status")
    message = summary.get("message", "")
    if returncode == 0 and status in ("completed", "step limit"):
        return ""
    if returncode == 2 and status == "failed" and \
            any(g in message for g in GUARD_MESSAGES):
        return ""
    return "exit status %s, status %r: %s" % (returncode, status, message)


def run_spall(command, work, timeout):
    """The finished process of @p command run in @p work, or None (and a
    FAILED line) if it did not end within @p timeout seconds."""
    try:
        return subprocess.run(command, cwd=work, capture_output=True,
                              text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        print("FAILED: no end within %g s (a hang)" % timeout)
        return None


def run_scene(args):
    scene = Scene(args.seed, args.index).build()
    work = args.work
    if os.path.isdir(work):
        shutil.rmtree(work)
    scene.write(work)
    print("scene %d of seed %d: %s" % (args.index, args.seed,
                                        " ".join(scene.drawn)))
    done = run_spall([args.spall, "scene.prm", "--threads", "1"], work,
                     args.timeout)
    if done is None:
        return 1
    with open(os.path.join(work, "stdout.txt"), "w") as f:
        f.write(done.stdout)
    with open(os.path.join(work, "stderr.txt"), "w") as f:
        f.write(done.stderr)
    if done.returncode == 1:
        print("FAILED: the generator wrote an invalid scene (%s/scene.prm):\n%s"
              % (work, done.stderr.strip()))
        return 1
    problems, summary = check_outputs(os.path.join(work, "output"))
    reason = verdict(done.returncode, summary, problems)
    if summary is not None:
        print("  %s after %s steps to t = %s s, max energy error %s%s" % (
            summary.get("status"), summary.get("n_steps"),
            summary.get("simulated_time"),
            summary.get("max_energy_balance_error"),
            (": " + summary["message"]) if "message" in summary else ""))
    if reason:
        print("FAILED: " + reason)
        if done.stderr.strip():
            print(done.stderr.strip()[-2000:])
        return 1
    print("passed")
    return 0


def run_case(args):
    """A fixed hard case: it must complete, not merely stop on a guard."""
    work = args.work
    if os.path.isdir(work):
        shutil.rmtree(work)
    os.makedirs(work)
    shutil.copy(args.scene, os.path.join(work, "scene.prm"))
    if args.jittered_mesh:
        dim, n, extent = args.jittered_mesh.split(":")
        n = [int(v) for v in n.split(",")]
        extent = [float(v) for v in extent.split(",")]
        with open(os.path.join(work, "jittered.msh"), "w") as f:
            f.write(jittered_mesh(random.Random("jittered-mesh"), int(dim),
                                  extent, n, 0.3))
    command = [args.spall, "scene.prm", "--threads", "1"]
    for entry in args.set or []:
        command += ["--set", entry]
    print(" ".join(command[1:]))
    done = run_spall(command, work, args.timeout)
    if done is None:
        return 1
    problems, summary = check_outputs(os.path.join(work, "output"))
    failures = list(problems)
    if summary is None:
        failures.append("exit status %d: %s" % (done.returncode,
                                                done.stderr.strip()[-2000:]))
    else:
        error = summary.get("max_energy_balance_error", float("inf"))
        print("  %s after %s steps to t = %s s, max energy error %.3g, "
              "fastest node %.4g m/s (limit %.4g), %.1f s" % (
                  summary.get("status"), summary.get("n_steps"),
                  summary.get("simulated_time"), error,
                  summary.get("max_speed", float("nan")),
                  summary.get("speed_limit", float("nan")),
                  summary.get("wall_time", float("nan"))))
        if args.expect_failure:
            if summary.get("status") != "failed" or done.returncode != 2 or \
                    not re.search(args.expect_failure,
                                  summary.get("message", "")):
                failures.append("expected a failure matching %r, got exit "
                                "%d, status %r: %s" % (
                                    args.expect_failure, done.returncode,
                                    summary.get("status"),
                                    summary.get("message", "")))
        elif summary.get("status") != "completed":
            failures.append("status %r: %s" % (summary.get("status"),
                                               summary.get("message", "")))
        if args.max_energy_error is not None and \
                not error <= args.max_energy_error:
            failures.append("max energy balance error %.3g above %.3g"
                            % (error, args.max_energy_error))
        if summary.get("n_steps", 0) < args.min_steps:
            failures.append("%s steps, fewer than %d"
                            % (summary.get("n_steps"), args.min_steps))
    if failures:
        print("FAILED: " + "; ".join(failures[:5]))
        return 1
    print("passed")
    return 0


def self_test():
    """Plant a NaN in each kind of file and expect the checker to find it."""
    import tempfile
    failures = 0
    with tempfile.TemporaryDirectory() as d:
        def fresh():
            shutil.rmtree(d)
            os.makedirs(d)
            with open(os.path.join(d, "summary.json"), "w") as f:
                json.dump({"status": "completed", "x": 1.0}, f)
            with open(os.path.join(d, "statistics.csv"), "w") as f:
                f.write("time,kinetic_energy\n0,1\n1e-6,2\n")
        values = struct.pack("<3d", 1.0, 2.0, 3.0)
        nan_values = struct.pack("<3d", 1.0, float("nan"), 3.0)

        def vtu(data, compressed):
            if compressed:
                block = zlib.compress(data)
                head = struct.pack("<4I", 1, len(data), len(data), len(block))
                text = (base64.b64encode(head) + base64.b64encode(block)).decode()
                attrs = ' compressor="vtkZLibDataCompressor"'
            else:
                text = base64.b64encode(struct.pack("<I", len(data)) + data).decode()
                attrs = ""
            return ('<?xml version="1.0"?><VTKFile type="UnstructuredGrid" '
                    'header_type="UInt32"%s><UnstructuredGrid><Piece>'
                    '<PointData><DataArray type="Float64" Name="v" '
                    'format="binary">%s</DataArray></PointData></Piece>'
                    '</UnstructuredGrid></VTKFile>' % (attrs, text))
        cases = [
            ("clean", None, None, False),
            ("csv", "statistics.csv", "time,kinetic_energy\n0,1\n1e-6,nan\n", True),
            ("csv -inf", "probes.csv", "time,p0_sxx\n0,-inf\n", True),
            ("json", "summary.json", '{"status": "completed", "x": NaN}', True),
            ("vtu", "a.vtu", vtu(nan_values, False), True),
            ("vtu zlib", "b.vtu", vtu(nan_values, True), True),
            ("vtu clean", "c.vtu", vtu(values, True), False),
            ("ragged csv", "statistics.csv", "a,b\n0,1\n0\n", True),
        ]
        for name, path, content, bad in cases:
            fresh()
            if path:
                with open(os.path.join(d, path), "w") as f:
                    f.write(content)
            problems, _ = check_outputs(d)
            found = bool(problems)
            print("%-10s %s" % (name, "found: " + problems[0] if found else
                                "clean"))
            if found != bad:
                print("  SELF-TEST FAILED: expected %s" %
                      ("a problem" if bad else "none"))
                failures += 1
        ok = verdict(0, {"status": "completed"}, [])
        guard = verdict(2, {"status": "failed", "message":
                            "energy balance error 0.3 exceeds"}, [])
        crash = verdict(3, {"status": "failed", "message": "internal"}, [])
        if ok or guard or not crash:
            print("SELF-TEST FAILED: verdicts %r %r %r" % (ok, guard, crash))
            failures += 1
    return 1 if failures else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    g = sub.add_parser("generate")
    g.add_argument("--seed", type=int, required=True)
    g.add_argument("--index", type=int, required=True)
    g.add_argument("--out", required=True)
    r = sub.add_parser("run")
    r.add_argument("--spall", required=True)
    r.add_argument("--seed", type=int, required=True)
    r.add_argument("--index", type=int, required=True)
    r.add_argument("--work", required=True)
    r.add_argument("--timeout", type=float, default=240)
    c = sub.add_parser("check")
    c.add_argument("directory")
    k = sub.add_parser("case")
    k.add_argument("--spall", required=True)
    k.add_argument("--scene", required=True)
    k.add_argument("--work", required=True)
    k.add_argument("--set", action="append")
    k.add_argument("--jittered-mesh")
    k.add_argument("--max-energy-error", type=float)
    k.add_argument("--min-steps", type=int, default=0)
    k.add_argument("--expect-failure", metavar="REGEX",
                   help="the run must stop (exit 2) with a message matching "
                        "REGEX, its outputs still free of NaN")
    k.add_argument("--timeout", type=float, default=600)
    sub.add_parser("self-test")
    args = parser.parse_args()
    if args.command == "generate":
        scene = Scene(args.seed, args.index).build()
        scene.write(args.out)
        print(" ".join(scene.drawn))
        return 0
    if args.command == "run":
        return run_scene(args)
    if args.command == "case":
        return run_case(args)
    if args.command == "check":
        problems, summary = check_outputs(args.directory)
        for p in problems:
            print(p)
        return 1 if problems else 0
    return self_test()


if __name__ == "__main__":
    sys.exit(main())
