#!/usr/bin/env bash
# Builds the operator console (felis-ui, egui/eframe + wgpu) for the browser into web/, which
# `felis serve` serves at /. The bundle is committed together with web/SOURCE_HASH, the hash of the
# ui + shared sources it was built from; `scripts/build-web.sh --check` (run by the tests) only
# recomputes that hash and compares, in milliseconds.
#
# Toolchain (see /work/shared/reference/toolchain.md):
#   - the rustup target wasm32-unknown-unknown when it is installed (ordinary machines:
#     `rustup target add wasm32-unknown-unknown`);
#   - else Debian's rustc-web (1.96) with build-std: packages rustc-web cargo-web
#     libstd-rust-web-dev rust-web-src rust-web-llvm lld-22, installed with apt-get when missing.
#   - wasm-bindgen-cli at exactly the wasm-bindgen version in Cargo.lock (cargo install, ~13 min once).
# Cold build on 2 loaded cores: about 17 min. Debian's wasm-opt (binaryen 108) breaks the module:
# not used. The .wasm is stored gzip-compressed (served with Content-Encoding: gzip).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

source_hash() {
    # Every ui and shared source, in byte order, each as "path NUL contents".
    find ui shared -type f \( -name '*.rs' -o -name '*.wgsl' -o -name 'Cargo.toml' \) -not -path '*/target/*' | LC_ALL=C sort |
        while IFS= read -r f; do printf '%s\0' "$f"; cat "$f"; done | sha256sum | cut -d' ' -f1
}

if [[ "${1:-}" == "--check" ]]; then
    want=$(cat web/SOURCE_HASH 2>/dev/null || echo none)
    have=$(source_hash)
    for f in web/index.html web/felis_ui.js web/felis_ui_bg.wasm.gz; do
        [[ -f "$f" ]] || { echo "web bundle incomplete: $f missing; run scripts/build-web.sh" >&2; exit 1; }
    done
    if [[ "$want" != "$have" ]]; then
        echo "web bundle is stale: built from $want, ui+shared sources are now $have; run scripts/build-web.sh and commit web/" >&2
        exit 1
    fi
    echo "web bundle matches the sources ($have)"
    exit 0
fi

NICE="nice -n 19"
TARGET=wasm32-unknown-unknown
WASM_TARGET_DIR=target/web
if rustup target list --installed 2>/dev/null | grep -qx "$TARGET"; then
    echo "== rustup target $TARGET"
    $NICE cargo build -p felis-ui --features gui --lib --release --target "$TARGET" --target-dir "$WASM_TARGET_DIR"
else
    echo "== no rustup $TARGET: Debian rustc-web with build-std"
    pkgs="rustc-web cargo-web libstd-rust-web-dev rust-web-src rust-web-llvm lld-22"
    missing=$(for p in $pkgs; do dpkg -s "$p" >/dev/null 2>&1 || echo "$p"; done)
    if [[ -n "$missing" ]]; then
        echo "installing: $missing"
        apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing
    fi
    PATH="/usr/bin:$PATH" RUSTC=/usr/bin/rustc CARGO=/usr/bin/cargo RUSTC_BOOTSTRAP=1 \
        $NICE /usr/bin/cargo build -Z build-std=std,panic_abort -p felis-ui --features gui --lib --release \
        --target "$TARGET" --target-dir "$WASM_TARGET_DIR"
fi

BINDGEN_VERSION=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
if [[ "$(wasm-bindgen --version 2>/dev/null | cut -d' ' -f2)" != "$BINDGEN_VERSION" ]]; then
    echo "== installing wasm-bindgen-cli $BINDGEN_VERSION"
    $NICE cargo install wasm-bindgen-cli --version "=$BINDGEN_VERSION"
fi
out=$(mktemp -d)
wasm-bindgen --target web --no-typescript --out-dir "$out" "$WASM_TARGET_DIR/$TARGET/release/felis_ui.wasm"
cp "$out/felis_ui.js" web/felis_ui.js
gzip -9 -n -c "$out/felis_ui_bg.wasm" > web/felis_ui_bg.wasm.gz
rm -rf "$out"
source_hash > web/SOURCE_HASH
ls -l web/
echo "bundle built from $(cat web/SOURCE_HASH); commit web/"
