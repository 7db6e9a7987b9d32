#!/usr/bin/env python3
"""A random field of the tensile strength in a coupled scene, through the
command line (issue 11): Stochastic/Random fields with Field sample >= 0
gives every particle and FE quadrature point its own strength (written as
the state variable "tensile strength" into the VTU files), with the
requested one-point distribution; another sample is another realisation;
Field sample = -1 (the default) applies none; a field of an entry the
material cannot take per point is refused by name.

  random_field_scene.py SPALL SOURCE_DIR WORK
"""
import os
import shutil
import statistics
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "stability"))
from random_scenes import vtu_arrays  # noqa: E402

FIELD = ("Material/Viscous damage/Tensile strength: "
         "lognormal(3.53e6, 0.18), 0.02")


def main():
    spall, source, work = sys.argv[1:4]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    scene = os.path.join(source, "parameter_files",
                         "hanchak-48MPa-axisymmetric-coupled.prm")
    failures = []

    def run(directory, *extra, expect=0):
        cmd = [spall, scene, "--threads", "1",
               "--set", "Time/End time=2e-6",
               "--set", "Output/Output directory=" + directory,
               "--set", "Output/Test mode=true"] + list(extra)
        r = subprocess.run(cmd, cwd=work, capture_output=True, text=True)
        if r.returncode != expect:
            failures.append(f"{' '.join(cmd)}: exit {r.returncode}, expected "
                            f"{expect}\n{r.stdout[-1500:]}{r.stderr[-1500:]}")
        return r

    def strengths(directory):
        values = {}
        for name in ("particles-00000.vtu", "fe-00000.000.vtu"):
            path = os.path.join(work, directory, name)
            for array, data in vtu_arrays(path):
                if array == "tensile strength":
                    values[name] = list(data)
        return values

    field = ["--set", "Stochastic/Random fields=" + FIELD]
    r0 = run("sample0", *field, "--set", "Stochastic/Field sample=0")
    line = ("random field Material/Viscous damage/Tensile strength: "
            "lognormal(3530000, 0.18), correlation length 0.02 m "
            "(exponential), realisation of sample 0")
    if line not in r0.stdout:
        failures.append("the start-up lines do not name the field:\n" +
                        r0.stdout[-1500:])
    run("sample1", *field, "--set", "Stochastic/Field sample=1")
    run("none", *field)
    s0, s1, none = strengths("sample0"), strengths("sample1"), strengths("none")
    if none:
        failures.append("Field sample = -1 applied a field: " + str(list(none)))
    for name in ("particles-00000.vtu", "fe-00000.000.vtu"):
        if name not in s0 or name not in s1:
            failures.append(f"{name}: no 'tensile strength' array")
            continue
        v = s0[name]
        median = statistics.median(v)
        cov = statistics.pstdev(v) / statistics.mean(v)
        print(f"{name}: {len(v)} values, median {median:.4g} Pa, "
              f"cov {cov:.3f}, range {min(v):.4g} to {max(v):.4g} Pa")
        # One realisation over a body some 10 correlation lengths across:
        # its statistics scatter about the field's (3.53e6 Pa, 0.18).
        if not (0.85 < median / 3.53e6 < 1.15 and 0.08 < cov < 0.3):
            failures.append(f"{name}: median {median} and cov {cov} are not "
                            "those of lognormal(3.53e6, 0.18)")
        if v == s1[name]:
            failures.append(f"{name}: samples 0 and 1 are the same field")
    bad = run("bad", "--set", "Stochastic/Random fields=Material/Viscous "
              "damage/Density: normal(2440, 10), 0.02",
              "--set", "Stochastic/Field sample=0", expect=1)
    if "Stochastic/Random fields: field 1 'Material/Viscous damage/" \
            "Density'" not in bad.stderr or "Tensile strength" not in bad.stderr:
        failures.append("a field of the density was not refused by name:\n" +
                        bad.stderr[-1000:])
    print("\n".join(line for line in bad.stderr.splitlines()
                    if line.startswith("spall: error")))
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        return 1
    print("random field scene: holds")
    return 0


if __name__ == "__main__":
    sys.exit(main())
