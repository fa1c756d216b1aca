#!/usr/bin/env bash
# Installs what the console's browser tests need (tests/browser/run.sh): Debian's Chromium, from
# the package registry when it is missing. Idempotent.
set -euo pipefail
if [[ -x /usr/bin/chromium ]]; then
  exit 0
fi
command -v apt-get >/dev/null || { echo "setup-browser: /usr/bin/chromium is missing and there is no apt-get to install it" >&2; exit 1; }
sudo=""
[[ $(id -u) -eq 0 ]] || sudo="sudo"
echo "setup-browser: installing chromium from Debian's packages" >&2
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends chromium >/dev/null
