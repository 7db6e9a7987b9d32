#!/usr/bin/env python3
"""Checkpoint and restart tests (issue 12), driven through the command line.

Each case runs a scene without interruption (checkpoints on), then runs it
again and interrupts it, resumes it with `spall SCENE.prm --resume`, and
requires the resumed run's summary.json to equal the uninterrupted one's to
1e-12 relative in every number (the timings, memory, thread count and the
checkpoint record itself excepted) and its statistics.csv and probes.csv to
be byte for byte the same.

  resume_check.py killed --spall BIN --scene FILE --work DIR [--set E=V ...]
      the second run is killed (SIGKILL) once its last checkpoint is at
      about half of the uninterrupted run's steps
  resume_check.py interrupted-write --spall BIN --scene FILE --work DIR ...
      the second run dies in the middle of writing a checkpoint (the test
      hook SPALL_TEST_INTERRUPT_CHECKPOINT=N exits the process halfway
      through the N-th write): the previous checkpoint must stay the last
      and whole, and the resumption must start from it
  resume_check.py errors --spall BIN --scene FILE --work DIR ...
      what a user gets wrong: --resume without a checkpoint runs from the
      start; a changed scene, a corrupt or a truncated checkpoint are
      refused with a message naming the cause, and nothing is overwritten
  resume_check.py self-test
      the comparison finds a planted difference

--mpi N runs every spall under `mpirun -np N`. Exit status 0 when the case
holds, 1 with the reasons otherwise.
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import time

# Fields of summary.json that are not results.
NOT_RESULTS = {
    "wall_time",
    "loop_wall_time",
    "peak_memory_bytes",
    "peak_memory_scope",
    "timers",
    "cpu_timers",
    "n_threads",
    "checkpoint",
}


def differences(a, b, path=""):
    """The numbers and values of summary @p a that @p b does not match."""
    found = []
    if isinstance(a, dict):
        if not isinstance(b, dict):
            return [f"{path}: an object against {b!r}"]
        for key in a:
            if path == "" and key in NOT_RESULTS:
                continue
            if key not in b:
                found.append(f"{path}{key}: missing")
            else:
                found += differences(a[key], b[key], path + key + "/")
        for key in b:
            if key not in a and not (path == "" and key in NOT_RESULTS):
                found.append(f"{path}{key}: not in the uninterrupted run")
    elif isinstance(a, list):
        if not isinstance(b, list) or len(a) != len(b):
            return [f"{path}: {a!r} against {b!r}"]
        for i, (x, y) in enumerate(zip(a, b)):
            found += differences(x, y, f"{path}{i}/")
    elif isinstance(a, (int, float)) and not isinstance(a, bool):
        if not isinstance(b, (int, float)) or isinstance(b, bool):
            return [f"{path}: {a!r} against {b!r}"]
        scale = max(abs(a), abs(b))
        if scale > 0 and abs(a - b) > 1e-12 * scale:
            found.append(f"{path}: {a!r} against {b!r} "
                         f"(relative {abs(a - b) / scale:.3g})")
    elif a != b:
        found.append(f"{path}: {a!r} against {b!r}")
    return found


class Case:
    def __init__(self, args):
        self.args = args
        self.work = os.path.abspath(args.work)
        shutil.rmtree(self.work, ignore_errors=True)
        os.makedirs(self.work)
        self.env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1",
                        OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
        self.env.pop("SPALL_TEST_INTERRUPT_CHECKPOINT", None)
        self.failures = []

    def command(self, directory, extra=()):
        cmd = [self.args.spall, self.args.scene, "--threads", "1"]
        for entry in self.args.set:
            cmd += ["--set", entry]
        cmd += ["--set", "Output/Output directory=" + directory,
                "--set", "Output/Test mode=true"]
        cmd += list(extra)
        if self.args.mpi > 1:
            cmd = ["mpirun", "--oversubscribe", "-np", str(self.args.mpi)] + cmd
        return cmd

    def run(self, directory, extra=(), env=None, expect=0):
        result = subprocess.run(self.command(directory, extra), cwd=self.work,
                                env=env or self.env, capture_output=True,
                                text=True)
        allowed = expect if isinstance(expect, tuple) else (expect,)
        if expect is not None and result.returncode not in allowed:
            self.fail(f"{' '.join(self.command(directory, extra))} exited with "
                      f"{result.returncode}, expected {expect}:\n"
                      f"{result.stdout[-2000:]}{result.stderr[-2000:]}")
        return result

    def fail(self, message):
        self.failures.append(message)

    def path(self, *parts):
        return os.path.join(self.work, *parts)

    def summary(self, directory):
        with open(self.path(directory, "summary.json")) as f:
            return json.load(f)

    def last_step(self, directory):
        """The step of the last checkpoint in @p directory (-1: none)."""
        try:
            with open(self.path(directory, "checkpoint", "last")) as f:
                return int(f.read().strip()[len("step-"):])
        except (OSError, ValueError):
            return -1

    def uninterrupted(self):
        # A run that a guard stops (exit 2) is as reproducible as one that
        # completes.
        self.run("uninterrupted", expect=(0, 2))
        reference = self.summary("uninterrupted")
        if reference.get("checkpoint", {}).get("written", 0) < 2:
            self.fail("the uninterrupted run wrote fewer than 2 checkpoints: "
                      f"{reference.get('checkpoint')}")
        return reference

    def compare(self, directory, reference, resumed_from):
        summary = self.summary(directory)
        record = summary.get("checkpoint", {})
        if record.get("resumed_from_step") != resumed_from:
            self.fail(f"{directory}: resumed from {record} , expected step "
                      f"{resumed_from}")
        for d in differences(reference, summary):
            self.fail(f"{directory}/summary.json: {d}")
        for name in ("statistics.csv", "probes.csv"):
            a, b = self.path("uninterrupted", name), self.path(directory, name)
            if os.path.exists(a) != os.path.exists(b):
                self.fail(f"{name} exists in only one of the runs")
            elif os.path.exists(a):
                with open(a, "rb") as f, open(b, "rb") as g:
                    x, y = f.read(), g.read()
                if x != y:
                    rows = (x.count(b"\n"), y.count(b"\n"))
                    self.fail(f"{directory}/{name} differs from the "
                              f"uninterrupted run's ({rows[1]} rows against "
                              f"{rows[0]})")

    def finish(self, what):
        if self.failures:
            print(f"{what}: FAILED")
            for f in self.failures:
                print("  " + f)
            return 1
        print(f"{what}: holds")
        return 0


def killed(args):
    case = Case(args)
    reference = case.uninterrupted()
    steps = reference["n_steps"]
    process = subprocess.Popen(case.command("killed"), cwd=case.work,
                               env=case.env, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL,
                               start_new_session=True)
    while process.poll() is None and case.last_step("killed") < steps // 2:
        time.sleep(0.005)
    if process.poll() is not None:
        return case.finish(f"killed: the run ended (exit {process.returncode})"
                           " before it could be killed; make the scene longer")
    # Every process of the run's session: under mpirun the ranks may sit
    # in process groups of their own.
    subprocess.run(["pkill", "-KILL", "-s", str(process.pid)])
    process.wait()
    while subprocess.run(["pgrep", "-s", str(process.pid)],
                         stdout=subprocess.DEVNULL).returncode == 0:
        time.sleep(0.01)
    at = case.last_step("killed")
    print(f"killed at its checkpoint of step {at} of {steps}")
    case.run("killed", ["--resume"], expect=(0, 2))
    case.compare("killed", reference, at)
    return case.finish(f"killed at step {at} of {steps} and resumed")


def interrupted_write(args):
    case = Case(args)
    reference = case.uninterrupted()
    n = reference.get("checkpoint", {}).get("written", 0)
    which = max(2, (n + 1) // 2)
    env = dict(case.env, SPALL_TEST_INTERRUPT_CHECKPOINT=str(which))
    result = case.run("interrupted", env=env, expect=None)
    if result.returncode == 0:
        case.fail("the run whose checkpoint write was interrupted completed")
    last = case.last_step("interrupted")
    folders = sorted(os.listdir(case.path("interrupted", "checkpoint")))
    partial = [f for f in folders if f != "last" and
               f != f"step-{last:09d}"]
    print(f"checkpoint write {which} of {n} interrupted: last = step {last}, "
          f"folders {folders}")
    if last < 0:
        case.fail("no checkpoint left after the interrupted write")
    if not partial:
        case.fail("the interrupted write left no partial folder: was it "
                  "interrupted?")
    case.run("interrupted", ["--resume"], expect=(0, 2))
    case.compare("interrupted", reference, last)
    return case.finish(f"write {which} of {n} interrupted, resumed from step "
                       f"{last}")


def errors(args):
    case = Case(args)
    # No checkpoint: --resume runs from the start.
    result = case.run("fresh", ["--resume"])
    if "no checkpoint in" not in result.stdout:
        case.fail("--resume without a checkpoint did not say so:\n" +
                  result.stdout[-1000:])
    reference = case.summary("fresh")
    if reference.get("checkpoint", {}).get("resumed_from_step") != -1:
        case.fail(f"a fresh run records {reference.get('checkpoint')}")
    # A changed scene is refused, naming the entry.
    changed = case.run("fresh", ["--resume", "--set", "Time/Safety factor=0.5"],
                       expect=1)
    if "another scene or other overrides" not in changed.stderr or \
            "Safety factor" not in changed.stderr:
        case.fail("a changed scene was not refused by name:\n" +
                  changed.stderr[-1000:])
    # Another thread count (the scene has an FE part) is refused.
    threads = case.run("fresh", ["--resume", "--threads", "2"], expect=1)
    if "resume with --threads 1" not in threads.stderr:
        case.fail("another thread count was not refused:\n" +
                  threads.stderr[-1000:])
    # A corrupt checkpoint: one byte flipped in the middle.
    last = case.last_step("fresh")
    folder = case.path("fresh", "checkpoint", f"step-{last:09d}")
    files = sorted(os.listdir(folder))
    with open(os.path.join(folder, files[0]), "r+b") as f:
        f.seek(0, os.SEEK_END)
        size = f.tell()
        f.seek(size // 2)
        byte = f.read(1)
        f.seek(size // 2)
        f.write(bytes([byte[0] ^ 0xFF]))
    before = open(case.path("fresh", "statistics.csv"), "rb").read()
    corrupt = case.run("fresh", ["--resume"], expect=1)
    if "corrupt" not in corrupt.stderr:
        case.fail("a corrupt checkpoint was not refused as such:\n" +
                  corrupt.stderr[-1000:])
    if open(case.path("fresh", "statistics.csv"), "rb").read() != before:
        case.fail("a refused resumption changed statistics.csv")
    # A truncated one.
    with open(os.path.join(folder, files[0]), "r+b") as f:
        f.truncate(size // 3)
    truncated = case.run("fresh", ["--resume"], expect=1)
    if "truncated" not in truncated.stderr and \
            "corrupt" not in truncated.stderr:
        case.fail("a truncated checkpoint was not refused as such:\n" +
                  truncated.stderr[-1000:])
    for r in (changed, threads, corrupt, truncated):
        print("\n".join(line for line in r.stderr.splitlines()
                        if line.startswith("spall: error")))
    return case.finish("errors")


def self_test(_):
    a = {"n_steps": 10, "kinetic_energy": 1.0, "wall_time": 3.0,
         "projectile": {"residual_velocity": 300.0, "perforated": True}}
    same = json.loads(json.dumps(a))
    same["wall_time"] = 5.0
    assert differences(a, same) == [], differences(a, same)
    close = json.loads(json.dumps(a))
    close["kinetic_energy"] = 1.0 + 1e-14
    assert differences(a, close) == []
    planted = json.loads(json.dumps(a))
    planted["projectile"]["residual_velocity"] = 300.0 * (1 + 1e-10)
    assert len(differences(a, planted)) == 1
    planted = json.loads(json.dumps(a))
    planted["projectile"]["perforated"] = False
    assert len(differences(a, planted)) == 1
    planted = json.loads(json.dumps(a))
    del planted["n_steps"]
    assert len(differences(a, planted)) == 1
    print("self-test: the comparison finds planted differences")
    return 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("mode", choices=["killed", "interrupted-write",
                                         "errors", "self-test"])
    parser.add_argument("--spall")
    parser.add_argument("--scene")
    parser.add_argument("--work", default="resume")
    parser.add_argument("--mpi", type=int, default=1)
    parser.add_argument("--set", action="append", default=[])
    args = parser.parse_args()
    if args.mode != "self-test" and not (args.spall and args.scene):
        parser.error("--spall and --scene are required")
    return {"killed": killed, "interrupted-write": interrupted_write,
            "errors": errors, "self-test": self_test}[args.mode](args)


if __name__ == "__main__":
    sys.exit(main())
