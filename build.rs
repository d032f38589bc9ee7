//! Emits an rpath to MuJoCo's runtime so that the binary, tests and benches run
//! without LD_LIBRARY_PATH (`tools/mujoco_rpath.rs`, shared with the Python
//! extension's build script).
//!
//! It also embeds the git commit the program is built from (and whether the
//! tree had uncommitted changes), so every result says what made it.
use std::path::{Path, PathBuf};
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status.success().then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn embed_commit() {
    // rebuild the stamp when HEAD moves (a commit, a checkout) or the index changes,
    // and when a tracked source changes (an edit makes the tree dirty without
    // touching the index)
    for path in ["src", "sys", "models", "examples", "Cargo.toml", "Cargo.lock"] {
        println!("cargo::rerun-if-changed={path}");
    }
    if let Some(dir) = git(&["rev-parse", "--git-dir"]) {
        let dir = PathBuf::from(dir);
        println!("cargo::rerun-if-changed={}", dir.join("HEAD").display());
        println!("cargo::rerun-if-changed={}", dir.join("index").display());
        if let Some(head) = git(&["symbolic-ref", "-q", "HEAD"]) {
            let r = dir.join(&head);
            if Path::new(&r).exists() {
                println!("cargo::rerun-if-changed={}", r.display());
            }
        }
    }
    let commit = git(&["rev-parse", "HEAD"]).unwrap_or_else(|| "unknown".into());
    // tracked files only: the campaign and results folders a user writes do not count
    // without optional locks: a plain `git status` may refresh .git/index,
    // which is watched above, and every build would then run this again
    let dirty =
        git(&["--no-optional-locks", "status", "--porcelain", "--untracked-files=no"]).is_some_and(|s| !s.is_empty());
    println!("cargo::rustc-env=FOCUSNBV_GIT_COMMIT={commit}");
    println!("cargo::rustc-env=FOCUSNBV_GIT_DIRTY={dirty}");
}

include!("tools/mujoco_rpath.rs");

fn main() {
    embed_commit();
    emit_mujoco_rpath();
}
