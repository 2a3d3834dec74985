#!/usr/bin/env bash
# SkipWhenBehindTest: the six services with volume_sampler.max_backlog 1 and full-size synthetic
# scans (HDL-64E, about 120k points) replayed at the sensor's 10 Hz. Each volume waits for the
# predictions of the scan before it, a round trip through inference and tracker longer than the
# 100 ms between scans, so the chain falls behind (about 20 of the 30 scans skipped): the sampler
# skips scans, and every skipped scan still reaches the sink marked (listed in its report, a
# prediction file of label 0), nothing is lost, and every scan the chain processed has real
# labels. What is tested is the sampler's policy, not the transport under a flood: public_output
# (a seventh reader a loaded machine can starve) is off, a reliable write may wait 60 s instead
# of 10 before it gives up, and the scans come at 10 Hz, not as fast as scan_ingest can send
# them: at --rate 0 the closed loop stood still in 2 to 4 of 5 runs here (inference had taken 12
# of 29 volumes, the tracker 9 of its 12 outputs, and nothing moved until a write timed out).
# Usage: skip_when_behind.sh SOURCE_DIR BUILD_DIR OUT_DIR
set -euo pipefail
src="$1" build="$2" out="$3"
rm -rf "$out"; mkdir -p "$out"
config="$out/config"
cp -r "$src/config" "$config"
sed -i 's/^\( *max_backlog:\).*/\1 1/' "$config/stage_services.yaml"
grep -q "max_backlog: 1$" "$config/stage_services.yaml" || { echo "could not set max_backlog" >&2; exit 1; }
sed -i 's/^\( *enabled:\).*/\1 false/' "$config/public_output.yaml"
sed -i 's/^\( *max_blocking_time_ms:\) 10000$/\1 60000/' "$config/qos.yaml"
grep -q "max_blocking_time_ms: 60000$" "$config/qos.yaml" || { echo "could not set max_blocking_time_ms" >&2; exit 1; }
frames=30
"$build/services/pls4d/pls4d" synth --config "$config/synth.yaml" --out "$out/data" --sequences 1 --frames $frames \
  --seed 3 > "$out/synth.log" 2>&1
"$src/scripts/launch" --dataset "$out/data" --sequence 00 --backend oracle --rate 10 --config-dir "$config" \
  --build "$build" --out "$out/run" --domain 49 > "$out/launch.log" 2>&1 \
  || { echo "launch failed, see $out/launch.log" >&2; tail -20 "$out/launch.log" >&2; exit 1; }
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
