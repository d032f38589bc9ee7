//! Campaigns end to end on tiny episodes: runs as child processes, resumed
//! from their folders, a changed spec refused, failures recorded without
//! stopping the others, a run killed with SIGKILL rerun.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const TINY: &str = r#"sets = ["map.resolution_m=0.06", "camera.width=96", "camera.height=74", "views.positions=20",
        "motion.time_limit_s=30", "gt.scan_width=160", "gt.scan_height=120", "nbvs=1"]
"#;

fn focusnbv(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_focusnbv"))
        .env("FOCUSNBV_CACHE_DIR", Path::new(env!("CARGO_TARGET_TMPDIR")).join("cache"))
        .args(args)
        .output()
        .unwrap()
}

fn text(o: &Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

fn result(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("result.json")).unwrap()).unwrap()
}

/// The episode's pid, from its run's `run.lock`.
fn lock_pid(run: &Path) -> u32 {
    let lock: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("run.lock")).unwrap()).unwrap();
    lock["pid"].as_u64().unwrap() as u32
}

/// Waits until the run's `result.json` has `n` steps (the initial view is step 0).
fn wait_for_steps(run: &Path, n: usize) {
    let t0 = std::time::Instant::now();
    loop {
        let steps = std::fs::read_to_string(run.join("result.json"))
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .map_or(0, |v| v["steps"].as_array().map_or(0, |s| s.len()));
        if steps >= n && run.join("run.lock").exists() {
            return;
        }
        assert!(t0.elapsed().as_secs() < 240, "{}: not {n} steps in 240 s", run.display());
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
}

/// True while `pid` is a process that is not a zombie.
fn process_lives(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .is_ok_and(|s| s.rsplit_once(')').is_some_and(|(_, rest)| !rest.trim_start().starts_with('Z')))
}

fn spawn_campaign(spec: &str, out: &str) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_focusnbv"))
        .env("FOCUSNBV_CACHE_DIR", Path::new(env!("CARGO_TARGET_TMPDIR")).join("cache"))
        .args(["campaign", spec, "--out", out, "--jobs", "2"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap()
}

fn run_dir(root: &Path, object: &str, method: &str) -> PathBuf {
    root.join("runs/default/wheeled/free").join(object).join(method).join("seed-0")
}

#[test]
fn a_campaign_runs_resumes_refuses_another_spec_and_records_failures() {
    let dir = tempfile::tempdir().unwrap();
    // a mesh that cannot load: its run fails, the others go on
    let broken = dir.path().join("broken.obj");
    std::fs::write(&broken, "v 0 0 0\nv 1 0 0\nf 1 2 7\n").unwrap();
    let spec = dir.path().join("spec.toml");
    std::fs::write(
        &spec,
        format!("objects = [\"builtin:table,barrier\", {:?}]\nmethods = [\"focus\", \"no_path\"]\n{TINY}", broken),
    )
    .unwrap();
    let out = dir.path().join("c");
    let (spec_s, out_s) = (spec.to_str().unwrap(), out.to_str().unwrap());
    let o = focusnbv(&["campaign", spec_s, "--out", out_s, "--jobs", "2"]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o));
    assert!(text(&o).contains("6 runs, 6 to run"), "{}", text(&o));
    for obj in ["table", "barrier"] {
        for m in ["focus", "no_path"] {
            let r = result(&run_dir(&out, obj, m));
            assert_eq!(r["complete"], true, "{obj}/{m}");
            assert_eq!(r["method"], m);
            assert!(run_dir(&out, obj, m).join("run.json").exists());
        }
    }
    let failed = run_dir(&out, "broken", "focus").join("failed.json");
    let f: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&failed).unwrap()).unwrap();
    assert_eq!(f["exit_code"], 2, "bad input: {f}");
    assert!(f["last_lines"].to_string().contains("broken.obj"), "{f}");
    assert!(out.join("campaign.toml").exists());

    // status: counts and the failures
    let o = focusnbv(&["campaign", "status", out_s, "--json"]);
    let st: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(st["counts"]["complete"], 4, "{st}");
    assert_eq!(st["counts"]["failed"], 2, "{st}");
    assert_eq!(st["failures"].as_array().unwrap().len(), 2);

    // rerun: complete runs and failed ones are skipped
    let table = run_dir(&out, "table", "focus").join("result.json");
    let before = std::fs::metadata(&table).unwrap().modified().unwrap();
    let o = focusnbv(&["campaign", spec_s, "--out", out_s]);
    assert!(text(&o).contains("0 to run (2 failed ones skipped"), "{}", text(&o));
    assert_eq!(std::fs::metadata(&table).unwrap().modified().unwrap(), before);

    // an interrupted run (complete = false) runs again
    let barrier = run_dir(&out, "barrier", "no_path");
    let mut r = result(&barrier);
    r["complete"] = serde_json::Value::Bool(false);
    std::fs::write(barrier.join("result.json"), r.to_string()).unwrap();
    let o = focusnbv(&["campaign", spec_s, "--out", out_s]);
    assert!(text(&o).contains("1 to run"), "{}", text(&o));
    assert_eq!(result(&barrier)["complete"], true);

    // another spec for the same folder is refused, naming what changed
    std::fs::write(&spec, format!("objects = [\"builtin:table\"]\nmethods = [\"focus\"]\n{TINY}")).unwrap();
    let o = focusnbv(&["campaign", spec_s, "--out", out_s]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).contains("changed: methods, objects"), "{}", text(&o));
}

