#!/usr/bin/env bash
# LaunchBadInputTest: scripts/launch refuses a stream it cannot replay before it starts anything:
# a sequence listed twice, and a sequence without velodyne/ (each named, exit 2).
# Usage: launch_bad_input.sh SOURCE_DIR OUT_DIR
set -uo pipefail
src="$1" out="$2"
rm -rf "$out"; mkdir -p "$out/data/sequences/00/velodyne" "$out/data/sequences/07/velodyne"
fail=0
expect() {  # expect NAME MESSAGE ARGS...: launch exits 2 and says MESSAGE
  local name="$1" message="$2"; shift 2
  "$src/scripts/launch" --dataset "$out/data" --out "$out/launch" "$@" > "$out/$name.log" 2>&1
  local rc=$?
  if [[ $rc -ne 2 ]] || ! grep -qF -- "$message" "$out/$name.log"; then
    echo "$name: exit $rc, expected 2 with '$message':"; cat "$out/$name.log"; fail=1
  fi
  [[ -e "$out/launch/logs" ]] && { echo "$name: services were started"; fail=1; }
}
expect twice "--sequence lists 00 twice" --sequence 00,07,00
expect missing "$out/data/sequences/09/velodyne not found" --sequence 00,09
exit $fail
