//! What made a result: the program's version and git commit (embedded at
//! build time by `build.rs`), its results epoch, and the machine.
//!
//! Two builds with the same [`RESULTS_EPOCH`] compute the same episodes: a
//! change that moves any result (a re-pin of `tests/fixtures/episode_pins.json`)
//! bumps it, a change that keeps them (speed, refactors) does not. Reports
//! list each group's commits and flag a group that mixes epochs.

use serde::{Deserialize, Serialize};

/// Bumped by every change meant to move results (the episode pins' test
/// refuses a re-pin that does not bump it).
///
/// 1: the episode after issue 20 (a frame at every leg end, the continuous
/// smooth minimum, the relaxed safety rows, OctoMap's discretization of far
/// returns).
///
/// 2: the legged table's robot is the paper's Unitree B1 + Z1 from their own
/// MJCF models (issue 39) instead of the hand-built legged robot; the wheeled
/// robot's episodes are those of epoch 1 (the throughput sample identical).
///
/// 3: the sampling baseline's RRT* nodes and sampled views keep to the
/// authors' height band, 0.3-0.5 m for 0.45 m views (was 0.25-0.70 m, whose
/// upper part the wheeled robot's camera cannot reach pitched up: issue 43);
/// the ground truth's reference scan keeps its rings (0.25, 0.45, 0.70 m),
/// so focus, no_path and the other methods do not move.
///
/// 4: a differential base's visibility rows act through its arm (head)
/// joints only: its heading is its way's (TIAGo's focus segments stalled
/// where the rows turned the base towards a focus point beyond the head's
/// pan); and among obstacles a turn on the spot that a row holds is taken
/// the other way round. Only differential bases' episodes move: focus and
/// only_visibility anywhere (results/robots' TIAGo focus runs), any method
/// among obstacles; holonomic and legged bases' episodes are those of
/// epoch 3.
pub const RESULTS_EPOCH: u32 = 4;

/// The program that computed a result.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Program {
    /// The crate's version.
    pub version: String,
    /// The git commit it was built from (`unknown` outside a git checkout).
    pub commit: String,
    /// Whether tracked files differed from that commit at build time.
    pub dirty: bool,
    /// See [`RESULTS_EPOCH`].
    pub results_epoch: u32,
}

impl Program {
    /// This build.
    pub fn this() -> Self {
        Self {
            version: env!("CARGO_PKG_VERSION").to_string(),
            commit: env!("FOCUSNBV_GIT_COMMIT").to_string(),
            dirty: env!("FOCUSNBV_GIT_DIRTY") == "true",
            results_epoch: RESULTS_EPOCH,
        }
    }

    /// The commit's first 10 hex digits, `+dirty` when the tree had changes.
    pub fn short_commit(&self) -> String {
        let c: String = self.commit.chars().take(10).collect();
        if self.dirty {
            format!("{c}+dirty")
        } else {
            c
        }
    }
}

/// The machine a run ran on.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Machine {
    /// Its host name.
    pub host: String,
    /// Logical cores available to the process.
    pub cores: usize,
    /// The processor, from `/proc/cpuinfo` (see [`cpu_description`]); empty in
    /// records written before it was kept.
    #[serde(default)]
    pub cpu: String,
    /// The map's vector kernels as dispatched on this processor
    /// ([`octomap_sys::simd_kernel`]: `avx2` or `scalar`; the same maps
    /// either way, not the same speed); empty in records written before it was kept.
    #[serde(default)]
    pub map_kernel: String,
}

impl Machine {
    /// This machine.
    pub fn this() -> Self {
        let host = host_name();
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let cpu = std::fs::read_to_string("/proc/cpuinfo").map_or_else(|_| "unknown".into(), |s| cpu_description(&s));
        Self { host, cores, cpu, map_kernel: octomap_sys::simd_kernel().to_string() }
    }
}

/// This machine's host name (empty where the kernel does not say): cheap,
/// for checks that need the host alone.
pub fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname").map(|s| s.trim().to_string()).unwrap_or_default()
}

/// The first processor of a `/proc/cpuinfo`: its name, vendor, family, model
/// and stepping, and whether it has AVX2 and AVX-512. Wall times compare only
/// on one processor, and a virtual machine's name alone ("AMD EPYC") does not
/// tell its generation; the family and model do (AMD's 23 / 1 is Zen 1,
/// where a 256-bit operation runs as two 128-bit halves).
pub fn cpu_description(cpuinfo: &str) -> String {
    let first = cpuinfo.split("\n\n").next().unwrap_or("");
    let field = |name: &str| {
        first.lines().find_map(|l| {
            let (k, v) = l.split_once(':')?;
            (k.trim() == name).then(|| v.trim().to_string())
        })
    };
    let Some(name) = field("model name") else { return "unknown".into() };
    let mut s = name;
    if let (Some(vendor), Some(family), Some(model)) = (field("vendor_id"), field("cpu family"), field("model")) {
        s += &format!(", {vendor} family {family} model {model}");
        if let Some(stepping) = field("stepping") {
            s += &format!(" stepping {stepping}");
        }
    }
    let flags = field("flags").unwrap_or_default();
    for f in ["avx2", "avx512f"] {
        if flags.split_whitespace().any(|x| x == f) {
            s += &format!(", {f}");
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_build_embeds_a_commit() {
        let p = Program::this();
        let head = std::process::Command::new("git")
            .args(["rev-parse", "HEAD"])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
        match head {
            // built from a git checkout: its HEAD (build.rs reruns when HEAD moves)
            Some(h) => assert_eq!(p.commit, h),
            None => assert_eq!(p.commit, "unknown"),
        }
        assert!(p.short_commit().starts_with(&p.commit[..p.commit.len().min(10)]));
        assert!(Machine::this().cores >= 1);
    }

    #[test]
    fn the_cpu_is_named_with_its_family_model_and_vector_units() {
        let info = "processor\t: 0\nvendor_id\t: AuthenticAMD\ncpu family\t: 23\nmodel\t\t: 1\n\
                    model name\t: AMD EPYC\nstepping\t: 2\nflags\t\t: fpu sse2 avx avx2 bmi2\n\n\
                    processor\t: 1\nvendor_id\t: GenuineIntel\nmodel name\t: other\nflags\t\t: avx512f\n";
        assert_eq!(cpu_description(info), "AMD EPYC, AuthenticAMD family 23 model 1 stepping 2, avx2");
        assert_eq!(cpu_description("processor\t: 0\nmodel name\t: X\nflags : avx2 avx512f\n"), "X, avx2, avx512f");
        assert_eq!(cpu_description(""), "unknown");
        // records from before the field read as before
        let old: Machine = serde_json::from_str(r#"{"host":"h","cores":2}"#).unwrap();
        assert_eq!(old.cpu, "");
        assert_eq!(old.map_kernel, "");
        if std::path::Path::new("/proc/cpuinfo").exists() {
            let m = Machine::this();
            assert_ne!(m.cpu, "unknown");
            // the kernel dispatched is the one the processor's flags allow
            assert_eq!(m.map_kernel, if m.cpu.contains("avx2") { "avx2" } else { "scalar" });
        }
    }
}
