#!/usr/bin/env bash
# SkipWhenBehindTest: the six services with volume_sampler.max_backlog 1 and scans replayed as
# fast as scan_ingest can send them (--rate 0), so the chain falls behind: the sampler skips
# scans, and every skipped scan still reaches the sink marked (listed in its report, a prediction
# file of label 0), nothing is lost, and every scan the chain processed has real labels.
# Usage: skip_when_behind.sh SOURCE_DIR BUILD_DIR OUT_DIR
set -euo pipefail
src="$1" build="$2" out="$3"
rm -rf "$out"; mkdir -p "$out"
config="$out/config"
cp -r "$src/config" "$config"
sed -i 's/^\( *num_beams:\).*/\1 16/; s/^\( *azimuth_steps:\).*/\1 512/' "$config/synth.yaml"
sed -i 's/^\( *max_backlog:\).*/\1 1/' "$config/stage_services.yaml"
grep -q "max_backlog: 1$" "$config/stage_services.yaml" || { echo "could not set max_backlog" >&2; exit 1; }
frames=40
"$build/services/pls4d/pls4d" synth --config "$config/synth.yaml" --out "$out/data" --sequences 1 --frames $frames \
  --seed 3 > "$out/synth.log" 2>&1
"$src/scripts/launch" --dataset "$out/data" --sequence 00 --backend oracle --rate 0 --config-dir "$config" \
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
