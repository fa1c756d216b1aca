#!/usr/bin/env bash
# Installs a trained policy from a run folder as a shipped artefact, with what its card cites:
#   scripts/ship-policy.sh NAME RUN_DIR [EVAL_EPISODES] [COLUMNS]
# copies RUN_DIR/policy.onnx to assets/policies/NAME.onnx; RUN_DIR's log.csv, config.toml and
# checkpoint.json to assets/policies/training/NAME/ (resume: copy that folder back to runs/ and pass
# --resume); plots the curve (NAME-curve.png, NAME-curve.csv); runs `felis eval NAME` on the shipped
# file and writes NAME-eval.json. The card (assets/policies/NAME.md) is written by hand from these.
# Uses FELIS (default target/release/felis) so a copy of the binary can run while cargo rebuilds.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
name="$1"; run="$2"; episodes="${3:-20}"
felis="${FELIS:-$root/target/release/felis}"
case "$name" in
  locomotion) columns="${4:-mean_return,mean_episode_length,reward/track_lin_vel_xy_exp,reward/track_ang_vel_z_exp,action_std,learning_rate}" ;;
  pedipulation) columns="${4:-mean_return,mean_episode_length,reward/foot_tracking,reward/foot_bonus,action_std,learning_rate}" ;;
  *) columns="${4:-mean_return,mean_episode_length,action_std,learning_rate}" ;;
esac
for f in policy.onnx log.csv config.toml checkpoint.json; do
  [[ -f "$run/$f" ]] || { echo "error: $run/$f does not exist" >&2; exit 1; }
done
dest="$root/assets/policies"
mkdir -p "$dest/training/$name"
cp "$run/policy.onnx" "$dest/$name.onnx"
cp "$run/log.csv" "$run/config.toml" "$run/checkpoint.json" "$dest/training/$name/"
cp "$run/log.csv" "$dest/$name-curve.csv"
"$felis" plot --csv "$run/log.csv" --out "$dest/$name-curve.png" --columns "$columns" --title "$name training ($(basename "$run"))"
"$felis" eval "$name" --onnx "$dest/$name.onnx" --episodes "$episodes" --json > "$dest/$name-eval.json"
cat "$dest/$name-eval.json"
