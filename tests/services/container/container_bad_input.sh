#!/usr/bin/env bash
# ContainerBadInputTest: scripts/container refuses bad arguments with exit 2 and a line that
# names the problem, before it installs or starts anything (no podman needed).
set -euo pipefail
src="$1" tmp="$2"
rm -rf "$tmp"; mkdir -p "$tmp/empty/sequences/00/velodyne"
fail=0
expect() {  # expect PATTERN ARGS...: exit 2 and PATTERN on stderr
  local pattern="$1"; shift
  local rc=0
  "$src/scripts/container" "$@" > "$tmp/out" 2> "$tmp/err" || rc=$?
  if [[ $rc -ne 2 ]] || ! grep -q -- "$pattern" "$tmp/err"; then
    echo "FAIL: container $*: exit $rc, stderr: $(head -2 "$tmp/err")"; fail=1
  else
    echo "ok: container $* -> $(head -1 "$tmp/err")"
  fi
}
expect "unknown command 'bogus'" bogus
expect "up needs --dataset and --sequence" up
expect "unknown argument '--frobnicate'" up --frobnicate 1
expect "no folder $tmp/missing" up --dataset "$tmp/missing" --sequence 00
expect "sequences/07/velodyne not found" up --dataset "$tmp/empty" --sequence 07
expect "holds no .bin scan" up --dataset "$tmp/empty" --sequence 00
expect "positive number of seconds, not '-5'" up --dataset "$tmp/empty" --sequence 00 --timeout -5
expect "a file name inside OUT, not a path: '../x.mcap'" up --dataset "$tmp/empty" --sequence 00 --record ../x.mcap
exit $fail
