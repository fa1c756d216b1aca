#!/usr/bin/env bash
# Runs the end-to-end browser tests (console.e2e.mjs: connect, draw, Stand; mission.e2e.mjs: a
# mission through Start mission / Start / Pedipulate / Push): builds felis, serves the committed bundle on a free port, drives
# it with playwright-core in Debian's headless Chromium (scripts/setup-browser.sh installs it; npm
# installs playwright-core here). `scripts/test` runs it after `cargo test`.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
root=../..
[[ -x /usr/bin/chromium ]] || { echo "needs /usr/bin/chromium (apt-get install chromium)" >&2; exit 2; }
if [[ ! -d node_modules/playwright-core ]]; then
    npm install --no-audit --no-fund --silent
fi
(cd "$root" && nice -n 19 cargo build -p felis-server --bin felis)
felis="$(cd "$root" && cargo metadata --format-version 1 --no-deps | python3 -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')/debug/felis"
port=$((20000 + RANDOM % 20000))
# Software WebGL draws 1-3 frames a second on a loaded machine and the console heartbeats as it
# draws: the deadman and the loop's watchdog get slow-host limits here (docs/operator-link.md).
"$felis" serve --bind "127.0.0.1:$port" --perception-hz 0.5 --deadman-s 10 --stall-ms 1000 > /tmp/felis-e2e-serve.log 2>&1 &
pid=$!
trap 'kill $pid 2>/dev/null || true' EXIT
for _ in $(seq 1 100); do curl -sf "http://127.0.0.1:$port/api/health" > /dev/null && break; sleep 0.2; done
# The console URL `felis serve` printed, with its fresh token in the fragment.
url=$(grep -o "http://127.0.0.1:$port/#token=[0-9a-f]*" /tmp/felis-e2e-serve.log | head -1)
[[ -n "$url" ]] || { echo "felis serve printed no console URL:" >&2; cat /tmp/felis-e2e-serve.log >&2; exit 1; }
node console.e2e.mjs "$url" "${1:-/tmp/felis-e2e}"
# A whole mission through the console's buttons (a few minutes with software WebGL).
node mission.e2e.mjs "$url" "${1:-/tmp/felis-e2e}"
