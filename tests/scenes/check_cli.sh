#!/usr/bin/env bash
# Runs one spall command in a fresh temporary working directory and checks
# its exit code, its output and the files it leaves behind.
#
#   check_cli.sh [checks] -- COMMAND [ARGS...]
#
# Checks (each may be repeated):
#   --copy FILE          copy FILE into the working directory before the run
#                        (scenes are run by their bare name, so that the
#                        messages and all output stay inside it)
#   --exit N             the exit code must be N (default 0)
#   --stderr REGEX       stderr must match the extended regex
#   --stdout REGEX       stdout must match the extended regex
#   --no-output DIR      DIR must not exist afterwards, and the working
#                        directory must hold nothing but the copied files
#   --file FILE          FILE must exist afterwards (relative to the
#                        working directory)
#   --file-matches FILE REGEX   FILE must contain a line matching REGEX
#   --same SOURCE FILE   FILE must be a byte-for-byte copy of SOURCE
set -u

copies=()
expected_exit=0
stderr_patterns=()
stdout_patterns=()
absent_dirs=()
files=()
matches=()
same=()
while [ $# -gt 0 ]; do
  case "$1" in
    --copy) copies+=("$2"); shift 2 ;;
    --exit) expected_exit="$2"; shift 2 ;;
    --stderr) stderr_patterns+=("$2"); shift 2 ;;
    --stdout) stdout_patterns+=("$2"); shift 2 ;;
    --no-output) absent_dirs+=("$2"); shift 2 ;;
    --file) files+=("$2"); shift 2 ;;
    --file-matches) matches+=("$2" "$3"); shift 3 ;;
    --same) same+=("$2" "$3"); shift 3 ;;
    --) shift; break ;;
    *) echo "check_cli.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
if [ $# -eq 0 ]; then
  echo "check_cli.sh: no command given" >&2
  exit 2
fi

# The command runs in $base/run; its stdout and stderr go beside it.
base=$(mktemp -d "${TMPDIR:-/tmp}/spall-cli.XXXXXX") || exit 2
trap 'rm -rf "$base"' EXIT
mkdir "$base/run" || exit 2
for f in "${copies[@]+"${copies[@]}"}"; do
  cp "$f" "$base/run/" || exit 2
done
cd "$base/run" || exit 2
before=$(find . | LC_ALL=C sort)
"$@" >"$base/stdout" 2>"$base/stderr" </dev/null
status=$?
after=$(find . | LC_ALL=C sort)
out=$(cat "$base/stdout")
err=$(cat "$base/stderr")

failures=0
fail() {
  echo "FAILED: $*"
  failures=$((failures + 1))
}

[ "$status" -eq "$expected_exit" ] ||
  fail "exit code $status, expected $expected_exit"
for p in "${stderr_patterns[@]+"${stderr_patterns[@]}"}"; do
  grep -Eq -- "$p" <<<"$err" || fail "stderr does not match /$p/"
done
for p in "${stdout_patterns[@]+"${stdout_patterns[@]}"}"; do
  grep -Eq -- "$p" <<<"$out" || fail "stdout does not match /$p/"
done
for d in "${absent_dirs[@]+"${absent_dirs[@]}"}"; do
  [ ! -e "$d" ] || fail "'$d' exists after the run"
done
if [ ${#absent_dirs[@]} -gt 0 ] && [ "$before" != "$after" ]; then
  fail "the run wrote files:" $(comm -13 <(echo "$before") <(echo "$after"))
fi
for f in "${files[@]+"${files[@]}"}"; do
  [ -f "$f" ] || fail "'$f' was not written"
done
for ((i = 0; i < ${#matches[@]}; i += 2)); do
  grep -Eq -- "${matches[i + 1]}" "${matches[i]}" 2>/dev/null ||
    fail "'${matches[i]}' has no line matching /${matches[i + 1]}/"
done
for ((i = 0; i < ${#same[@]}; i += 2)); do
  cmp -s "${same[i]}" "${same[i + 1]}" ||
    fail "'${same[i + 1]}' is not a verbatim copy of '${same[i]}'"
done

if [ "$failures" -gt 0 ]; then
  echo "--- command: $*"
  echo "--- exit code: $status"
  echo "--- stdout:"
  echo "$out"
  echo "--- stderr:"
  echo "$err"
  exit 1
fi
echo "passed: $*"
