#!/usr/bin/env bash
# Missions over loopback DDS beside the same missions in process (issue 32's goal: touches within
# 5 points on 50 trials). For each seed: `felis go2-sim --lockstep` serves the world on its own
# domain, `felis mission --robot dds` runs the mission on the estimate; then the in-process mission
# on the estimate. Writes OUT/dds.jsonl, OUT/in-process.jsonl and prints the touch counts.
# Usage: scripts/dds-trials.sh [FIRST_SEED] [COUNT] [OUT] (defaults 0 50 /tmp/dds-trials);
# FELIS=path/to/felis to use a given binary (default: target/release/felis).
set -euo pipefail
first="${1:-0}" count="${2:-50}" out="${3:-/tmp/dds-trials}"
felis="${FELIS:-$(dirname "$0")/../target/release/felis}"
mkdir -p "$out"
: >"$out/dds.jsonl"
: >"$out/in-process.jsonl"
for ((seed = first; seed < first + count; seed++)); do
  domain=$((50 + seed % 100))
  "$felis" go2-sim --domain "$domain" --seed "$seed" --lockstep --seconds 300 >"$out/go2-sim-$seed.log" 2>&1 &
  sim=$!
  # Lockstep paces the simulator by the mission; the robot's 50 ms link watchdog (tested in
  # server/tests/dds_interop.rs) would trip on a loaded machine's scheduling, not on the link.
  "$felis" mission --robot dds --domain "$domain" --seed "$seed" --auto --state estimate --stale-ms 1000 --json 2>"$out/mission-$seed.err" | tr -d '\n' >>"$out/dds.jsonl" || true
  echo >>"$out/dds.jsonl"
  kill "$sim" 2>/dev/null || true
  wait "$sim" 2>/dev/null || true
  "$felis" mission --seed "$seed" --auto --state estimate --json 2>/dev/null | tr -d '\n' >>"$out/in-process.jsonl" || true
  echo >>"$out/in-process.jsonl"
  echo "seed $seed done" >&2
done
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
def load(name):
    rows = []
    for line in open(f"{out}/{name}.jsonl"):
        line = line.strip()
        rows.append(json.loads(line) if line else None)
    return rows
dds, local = load("dds"), load("in-process")
def summary(rows):
    ok = [r for r in rows if r]
    done = sum(1 for r in ok if r.get("failure") is None)
    touch = sum(1 for r in ok if r["touch"])
    return len(rows), done, touch
for name, rows in (("over DDS", dds), ("in process", local)):
    n, done, touch = summary(rows)
    print(f"{name:>11}: {n} trials, {done} done, {touch} touches ({100 * touch / max(n, 1):.0f} %)")
PY
