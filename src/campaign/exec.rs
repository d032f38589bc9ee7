//! Running a campaign's episodes as child processes of the same binary (one
//! crash cannot take the campaign down), a few at a time, with their state
//! on disk: a run is complete when its `result.json` says so, failed when it
//! has a `failed.json`, running while its `run.lock` names a live process.

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

use serde::{Deserialize, Serialize};

use super::spawner::spawn_dying_with_process;
use super::spec::{CampaignSpec, Run};
use crate::error::{Error, Result};
use crate::stop::StopRequests;
use crate::util::write_json_atomic;

/// Where a run stands, from its folder.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RunState {
    /// Its `result.json` is complete.
    Complete,
    /// A live process holds its lock.
    Running,
    /// It ended with an error (`failed.json`).
    Failed,
    /// Started and stopped before the end (interrupted or killed with its campaign).
    Incomplete,
    /// Never started.
    Pending,
}

impl RunState {
    /// Every state, in the order status lists them.
    pub const ALL: [RunState; 5] =
        [RunState::Complete, RunState::Running, RunState::Failed, RunState::Incomplete, RunState::Pending];

    /// The state's name.
    pub fn name(&self) -> &'static str {
        match self {
            RunState::Complete => "complete",
            RunState::Running => "running",
            RunState::Failed => "failed",
            RunState::Incomplete => "incomplete",
            RunState::Pending => "pending",
        }
    }
}

/// What a failed run left: how it ended and the last lines it printed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Failure {
    /// Why it counts as failed.
    #[serde(default)]
    pub reason: String,
    /// The exit code (None: killed by a signal).
    pub exit_code: Option<i32>,
    /// The signal that killed it.
    pub signal: Option<i32>,
    /// The last lines of its `episode.log`.
    pub last_lines: Vec<String>,
    /// Wall time until it ended (s).
    pub wall_s: f64,
}

/// A campaign folder: its resolved spec and runs.
#[derive(Debug, Clone)]
pub struct Campaign {
    /// The campaign folder.
    pub root: PathBuf,
    /// The resolved spec (`campaign.toml`).
    pub spec: CampaignSpec,
    /// Every run, in index order.
    pub runs: Vec<Run>,
}

const SPEC_FILE: &str = "campaign.toml";
const RESULT: &str = "result.json";
const FAILED: &str = "failed.json";
const LOCK: &str = "run.lock";
const LOG: &str = "episode.log";

impl Campaign {
    /// Creates or reopens `root` for `spec` (resolved): writes `campaign.toml`
    /// first; a folder made for another spec is an error naming what changed
    /// (unless `force`, which replaces the spec and keeps the runs' folders).
    pub fn create(root: &Path, spec: &CampaignSpec, force: bool) -> Result<Self> {
        std::fs::create_dir_all(root).map_err(|e| Error::io(root, e))?;
        let path = root.join(SPEC_FILE);
        if path.exists() && !force {
            let old = CampaignSpec::load(&path)?;
            let changed = old.differences(spec);
            if !changed.is_empty() {
                return Err(Error::Input(format!(
                    "{} holds a campaign with another spec (changed: {}); use a new --out folder, or --force to replace it",
                    root.display(),
                    changed.join(", ")
                )));
            }
        }
        remove_dead_writers_temporaries(root)?;
        crate::util::write_atomic(&path, spec.to_toml()?.as_bytes())?;
        let c = Self { root: root.to_path_buf(), runs: spec.runs(), spec: spec.clone() };
        c.remove_dead_locks()?;
        Ok(c)
    }

    /// Removes the locks whose process is gone. A rerun's spawn replaces its
    /// own, but a campaign killed between its episode's complete result and
    /// the lock's removal leaves one in a run that is never run again.
    fn remove_dead_locks(&self) -> Result<()> {
        self.runs.iter().try_for_each(|run| self.remove_dead_lock(run))
    }

    /// Removes `run`'s lock if its process is gone.
    fn remove_dead_lock(&self, run: &Run) -> Result<()> {
        let lock = run.dir(&self.root).join(LOCK);
        if lock.exists() && !lock_alive(&lock) {
            match std::fs::remove_file(&lock) {
                Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(Error::io(&lock, e)),
                _ => {}
            }
        }
        Ok(())
    }

