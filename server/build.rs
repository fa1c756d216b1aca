//! Adds an rpath to the MuJoCo library unpacked by `scripts/setup-mujoco.sh`, so `felis` and the test
//! binaries find `libmujoco.so.3.17.0` without LD_LIBRARY_PATH (a dependency's build script cannot do this).
use std::path::PathBuf;

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let lib_dir = manifest.join("../third_party/mujoco/lib");
    let lib_dir = lib_dir.canonicalize().unwrap_or(lib_dir);
    if !lib_dir.join("libmujoco.so.3.17.0").exists() {
        panic!(
            "MuJoCo 3.17.0 is missing at {}: run scripts/setup-mujoco.sh (the README's commands do it for you)",
            lib_dir.display()
        );
    }
    println!("cargo:rustc-link-arg=-Wl,-rpath,{}", lib_dir.display());
    println!("cargo:rerun-if-changed=../third_party/mujoco/lib/libmujoco.so.3.17.0");
}
