#!/usr/bin/env bash
# Installs the CycloneDDS peer the DDS interop tests talk to (issue 32): the PyPI binary wheel
# `cyclonedds==11.0.1` (the robot runs CycloneDDS 0.10.2; DDSI-RTPS interoperates across these
# versions) in a virtual environment at third_party/cyclonedds-venv. Idempotent.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
venv="$root/third_party/cyclonedds-venv"
if [[ -x "$venv/bin/python" ]] && "$venv/bin/python" -c 'import cyclonedds' 2>/dev/null; then
  exit 0
fi
command -v python3 >/dev/null || { echo "setup-dds-peer: python3 is needed" >&2; exit 1; }
echo "setup-dds-peer: installing cyclonedds==11.0.1 from PyPI into $venv" >&2
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --only-binary=:all: cyclonedds==11.0.1
"$venv/bin/python" -c 'import cyclonedds' >/dev/null
echo "setup-dds-peer: ready" >&2
