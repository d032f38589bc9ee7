//! An rpath to MuJoCo's runtime (as the root package's build script gives the
//! binary), so that `import focusnbv` finds libmujoco without LD_LIBRARY_PATH.
fn main() {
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
