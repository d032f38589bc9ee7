//! Emits an rpath to MuJoCo's runtime so that the binary, tests and benches run
//! without LD_LIBRARY_PATH. A dependency's build script cannot do this for us:
//! link arguments only reach the final artefact from the root package.
use std::path::PathBuf;

fn main() {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    let dir = std::env::var("MUJOCO_DYNAMIC_LINK_DIR").unwrap_or_default();
    if dir.is_empty() {
        println!(
            "cargo::warning=MUJOCO_DYNAMIC_LINK_DIR is not set; run `make setup` (it unpacks MuJoCo into .mujoco/lib)"
        );
        return;
    }
    let dir = PathBuf::from(dir);
    let dir = dir.canonicalize().unwrap_or(dir);
    println!("cargo::rustc-link-arg=-Wl,-rpath,{}", dir.display());
}
