#!/usr/bin/env bash
# The cli tests of spall ensemble that take several invocations, run by
# check_cli.sh in its working directory with the scene copied there:
#
#   check_ensemble.sh mpi|resume|killed SPALL_BINARY SCENE.prm
#
# mpi:    the same seed gives the same samples.csv byte for byte on 1 and on
#         2 MPI ranks, and another seed other values;
# resume: an ensemble stopped by Stochastic/Run limit and run again does not
#         recompute the finished runs and ends with the samples.csv of an
#         uninterrupted one; run a third time, it recomputes nothing;
# killed: the same when the first invocation is killed (SIGKILL) as soon as
#         sample 0 has finished.
# Exits 9 saying what is wrong; the logs of the invocations are shown.
set -u
what=$1
spall=$2
scene=$3
export SPALL_PYTHON=/nonexistent OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fail() { echo "check_ensemble $what: $*"; exit 9; }
# ensemble LOG DIRECTORY [--set ...]: one invocation, its output in LOG.
ensemble() {
  local log=$1 dir=$2
  shift 2
  "$spall" ensemble --threads 1 --set "Output/Output directory=$dir" "$@" "$scene" > "$log" 2>&1 \
    || { cat "$log"; fail "spall ensemble into $dir failed"; }
  cat "$log"
}

case "$what" in
  mpi)
    ensemble serial.log serial
    mpirun --oversubscribe -np 2 "$spall" ensemble --threads 1 \
      --set "Output/Output directory=mpi" "$scene" > mpi.log 2>&1 || { cat mpi.log; fail "mpirun failed"; }
    cat mpi.log
    grep -q "(rank 1)" mpi.log || fail "rank 1 computed no sample"
    cmp serial/samples.csv mpi/samples.csv || fail "samples.csv differs between 1 and 2 ranks"
    ensemble seed6.log seed6 --set "Stochastic/Seed=6"
    cmp -s serial/samples.csv seed6/samples.csv && fail "seed 5 and seed 6 gave the same samples.csv"
    for value in $(tail -n +2 serial/samples.csv | cut -d, -f2,3 | tr , ' '); do
      cut -d, -f2,3 seed6/samples.csv | tr , '\n' | grep -qx "$value" \
        && fail "seed 6 drew $value as seed 5 did"
    done
    ;;
  resume)
    ensemble first.log resume --set "Stochastic/Run limit=3"
    grep -q "^spall ensemble: Run limit 3: computing 3 of the runs not done" first.log \
      || fail "the first invocation does not say it stops at the run limit"
    grep -Eq "^2,[^,]+,[^,]+,,,,not run,,$" resume/samples.csv || fail "sample 2 is not marked 'not run'"
    ensemble second.log resume
    for k in 0 1; do
      grep -q -- "-> resume/sample-$k/" second.log && fail "sample $k was recomputed"
    done
    grep -q "^spall ensemble: deterministic run: already done, not recomputed" second.log \
      || fail "the deterministic run is not reported done"
    ensemble whole.log whole
    cmp resume/samples.csv whole/samples.csv || fail "the resumed samples.csv differs from an uninterrupted one"
    ensemble third.log resume
    grep -q -- "-> resume/" third.log && fail "a finished ensemble recomputed a run"
    ;;
  killed)
    "$spall" ensemble --threads 1 --set "Output/Output directory=killed" "$scene" > first.log 2>&1 &
    pid=$!
    for _ in $(seq 1 600); do
      [ -e killed/sample-0/run-parameters.prm ] && break
      sleep 0.05
    done
    kill -KILL "$pid"
    wait "$pid" 2> /dev/null
    [ -e killed/samples.csv ] && fail "the ensemble finished before it was killed"
    ensemble second.log killed
    ensemble whole.log whole
    cmp killed/samples.csv whole/samples.csv || fail "the resumed samples.csv differs from an uninterrupted one"
    ;;
  *)
    fail "unknown check '$what'"
    ;;
esac
echo "check_ensemble $what: passed"
