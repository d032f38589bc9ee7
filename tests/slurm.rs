//! A campaign as a Slurm job array on a real one-node cluster
//! (`scripts/slurm-cluster.sh`). Needs root and Slurm's packages: run it with
//! `make test-slurm` (which installs them), or
//! `cargo test --release --test slurm -- --ignored`.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

const CLUSTER: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scripts/slurm-cluster.sh");

/// The cluster, stopped when the test ends (whatever happens).
struct Cluster(PathBuf);

impl Cluster {
    fn start(dir: &Path) -> Self {
        let st = Command::new(CLUSTER).arg("start").arg(dir).status().unwrap();
        assert!(st.success(), "the cluster did not start");
        Cluster(dir.to_path_buf())
    }
    fn conf(&self) -> PathBuf {
        self.0.join("slurm.conf")
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = Command::new(CLUSTER).arg("stop").arg(&self.0).status();
    }
}

#[test]
#[ignore = "needs a Slurm cluster: make test-slurm"]
fn a_campaign_runs_as_a_job_array_and_a_resubmission_submits_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let cluster = Cluster::start(&dir.path().join("cluster"));
    let spec = dir.path().join("spec.toml");
    std::fs::write(
        &spec,
        r#"objects = ["builtin:table,barrier"]
methods = ["focus", "no_path"]
sets = ["map.resolution_m=0.06", "camera.width=96", "camera.height=74", "views.positions=20",
        "motion.time_limit_s=30", "gt.scan_width=160", "gt.scan_height=120", "nbvs=1"]
"#,
    )
    .unwrap();
    let out = dir.path().join("c");
    let focusnbv = |args: &[&str]| {
        Command::new(env!("CARGO_BIN_EXE_focusnbv"))
            .env("SLURM_CONF", cluster.conf())
            .env("FOCUSNBV_CACHE_DIR", Path::new(env!("CARGO_TARGET_TMPDIR")).join("cache"))
            .args(args)
            .output()
            .unwrap()
    };
    let (spec_s, out_s) = (spec.to_str().unwrap(), out.to_str().unwrap());
    let o = focusnbv(&["campaign", spec_s, "--out", out_s, "--slurm", "--time", "00:10:00", "--cpus-per-task", "1"]);
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(o.status.success(), "{text}{}", String::from_utf8_lossy(&o.stderr));
    let job = text.split("submitted job ").nth(1).and_then(|t| t.split(':').next()).expect("a job id").to_string();
    let script = std::fs::read_to_string(out.join("slurm/campaign.sbatch")).unwrap();
    assert!(script.contains("#SBATCH --array=0-3") && script.contains("--index \"$SLURM_ARRAY_TASK_ID\""), "{script}");
    // wait for the array to leave the queue
    let t0 = Instant::now();
    loop {
        let q = Command::new("squeue").env("SLURM_CONF", cluster.conf()).args(["-h", "-j", &job]).output().unwrap();
        if String::from_utf8_lossy(&q.stdout).trim().is_empty() {
            break;
        }
        assert!(t0.elapsed() < Duration::from_secs(300), "the array did not finish in 300 s");
        std::thread::sleep(Duration::from_millis(500));
    }
    let o = focusnbv(&["campaign", "status", out_s, "--json"]);
    let st: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(st["counts"]["complete"], 4, "{st}");
    for task in 0..4 {
        let log = std::fs::read_to_string(out.join(format!("slurm/logs/{job}_{task}.out"))).unwrap();
        assert!(log.contains(&format!("run {task} (")) && log.contains("complete"), "{log}");
    }
    // every run is done: a resubmission submits nothing
    let o = focusnbv(&["campaign", spec_s, "--out", out_s, "--slurm", "--time", "00:10:00"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("0 to run") && text.contains("nothing to submit"), "{text}");
    let again = std::fs::read_to_string(out.join("slurm/campaign.sbatch")).unwrap();
    assert_eq!(again, script, "the first array's script stays: no empty #SBATCH --array= written over it");
    // a task run again finds its run complete
    let o = focusnbv(&["campaign", "run", out_s, "--index", "2"]);
    assert!(o.status.success() && String::from_utf8_lossy(&o.stdout).contains("is complete"));
}
