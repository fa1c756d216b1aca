#!/usr/bin/env bash
# Checks `.rrd` files written by `felis export-rrd` with Rerun's own reader: `rerun rrd verify` and
# `rerun rrd stats` of rerun-cli 0.36.3 (the version of the SDK felis writes with), taken from the
# rerun-sdk wheel on PyPI (163 MB, downloaded once into target/rerun-cli). Usage:
#   scripts/verify-rrd.sh FILE.rrd [FILE.rrd ...]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
[[ $# -ge 1 ]] || { echo "usage: scripts/verify-rrd.sh FILE.rrd [FILE.rrd ...]" >&2; exit 2; }
dir=target/rerun-cli
cli=$dir/rerun_sdk/rerun_cli/rerun
if [[ ! -x "$cli" ]]; then
    mkdir -p "$dir"
    python3 -m pip download --quiet --no-deps --only-binary=:all: --platform manylinux_2_28_x86_64 -d "$dir" rerun-sdk==0.36.3
    (cd "$dir" && python3 -c 'import glob, zipfile; zipfile.ZipFile(glob.glob("rerun_sdk-0.36.3-*.whl")[0]).extract("rerun_sdk/rerun_cli/rerun")')
    chmod +x "$cli"
    "$cli" analytics disable > /dev/null 2>&1 || true
fi
for f in "$@"; do
    "$cli" rrd verify "$f"
    "$cli" rrd stats "$f" | grep -E "num_entity_paths|num_chunks_indexed|chunk_byte_size_total" || true
done
