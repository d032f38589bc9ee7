//! An rpath to MuJoCo's runtime (as the root package's build script gives the
//! binary), so that `import focusnbv` finds libmujoco without LD_LIBRARY_PATH.
include!("../tools/mujoco_rpath.rs");

fn main() {
    emit_mujoco_rpath();
}
