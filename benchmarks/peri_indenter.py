#!/usr/bin/env python3
"""Spall against a peer program: the LAMMPS peridynamic indenter (issue 12).

Runs parameter_files/peri-indenter-efg.prm (26,397 particles, a rigid sphere
on a prescribed path, 1,000 steps, viscous damage with cracking and contact)
and, in the same session, the LAMMPS peer of the project's peer benchmarks
(`run.sh DX RANKS`, LAMMPS PERI package, bond-based PMB peridynamics) on the
same lattice, alternating the two programs, on one core and on two (Spall:
--threads 1 and 2; LAMMPS: 1 and 2 MPI ranks). Each configuration runs
--repeat times; the medians and their ratio are reported.

Particle-steps per second: particles x steps / the wall time of the time
loop: Spall's `loop_wall_time` of summary.json (from the first step to the
last output, set-up excluded), LAMMPS's "Loop time". Both include their
output, contact and neighbour updates.

  python3 benchmarks/peri_indenter.py [--binary build/spall]
          [--peer PATH/lammps-peri/run.sh] [--repeat 3] [--threads 1,2]
          [--markdown table.md] [--smoke]

Without --peer (or when LAMMPS is not installed) only Spall runs, and the
table says so. --smoke (ctest benchmarks/peri_indenter): the scene at twice
the spacing (3,487 particles) for 20 steps, once, Spall only: every line of
the script runs, its numbers measure nothing.
"""
import argparse
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "..", "parameter_files", "peri-indenter-efg.prm")


def run_spall(binary, threads, spacing, steps, directory):
    dt = 0.2 * spacing * 1e-3  # LAMMPS's step, 0.2 DX / 1000 s per m
    args = [binary, SCENE, "--threads", str(threads),
            "--set", "Geometry/Particle spacing=%g" % spacing,
            # The same 0.05 mm gap to the surface, half a spacing above
            # the top particles.
            "--set", "Projectile/Nose position=0, %g, 0" % (5e-5 + spacing / 2),
            "--set", "Time/Time step=%g" % dt,
            "--set", "Time/End time=%g" % (steps * dt),
            "--set", "Output/Write particles=false",
            "--set", "Output/Output interval=0",
            "--set", "Output/Statistics interval=100",
            "--set", "Output/Test mode=true",
            "--set", "Output/Output directory=" + directory]
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit("spall failed (exit %d):\n%s" % (done.returncode,
                                                  done.stderr[-3000:]))
    s = json.load(open(os.path.join(directory, "summary.json")))
    loop = s["loop_wall_time"]
    return {"n": s["n_particles"], "steps": s["n_steps"], "loop": loop,
            "rate": s["n_particles"] * s["n_steps"] / loop,
            "cracks": s.get("fracture", {}).get("n_cracks", 0),
            "released": s.get("fracture", {}).get("n_released", 0),
            "status": s["status"]}


def run_peer(peer, spacing, ranks):
    done = subprocess.run(["bash", peer, "%g" % spacing, str(ranks)],
                          capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit("the peer failed (exit %d):\n%s" % (done.returncode,
                                                     done.stderr[-3000:]))
    m = re.search(r"lammps peri/pmb: (\d+) particles, (\d+) steps, "
                  r"([0-9.e+-]+) s loop, ([0-9.e+-]+) particle-steps/s",
                  done.stdout)
    if not m:
        sys.exit("cannot read the peer's output:\n" + done.stdout)
    return {"n": int(m.group(1)), "steps": int(m.group(2)),
            "loop": float(m.group(3)), "rate": float(m.group(4))}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--binary", default=os.path.join(HERE, "..", "build",
                                                         "spall"))
    parser.add_argument("--peer", help="the peer's run.sh")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--threads", default="1,2")
    parser.add_argument("--markdown")
    parser.add_argument("--smoke", action="store_true")
    args = parser.parse_args()
    spacing, steps, repeat = 0.00025, 1000, args.repeat
    threads = [int(t) for t in args.threads.split(",")]
    peer = args.peer
    if args.smoke:
        spacing, steps, repeat, peer = 0.0005, 20, 1, None
    if peer and not shutil.which("lmp"):
        print("LAMMPS (lmp) is not installed: the peer is not run "
              "(apt-get install lammps)")
        peer = None

    rows = []
    with tempfile.TemporaryDirectory() as work:
        for t in threads:
            spall_runs, peer_runs = [], []
            for r in range(repeat):
                spall_runs.append(run_spall(args.binary, t, spacing, steps,
                                            os.path.join(work, "s%d%d" % (t, r))))
                print("spall, %d thread(s), run %d: %d particles, %d steps, "
                      "%.2f s loop, %.3e particle-steps/s, %d cracks, "
                      "%d released" % (t, r + 1, spall_runs[-1]["n"],
                                       spall_runs[-1]["steps"],
                                       spall_runs[-1]["loop"],
                                       spall_runs[-1]["rate"],
                                       spall_runs[-1]["cracks"],
                                       spall_runs[-1]["released"]),
                      flush=True)
                if peer:
                    peer_runs.append(run_peer(peer, spacing, t))
                    print("lammps, %d rank(s), run %d: %d particles, %.2f s "
                          "loop, %.3e particle-steps/s" % (
                              t, r + 1, peer_runs[-1]["n"],
                              peer_runs[-1]["loop"], peer_runs[-1]["rate"]),
                          flush=True)
            rate = statistics.median(x["rate"] for x in spall_runs)
            row = {"cores": t, "n": spall_runs[0]["n"],
                   "steps": spall_runs[0]["steps"], "spall": rate,
                   "spall_all": [x["rate"] for x in spall_runs]}
            if peer_runs:
                row["peer"] = statistics.median(x["rate"] for x in peer_runs)
                row["peer_n"] = peer_runs[0]["n"]
                row["peer_all"] = [x["rate"] for x in peer_runs]
                # The ratio of each pair measured side by side, then the
                # median of those.
                row["ratio"] = statistics.median(
                    s["rate"] / p["rate"] for s, p in zip(spall_runs, peer_runs))
            rows.append(row)

    lines = ["| cores | particles (Spall / LAMMPS) | steps | Spall particle-steps/s "
             "| LAMMPS particle-steps/s | ratio (median of pairs) | "
             "Spall runs | LAMMPS runs |",
             "|---:|---|---:|---:|---:|---:|---|---|"]
    for row in rows:
        lines.append("| %d | %d / %s | %d | %.3e | %s | %s | %s | %s |" % (
            row["cores"], row["n"], row.get("peer_n", "-"), row["steps"],
            row["spall"],
            "%.3e" % row["peer"] if "peer" in row else "not run",
            "%.2f" % row["ratio"] if "ratio" in row else "-",
            ", ".join("%.3e" % x for x in row["spall_all"]),
            ", ".join("%.3e" % x for x in row.get("peer_all", []))))
    table = "\n".join(lines)
    print(table)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write(table + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
