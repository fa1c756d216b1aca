#!/usr/bin/env bash
# Reruns every experiment committed under experiments/ (both presets), then the presets table
# (experiments/presets.md) and the preset ablation (experiments/preset-ablation/). A few minutes on
# two cores; the same seeds give the same CSVs.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
felis() { scripts/felis "$@"; }
q=--quiet
# --preset felis (the defaults)
felis experiment trials $q
felis experiment trials $q --scenario heavy --out experiments/trials-heavy
felis experiment approach $q
felis experiment approach $q --trials 672 --seed 1000 --out experiments/approach-seed1000
felis experiment contact-point $q
felis experiment contact-point $q --trials 200 --seed 1000 --out experiments/contact-point-seed1000
felis experiment spline-duration $q
felis experiment spline-duration $q --seed 100 --out experiments/spline-duration-seed100
# --preset paper
felis experiment trials $q --preset paper
felis experiment approach $q --preset paper
felis experiment approach $q --preset paper --trials 672 --seed 1000 --out experiments/approach-paper-seed1000
felis experiment contact-point $q --preset paper
felis experiment contact-point $q --preset paper --trials 200 --seed 1000 --out experiments/contact-point-paper-seed1000
felis experiment presets
felis experiment preset-ablation $q
scripts/figure5-traces.sh