    /// Opens an existing campaign folder.
    pub fn open(root: &Path) -> Result<Self> {
        let path = root.join(SPEC_FILE);
        if !path.exists() {
            return Err(Error::input_file(&path, "not a campaign folder (no campaign.toml)"));
        }
        let spec = CampaignSpec::load(&path)?;
        Ok(Self { root: root.to_path_buf(), runs: spec.runs(), spec })
    }

    /// The run of an index (an input error when there is none).
    pub fn run(&self, index: usize) -> Result<&Run> {
        self.runs
            .get(index)
            .ok_or_else(|| Error::Input(format!("--index {index}: the campaign has runs 0..{}", self.runs.len())))
    }

    /// The state of a run, from its folder.
    pub fn state(&self, run: &Run) -> RunState {
        let dir = run.dir(&self.root);
        if read_result(&dir).is_some_and(|r| r.complete) {
            RunState::Complete
        } else if lock_alive(&dir.join(LOCK)) {
            RunState::Running
        } else if dir.join(FAILED).exists() {
            RunState::Failed
        } else if dir.join(RESULT).exists() || dir.join(LOG).exists() {
            RunState::Incomplete
        } else {
            RunState::Pending
        }
    }

    /// The failure record of a failed run.
    pub fn failure(&self, run: &Run) -> Option<Failure> {
        let text = std::fs::read_to_string(run.dir(&self.root).join(FAILED)).ok()?;
        serde_json::from_str(&text).ok()
    }

    /// The runs still to do: incomplete and pending ones, failed ones with `retry_failed`.
    pub fn todo(&self, retry_failed: bool) -> Vec<usize> {
        self.runs
            .iter()
            .filter(|r| match self.state(r) {
                RunState::Incomplete | RunState::Pending => true,
                RunState::Failed => retry_failed,
                RunState::Complete | RunState::Running => false,
            })
            .map(|r| r.index)
            .collect()
    }
}

/// What the progress display is told.
pub trait Monitor {
    /// Every second or so: the runs now running (with their NBV step and
    /// total), how many are done, failed and left, and the ETA (s) when known.
    fn update(&mut self, _progress: &Progress) {}
    /// A run ended.
    fn finished(&mut self, _run: &Run, _outcome: &Outcome) {}
}

/// A snapshot of the campaign for the display.
#[derive(Debug, Clone, Default)]
pub struct Progress {
    /// Runs of this invocation.
    pub total: usize,
    /// Runs finished complete in this invocation.
    pub done: usize,
    /// Runs failed in this invocation.
    pub failed: usize,
    /// Running: short name, NBV steps done, NBVs in all.
    pub running: Vec<(String, usize, usize)>,
    /// Estimated seconds to the end.
    pub eta_s: Option<f64>,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Complete.
    Complete {
        /// Wall time of the run (s).
        wall_s: f64,
        /// Its final coverage.
        coverage: f64,
    },
    /// Failed (recorded in `failed.json`).
    Failed(Failure),
    /// Stopped by Ctrl-C: its finished steps stay, it reruns next time.
    Interrupted,
}

/// The part of `result.json` a campaign reads.
#[derive(Debug, Deserialize)]
struct ResultHead {
    complete: bool,
    #[serde(default)]
    coverage: f64,
    #[serde(default)]
    wall_s: f64,
    #[serde(default)]
    steps: Vec<serde::de::IgnoredAny>,
    #[serde(default)]
    config: Option<NbvsOnly>,
}

#[derive(Debug, Deserialize)]
struct NbvsOnly {
    nbvs: usize,
}

fn read_result(dir: &Path) -> Option<ResultHead> {
    serde_json::from_str(&std::fs::read_to_string(dir.join(RESULT)).ok()?).ok()
}

fn hostname() -> String {
    crate::provenance::host_name()
}

/// `run.json`: the run, the program that ran it and the machine.
#[derive(Serialize)]
struct RunRecord<'a> {
    #[serde(flatten)]
    run: &'a Run,
    program: crate::provenance::Program,
    machine: crate::provenance::Machine,
}

