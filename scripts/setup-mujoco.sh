#!/usr/bin/env bash
# Installs the MuJoCo 3.17.0 shared library that mujoco-rs 7.0 links against, from the PyPI wheel
# `mujoco==3.17.0`, pinned by hash (Debian's libmujoco-dev is 2.2.2: too old; mujoco-rs' own download
# feature needs GitHub). Idempotent: does nothing when the library is already in place.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dest="$root/third_party/mujoco/lib"
lib="libmujoco.so.3.17.0"
wheel_sha256="d66928d86a2d1b601bbaa4dc11db50214d17d5301bb8afd84721313b67ff0874"
wheel_name="mujoco-3.17.0-cp311-cp311-manylinux_2_27_x86_64.manylinux_2_28_x86_64.whl"

if [[ -f "$dest/$lib" && -L "$dest/libmujoco.so" ]]; then
  exit 0
fi
command -v python3 >/dev/null || { echo "setup-mujoco: python3 with pip is needed to fetch the MuJoCo wheel (apt-get install python3-pip)" >&2; exit 1; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
echo "setup-mujoco: fetching mujoco==3.17.0 from PyPI (26.5 MB, pinned by sha256)" >&2
echo "mujoco==3.17.0 --hash=sha256:$wheel_sha256" >"$tmp/req.txt"
# The platform/ABI flags pick the same wheel whatever python3 this machine has, so the hash always matches.
python3 -m pip download --quiet --no-deps --only-binary=:all: --require-hashes \
  --python-version 3.11 --implementation cp --abi cp311 --platform manylinux_2_28_x86_64 \
  -r "$tmp/req.txt" -d "$tmp"
echo "$wheel_sha256  $tmp/$wheel_name" | sha256sum --check --quiet
mkdir -p "$dest"
python3 - "$tmp/$wheel_name" "$dest" "$lib" <<'PY'
import sys, zipfile, shutil, os
wheel, dest, lib = sys.argv[1:]
with zipfile.ZipFile(wheel) as z, z.open(f"mujoco/{lib}") as src, open(os.path.join(dest, lib), "wb") as out:
    shutil.copyfileobj(src, out)
PY
ln -sf "$lib" "$dest/libmujoco.so"
echo "setup-mujoco: installed $dest/$lib" >&2
