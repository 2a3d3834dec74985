#!/usr/bin/env bash
# SkipWhenBehindTest: the six services with volume_sampler.max_backlog 1 and full-size synthetic
# scans (HDL-64E, about 120k points) replayed at 25 Hz. Each volume waits for the predictions of
# the scan before it, a round trip through inference and tracker longer than the 40 ms between
# scans, so the chain falls behind (18 of the 30 scans skipped on a quiet machine, more on a
# loaded one; at 10 Hz the oracle chain keeps up on a quiet machine of this kind and skipped
# none, with the chain settings of now and of before alike, which says nothing about the policy): the sampler
# skips scans, and every skipped scan still reaches the sink marked (listed in its report, a
# prediction file of label 0), nothing is lost, and every scan the chain processed has real
# labels. public_output (a seventh reader a loaded machine can starve) is off and a reliable
# write may wait 60 s instead of 10 before it gives up.
# With RATE 0 the scans come as fast as scan_ingest's replay window lets them (8 frames ahead of
# the tracker): the same must hold, and the window, not a full reader, must have paced the
# replay. Without the window the closed loop stood still in 3 of 11 such runs here (a service
# blocked in a write whose acknowledgement its own socket thread could not read while it retried
# a sample into a full reader), and lost the last frames in 5 of 10 with Cyclone delivering from
# a queue instead.
# Usage: skip_when_behind.sh SOURCE_DIR BUILD_DIR OUT_DIR [RATE]
set -euo pipefail
src="$1" build="$2" out="$3" rate="${4:-25}"
domain=49; [ "$rate" = 0 ] && domain=59  # ctest may run both rates at once
rm -rf "$out"; mkdir -p "$out"
config="$out/config"
cp -r "$src/config" "$config"
sed -i 's/^\( *max_backlog:\).*/\1 1/' "$config/stage_services.yaml"
grep -q "max_backlog: 1$" "$config/stage_services.yaml" || { echo "could not set max_backlog" >&2; exit 1; }
sed -i 's/^\( *enabled:\).*/\1 false/' "$config/public_output.yaml"
sed -i 's/^\( *max_blocking_time_ms:\) 10000$/\1 60000/' "$config/qos.yaml"
grep -q "max_blocking_time_ms: 60000$" "$config/qos.yaml" || { echo "could not set max_blocking_time_ms" >&2; exit 1; }
# A loaded machine may leave the tracker without progress for seconds: the window waits 30 s
# before it gives up, so that a forced send means a stuck chain, not a slow one.
sed -i 's/^\( *max_in_flight_wait_ms:\).*/\1 30000/' "$config/scan_ingest.yaml"
grep -q "max_in_flight_wait_ms: 30000$" "$config/scan_ingest.yaml" || { echo "could not set max_in_flight_wait_ms" >&2; exit 1; }
frames=30
"$build/services/pls4d/pls4d" synth --config "$config/synth.yaml" --out "$out/data" --sequences 1 --frames $frames \
  --seed 3 > "$out/synth.log" 2>&1
"$src/scripts/launch" --dataset "$out/data" --sequence 00 --backend oracle --rate "$rate" --config-dir "$config" \
  --build "$build" --out "$out/run" --domain "$domain" > "$out/launch.log" 2>&1 \
  || { echo "launch failed, see $out/launch.log" >&2; tail -20 "$out/launch.log" >&2; exit 1; }
if [ "$rate" = 0 ] && grep -q "no tracker finished a frame" "$out/run/logs/scan_ingest.log"; then
  echo "the replay window was forced open (no tracker progress):" >&2
  grep "no tracker finished a frame" "$out/run/logs/scan_ingest.log" >&2
  exit 1
fi
python3 - "$out/run" "$frames" <<'PY'
import json, os, struct, sys
run, frames = sys.argv[1], int(sys.argv[2])
report = json.load(open(os.path.join(run, "metrics", "sequence_00.json")))
skipped = report["timing"]["skipped_frames"]
pred = os.path.join(run, "sequences", "00", "predictions")
files = sorted(os.listdir(pred))
zero = []
for f in files:
    data = open(os.path.join(pred, f), "rb").read()
    if not any(struct.unpack("<%dI" % (len(data) // 4), data)):
        zero.append(int(f.split(".")[0]))
lost = len(report.get("lost_frames", [])) + report.get("lost_after_last", 0)
print("frames %d, predictions %d, skipped by the sampler %d %s, all-zero predictions %d, lost %d, LSTQ %.3f"
      % (frames, len(files), len(skipped), skipped[:10], len(zero), lost, report["metrics"]["lstq"]["lstq"]))
ok = len(files) == frames and lost == 0 and len(skipped) > 0 and sorted(skipped) == zero
sys.exit(0 if ok else 1)
PY
