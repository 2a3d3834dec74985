#!/usr/bin/env bash
# ContainerTest: the image built with podman (scripts/container build), the six services and
# public_output each in its own container (scripts/container up, podman-compose), on real
# sequence 07; every prediction file must be byte-identical to `pls4d run`'s on the same scans,
# in an undisturbed run (which also records the public output) and in one where the tracker's
# process is killed (-9) mid-sequence and the compose restart policy brings it back.
# Usage: container_matches_run.sh SOURCE_DIR BUILD_DIR OUT_DIR
# Exit 77 (skip) when ../shared's real data is absent or podman cannot run containers here.
set -euo pipefail
src="$1" build="$2" out="$3"
dataset="$src/../shared/data/semantickitti-mini"
sequence=07
[[ -d "$dataset/sequences/$sequence/velodyne" ]] || { echo "skip: no real data at $dataset"; exit 77; }
rm -rf "$out"; mkdir -p "$out"

"$src/scripts/container" build > "$out/build.log" 2>&1 \
  || { echo "container build failed, see $out/build.log" >&2; tail -20 "$out/build.log" >&2; exit 1; }
grep "^container: built" "$out/build.log"

"$src/scripts/container" up --dataset "$dataset" --sequence "$sequence" --out "$out/container" --record run.mcap \
  || { echo "scripts/container up failed" >&2; tail -15 "$out"/container/logs/*.log >&2 || true; exit 1; }
[[ -s "$out/container/run.mcap" ]] || { echo "public_output recorded nothing to $out/container/run.mcap" >&2; exit 1; }

# The same with the tracker killed once the sink has 3 of the 10 predictions.
"$src/scripts/container" up --dataset "$dataset" --sequence "$sequence" --out "$out/killed" > "$out/killed.log" 2>&1 &
up=$!
trap 'kill "$up" 2> /dev/null || true' EXIT  # an early exit here stops that run (it removes its containers)
killed=0
for _ in $(seq 600); do
  n=$( (find "$out/killed/sequences/$sequence/predictions" -name '*.label' 2>/dev/null || true) | wc -l)
  if [[ $n -ge 3 ]]; then
    pid=$(CONTAINERS_CONF="$src/docker/containers.conf" podman inspect -f '{{.State.Pid}}' pls4d_tracker_1)
    kill -9 "$pid" && killed=1
    break
  fi
  sleep 0.1
done
rc=0; wait "$up" || rc=$?
[[ $rc -eq 0 ]] || { echo "scripts/container up with the tracker killed failed ($rc), see $out/killed.log" >&2; tail -15 "$out"/killed/logs/*.log >&2 || true; exit 1; }
[[ $killed -eq 1 ]] || { echo "the tracker was not killed (the sink never had 3 predictions)" >&2; exit 1; }
starts=$(grep -c "ready:" "$out/killed/logs/tracker.log" || true)
[[ $starts -eq 2 ]] || { echo "the tracker started $starts time(s), not 2 (killed once, restarted once)" >&2; exit 1; }
echo "tracker killed (-9) after 3 predictions and restarted by the compose policy"

"$build/services/pls4d/pls4d" run --dataset "$dataset" --sequences "$sequence" --out "$out/run" > "$out/run.log" 2>&1 \
  || { echo "pls4d run failed, see $out/run.log" >&2; tail -5 "$out/run.log" >&2; exit 1; }

python3 - "$out" "$sequence" <<'PY'
import json, os, sys
out, seq = sys.argv[1], sys.argv[2]
b = os.path.join(out, "run", "sequences", seq, "predictions")
files = sorted(os.listdir(b))
read = lambda p: open(p, "rb").read()
ok = bool(files)
for run in ("container", "killed"):
    a = os.path.join(out, run, "sequences", seq, "predictions")
    same = [f for f in files if os.path.exists(os.path.join(a, f)) and read(os.path.join(a, f)) == read(os.path.join(b, f))]
    got = len(os.listdir(a)) if os.path.isdir(a) else 0
    info = json.load(open(os.path.join(out, run, "container.json")))
    print("%-9s image %s: %.0f MB; start-up %.1f s (up to the first scan sent); %d frames in %.1f s; "
          "predictions %d, byte-identical to pls4d run %d/%d"
          % (run, info["image"], info["image_bytes"] / 1e6, info["startup_s"], info["frames"], info["wall_s"],
             got, len(same), len(files)))
    ok = ok and len(same) == len(files) and got == len(files)
sys.exit(0 if ok else 1)
PY