/// `run.lock`: the process that runs a run. A pid alone cannot tell: once
/// its process is gone (killed, or the machine rebooted) the pid may name
/// another one. Its start time since boot and the boot id identify it on its
/// host; the Slurm job id lets other nodes ask the queue.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Lock {
    /// The episode's process id.
    pub pid: u32,
    /// The host it runs on.
    pub host: String,
    /// `/proc/sys/kernel/random/boot_id` of that host when it started.
    #[serde(default)]
    pub boot_id: Option<String>,
    /// Its start time in clock ticks after boot (`/proc/PID/stat`, field 22).
    #[serde(default)]
    pub start_ticks: Option<u64>,
    /// The Slurm job it runs in.
    #[serde(default)]
    pub slurm_job: Option<String>,
}

fn boot_id() -> Option<String> {
    std::fs::read_to_string("/proc/sys/kernel/random/boot_id").ok().map(|s| s.trim().to_string())
}

/// A process's state letter and start time (ticks after boot), from `/proc/PID/stat`.
fn proc_stat(pid: u32) -> Option<(String, u64)> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // the command name (field 2) may hold spaces and parentheses: split after the last ')'
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    Some((fields.first()?.to_string(), fields.get(19)?.parse().ok()?))
}

impl Lock {
    /// The lock of process `pid` on this host, now.
    pub fn of_process(pid: u32) -> Self {
        Self {
            pid,
            host: hostname(),
            boot_id: boot_id(),
            start_ticks: proc_stat(pid).map(|s| s.1),
            slurm_job: std::env::var("SLURM_JOB_ID").ok(),
        }
    }

    /// Reads a lock: JSON, or the `PID HOST [JOB]` line of earlier versions.
    pub fn read(path: &Path) -> Option<Self> {
        let text = std::fs::read_to_string(path).ok()?;
        if let Ok(lock) = serde_json::from_str(&text) {
            return Some(lock);
        }
        let mut it = text.split_whitespace();
        let (pid, host) = (it.next()?.parse().ok()?, it.next()?.to_string());
        Some(Self { pid, host, boot_id: None, start_ticks: None, slurm_job: it.next().map(str::to_string) })
    }

    /// True while the process it names runs: on this host, the same process
    /// (same boot, same start time) and not a zombie; on another host, a
    /// Slurm job still in the queue (a lock of another host without a job
    /// counts as live: nothing here can tell).
    pub fn alive(&self) -> bool {
        if self.host != hostname() {
            return match &self.slurm_job {
                Some(job) => crate::campaign::slurm::job_queued(job),
                None => true,
            };
        }
        if let (Some(then), Some(now)) = (&self.boot_id, boot_id()) {
            if *then != now {
                return false;
            }
        }
        match proc_stat(self.pid) {
            Some((state, _)) if state == "Z" => false,
            Some((_, start)) => match self.start_ticks {
                Some(t) => t == start,
                // a lock of an earlier version (pid and host only): the pid
                // must at least be an episode's
                None => std::fs::read(format!("/proc/{}/cmdline", self.pid))
                    .is_ok_and(|c| c.split(|&b| b == 0).any(|a| a == b"episode")),
            },
            None => false,
        }
    }
}

fn lock_alive(path: &Path) -> bool {
    Lock::read(path).is_some_and(|l| l.alive())
}

fn last_lines(path: &Path, n: usize) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    // progress bars redraw with carriage returns: keep what a terminal would show
    let lines: Vec<String> = text
        .lines()
        .map(|l| l.rsplit('\r').next().unwrap_or("").trim_end().to_string())
        .filter(|l| !l.is_empty())
        .collect();
    lines[lines.len().saturating_sub(n)..].to_vec()
}

/// One child episode.
struct Running {
    run: Run,
    child: Child,
    started: Instant,
    dir: PathBuf,
}

