#!/usr/bin/env python3
"""Mutation check of the test suite (issue 15).

Applies each deliberate fault of FAULTS to the sources, one at a time (an
exact text substitution that must match exactly once), rebuilds in a
separate build directory, runs the tests and reports whether the suite
notices (the fault is "killed") or not ("survived"). The source is always
restored, also on Ctrl-C or a failing build.

  tests/mutation/run_mutations.py                      # every fault, ctest -LE long
  tests/mutation/run_mutations.py --list
  tests/mutation/run_mutations.py --only fe-hoop-halved --tests 'fe/|time/lame'

Each fault costs a rebuild of one file, the library and the test programs
that the chosen tests need, then the tests. Results go to the screen and,
with --report FILE, to a Markdown table (doc/testing.md quotes it).
"""
import argparse
import os
import re
import signal
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# (name, file, exact original text, faulty text, what it breaks)
FAULTS = [
    ("fe-hoop-halved", "source/fe/subdomain.cc",
     "-w * Pq[2][2] / phi.quadrature_point(q)[0][l]",
     "-0.5 * w * Pq[2][2] / phi.quadrature_point(q)[0][l]",
     "FE axisymmetric hoop force halved"),
    ("fe-pressure-10pc", "source/fe/subdomain.cc",
     "load(dofs[i]) -= w * face_values.shape_value(i, q)",
     "load(dofs[i]) -= 1.1 * w * face_values.shape_value(i, q)",
     "every FE pressure load 10 % too large"),
    ("mls-moment-matrix", "source/efg/mls.cc",
     "a[i][j] += w * p[i] * p[j];",
     "a[i][j] += w * w * p[i] * p[j];",
     "MLS moment matrix with the squared weight (no reproduction)"),
    ("scni-gradient-5pc", "source/efg/subdomain.cc",
     "cloud.face_weighted_normal[q] * inv_measure;",
     "cloud.face_weighted_normal[q] * (1.05 * inv_measure);",
     "SCNI smoothed gradient 5 % too large"),
    ("tie-particle-side", "source/coupling/ties.cc",
     "w * rows.coefficient[k];",
     "0.9 * w * rows.coefficient[k];",
     "coupling tie: particle side of the row scaled by 0.9"),
    ("constraint-target", "source/constraints/velocity_constraints.cc",
     "return row.target->value(row.location, row.component);",
     "return 0.9 * row.target->value(row.location, row.component);",
     "prescribed velocity imposed 10 % too small"),
    ("time-acceleration", "source/time/central_difference.cc",
     "v[i] = (d1 * v[i] + step_to * a[i]) * d2;",
     "v[i] = (d1 * v[i] + 0.9 * step_to * a[i]) * d2;",
     "central difference: velocity update with 0.9 a"),
    ("energy-external-work", "source/time/central_difference.cc",
     "energy.external_work += 0.5 * work_ext;",
     "energy.external_work += 0.45 * work_ext;",
     "energy balance: external work of the forces 10 % short"),
    ("elastic-shear", "source/material/linear_elastic.cc",
     "P[0][1] = P[1][0] = mu * (F[0][1] + F[1][0]);",
     "P[0][1] = P[1][0] = 0.5 * mu * (F[0][1] + F[1][0]);",
     "linear elastic (small strain): shear stress halved"),
    ("elastic-out-of-plane", "source/material/linear_elastic.cc",
     "P[2][2]         = lt + 2. * mu * e2;",
     "P[2][2]         = lt + mu * e2;",
     "linear elastic (small strain): sigma_33 (plane-strain zz, hoop) wrong"),
    ("neo-hookean-mu", "source/material/neo_hookean.cc",
     "const double b = (lambda * std::log(J) - mu) / J;",
     "const double b = (lambda * std::log(J) - 0.9 * mu) / J;",
     "neo-Hookean stress not zero at F = I"),
    ("viscous-damage-law", "source/material/viscous_damage.cc",
     "const double f = std::exp(-p);",
     "const double f = std::exp(-0.9 * p);",
     "viscous damage: softening law 10 % slower"),
    ("hjc-rate", "source/material/holmquist_johnson_cook.cc",
     "rate_factor = 1. + c.C * std::log(rate_star);",
     "rate_factor = 1. + 0.5 * c.C * std::log(rate_star);",
     "Holmquist-Johnson-Cook: strain-rate factor halved"),
    ("statistics-precision", "source/output/statistics_file.cc",
     '"%.9e", value);',
     '"%.3e", value);',
     "statistics/probes CSV written with 4 digits instead of 10"),
    ("checkpoint-solver-work", "source/constraints/velocity_constraints.cc",
     "archive(stale, shift, factorization_work, iteration_work, spent_work);",
     "archive(stale, shift, factorization_work, iteration_work);",
     "checkpoint: the constraint solver's work since its factorisation lost"),
    ("checkpoint-contact-forces", "source/contact/penalty_contact.cc",
     "nodal_force[touched[k]] = touched_force[k];",
     "nodal_force[touched[k]] = 0.5 * touched_force[k];",
     "checkpoint: the contact forces of the last step restored halved"),
    ("hidden-pairs-forgotten", "source/fracture/cracking_particles.cc",
     "const std::size_t middle = list.size();",
     "list.clear(); const std::size_t middle = 0;",
     "cracking: a row rebuilt for a new crack forgets the pairs older cracks hide"),
    ("checkpoint-hidden-pairs", "source/fracture/cracking_particles.cc",
     "archive(crack_list, n_rebuilt, cracked, newly_released, bins, hidden);",
     "archive(crack_list, n_rebuilt, cracked, newly_released, bins);",
     "checkpoint: the pairs the cracks hide not saved (a resumed run rebuilds rows without them)"),
    ("fe-reduced-no-hourglass-moment", "source/fe/subdomain.cc",
     "q -= (Fq[a][c] - (a == c)) * hX[m * dim + c];",
     "q -= 0.0 * (Fq[a][c] - (a == c)) * hX[m * dim + c];",
     "reduced FE integration: hourglass vectors h instead of gamma on distorted cells"),
    ("fe-reduced-affine-gradient", "source/fe/subdomain.cc",
     "Fq[a][c] += G[d] * K[c * dim + d];",
     "Fq[a][c] += 1.01 * G[d] * K[c * dim + d];",
     "reduced FE integration: the gradient of parallelepipeds 1 % too large"),
    ("fe-hourglass-stiffness-10x", "source/fe/subdomain.cc",
     "? kappa * rho * c_p * c_p * V * B_norm / (3.0 * dim * nv)",
     "? 10 * kappa * rho * c_p * c_p * V * B_norm / (3.0 * dim * nv)",
     "reduced FE integration: hourglass stiffness 10 times the documented one"),
    ("checkpoint-hourglass-rates", "source/fe/subdomain.cc",
     "archive(d.hourglass_q, d.hourglass_stored, d.hourglass_dissipated);",
     "archive(d.hourglass_stored, d.hourglass_dissipated);",
     "checkpoint: the viscous hourglass form's displacements of the last step not saved"),
    ("region-precedence", "source/material/library.cc",
     "if (key.id == material_id)\n                return k;",
     "if (key.id == material_id)\n                found = k;",
     "materials per region: a zone region listed after a material id overrides it"),
    ("region-state-unpacked", "source/material/library.cc",
     "if (own == n_state)\n            part.state = all;",
     "if (true)\n            part.state = all;",
     "materials per region: a model with fewer state variables reads the common stride"),
    ("region-fe-mass-body", "source/fe/subdomain.cc",
     "library[material_of_cell(cell)].reference_density();",
     "library[0].reference_density();",
     "materials per region: every FE cell's mass with the body's density"),
    ("subdivided-ties-coarse-points", "source/coupling/conversion.cc",
     "if (per_edge == 1)\n                {\n                  face_values.reinit(cell, f);",
     "if (true)\n                {\n                  face_values.reinit(cell, f);",
     "k^dim particles per cell: ties at the coarse face's points, not the particles'"),
    ("direct-row-never-joins", "source/constraints/velocity_constraints.cc",
     "if (d >= 0)\n                make_system_row(d);",
     "if (d >= 0)\n                {}",
     "velocity constraints: a direct row stays direct when fracture shares its node"),
    ("subcycling-fine-step", "source/time/central_difference.cc",
     "v[i] += level_step_to[level[i]] * a[i];",
     "v[i] += level_step_to[0] * a[i];",
     "subcycling: every advancing node takes the fine step's velocity update"),
    ("subcycling-partial-forces", "source/fe/subdomain.cc",
     "if (impl->node_level[k] <= level)",
     "if (impl->node_level[k] <= level + 1)",
     "subcycling: the nodes of the next level take their partial force sums"),
    ("subcycling-cell-step", "source/fe/subdomain.cc",
     "const double dt_run = std::ldexp(dt, run[2]);",
     "const double dt_run = dt;",
     "subcycling: a coarse cell's material and hourglass rates over the fine step"),
    ("subcycling-work-interval", "source/time/central_difference.cc",
     "return cycling ? std::ldexp(h, level[i]) : h;",
     "return h;",
     "subcycling: a coarse node's work booked over one fine step"),
    ("subcycling-unchecked-levels", "source/fe/subdomain.cc",
     "if (d.largest_eigenvalue(l, &mode) * std::ldexp(1.0, 2 * l) >\n                0.8 * lambda_0)",
     "if (d.largest_eigenvalue(l, &mode) * std::ldexp(1.0, 2 * l) >\n                4 * lambda_0)",
     "subcycling: the levels' stable steps not checked"),
]


