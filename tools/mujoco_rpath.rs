// An rpath to MuJoCo's runtime for the package's artefacts, so that they run
// without LD_LIBRARY_PATH: the binary, tests and benches (build.rs) and the
// Python extension (python/build.rs), both of which `include!` this file. A
// dependency's build script cannot do it for them: link arguments reach the
// final artefact only from its own package.

/// Emits `-Wl,-rpath,$MUJOCO_DYNAMIC_LINK_DIR` (`.cargo/config.toml` sets it
/// to `.mujoco/lib`, which `make setup` fills); a warning when it is unset.
fn emit_mujoco_rpath() {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    let dir = std::env::var("MUJOCO_DYNAMIC_LINK_DIR").unwrap_or_default();
    if dir.is_empty() {
        println!(
            "cargo::warning=MUJOCO_DYNAMIC_LINK_DIR is not set; run `make setup` (it unpacks MuJoCo into .mujoco/lib)"
        );
        return;
    }
    let dir = std::path::PathBuf::from(dir);
    let dir = dir.canonicalize().unwrap_or(dir);
    println!("cargo::rustc-link-arg=-Wl,-rpath,{}", dir.display());
}