fn spawn(c: &Campaign, run: &Run, exe: &Path, threads: usize) -> Result<Running> {
    let dir = run.dir(&c.root);
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
    // a rerun starts the episode over: the old failure no longer stands, and
    // the temporary files of a run killed mid-write go
    let _ = std::fs::remove_file(dir.join(FAILED));
    remove_temporaries(&dir)?;
    let record =
        RunRecord { run, program: crate::provenance::Program::this(), machine: crate::provenance::Machine::this() };
    write_json_atomic(&dir.join("run.json"), &record)?;
    let log = File::create(dir.join(LOG)).map_err(|e| Error::io(dir.join(LOG), e))?;
    let err = log.try_clone().map_err(|e| Error::io(dir.join(LOG), e))?;
    use std::os::unix::process::CommandExt;
    // a Python method runs in Python's episode, with the same arguments
    let (program, prefix): (PathBuf, &[&str]) = if super::spec::python_method(&run.method).is_some() {
        (std::env::var_os("FOCUSNBV_PYTHON").map_or_else(|| "python3".into(), PathBuf::from), &["-m", "focusnbv"])
    } else {
        (exe.to_path_buf(), &[])
    };
    let mut cmd = Command::new(&program);
    cmd.args(prefix)
        .args(run.episode_args(&c.spec, &dir))
        // its share of the cores (never a result: the same episode for any number)
        .args(["--threads".to_string(), threads.to_string()])
        // its own process group: a terminal's Ctrl-C reaches the campaign, which forwards it once
        .process_group(0)
        .stdin(Stdio::null())
        .stdout(log)
        .stderr(err);
    // the episode dies with the campaign, even a SIGKILLed one, whichever thread runs it
    let mut child = spawn_dying_with_process(cmd).map_err(|e| Error::io(&program, e))?;
    // the lock names the child, so it comes after it; a child whose lock
    // cannot be written would be in no list to stop or wait for: it goes now
    if let Err(e) = write_json_atomic(&dir.join(LOCK), &Lock::of_process(child.id())) {
        let _ = child.kill();
        let _ = child.wait();
        return Err(e);
    }
    Ok(Running { run: run.clone(), child, started: Instant::now(), dir })
}

/// Removes what [`crate::util::write_atomic`] leaves when killed mid-write
/// (`.NAME.PID.N.tmp`) in a run folder no process is writing.
fn remove_temporaries(dir: &Path) -> Result<()> {
    remove_temporaries_where(dir, |_| true)
}

/// Removes the temporaries a killed campaign left in its folder (a
/// `campaign.toml` being replaced: `.campaign.toml.PID.N.tmp`) whose writer
/// is gone; a live campaign's are its own business.
fn remove_dead_writers_temporaries(root: &Path) -> Result<()> {
    let prefix = format!(".{SPEC_FILE}.");
    remove_temporaries_where(root, |name| {
        let Some(rest) = name.strip_prefix(&prefix) else { return false };
        let pid = rest.split('.').next().and_then(|p| p.parse::<i32>().ok());
        // SAFETY: kill(2) with signal 0 only asks whether the process exists.
        !pid.is_some_and(|pid| pid > 0 && unsafe { libc::kill(pid, 0) } == 0)
    })
}

/// Removes the temporaries `.NAME.PID.N.tmp` in `dir` whose name `remove` accepts.
fn remove_temporaries_where(dir: &Path, remove: impl Fn(&str) -> bool) -> Result<()> {
    for e in std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))? {
        let p = e.map_err(|e| Error::io(dir, e))?.path();
        let name = p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        if name.starts_with('.') && name.ends_with(".tmp") && remove(&name) {
            std::fs::remove_file(&p).map_err(|e| Error::io(&p, e))?;
        }
    }
    Ok(())
}

fn outcome(r: &Running, status: ExitStatus, stopping: bool) -> Result<Outcome> {
    use std::os::unix::process::ExitStatusExt;
    let _ = std::fs::remove_file(r.dir.join(LOCK));
    let wall_s = r.started.elapsed().as_secs_f64();
    // a complete result.json is written last, after map.bt and the log: an
    // episode killed after it (a second Ctrl-C, a kill in the soak) is done
    if let Some(res) = read_result(&r.dir).filter(|res| res.complete) {
        return Ok(Outcome::Complete { wall_s, coverage: res.coverage });
    }
    if stopping {
        return Ok(Outcome::Interrupted);
    }
    let reason = match (status.code(), read_result(&r.dir)) {
        (Some(0), Some(res)) => format!("ended without error after {} of its steps", res.steps.len()),
        (Some(0), None) => "ended without error and without a result".to_string(),
        (Some(c), _) => format!("exited with code {c}"),
        (None, _) => format!("killed by signal {}", status.signal().unwrap_or(0)),
    };
    let f = Failure {
        reason,
        exit_code: status.code(),
        signal: status.signal(),
        last_lines: last_lines(&r.dir.join(LOG), 20),
        wall_s,
    };
    write_json_atomic(&r.dir.join(FAILED), &f)?;
    Ok(Outcome::Failed(f))
}