#[test]
fn a_run_killed_mid_episode_is_recorded_and_reruns_with_retry_failed() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("spec.toml");
    let sets = TINY.replace("nbvs=1", "nbvs=4");
    std::fs::write(&spec, format!("objects = [\"builtin:barrier\"]\nmethods = [\"no_path\"]\n{sets}")).unwrap();
    let out = dir.path().join("c");
    let (spec_s, out_s) = (spec.to_str().unwrap(), out.to_str().unwrap());
    let mut campaign = Command::new(env!("CARGO_BIN_EXE_focusnbv"))
        .env("FOCUSNBV_CACHE_DIR", Path::new(env!("CARGO_TARGET_TMPDIR")).join("cache"))
        .args(["campaign", spec_s, "--out", out_s, "--jobs", "1"])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let run = run_dir(&out, "barrier", "no_path");
    let t0 = std::time::Instant::now();
    // wait for the first NBV, then SIGKILL the episode (its pid is in run.lock)
    loop {
        let steps = std::fs::read_to_string(run.join("result.json"))
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .map_or(0, |v| v["steps"].as_array().map_or(0, |s| s.len()));
        if steps >= 2 {
            break;
        }
        assert!(t0.elapsed().as_secs() < 240, "no first NBV in 240 s");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let pid = lock_pid(&run).to_string();
    assert!(Command::new("kill").args(["-9", &pid]).status().unwrap().success());
    let status = campaign.wait().unwrap();
    assert_eq!(status.code(), Some(1));
    let f: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("failed.json")).unwrap()).unwrap();
    assert_eq!(f["signal"], 9, "{f}");
    assert_eq!(result(&run)["complete"], false, "the finished steps stay");
    let o = focusnbv(&["campaign", spec_s, "--out", out_s, "--retry-failed"]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(result(&run)["complete"], true);
    assert!(!run.join("failed.json").exists());
    assert_eq!(result(&run)["steps"].as_array().unwrap().len(), 5);
}

