#!/usr/bin/env bash
# The console's native frame time (issue 7, Benchmarks: "the ui's frame time natively"): starts
# `felis serve` on a free port, the native console `felis-ui --bench-frames N` under Xvfb (software
# rendering: Mesa's lavapipe Vulkan, or llvmpipe GL), and prints the console's JSON line: frame
# interval p50/p99 (the whole frame: build, tessellate, the wgpu 3D view, present; no vsync), fps,
# and the time to build a frame (FelisApp::ui). Usage: scripts/bench-ui.sh [FRAMES] (default 600).
# Needs: apt-get install xvfb mesa-vulkan-drivers libvulkan1 libgl1-mesa-dri libegl1 libxkbcommon-x11-0
# (toolchain.md); builds the release binaries first.
# Measured 2026-12-13 (2-core machine, software Vulkan/GL under Xvfb, felis serve beside it, 300
# frames): frame interval p50 114 ms / p99 224 ms (8.4 fps), frame build p50 1.1 ms / p99 2.2 ms —
# the software rasteriser, not the console's logic, sets the frame time here.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
frames=${1:-600}
target=${CARGO_TARGET_DIR:-target}
command -v Xvfb > /dev/null || { echo "needs Xvfb (apt-get install xvfb)" >&2; exit 2; }
nice -n 19 cargo build --release -p felis-ui --features gui --bin felis-ui
nice -n 19 cargo build --release -p felis-server --bin felis
port=$((20000 + RANDOM % 20000))
display=":$((50 + RANDOM % 40))"
"$target/release/felis" serve --bind "127.0.0.1:$port" > /tmp/felis-bench-ui-serve.log 2>&1 &
serve=$!
Xvfb "$display" -screen 0 1600x1000x24 > /tmp/felis-bench-ui-xvfb.log 2>&1 &
xvfb=$!
trap 'kill $serve $xvfb 2>/dev/null || true' EXIT
for _ in $(seq 1 100); do curl -sf "http://127.0.0.1:$port/api/health" > /dev/null && break; sleep 0.2; done
DISPLAY="$display" timeout 300 "$target/release/felis-ui" --bench-frames "$frames" "ws://127.0.0.1:$port/ws" | tail -n 1