/// Sends `signal` to a child: SIGINT for the episode's clean stop, SIGKILL
/// for the second request (a forwarded second SIGINT could reach the episode
/// within a second of the first, where it counts as the same request).
fn signal(child: &Child, signal: libc::c_int) {
    // SAFETY: kill(2) on a pid this process spawned and has not reaped yet.
    unsafe {
        libc::kill(child.id() as libc::pid_t, signal);
    }
}

/// A campaign that cannot go on (`e`: a run folder it cannot write, a child
/// it cannot wait for) stops its running episodes cleanly and waits for
/// them before it returns the error: they keep their finished steps.
fn stop_all(running: &mut Vec<Running>, e: Error) -> Error {
    for r in running.iter() {
        signal(&r.child, libc::SIGINT);
    }
    for mut r in running.drain(..) {
        let _ = r.child.wait();
        let _ = std::fs::remove_file(r.dir.join(LOCK));
    }
    e
}

/// Runs `todo` (run indices) with up to `jobs` episodes at once, the binary
/// `exe` for each. `stop` (Ctrl-C) interrupts the running episodes, which keep
/// their finished steps, and starts no more. Returns the outcomes in order of
/// completion.
pub fn execute(
    c: &Campaign,
    exe: &Path,
    todo: &[usize],
    jobs: usize,
    stop: &StopRequests,
    monitor: &mut dyn Monitor,
) -> Result<Vec<(usize, Outcome)>> {
    let jobs = jobs.max(1);
    let threads = (crate::episode::default_threads() / jobs).max(1);
    let mut queue: std::collections::VecDeque<usize> = todo.iter().copied().collect();
    let mut running: Vec<Running> = vec![];
    let mut outcomes = vec![];
    // earlier complete runs' wall times seed the ETA
    let mut walls: Vec<f64> =
        c.runs.iter().filter_map(|r| read_result(&r.dir(&c.root)).filter(|h| h.complete).map(|h| h.wall_s)).collect();
    let mut signals_sent = 0;
    let mut last_update = Instant::now() - Duration::from_secs(10);
    loop {
        let requests = stop.count();
        let stopping = requests > 0;
        // the first request stops the episodes cleanly, the second at once
        while signals_sent < requests.min(2) {
            let sig = if signals_sent == 0 { libc::SIGINT } else { libc::SIGKILL };
            for r in &running {
                signal(&r.child, sig);
            }
            signals_sent += 1;
        }
        while !stopping && running.len() < jobs {
            let Some(i) = queue.pop_front() else { break };
            match spawn(c, &c.runs[i], exe, threads) {
                Ok(r) => running.push(r),
                Err(e) => return Err(stop_all(&mut running, e)),
            }
        }
        let mut k = 0;
        while k < running.len() {
            let waited = running[k].child.try_wait().map_err(|e| Error::io(exe, e));
            match waited {
                Err(e) => return Err(stop_all(&mut running, e)),
                Ok(Some(status)) => {
                    let r = running.swap_remove(k);
                    let o = match outcome(&r, status, stopping) {
                        Ok(o) => o,
                        Err(e) => return Err(stop_all(&mut running, e)),
                    };
                    if let Outcome::Complete { wall_s, .. } = o {
                        walls.push(wall_s);
                    }
                    monitor.finished(&r.run, &o);
                    outcomes.push((r.run.index, o));
                }
                Ok(None) => k += 1,
            }
        }
        if running.is_empty() && (queue.is_empty() || stopping) {
            break;
        }
        if last_update.elapsed() >= Duration::from_secs(1) {
            last_update = Instant::now();
            monitor.update(&progress(todo.len(), &outcomes, &walls, &running, queue.len(), jobs));
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    Ok(outcomes)
}

/// Where a campaign of `total` runs stands: the runs done and failed, the
/// running ones' steps, and the time left from the median wall time of the
/// complete runs (`walls`) with `queued` runs still to start.
fn progress(
    total: usize,
    outcomes: &[(usize, Outcome)],
    walls: &[f64],
    running: &[Running],
    queued: usize,
    jobs: usize,
) -> Progress {
    let mut p = Progress {
        total,
        done: outcomes.iter().filter(|o| matches!(o.1, Outcome::Complete { .. })).count(),
        failed: outcomes.iter().filter(|o| matches!(o.1, Outcome::Failed(_))).count(),
        ..Default::default()
    };
    let mut left_s = 0.0;
    let median = (!walls.is_empty()).then(|| crate::util::median(walls));
    for r in running {
        let head = read_result(&r.dir);
        let nbvs = head.as_ref().and_then(|h| h.config.as_ref()).map_or(0, |c| c.nbvs);
        let steps = head.as_ref().map_or(0, |h| h.steps.len().saturating_sub(1));
        p.running.push((r.run.short(), steps, nbvs));
        if let Some(m) = median {
            left_s += (m - r.started.elapsed().as_secs_f64()).max(0.0);
        }
    }
    p.eta_s = median.map(|m| (left_s + m * queued as f64) / jobs as f64);
    p
}

/// Runs one run (Slurm's array task): skipped when complete (its lock
/// removed if its process is gone: a task killed between the complete result
/// and the lock's removal left it), otherwise run from the start. Returns its
/// outcome (None: it was complete already).
pub fn run_one(c: &Campaign, index: usize, exe: &Path, stop: &StopRequests) -> Result<Option<Outcome>> {
    let run = c.run(index)?;
    match c.state(run) {
        RunState::Complete => {
            c.remove_dead_lock(run)?;
            return Ok(None);
        }
        RunState::Running => {
            return Err(Error::Runtime(format!("run {index} ({}) is running in another process", run.short())))
        }
        _ => {}
    }
    if stop.count() > 0 {
        return Ok(Some(Outcome::Interrupted));
    }
    let out = execute(c, exe, &[index], 1, stop, &mut Silent)?;
    Ok(Some(out.into_iter().next().map_or(Outcome::Interrupted, |o| o.1)))
}

/// A monitor that shows nothing.
pub struct Silent;
impl Monitor for Silent {}

/// Counts of runs by state, and the failures.
#[derive(Debug, Clone, Serialize)]
pub struct Status {
    /// Runs by state name.
    pub counts: std::collections::BTreeMap<&'static str, usize>,
    /// Failed runs: folder and failure.
    pub failures: Vec<(String, Failure)>,
    /// Wall time of the complete runs (s).
    pub used_s: f64,
    /// Estimated wall time of the rest, one at a time (s): the median complete run's times the runs left.
    pub left_s: Option<f64>,
}

impl Campaign {
    /// Where the campaign stands.
    pub fn status(&self) -> Status {
        let mut counts: std::collections::BTreeMap<&'static str, usize> =
            RunState::ALL.iter().map(|s| (s.name(), 0)).collect();
        let mut failures = vec![];
        let mut walls = vec![];
        for r in &self.runs {
            let s = self.state(r);
            *counts.entry(s.name()).or_default() += 1;
            match s {
                RunState::Complete => {
                    if let Some(h) = read_result(&r.dir(&self.root)) {
                        walls.push(h.wall_s);
                    }
                }
                RunState::Failed => {
                    if let Some(f) = self.failure(r) {
                        let rel = r.dir(&self.root).strip_prefix(&self.root).map(Path::to_path_buf).unwrap_or_default();
                        failures.push((rel.to_string_lossy().into_owned(), f));
                    }
                }
                _ => {}
            }
        }
        let left = self.runs.len() - counts["complete"];
        let left_s = (!walls.is_empty()).then(|| crate::util::median(&walls) * left as f64);
        Status { counts, failures, used_s: walls.iter().sum(), left_s }
    }
}