def run(command, log, cwd=ROOT, capture=False):
    """Run command in its own process group, killed whole on an interrupt
    (so no compiler keeps building a mutated file after the restore)."""
    with open(log, "a") as out:
        out.write("$ " + " ".join(command) + "\n")
        out.flush()
        p = subprocess.Popen(command, cwd=cwd, start_new_session=True, text=True,
                             stdout=subprocess.PIPE if capture else out,
                             stderr=subprocess.STDOUT)
        try:
            text = p.communicate()[0]
        except BaseException:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()
            raise
        if capture:
            out.write(text)
            return p.returncode, text
        return p.returncode


def test_targets(build, regex):
    """The executables behind the ctest names matching regex (None: all)."""
    out = subprocess.run(["ctest", "--test-dir", build, "-N"] +
                         (["-R", regex] if regex else []) + ["-LE", "long"],
                         capture_output=True, text=True).stdout
    names = re.findall(r"Test\s+#\d+: (\S+)", out)
    targets = ["spall-bin"]
    for n in names:
        parts = n.split("/")
        if len(parts) == 2 and parts[0] not in ("layout", "benchmarks", "scenes"):
            targets.append("test_%s_%s" % (parts[0], parts[1]))
    return sorted(set(targets)), names


def build(args, targets, log):
    command = ["cmake", "--build", args.build_dir, "-j", str(args.jobs)]
    for t in targets:
        command += ["--target", t]
    return run(command, log)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build-dir", default=os.path.join(ROOT, "build-mutation"))
    parser.add_argument("--tests", default=None,
                        help="ctest -R regex (default: the whole suite without label long)")
    parser.add_argument("--only", nargs="*", help="fault names to apply, in this order")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--list", action="store_true")
    parser.add_argument("--report", help="write a Markdown table here")
    args = parser.parse_args()
    # In the order given with --only (the cheapest or most wanted first).
    by_name = {f[0]: f for f in FAULTS}
    unknown = [n for n in args.only or [] if n not in by_name]
    if unknown:
        sys.exit("unknown fault(s): " + " ".join(unknown))
    faults = [by_name[n] for n in args.only] if args.only else FAULTS
    if args.list:
        for f in faults:
            print("%-22s %-45s %s" % (f[0], f[1], f[4]))
        return 0

    # Every fault must match exactly once before anything is touched.
    for name, path, old, new, _ in faults:
        n = open(os.path.join(ROOT, path)).read().count(old)
        if n != 1:
            sys.exit("fault %s: the text matches %d times in %s" % (name, n, path))

    os.environ.setdefault("CCACHE_BASEDIR", ROOT)
    log = os.path.join(args.build_dir, "mutation.log")
    os.makedirs(args.build_dir, exist_ok=True)
    if not os.path.exists(os.path.join(args.build_dir, "CMakeCache.txt")):
        if run(["cmake", "-S", ROOT, "-B", args.build_dir,
                "-DCMAKE_BUILD_TYPE=Release"], log) != 0:
            sys.exit("configure failed, see " + log)
    targets, names = test_targets(args.build_dir, args.tests)
    print("tests:", " ".join(names) if args.tests else "all (-LE long)")
    if build(args, targets if args.tests else [], log) != 0:
        sys.exit("the unmutated build fails, see " + log)

    # SIGTERM like Ctrl-C, so that the finally below restores the source.
    signal.signal(signal.SIGTERM, lambda *a: (_ for _ in ()).throw(KeyboardInterrupt()))
    results = []
    for name, path, old, new, what in faults:
        full = os.path.join(ROOT, path)
        original = open(full).read()
        start = time.time()
        try:
            open(full, "w").write(original.replace(old, new, 1))
            if build(args, targets if args.tests else [], log) != 0:
                verdict, failed = "build failed", ""
            else:
                # A fault can make a scene run crawl (the MLS one: minutes);
                # a test that times out counts as failed, so as killed.
                command = ["ctest", "--test-dir", args.build_dir, "-LE", "long",
                           "-j", str(args.jobs), "--timeout", "300"]
                if args.tests:
                    command += ["-R", args.tests]
                out = run(command, log, capture=True)[1]
                failed = " ".join(re.findall(r"\d+ - (\S+) \(", out))
                verdict = "killed" if failed else "survived"
        finally:
            open(full, "w").write(original)
            # Keep the restored file newer than its object, so the next
            # build recompiles it even within one second.
            os.utime(full)
        results.append((name, what, verdict, failed, time.time() - start))
        print("%-22s %-9s %5.0f s  %s" % (name, verdict, time.time() - start, failed),
              flush=True)

    survivors = [r for r in results if r[2] != "killed"]
    print("%d faults, %d killed, %d not" % (len(results), len(results) - len(survivors),
                                           len(survivors)))
    if args.report:
        with open(args.report, "w") as f:
            f.write("| fault | what it breaks | result | failing tests |\n|---|---|---|---|\n")
            for name, what, verdict, failed, _ in results:
                f.write("| `%s` | %s | %s | %s |\n" % (name, what, verdict, failed))
    return 1 if survivors else 0


if __name__ == "__main__":
    sys.exit(main())
