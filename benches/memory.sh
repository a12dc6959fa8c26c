#!/usr/bin/env bash
# Peak memory of long work (GNU time's maximum resident set size), the engine issue's goals:
#   1. `satrise run` of the default scenario for 36,000 s at 1 kHz (decimation 1, monitor on),
#      log.csv and monitor.csv streamed to disk: goal <= 100 MB;
#   2. `satrise.sweep` of 10,000 runs of the default scenario (20 s each), no logs:
#      goal <= 300 MB.
# Usage: bash benches/memory.sh [PYTHON] [DURATION]   (PYTHON with satrise installed;
# DURATION defaults to 36000 s; the CSVs take about 17 GB of disk under a temporary folder,
# removed at the end). Needs /usr/bin/time (Debian's `time`).
set -euo pipefail
cd "$(dirname "$0")/.."
py=${1:-python3}
duration=${2:-36000}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cargo build --release --quiet --bin satrise
sed "s/^duration = 20.0 /duration = $duration /" crates/satrise-sim/scenarios/default.toml >"$tmp/long.toml"
grep -q "^duration = $duration " "$tmp/long.toml"
echo "== satrise run, $duration s at 1 kHz, streamed to CSV"
/usr/bin/time -f "peak RSS %M kB, wall %e s" target/release/satrise run "$tmp/long.toml" --out "$tmp/out" \
    2>&1 >/dev/null | grep -E "peak RSS|simulated|error"
ls -l "$tmp/out/log.csv" "$tmp/out/monitor.csv" | awk '{print $5, $9}'
rm -rf "$tmp/out"
echo "== satrise.sweep, 10,000 runs of 20 s, no logs"
/usr/bin/time -f "peak RSS %M kB, wall %e s" "$py" -c '
import satrise
t = satrise.sweep(base=None, grid={"controller.beta": [20.0 + 1e-3 * k for k in range(10000)]})
print("runs", len(t["index"]), "errors", sum(e is not None for e in t["error"]))
' 2>&1 | grep -E "peak RSS|runs|Error"