#[test]
fn sigterm_stops_a_campaign_cleanly_and_a_sigkilled_campaign_leaves_no_orphan() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("spec.toml");
    let sets = TINY.replace("nbvs=1", "nbvs=4");
    std::fs::write(&spec, format!("objects = [\"builtin:barrier\"]\nmethods = [\"no_path\", \"focus\"]\n{sets}"))
        .unwrap();
    let out = dir.path().join("c");
    let (spec_s, out_s) = (spec.to_str().unwrap(), out.to_str().unwrap());
    let runs = [run_dir(&out, "barrier", "no_path"), run_dir(&out, "barrier", "focus")];

    // SIGTERM (timeout, Slurm, systemd) is a Ctrl-C: the episodes stop
    // cleanly with their finished steps, nothing counts as failed
    let mut campaign = spawn_campaign(spec_s, out_s);
    for r in &runs {
        wait_for_steps(r, 2);
    }
    let pids: Vec<u32> = runs.iter().map(|r| lock_pid(r)).collect();
    assert!(Command::new("kill").args(["-TERM", &campaign.id().to_string()]).status().unwrap().success());
    let status = campaign.wait().unwrap();
    assert_eq!(status.code(), Some(1), "the campaign says it stopped");
    for (r, pid) in runs.iter().zip(&pids) {
        assert!(!process_lives(*pid), "episode {pid} outlived its campaign");
        let res = result(r);
        assert_eq!(res["complete"], false);
        assert!(res["steps"].as_array().unwrap().len() >= 2, "finished steps kept");
        assert!(r.join("map.bt").exists() && r.join("episode.mcap").exists());
        assert!(!r.join("failed.json").exists(), "a stopped run is not a failure");
        assert!(!r.join("run.lock").exists());
    }

    // SIGKILL: the campaign cannot forward anything; its episodes die with it
    let mut campaign = spawn_campaign(spec_s, out_s);
    for r in &runs {
        wait_for_steps(r, 2);
    }
    let pids: Vec<u32> = runs.iter().map(|r| lock_pid(r)).collect();
    campaign.kill().unwrap();
    campaign.wait().unwrap();
    let t0 = std::time::Instant::now();
    while pids.iter().any(|p| process_lives(*p)) {
        assert!(t0.elapsed().as_secs() < 10, "episodes {pids:?} orphaned by a SIGKILLed campaign");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    // their locks stay behind and name dead processes: the runs are incomplete, and rerun
    let o = focusnbv(&["campaign", "status", out_s, "--json"]);
    let st: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(st["counts"]["incomplete"], 2, "{st}");
    let o = focusnbv(&["campaign", spec_s, "--out", out_s]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("2 runs, 2 to run"), "{}", text(&o));
    for r in &runs {
        assert_eq!(result(r)["complete"], true);
        assert_eq!(result(r)["steps"].as_array().unwrap().len(), 5);
    }
}

