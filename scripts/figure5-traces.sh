#!/usr/bin/env bash
# Figure 5 traced: 20 flat worlds per contact strategy under --preset paper, --preset felis, and
# --preset paper with T = 1.0 s, each mission's trace summarised by scripts/push-traces.py into
# experiments/contact-point-paper/traces.md (the account of why the paper's ordering does not
# reproduce here).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
scripts/setup-mujoco.sh
cargo build --quiet --release -p felis-server
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/traces"
printf 'preset = "paper"\n[pipeline.affordance.spline]\nduration_s = 1.0\n' > "$tmp/paperT1.toml"
for strategy in closest-to-foot closest-to-base centre; do
  for seed in $(seq 0 19); do
    for run in paper felis paperT1; do
      case $run in
        paperT1) opts=(--config "$tmp/paperT1.toml") ;;
        *) opts=(--preset "$run") ;;
      esac
      target/release/felis mission --scenario flat --seed "$seed" --strategy "$strategy" "${opts[@]}" --auto --json \
        --trace "$tmp/traces/$run-$strategy-$seed.csv" > "$tmp/traces/$run-$strategy-$seed.json" 2>/dev/null || true
    done
  done
done
out=experiments/contact-point-paper/traces.md
{
  echo "# Figure 5 traced"
  echo
  echo "\`scripts/figure5-traces.sh\`: flat worlds 0–19 per contact strategy, each mission run with \`felis mission --trace\`"
  echo "under \`--preset paper\` (run *paper*), \`--preset felis\` (*felis*) and \`--preset paper\` with T = 1.0 s (*paperT1*),"
  echo "summarised by \`scripts/push-traces.py\`. Times from the push trigger. *idle*: the foot sensor's reading the touch is"
  echo "taken against; *foot off ground*: the first Push sample with no force on the foot; *meets rock*: the first with the"
  echo "rock's force on it; *foot speed then*: its speed in the command frame over that sample; *sensor rise*: the touch's"
  echo "quantity (peak over idle); *push x*: the push point's x in the command frame (WP1)."
  echo
  python3 scripts/push-traces.py "$tmp/traces"
} > "$out"
echo "wrote $out"