#[test]
fn a_lock_names_its_process_by_boot_and_start_time_not_by_pid_alone() {
    use focusnbv::campaign::exec::Lock;
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("spec.toml");
    std::fs::write(&spec, format!("objects = [\"builtin:barrier\"]\nmethods = [\"no_path\"]\n{TINY}")).unwrap();
    let c = focusnbv::campaign::Campaign::create(
        &dir.path().join("c"),
        &focusnbv::campaign::CampaignSpec::load(&spec).unwrap().resolve().unwrap(),
        false,
    )
    .unwrap();
    let run = c.runs[0].clone();
    let rd = run.dir(&c.root);
    std::fs::create_dir_all(&rd).unwrap();
    std::fs::write(rd.join("episode.log"), "").unwrap();
    let write = |l: &Lock| std::fs::write(rd.join("run.lock"), serde_json::to_string(l).unwrap()).unwrap();
    // a live process (a sleep) that holds the lock: running
    let mut sleep = Command::new("sleep").arg("30").spawn().unwrap();
    let live = Lock::of_process(sleep.id());
    assert!(live.start_ticks.is_some() && live.boot_id.is_some());
    write(&live);
    assert_eq!(c.state(&run), focusnbv::campaign::RunState::Running);
    // the same pid, now another process (started at another time): stale
    write(&Lock { start_ticks: live.start_ticks.map(|t| t + 1), ..live.clone() });
    assert_eq!(c.state(&run), focusnbv::campaign::RunState::Incomplete);
    // written before a reboot: stale, whatever runs under that pid today
    write(&Lock { boot_id: Some("00000000-0000-0000-0000-000000000000".into()), ..live.clone() });
    assert_eq!(c.state(&run), focusnbv::campaign::RunState::Incomplete);
    // a lock of an earlier version (pid and host): live only if the pid is an episode's
    std::fs::write(rd.join("run.lock"), format!("{} {}\n", sleep.id(), live.host)).unwrap();
    assert_eq!(c.state(&run), focusnbv::campaign::RunState::Incomplete, "a sleep is no episode");
    // the process gone
    sleep.kill().unwrap();
    sleep.wait().unwrap();
    write(&live);
    assert_eq!(c.state(&run), focusnbv::campaign::RunState::Incomplete);
    // a campaign resumes over a stale lock: the run reruns and completes
    write(&Lock {
        start_ticks: Lock::of_process(std::process::id()).start_ticks.map(|t| t + 1),
        ..Lock::of_process(std::process::id())
    });
    let o = focusnbv(&["campaign", spec.to_str().unwrap(), "--out", c.root.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("1 runs, 1 to run") || text(&o).contains("1 run, 1 to run"), "{}", text(&o));
    assert_eq!(c.state(&run), focusnbv::campaign::RunState::Complete);
    assert!(!rd.join("run.lock").exists());
    // a campaign killed between its episode's complete result and the lock's
    // removal: the next start removes the dead lock of the complete run, and
    // keeps a live one
    let reopen = || {
        focusnbv::campaign::Campaign::create(
            &c.root,
            &focusnbv::campaign::CampaignSpec::load(&spec).unwrap().resolve().unwrap(),
            false,
        )
        .unwrap()
    };
    let mut sleep = Command::new("sleep").arg("30").spawn().unwrap();
    write(&Lock::of_process(sleep.id()));
    reopen();
    assert!(rd.join("run.lock").exists(), "a live lock stays");
    sleep.kill().unwrap();
    sleep.wait().unwrap();
    reopen();
    assert!(!rd.join("run.lock").exists(), "a dead lock goes");
    assert_eq!(c.state(&run), focusnbv::campaign::RunState::Complete);
    // so does a Slurm task's, when its task runs again on the complete run
    let dead = Lock::of_process(std::process::id());
    write(&Lock { start_ticks: dead.start_ticks.map(|t| t + 1), ..dead });
    let o = focusnbv(&["campaign", "run", c.root.to_str().unwrap(), "--index", "0"]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(!rd.join("run.lock").exists(), "a task's dead lock goes:\n{}", text(&o));
    assert_eq!(c.state(&run), focusnbv::campaign::RunState::Complete);
}

/// A run whose `run.lock` cannot be written after its episode started: the
/// campaign returns the error and the episode is killed and reaped, not left
/// running in no list that would stop or wait for it.
#[test]
fn an_episode_whose_lock_cannot_be_written_is_killed_and_reaped() {
    use focusnbv::campaign::{exec, Campaign, CampaignSpec};
    let dir = tempfile::tempdir().unwrap();
    let spec_path = dir.path().join("spec.toml");
    std::fs::write(&spec_path, format!("objects = [\"builtin:table\"]\nmethods = [\"no_path\"]\n{TINY}")).unwrap();
    let (spec, _) = CampaignSpec::load_resolved(&spec_path).unwrap();
    let root = dir.path().join("c");
    let c = Campaign::create(&root, &spec, false).unwrap();
    // an "episode" that waits (the shell stays: its command line names the script)
    let exe = dir.path().join("episode.sh");
    std::fs::write(&exe, "#!/bin/sh\nsleep 60\n").unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&exe, std::fs::Permissions::from_mode(0o755)).unwrap();
    // run.lock is a folder with a file in it: the lock's rename onto it fails
    let run = c.runs[0].dir(&root);
    std::fs::create_dir_all(run.join("run.lock/in")).unwrap();
    let stop = focusnbv::stop::StopRequests::default();
    let Err(e) = exec::execute(&c, &exe, &[0], 1, &stop, &mut exec::Silent) else {
        panic!("the lock's error was not reported")
    };
    assert!(e.to_string().contains("run.lock"), "{e}");
    // no child of this process runs the script any more (killed and reaped)
    let script = exe.display().to_string();
    let ours: Vec<String> = std::fs::read_dir("/proc")
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().to_str()?.parse::<u32>().ok())
        .filter(|pid| {
            let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
            let ppid = stat.rsplit_once(')').and_then(|(_, r)| r.split_whitespace().nth(1)?.parse::<u32>().ok());
            let cmdline = std::fs::read(format!("/proc/{pid}/cmdline")).unwrap_or_default();
            ppid == Some(std::process::id()) && String::from_utf8_lossy(&cmdline).contains(&script)
        })
        .map(|pid| pid.to_string())
        .collect();
    assert!(ours.is_empty(), "the episode is still there (running or a zombie): {ours:?}");
}
